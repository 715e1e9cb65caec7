# SPDX-License-Identifier: GPL-2.0-or-later
"""What scripts/calibrate_stiffness says the Hertz run will cost, and what
it does above --max-minutes, on a tiny column (r_i/d_p = 3, a = 1, packed
once by the tool):

- --method hertz_run with a limit far below the estimate: status 3, nothing
  run (no hertz.in), the estimate (steps x grains, the probe's rate, the
  minutes) and the exact command that forces the run on stderr; that
  command, run as printed, does the Hertz run (status 0) and the steps it
  took lie within the estimate's bounds;
- the default --method auto with the same limit: the force map instead
  (status 0, stiffness.json says force_map and keeps the estimate);
- auto on a packing not known to be made with the case's stiffnesses (a
  data file without packing.key): it stops instead (status 3);
- the library's progress lines during the Hertz run (every thermo chunk
  here): the step grows, the most time left is named, and the final line
  compares the run with its estimate.
"""
import json
import os
import shlex
import shutil
import subprocess
import sys

import pytest

from conftest import CALIBRATION_D, write_calibration_case
from hertz_mindlin_stiffness import calibrate, relax_chunks

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
BIN = os.path.join(os.environ.get("COLLAPSE_BUILD_DIR", os.path.join(ROOT, "build")), "bin")
DRIVER = os.path.join(BIN, "liggghts-collapse")
TOOL = os.path.join(ROOT, "scripts", "calibrate_stiffness")
pytestmark = pytest.mark.skipif(not os.path.exists(DRIVER), reason="liggghts-collapse not built")

D = CALIBRATION_D


@pytest.fixture(scope="module")
def column(tmp_path_factory):
    """A tiny column's case and the tool's own packing of it (with its packing.key)."""
    base = tmp_path_factory.mktemp("cost")
    case = write_calibration_case(base / "tiny.toml", 1.0, 3 * D)
    calibrate(str(case), str(base / "first"), driver=DRIVER, method="force_map", log=lambda s: None)
    restart = base / "first" / "packing" / "packing.restart"
    assert restart.exists() and (restart.parent / "packing.key").exists()
    return case, restart


def tool(*args):
    return subprocess.run([sys.executable, TOOL, *map(str, args), "--driver", DRIVER], capture_output=True,
                          text=True, cwd=ROOT)


def test_refusal_names_the_estimate_and_the_forcing_command(column, tmp_path):
    case, restart = column
    out = tmp_path / "refused"
    p = tool(case, "--out", out, "--packing", restart, "--method", "hertz_run", "--max-minutes", "1e-6")
    print(p.stdout, p.stderr)
    assert p.returncode == 3, p.stdout + p.stderr
    assert "estimate:" in p.stdout and "grain-steps/s" in p.stdout and "steps (t_min" in p.stdout
    assert "above the limit of 1e-06 min" in p.stderr and "not run" in p.stderr
    assert not (out / "hertz.in").exists() and not (out / "stiffness.json").exists()
    cmd = shlex.split(p.stderr.split("To run it anyway: ", 1)[1].strip())
    assert cmd[-4:-2] == ["--method", "hertz_run"] and int(cmd[-1]) >= 1
    assert cmd.count("--method") == 1 and cmd.count("--max-minutes") == 1
    # the command as printed runs the Hertz run
    q = subprocess.run([sys.executable, *cmd], capture_output=True, text=True, cwd=ROOT)
    assert q.returncode == 0, q.stdout + q.stderr
    j = json.loads((out / "stiffness.json").read_text())
    assert j["method"] == "hertz_run" and j["hertz_run"]["at_rest"]
    e = j["hertz_run"]["estimate"]
    assert e["steps_min"] <= j["hertz_run"]["steps"] <= e["steps_max"], (j["hertz_run"]["steps"], e)
    # the bounds are the script's loop: every phase between its minimum and maximum chunks
    ph = relax_chunks(e["dt"], e["t_min"], e["t_max"], 500, relieved=False)
    assert e["steps_min"] == 500 * sum(a for a, _ in ph.values())
    assert e["steps_max"] == 500 * sum(b for _, b in ph.values())
    # the grains are the packing's (the probe's atoms), about the case's estimate of them
    assert e["grain_steps_max"] == e["steps_max"] * e["grains"] and abs(e["grains"] / j["n_particles"] - 1) < 0.1
    assert e["rate_grain_steps_per_s"] > 0 and e["min_s"] < e["max_s"]


def test_auto_uses_the_force_map_above_the_limit(column, tmp_path):
    case, restart = column
    out = tmp_path / "auto"
    p = tool(case, "--out", out, "--packing", restart, "--max-minutes", "1e-6")
    assert p.returncode == 0, p.stdout + p.stderr
    assert "the force map of the packing's contact forces instead" in p.stdout
    assert "--method hertz_run --max-minutes" in p.stdout
    j = json.loads((out / "stiffness.json").read_text())
    assert j["method"] == "force_map" and j["hertz_run"]["hertz_run_estimate"]["max_s"] > 60e-6
    assert not (out / "hertz.in").exists()


def test_auto_stops_on_a_packing_of_unknown_stiffness(column, tmp_path):
    case, restart = column
    data = tmp_path / "packing.data"
    shutil.copy(restart.parent.parent / "hertz_packing.data", data)  # the first run's data file, no key
    p = tool(case, "--out", tmp_path / "unknown", "--packing", data, "--max-minutes", "1e-6")
    assert p.returncode == 3, p.stdout + p.stderr
    assert "not known to be one" in p.stderr and "--method hertz_run --max-minutes" in p.stderr


def test_progress_during_the_hertz_run(column, tmp_path):
    case, restart = column
    lines = []
    r = calibrate(str(case), str(tmp_path / "progress"), packing=str(restart), driver=DRIVER, log=lines.append,
                  progress_every=0.0, max_minutes=60.0)
    prog = [l for l in lines if l.startswith("  Hertz run: step ")]
    assert len(prog) >= 3, lines
    steps = [int(l.split("step ")[1].split(" of")[0].replace(" ", "")) for l in prog]
    assert steps == sorted(steps) and steps[-1] > steps[0]
    assert all("left" in l and "elapsed" in l for l in prog)
    assert any(l.startswith("Hertz-Mindlin relaxation done: ") and "(estimate " in l for l in lines)
    assert r["hertz_run"]["steps"] <= r["hertz_run"]["estimate"]["steps_max"]
