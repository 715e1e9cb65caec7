# SPDX-License-Identifier: GPL-2.0-or-later
"""scripts/compare --figures-only on fake outputs of both solvers: every
figure, CSV and summary.md is written, with finite values; missing outputs
are n/a, not a crash."""

import csv
import json
import math
import os
import re
import subprocess
import sys

import pytest

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.abspath(os.path.join(HERE, "..", ".."))
SCRIPTS = os.path.join(ROOT, "scripts")
if SCRIPTS not in sys.path:
    sys.path.insert(0, SCRIPTS)
if HERE not in sys.path:
    sys.path.insert(0, HERE)

from collapse.figures import OUTPUT_PATTERN  # noqa: E402
from conftest import load_script  # noqa: E402
from fake_run import write_fake_run  # noqa: E402

A_VALUES = (0.55, 1.0, 2.0)
VALID_BASE = os.path.join(ROOT, "tests", "data", "valid_base.toml")
BUILD = os.environ.get("COLLAPSE_BUILD_DIR", os.path.join(ROOT, "build"))


def build_without_solvers(path):
    """A build directory with the case library (compare reads cases through
    it) and no solver."""
    path.mkdir(parents=True, exist_ok=True)
    (path / "python").symlink_to(os.path.join(BUILD, "python"))
    return path
FILES = ["fig3.png", "fig4.png", "fig5.png", "fig6.png", "fig7.png", "fig8.png",
         "fig5.csv", "fig6.csv", "fig7.csv", "fig8.csv", "summary.md"]


def make_set(tmp_path, solvers=("sph", "dem"), skip=(), a_values=A_VALUES):
    set_dir = tmp_path / "fakeset"
    set_dir.mkdir()
    res = tmp_path / "results"
    res.mkdir()
    for a in a_values:
        stem = f"a{a}"
        (set_dir / f"{stem}.toml").write_text(
            f'include = "{VALID_BASE}"\nname = "{stem}"\n[geometry]\nr_i = 5.68e-3\naspect_ratio = {a}\n'
            "[run]\nt_max = 1.0\noutput_interval = 0.05\n")
        for solver in solvers:
            if (solver, a) in skip:
                continue
            out = res / OUTPUT_PATTERN[solver].format(case=stem)
            out.parent.mkdir(parents=True, exist_ok=True)
            # SPH at its friction angle; DEM at a lower repose angle, so a
            # longer runout, as the seed found
            write_fake_run(str(out), solver, a, theta=30.0 if solver == "sph" else 24.0)
    return set_dir, res


def run_compare(set_dir, res, *extra):
    env = dict(os.environ, PYTHONDONTWRITEBYTECODE="1")
    return subprocess.run(["/usr/bin/python3", os.path.join(SCRIPTS, "compare"), str(set_dir),
                           "--results", str(res), *extra],
                          capture_output=True, text=True, env=env, timeout=120)


def read_csv(path):
    with open(path) as f:
        return list(csv.DictReader(f))


def test_figures_only_writes_everything_finite(tmp_path):
    set_dir, res = make_set(tmp_path)
    p = run_compare(set_dir, res, "--figures-only")
    assert p.returncode == 0, p.stderr
    for name in FILES:
        assert (res / name).stat().st_size > 0, name
    fig5 = read_csv(res / "fig5.csv")
    for solver in ("sph", "dem"):
        rows = [r for r in fig5 if r["solver"] == solver]
        assert sorted(float(r["a"]) for r in rows) == list(A_VALUES)
        for r in rows:
            for k in ("hf_over_hi", "hf_over_ri", "rf_over_ri"):
                assert math.isfinite(float(r[k]))
    assert {"geometric_theta24", "geometric_theta30", "lube2004"} <= {r["solver"] for r in fig5}
    for name, cols in (("fig6.csv", ["t_n", "h_center_over_hi", "h_corner_over_hi"]),
                       ("fig7.csv", ["a", "dE_over_Epi"]), ("fig8.csv", ["a", "t_n", "Ef_over_Ed"])):
        rows = read_csv(res / name)
        assert rows, name
        for r in rows:
            for k in cols:
                assert math.isfinite(float(r[k])), (name, k, r)
    assert {r["solver"] for r in read_csv(res / "fig6.csv")} == {"sph", "dem"}
    assert {float(r["a"]) for r in read_csv(res / "fig8.csv")} == set(A_VALUES)
    summary = (res / "summary.md").read_text()
    for word in ("h_f / h_i", "r_f / r_i", "dE / E_pi", "0:00:12"):
        assert word in summary
    verdicts = [line.split("|")[3].strip() for line in summary.splitlines()
                if line.startswith("| ") and "**" in line]
    assert len(verdicts) == 6
    # the fake deposits are geometric: flat top at 0.55, cone at 2.0, DEM runout larger,
    # dE/E_pi growing with a, friction share growing in time and largest at 0.55
    assert verdicts == ["**holds**"] * 6, summary


def test_summary_with_the_sets_uncertainty(tmp_path):
    """With uncertainty.json in the case folder every value is v +- u, each
    SPH-DEM difference is resolved or not by 2 sqrt(u_s^2 + u_d^2), figures 5
    and 7 carry the uncertainties, and a finding whose margin is inside 2u
    is undecided; without the file the summary says none is known."""
    set_dir, res = make_set(tmp_path)
    p = run_compare(set_dir, res, "--figures-only")
    assert p.returncode == 0, p.stderr
    plain = (res / "summary.md").read_text()
    assert "No uncertainty is known for this set" in plain and "±" not in plain
    from collapse import uncertainty as U
    f5 = {(r["solver"], float(r["a"])): r for r in read_csv(res / "fig5.csv")}
    # the fake DEM runs out further than SPH at every a: make a = 1.0's
    # difference unresolved (u of 30 %) and the others resolved (u of 0.1 %)
    for a in A_VALUES:
        u = 0.30 if a == 1.0 else 0.001
        for solver in ("sph", "dem"):
            U.merge_parts(str(set_dir / U.FILE_NAME), f"a{a}", solver,
                          {"packing" if solver == "dem" else "discretisation":
                           {"relative": {m: u for m in U.METRICS}, "source": "test"}}, "test")
    p = run_compare(set_dir, res, "--figures-only")
    assert p.returncode == 0, p.stderr
    text = (res / "summary.md").read_text()
    assert "No uncertainty is known" not in text and "uncertainty.json" in text
    rows = {}
    for block in text.split("### ")[1:]:
        stem = block.split()[0]
        for line in block.splitlines():
            if line.startswith("| r_f / r_i"):
                rows[stem] = line
    rf_s = float(f5["sph", 1.0]["rf_over_ri"])
    assert f"{rf_s:.4g} ± {0.3 * rf_s:.2g}" in rows["a1.0"]
    assert " unresolved" in rows["a1.0"] and " resolved" in rows["a0.55"] and "unresolved" not in rows["a0.55"]
    fig5 = read_csv(res / "fig5.csv")
    dem1 = next(r for r in fig5 if r["solver"] == "dem" and float(r["a"]) == 1.0)
    assert float(dem1["u_rf_over_ri"]) == pytest.approx(0.3 * float(dem1["rf_over_ri"]), rel=1e-6)
    assert all(r["u_dE_over_Epi"] for r in read_csv(res / "fig7.csv") if r["solver"] in ("sph", "dem"))
    finding3 = next(line for line in text.splitlines() if line.startswith("| 3 |"))
    assert "**undecided**" in finding3, finding3


def test_missing_outputs_are_na(tmp_path):
    set_dir, res = make_set(tmp_path, solvers=("sph",), skip={("sph", 2.0)})
    # a killed run: plotted, listed with its status, not judged
    write_fake_run(str(res / "sph_a0.55.h5"), "sph", 0.55, status="running", ragged=True)
    (res / "dem_a1.0").mkdir()
    (res / "dem_a1.0" / "dem.h5").write_bytes(b"truncated garbage")
    # not --figures-only, but nothing is built: every run is skipped
    nobuild = build_without_solvers(tmp_path / "nobuild")
    env = dict(os.environ, COLLAPSE_BUILD_DIR=str(nobuild), PYTHONDONTWRITEBYTECODE="1")
    p = subprocess.run(["/usr/bin/python3", os.path.join(SCRIPTS, "compare"), str(set_dir),
                        "--results", str(res)], capture_output=True, text=True, env=env,
                       timeout=120)
    assert p.returncode == 0, p.stderr
    skipped = [line for line in p.stdout.splitlines() if line.startswith("skip ")]
    assert len(skipped) == 6 and all("not built" in line for line in skipped), p.stdout
    assert "# Collapse comparison" in p.stdout  # the summary is printed at the end
    for name in FILES:
        assert (res / name).exists(), name
    summary = (res / "summary.md").read_text()
    assert "n/a (no output; bin/sph not built)" in summary
    assert "n/a (unreadable" in summary
    assert "| SPH | a0.55 | 0.55 | running |" in summary
    rows = {int(line.split("|")[1]): line.split("|")[3].strip() for line in summary.splitlines()
            if line.startswith("| ") and "**" in line}
    assert rows[1] == "**n/a**"        # a = 0.55: only a killed run
    assert rows[2] == "**n/a**"        # a = 2.0: nothing
    assert rows[3] == "**n/a**"        # no DEM
    assert rows[4] == "**n/a**"        # a single completed SPH run (a = 1.0)
    assert {float(r["a"]) for r in read_csv(res / "fig5.csv") if r["solver"] == "sph"} == {0.55, 1.0}
    assert not read_csv(res / "fig8.csv")       # no DEM: header only


def test_up_to_date_decision(tmp_path):
    """A completed output with a matching sidecar is reused, also after a
    comment is added to its case; a case whose values changed is not."""
    cmp = load_script("compare")
    set_dir, res = make_set(tmp_path, solvers=("sph",))
    case = str(set_dir / "a1.0.toml")
    # a loadable case (the demo's, resolved into one file), so that the
    # fingerprint is that of its values
    from collapse.case import case_toml, load_case
    with open(case, "w") as f:
        f.write(case_toml(load_case(os.path.join(ROOT, "cases", "demo", "a1.0.toml"))))
    def up_to_date():
        return cmp.up_to_date(str(res), "sph", "a1.0", cmp.case_sha256(load_case(case)))
    assert up_to_date() == (False, "no sidecar")
    with open(cmp.sidecar_path(str(res), "sph", "a1.0"), "w") as f:
        json.dump({"case_sha256": cmp.case_sha256(load_case(case)), "case": cmp.relative_case(case)}, f)
    out = res / "sph_a1.0.h5"
    assert up_to_date() == (True, "up to date")
    with open(case, "a") as f:
        f.write("# edited\n")
    assert up_to_date() == (True, "up to date")
    with open(case) as f:
        text = f.read()
    with open(case, "w") as f:
        f.write(re.sub(r"(?m)^t_max = .*$", "t_max = 9.0", text))
    assert up_to_date() == (False, "case changed")
    # the rerun may replace the output compare made from this case file, not
    # one another case file left in the results (unless --force)
    assert cmp.may_replace(str(res), "sph", "a1.0", case, force=False)
    assert not cmp.may_replace(str(res), "sph", "a1.0", str(set_dir / "a2.0.toml"), force=False)
    assert cmp.may_replace(str(res), "sph", "a1.0", str(set_dir / "a2.0.toml"), force=True)
    # a killed run is never up to date
    write_fake_run(str(out), "sph", 1.0, status="running")
    with open(cmp.sidecar_path(str(res), "sph", "a1.0"), "w") as f:
        json.dump({"case_sha256": cmp.case_sha256(load_case(case))}, f)
    assert up_to_date() == (False, "status running")
    with pytest.raises(SystemExit):
        cmp.main([str(tmp_path / "missing_dir")])


FAKE_SOLVER = """#!/usr/bin/python3
# a stand-in solver: writes a fake output for the case it is given
import os, re, sys, time
sys.path.insert(0, {here!r})
sys.path.insert(0, {scripts!r})
from fake_run import write_fake_run
args = sys.argv[1:]
solver = {solver!r}
if solver == "sph":
    case, out = args[0], args[args.index("-o") + 1]
else:
    case, outdir = args[args.index("-case") + 1], args[args.index("-out") + 1]
    os.makedirs(outdir, exist_ok=True)
    out = os.path.join(outdir, "dem.h5")
a = float(re.search(r"aspect_ratio = ([0-9.]+)", open(case).read()).group(1))
if os.environ.get("FAKE_FAIL") == solver + str(a):
    sys.exit(3)
if solver == "sph":  # as sph does: SIGUSR1 asks for one thread more
    import signal
    signal.signal(signal.SIGUSR1, lambda *_: print("SIGUSR1: one thread more", flush=True))
time.sleep(float(os.environ.get(f"FAKE_SLEEP_{{solver}}{{a}}", os.environ.get("FAKE_SLEEP_" + solver, "0.2"))))
write_fake_run(out, solver, a, theta=30.0 if solver == "sph" else 24.0)
print("fake", solver, case, out)
"""


def fake_solvers(tmp_path):
    """tmp_path/build: the case library and the stand-in solvers."""
    bindir = build_without_solvers(tmp_path / "build") / "bin"
    bindir.mkdir()
    for solver, exe in (("sph", "sph"), ("dem", "liggghts-collapse")):
        p = bindir / exe
        p.write_text(FAKE_SOLVER.format(here=HERE, scripts=SCRIPTS, solver=solver))
        p.chmod(0o755)


def test_runs_missing_outputs_then_reuses_them(tmp_path):
    set_dir, res = make_set(tmp_path, solvers=(), a_values=(0.55, 2.0))
    fake_solvers(tmp_path)
    env = dict(os.environ, COLLAPSE_BUILD_DIR=str(tmp_path / "build"),
               PYTHONDONTWRITEBYTECODE="1", FAKE_FAIL="dem2.0")
    cmd = ["/usr/bin/python3", os.path.join(SCRIPTS, "compare"), str(set_dir), "--results",
           str(res), "--jobs", "2"]
    p = subprocess.run(cmd, capture_output=True, text=True, env=env, timeout=120)
    assert p.returncode == 0, p.stderr
    assert p.stdout.count("start ") == 4
    assert "FAILED dem a2.0: exit 3" in p.stdout
    for name in FILES:
        assert (res / name).exists(), name
    side = json.loads((res / "sph_a2.0.run.json").read_text())
    assert side["returncode"] == 0 and side["status"] == "completed"
    assert (res / "logs" / "sph_a2.0.log").read_text().startswith("fake sph")
    summary = (res / "summary.md").read_text()
    assert "run failed: exit 3" in summary
    # second pass: everything that completed is reused, the failed run is retried
    p = subprocess.run(cmd, capture_output=True, text=True, env=env, timeout=120)
    assert p.returncode == 0, p.stderr
    assert p.stdout.count("reuse ") == 3
    assert p.stdout.count("start ") == 1 and "start  dem a2.0" in p.stdout


def test_a_free_core_goes_to_the_running_sph_run(tmp_path):
    """A core that a finished run leaves, with no run left to start, is
    given to the running SPH run (SIGUSR1, once: sph is the same run to the
    bit on 1 or 2 threads), never to a DEM run; the DEM runs start first,
    but the longest SPH run at once (compare's start_order), so that the
    set ends on SPH runs. One run a core (--jobs = the cores), so that each
    starts on one thread whatever the machine."""
    cores = os.cpu_count() or 1
    if cores < 2:
        pytest.skip("one core: no core to give")
    set_dir, res = make_set(tmp_path, solvers=(), a_values=(0.55, 2.0))
    fake_solvers(tmp_path)
    env = dict(os.environ, COLLAPSE_BUILD_DIR=str(tmp_path / "build"), PYTHONDONTWRITEBYTECODE="1",
               FAKE_SLEEP_sph="0.3", FAKE_SLEEP_dem="0.1", **{"FAKE_SLEEP_sph2.0": "2.5"})
    env.pop("OMP_NUM_THREADS", None)
    cmd = ["/usr/bin/python3", os.path.join(SCRIPTS, "compare"), str(set_dir), "--results",
           str(res), "--jobs", str(cores)]
    p = subprocess.run(cmd, capture_output=True, text=True, env=env, timeout=120)
    assert p.returncode == 0, p.stderr
    starts = [line.split(":")[0] for line in p.stdout.splitlines() if line.startswith("start ")]
    assert len(starts) == 4, starts
    first = starts[:min(cores, 4)]
    assert "start  sph a2.0" in first and "start  dem a2.0" in first, starts   # both longest at once
    assert starts.index("start  dem a0.55") < starts.index("start  sph a0.55"), starts   # then the DEM
    widened = [line for line in p.stdout.splitlines() if line.startswith("widen ")]
    assert widened and all(line.startswith("widen  sph ") for line in widened), p.stdout
    assert all("2 threads" in line for line in widened), widened            # at most 2 for sph
    for stem in ("a0.55", "a2.0"):
        log = (res / "logs" / f"sph_{stem}.log").read_text()
        assert log.count("SIGUSR1") == sum(f"sph {stem}:" in line for line in widened), (stem, log)


def test_start_order_puts_the_longest_sph_run_among_the_first():
    """compare's start_order: DEM runs first, then SPH, each the longest
    first, with the longest SPH run moved into the last of the first slots
    (when it is not among them already); one slot: DEM first throughout."""
    compare = load_script("compare")

    class J:
        def __init__(self, solver, seconds):
            self.solver, self.seconds = solver, seconds

        def __repr__(self):
            return f"{self.solver}{self.seconds}"

    jobs = [J("sph", 130), J("dem", 430), J("sph", 430), J("dem", 80), J("sph", 210), J("dem", 150)]
    order = lambda slots: repr(compare.start_order(jobs, lambda j: j.seconds, slots))  # noqa: E731
    assert order(2) == "[dem430, sph430, dem150, dem80, sph210, sph130]"
    assert order(1) == "[dem430, dem150, dem80, sph430, sph210, sph130]"
    assert order(3) == "[dem430, dem150, sph430, dem80, sph210, sph130]"
    assert order(4) == "[dem430, dem150, dem80, sph430, sph210, sph130]"   # already among the first 4


def test_run_time_estimates_rank_the_paper_set_by_its_measured_run_times():
    """The estimates that order the runs count the steps to the expected
    end (the cylinder past the geometric deposit's runout, plus the settle
    window), not to t_max: on the paper set they rank the runs as the run
    times measured on 2026-12-24 (DEM 77 / 157 / 432 s, SPH 131 / 213 / 431
    s for a = 0.55 / 1.0 / 2.0); counted to t_max, the SPH a = 0.55 run
    ranked above the a = 1.0 run."""
    from collapse.case import estimated_end_time, estimated_run_seconds, load_case
    cases = {a: load_case(os.path.join(ROOT, "cases", "paper", f"a{a}.toml")) for a in ("0.55", "1.0", "2.0")}
    for a, c in cases.items():
        assert 0.0 < estimated_end_time(c) < c["run"]["t_max"], a
    measured = {("dem", "0.55"): 77, ("dem", "1.0"): 157, ("dem", "2.0"): 432,
                ("sph", "0.55"): 131, ("sph", "1.0"): 213, ("sph", "2.0"): 431}
    by_estimate = sorted(measured, key=lambda k: -estimated_run_seconds(cases[k[1]], k[0]))
    # (the two a = 2.0 runs take the same time within a second: either first)
    assert by_estimate[2:] == sorted(measured, key=lambda k: -measured[k])[2:], by_estimate
    assert set(by_estimate[:2]) == {("dem", "2.0"), ("sph", "2.0")}
    dynamic = dict(cases["1.0"], run=dict(cases["1.0"]["run"], end="t_max"))
    assert estimated_end_time(dynamic) == dynamic["run"]["t_max"]


def test_only_final_deposits_are_judged():
    from collapse.figures import final_deposit
    assert final_deposit({"status": "completed", "settled": 1.0})
    assert final_deposit({"status": "completed", "settled": float("nan")})   # no attribute
    assert not final_deposit({"status": "completed", "settled": 0.0})        # stopped at t_max
    assert not final_deposit({"status": "running", "settled": 1.0})
    assert not final_deposit(None)
