# SPDX-License-Identifier: GPL-2.0-or-later
"""No finished result is overwritten by accident.

An output path that holds the completed run of another case is refused by
both solvers (status 2, one line naming the path) and the file stays byte
for byte as it was; the same case, an unfinished run, and --overwrite may
replace it.
"""
import hashlib
import subprocess
from pathlib import Path

import h5py
import pytest

SOURCE = Path(__file__).resolve().parents[2]
# a short SPH run (about 1 s): the demo a = 1 column as it was until
# 2026-12-21 (tests/data/demo_fast, Courant number 0.3) for 0.02 s
CASE_A = f"""include = "{SOURCE}/tests/data/demo_fast/a1.0.toml"
name = "overwrite_a"
[run]
end = "time"
t_max = 0.02
output_interval = 0.01
"""
CASE_B = CASE_A.replace('name = "overwrite_a"', 'name = "overwrite_b"') + "[sph]\ncfl = 0.25\n"


def digest(p):
    return hashlib.sha256(Path(p).read_bytes()).hexdigest()


@pytest.fixture(scope="module")
def cases(tmp_path_factory):
    d = tmp_path_factory.mktemp("cases")
    (d / "a.toml").write_text(CASE_A)
    (d / "b.toml").write_text(CASE_B)
    return d / "a.toml", d / "b.toml"


def sph(bin_dir, case, out, *extra):
    exe = bin_dir / "sph"
    if not exe.exists():
        pytest.skip("sph not built")
    return subprocess.run([str(exe), str(case), "-o", str(out), "--quiet", "--threads", "1", *extra],
                          capture_output=True, text=True, timeout=300)


@pytest.fixture(scope="module")
def completed_a(cases, bin_dir, tmp_path_factory):
    out = tmp_path_factory.mktemp("a") / "run.h5"
    r = sph(bin_dir, cases[0], out)
    assert r.returncode == 0, r.stderr
    with h5py.File(out) as f:
        assert f.attrs["status"] == "completed" and f.attrs["case_name"] == "overwrite_a"
    return out


def test_sph_refuses_another_case_and_keeps_the_file(cases, completed_a, bin_dir):
    before = digest(completed_a), digest(str(completed_a) + ".xdmf")
    r = sph(bin_dir, cases[1], completed_a)
    assert r.returncode == 2
    err = [l for l in r.stderr.splitlines() if not l.startswith("sph: warning")]
    assert err == [f"sph: error: {completed_a} holds the completed run of another case ('overwrite_a'; "
                   "sph.cfl = 0.3 there, 0.25 here): refusing to overwrite it (--overwrite replaces it)"]
    assert (digest(completed_a), digest(str(completed_a) + ".xdmf")) == before
    assert not Path(str(completed_a) + ".part").exists()


def test_dem_refuses_another_case_and_keeps_the_file(cases, completed_a, bin_dir, tmp_path):
    exe = bin_dir / "liggghts-collapse"
    if not exe.exists():
        pytest.skip("liggghts-collapse not built")
    out = tmp_path / "dem"
    out.mkdir()
    (out / "dem.h5").write_bytes(completed_a.read_bytes())
    before = digest(out / "dem.h5")
    r = subprocess.run([str(exe), "-case", str(cases[1]), "-out", str(out)], capture_output=True, text=True,
                       timeout=60)
    assert r.returncode == 2
    assert f"liggghts-collapse: error: {out}/dem.h5 holds the completed run of another case ('overwrite_a'" in r.stderr
    assert digest(out / "dem.h5") == before
    assert sorted(p.name for p in out.iterdir()) == ["dem.h5"], "refused before any work"


def test_a_file_that_is_not_an_output_is_kept(cases, bin_dir, tmp_path):
    junk = tmp_path / "notes.h5"
    junk.write_text("my notes\n")
    r = sph(bin_dir, cases[0], junk)
    assert r.returncode == 2 and "exists and is not the output of a run" in r.stderr
    assert junk.read_text() == "my notes\n"


def test_same_case_unfinished_run_and_overwrite_may_replace(cases, completed_a, bin_dir, tmp_path):
    out = tmp_path / "run.h5"
    out.write_bytes(completed_a.read_bytes())
    # the same case reruns over its own output
    assert sph(bin_dir, cases[0], out).returncode == 0
    # an unfinished run (a step limit) of B over A's output needs --overwrite ...
    r = sph(bin_dir, cases[1], out, "--steps", "5")
    assert r.returncode == 2
    r = sph(bin_dir, cases[1], out, "--steps", "5", "--overwrite")
    assert r.returncode == 130, r.stderr  # stopped by the step limit: resumable
    with h5py.File(out) as f:
        assert f.attrs["status"] == "interrupted" and f.attrs["case_name"] == "overwrite_b"
    # ... and an unfinished run of any case may be replaced
    assert sph(bin_dir, cases[0], out).returncode == 0
    with h5py.File(out) as f:
        assert f.attrs["status"] == "completed" and f.attrs["case_name"] == "overwrite_a"
    assert not Path(str(out) + ".part").exists()
