# SPDX-License-Identifier: GPL-2.0-or-later
"""write_fake_run: a run file in the shared schema (common/output.hpp), written
with h5py, whose deposit moves from the column to a geometric repose deposit.
Used by test_output_reader.py, test_pipeline.py and the stand-in solvers of
test_pipeline.py (so it imports neither pytest nor matplotlib); that its
layout is the real writer's is tested in test_output_schema.py."""

import os
import sys

import h5py
import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
SCRIPTS = os.path.abspath(os.path.join(HERE, "..", "..", "scripts"))
if SCRIPTS not in sys.path:
    sys.path.insert(0, SCRIPTS)

from collapse import metrics as M  # noqa: E402
from collapse.output import STANDARD_SERIES  # noqa: E402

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


def write_frame_datasets(g, solver, pos, size, plastic_strain=None):
    """A frame's datasets at rest (docs/output_schema.md): positions, and the
    DEM's radius and spin or the SPH's density, stress and plastic strain."""
    n = len(pos)
    g["position"] = pos
    g["velocity"] = np.zeros_like(pos)
    if solver == "dem":
        g["radius"] = np.full(n, 0.5 * size)
        g["angular_velocity"] = np.zeros((n, 3))
    else:
        g["density"] = np.full(n, 1540.0)
        g["stress"] = np.zeros((n, 6))
        g["plastic_strain"] = np.zeros(n) if plastic_strain is None else plastic_strain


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
            write_frame_datasets(g, solver, pos, size)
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
        s.attrs["extras"] = ["contacts"]
    return path
