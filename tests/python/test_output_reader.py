# SPDX-License-Identifier: GPL-2.0-or-later
"""collapse.output.RunFile on files written with h5py in the shared schema,
including a run killed while writing (status 'running', ragged series, a
half-written frame). write_fake_run is also used by test_pipeline.py."""

import math
import os
import sys

import h5py
import numpy as np
import pytest

HERE = os.path.dirname(os.path.abspath(__file__))
SCRIPTS = os.path.abspath(os.path.join(HERE, "..", "..", "scripts"))
if SCRIPTS not in sys.path:
    sys.path.insert(0, SCRIPTS)

from collapse import metrics as M  # noqa: E402
from collapse.output import STANDARD_SERIES, RunFile, open_run  # noqa: E402

R_I = 5.68e-3
G = 9.81


def case_toml(a, size):
    return f"""name = "fake_a{a}"
gravity = {G}
[geometry]
r_i = {R_I}
aspect_ratio = {a}
h_i = {a * R_I}
[run]
t_max = 1.0
output_interval = 0.05
settle_ke_fraction = 1e-4
settle_min_time = 0.0
[dem]
d_p = {size}
density = 2650.0
[sph]
dx = {size}
density = 1540.0
"""


def _lattice(surface, rmax, hmax, dx):
    g = (np.arange(-int(rmax / dx) - 1, int(rmax / dx) + 1) + 0.5) * dx
    X, Y = np.meshgrid(g, g, indexing="ij")
    X, Y = X.ravel(), Y.ravel()
    hs = surface(np.hypot(X, Y))
    pts = [np.column_stack([X[z < hs], Y[z < hs], np.full((z < hs).sum(), z)])
           for z in (np.arange(int(hmax / dx) + 1) + 0.5) * dx]
    return np.vstack([p for p in pts if len(p)])


def write_fake_run(path, solver, a, theta=30.0, n_frames=5, n_series=21, status="completed",
                   size=None, ragged=False, half_frame=False, t_f=None):
    """A run file whose deposit moves from the column (t = 0) to the geometric
    deposit of angle theta (t = 0.8), then rests until t = 1."""
    size = size or R_I / 8
    h_i = a * R_I
    ref = M.geometric_deposit(a, theta, R_I)
    rng = np.random.default_rng(int(a * 100) + (solver == "dem"))

    def surface_at(tn):
        w = min(1.0, tn / 0.8)
        return lambda rho: (1 - w) * np.where(rho <= R_I, h_i, 0.0) + \
            w * M.geometric_surface(rho, a, theta, R_I)

    times = np.linspace(0.0, 1.0, n_series)
    ftimes = np.linspace(0.0, 1.0, n_frames)
    mass = 1540.0 * size ** 3
    with h5py.File(path, "w") as f:
        f.attrs["solver"] = solver
        f.attrs["case_name"] = f"fake_a{a}"
        f.attrs["case_toml"] = case_toml(a, size)
        f.attrs["code_version"] = "test"
        f.attrs["status"] = status
        f.attrs["wall_clock_seconds"] = 12.5
        f.attrs["steps"] = 1000
        if t_f is not None:
            f.attrs["t_f"] = t_f
        frames = f.create_group("frames")
        pe_frames = []
        for k, t in enumerate(ftimes):
            pos = _lattice(surface_at(t), ref["r_f"] + size, max(h_i, ref["h_f"]) + size, size)
            if solver == "dem":
                pos = pos + rng.uniform(-0.02, 0.02, pos.shape) * size
            pe_frames.append(M.potential_energy(pos[:, 2], mass, G))
            g = frames.create_group(f"{k:06d}")
            g.attrs["time"] = t
            g.attrs["step"] = int(1000 * t)
            g["position"] = pos
            g["velocity"] = np.zeros_like(pos)
            n = len(pos)
            if solver == "dem":
                g["radius"] = np.full(n, 0.5 * size)
                g["angular_velocity"] = np.zeros((n, 3))
            else:
                g["density"] = np.full(n, 1540.0)
                g["stress"] = np.zeros((n, 6))
                g["plastic_strain"] = np.zeros(n)
        f.attrs["particles"] = len(pos)
        if half_frame:   # killed while writing the next frame
            g = frames.create_group(f"{n_frames:06d}")
            g.attrs["time"] = 1.1
        s = f.create_group("series")
        pe = np.interp(times, ftimes, pe_frames)
        ke = np.where(times < 0.8, 1e-3, 0.0) * pe_frames[0]
        share = 0.4 + 0.3 * times / (0.6 + 0.1 * a)
        ed = 0.5 * pe_frames[0] * times     # cumulative dissipation
        data = {"time": times, "potential_energy": pe, "kinetic_energy": ke,
                "rotational_energy": 0.1 * ke, "elastic_energy": 1e-3 * pe,
                "dissipated_friction": share * ed, "dissipated_damping": 0.7 * (1 - share) * ed,
                "dissipated_rotational_resistance": 0.3 * (1 - share) * ed,
                "wall_work": np.zeros_like(times),
                "wall_radius": R_I * (1 + times)}
        for name in STANDARD_SERIES:
            v = data[name]
            if ragged and name in ("wall_work", "wall_radius"):
                v = v[:-1]   # the kill came between two datasets of one row
            s.create_dataset(name, data=v, maxshape=(None,))
        if solver == "sph":
            s.attrs["unavailable"] = ["rotational_energy", "dissipated_friction",
                                      "dissipated_rotational_resistance"]
            for name in s.attrs["unavailable"]:
                s[name][...] = 0.0
        else:
            s.attrs["unavailable"] = []
        s["contacts"] = np.arange(len(s["time"]), dtype=float)   # a solver extra
    return path


def test_reads_completed_file(tmp_path):
    p = write_fake_run(str(tmp_path / "dem.h5"), "dem", 2.0)
    with RunFile(p) as rf:
        assert rf.solver == "dem" and rf.completed
        assert rf.case["geometry"]["aspect_ratio"] == 2.0
        assert rf.attr_float("wall_clock_seconds") == 12.5
        assert math.isnan(rf.attr_float("t_f"))
        s = rf.series
        assert set(STANDARD_SERIES) <= set(s) and "contacts" in s
        assert len(s["time"]) == 21 and s["time"][-1] == pytest.approx(1.0)
        assert rf.unavailable == []
        assert [fr.name for fr in rf.frames] == [f"{k:06d}" for k in range(5)]
        assert rf.frame_times == pytest.approx(np.linspace(0, 1, 5))
        f0 = rf.frame(0)
        assert f0["position"].shape[1] == 3 and f0["radius"].shape == (len(f0["position"]),)
        assert rf.frame_near(0.74).name == "000003"


def test_reads_killed_run(tmp_path):
    p = write_fake_run(str(tmp_path / "sph.h5"), "sph", 0.55, status="running",
                       ragged=True, half_frame=True)
    with RunFile(p) as rf:
        assert rf.status == "running" and not rf.completed
        lens = {len(v) for v in rf.series.values()}
        assert lens == {20}                       # cut to the shortest dataset
        assert len(rf.frames) == 5                # the half-written frame is skipped
        assert "dissipated_friction" in rf.unavailable
        assert not rf.has_series("dissipated_friction")
    m = M.run_metrics(p)
    assert m["status"] == "running"
    assert np.isfinite(m["h_f"]) and np.isfinite(m["r_f"]) and np.isfinite(m["dE_over_Epi"])
    assert np.all(np.isnan(m["share"]["Ef_over_Ed"]))   # SPH has no friction tally


def test_run_metrics_of_fake_run(tmp_path):
    p = write_fake_run(str(tmp_path / "dem.h5"), "dem", 2.0)
    m = M.run_metrics(p)
    ref = M.geometric_deposit(2.0, 30.0)
    assert m["a"] == 2.0 and m["t_f_method"] == "kinetic_energy"
    assert m["t_f"] == pytest.approx(0.8)
    assert m["hf_over_ri"] == pytest.approx(ref["h_f"], rel=0.06)     # coarse: r_i / s = 8
    assert m["dE_over_Epi"] == pytest.approx(ref["dE_over_Epi"], rel=0.03)
    h = m["history"]
    assert h["h_center_over_hi"][0] == pytest.approx(1.0, abs=0.07)
    assert h["h_center_over_hi"][-1] < 0.7
    assert h["t_n"][-1] == pytest.approx(1.25)
    assert np.nanmax(m["share"]["Ef_over_Ed"]) > 0.4


def test_t_f_attribute_is_used(tmp_path):
    p = write_fake_run(str(tmp_path / "sph.h5"), "sph", 1.0, t_f=0.5)
    m = M.run_metrics(p, with_history=False)
    assert (m["t_f"], m["t_f_method"]) == (0.5, "attribute")


def test_open_run_on_missing_or_broken_file(tmp_path):
    assert open_run(str(tmp_path / "none.h5")) is None
    bad = tmp_path / "bad.h5"
    bad.write_bytes(b"not hdf5")
    assert open_run(str(bad)) is None
