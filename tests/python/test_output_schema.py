# SPDX-License-Identifier: GPL-2.0-or-later
"""The shared output writer: the schema, the XDMF companion, and files of killed runs.

Uses build/bin/output_writer_demo, a stand-in solver that writes through
the same collapse::OutputWriter as both solvers.
"""
import re
import signal
import subprocess
import time
import xml.etree.ElementTree as ET
from pathlib import Path

import h5py
import numpy as np
import pytest

SOURCE = Path(__file__).resolve().parents[2]
CASE = SOURCE / "tests" / "data" / "valid_base.toml"
STANDARD = ["time", "potential_energy", "kinetic_energy", "rotational_energy", "elastic_energy",
            "dissipated_friction", "dissipated_damping", "dissipated_rotational_resistance", "wall_work",
            "wall_radius"]


def run_demo(bin_dir, out, rows, sleep_ms=0, n=50, extra=()):
    return subprocess.run([str(bin_dir / "output_writer_demo"), str(CASE), str(out), str(rows), str(sleep_ms), str(n),
                           *extra], capture_output=True, text=True, timeout=120)


def test_schema_of_a_completed_run(bin_dir, tmp_path):
    out = tmp_path / "run.h5"
    r = run_demo(bin_dir, out, rows=25, n=40)
    assert r.returncode == 0, r.stderr
    with h5py.File(out, "r") as f:
        a = f.attrs
        assert a["solver"] == "sph" and a["case_name"] == "valid_base" and a["status"] == "completed"
        for k in ("case_toml", "case_json", "code_version", "wall_clock_seconds", "steps", "particles"):
            assert k in a
        assert int(a["steps"]) == 240 and int(a["particles"]) == 40
        assert "[geometry]" in a["case_toml"] and a["code_version"] != ""
        s = f["series"]
        for name in STANDARD + ["max_speed"]:
            assert s[name].shape == (25,), name
        assert list(s.attrs["unavailable"]) == ["rotational_energy", "dissipated_rotational_resistance"]
        assert np.allclose(s["time"][:], 0.01 * np.arange(25))
        # wall radius r(t) = r_i + u_r t, exactly what the case resolves
        from collapse.case import load_case
        c = load_case(CASE)
        assert np.allclose(s["wall_radius"][:], c["geometry"]["r_i"] + c["wall"]["speed"] * s["time"][:], rtol=1e-14)
        frames = sorted(f["frames"])
        assert frames == ["000000", "000001", "000002"]  # every 10 rows
        fr = f["frames/000002"]
        assert fr.attrs["time"] == pytest.approx(0.2) and fr["position"].shape == (40, 3)
        assert fr["velocity"].shape == (40, 3) and fr["density"].shape == (40,)
    # The XDMF companion names every frame and only datasets that exist.
    tree = ET.parse(str(out) + ".xdmf")
    grids = tree.getroot().findall(".//Grid[@GridType='Uniform']")
    assert len(grids) == 3
    times = [float(g.find("Time").get("Value")) for g in grids]
    assert times == pytest.approx([0.0, 0.1, 0.2])
    with h5py.File(out, "r") as f:
        for item in tree.getroot().iter("DataItem"):
            fname, dset = item.text.strip().split(":")
            assert fname == "run.h5" and dset in f


def test_killed_run_leaves_a_readable_file(bin_dir, tmp_path):
    """SIGKILL at an arbitrary moment: every output written so far is readable."""
    out = tmp_path / "killed.h5"
    p = subprocess.Popen([str(bin_dir / "output_writer_demo"), str(CASE), str(out), "100000", "3", "2000"],
                         stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    time.sleep(1.5)
    p.send_signal(signal.SIGKILL)
    p.wait()
    with h5py.File(out, "r") as f:
        assert f.attrs["status"] == "running"
        lengths = {n: f["series"][n].shape[0] for n in STANDARD}
        n = lengths["time"]
        assert n > 10, "the run wrote outputs before it was killed"
        # all series hold the same rows, up to the one being written at the kill
        assert max(lengths.values()) - min(lengths.values()) <= 1
        t = f["series/time"][: min(lengths.values())]
        assert np.all(np.diff(t) > 0)
        last = sorted(f["frames"])[-2]  # the last complete frame (the newest may be in writing)
        assert f["frames"][last]["position"][:].shape == (2000, 3)


def test_sigterm_marks_the_run_interrupted(bin_dir, tmp_path):
    out = tmp_path / "term.h5"
    p = subprocess.Popen([str(bin_dir / "output_writer_demo"), str(CASE), str(out), "100000", "5", "100"],
                         stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    time.sleep(1.0)
    p.send_signal(signal.SIGTERM)
    assert p.wait(timeout=30) != 0
    with h5py.File(out, "r") as f:
        assert f.attrs["status"] == "interrupted"
        assert f["series/time"].shape[0] > 5


def test_reopen_continues_from_a_checkpoint(bin_dir, tmp_path):
    """A resumed run drops what was written after its checkpoint and ends like an uninterrupted one."""
    ref, res = tmp_path / "ref.h5", tmp_path / "res.h5"
    assert run_demo(bin_dir, ref, rows=35).returncode == 0
    assert run_demo(bin_dir, res, rows=27).returncode == 0   # "killed" after 27 rows, 3 frames
    r = run_demo(bin_dir, res, rows=35, extra=("--resume", "20", "2"))  # checkpoint at row 20, frames 0-1
    assert r.returncode == 0, r.stderr
    with h5py.File(ref, "r") as a, h5py.File(res, "r") as b:
        assert b.attrs["status"] == "completed"
        for n in STANDARD + ["max_speed"]:
            assert np.array_equal(a["series"][n][:], b["series"][n][:]), n
        assert sorted(a["frames"]) == sorted(b["frames"])
        for fr in a["frames"]:
            assert np.array_equal(a["frames"][fr]["position"][:], b["frames"][fr]["position"][:])
    assert len(ET.parse(str(res) + ".xdmf").getroot().findall(".//Grid[@GridType='Uniform']")) == 4


def documented_frame_datasets(solver):
    """The frame datasets docs/output_schema.md gives the solver."""
    text = (SOURCE / "docs" / "output_schema.md").read_text()
    rows = re.findall(r"^\| `(\w+)` \| [^|]+ \| (both|DEM|SPH) \|$", text, re.M)
    return {name for name, who in rows if who in ("both", solver.upper())}


@pytest.mark.parametrize("solver", ["sph", "dem"])
def test_fake_run_has_the_writers_layout(bin_dir, tmp_path, solver):
    """The files the reader and pipeline tests are made of (fake_run.py) have
    the layout of the real writer (root attributes, standard series, series
    attributes, frame attributes, taken from a file output_writer_demo
    writes) and the frame datasets docs/output_schema.md gives the solver
    (a change of the writer's schema or of the document fails here)."""
    import sys
    sys.path.insert(0, str(Path(__file__).resolve().parent))
    from fake_run import write_fake_run
    real = tmp_path / "real.h5"
    assert run_demo(bin_dir, real, rows=12, n=20).returncode == 0
    fake = write_fake_run(str(tmp_path / "fake.h5"), solver, 1.0, n_frames=3, n_series=7)

    def layout(path):
        with h5py.File(path, "r") as f:
            frame = f["frames"][sorted(f["frames"])[0]]
            return (set(f.attrs), set(STANDARD) & set(f["series"]), set(frame), set(frame.attrs),
                    set(f["series"].attrs))
    r, k = layout(real), layout(fake)
    assert k[0] <= r[0], "root attributes the writer does not write: %s" % (k[0] - r[0])
    assert k[1] == r[1] == set(STANDARD)
    assert k[3] <= r[3] and k[4] == r[4]
    assert r[2] <= documented_frame_datasets("sph")  # the stand-in writes SPH frames
    assert k[2] == documented_frame_datasets(solver), "frame datasets: %s" % (k[2] ^ documented_frame_datasets(solver))
