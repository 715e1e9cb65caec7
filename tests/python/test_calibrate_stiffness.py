# SPDX-License-Identifier: GPL-2.0-or-later
"""scripts/calibrate_stiffness (the hybrid contact stiffness) against Hertz
theory and against the column's statics.

- Two spheres stacked on the axis, on the base: the pair carries the top
  sphere's weight m g, the base both, 2 m g. The measured secant stiffness
  F_n/delta_n must be Hertz's, F/delta(F) with delta = (3F/(4 E* sqrt R*))^(2/3)
  (sphere-sphere R* = R/2, sphere-plane R* = R), within 1 %.
- A small column packed by the project (r_i/d_p = 3): the particle-particle
  stiffness grows with the column's height (a Hertz contact stiffens as
  F^(1/3), and the contact forces grow with the weight above), between a
  column of a = 1 and one of a = 4, and from the top to the bottom slice
  of the tall column.
"""
import json
import os
import subprocess
import sys

import pytest

from collapse.case import load_case
from collapse.stiffness import calibrate, effective_modulus, hertz_secant

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
BIN = os.path.join(os.environ.get("COLLAPSE_BUILD_DIR", os.path.join(ROOT, "build")), "bin")
DRIVER = os.path.join(BIN, "liggghts-collapse")
pytestmark = pytest.mark.skipif(not os.path.exists(DRIVER), reason="liggghts-collapse not built")

D = 3.2e-4


def write_case(path, a, r_i):
    path.write_text(f"""include = "{ROOT}/cases/base/material.toml"
name = "{path.stem}"
[geometry]
r_i = {r_i!r}
aspect_ratio = {a!r}
[wall]
kind = "none"
[run]
t_max = 0.01
output_interval = 0.005
end = "time"
checkpoint_every = 0
[dem]
d_p = {D!r}
kn = 1450.0
ks = 1200.0
kn_wall = 1300.0
ks_wall = 1100.0
dt_fraction = 0.05
[sph]
dx = {D!r}
""")
    return path


def test_sphere_pair_gives_the_hertz_secant_stiffness(tmp_path):
    case = write_case(tmp_path / "pair.toml", 1.0, 10 * D)
    data = tmp_path / "pair.data"
    R = D / 2
    data.write_text(f"""LIGGGHTS data file

2 atoms
1 atom types

{-10 * D!r} {10 * D!r} xlo xhi
{-10 * D!r} {10 * D!r} ylo yhi
{-R!r} {10 * D!r} zlo zhi

Atoms

1 1 {D!r} 2650 0 0 {R!r}
2 1 {D!r} 2650 0 0 {3 * R!r}
""")
    r = calibrate(str(case), str(tmp_path / "out"), packing=str(data), driver=DRIVER,
                  t_min=2e-4, ke_fraction=1e-20, log=lambda s: None)
    c = load_case(str(case))
    E, nu, m, g = c["dem"]["youngs_modulus"], c["dem"]["poisson"], c["derived"]["dem"]["mass"], c["gravity"]
    Es = effective_modulus(E, nu, E, nu)
    assert r["hertz_run"]["at_rest"]
    assert r["contact"]["kn"]["contacts"] == 1 and r["wall_contacts"] == {"cylinder": 0, "base": 1}
    for key, F, R_star in (("kn", m * g, R / 2), ("kn_wall", 2 * m * g, R)):
        want = hertz_secant(F, Es, R_star)
        got = r["contact"][key]["force_weighted_mean"]
        print(f"{key}: measured {got:.6g} N/m, Hertz {want:.6g} N/m")
        assert abs(got / want - 1) < 0.01, (key, got, want)
    # the PFC reading of the same contacts: ball = 2 contact
    assert r["pfc_ball"]["kn"] == pytest.approx(2 * r["contact"]["kn"]["force_weighted_mean"], rel=1e-12)


def test_column_stiffness_grows_with_height(tmp_path):
    kn = {}
    for a in (1.0, 4.0):
        case = write_case(tmp_path / f"col{a}.toml", a, 3 * D)
        out = tmp_path / f"out{a}"
        r = calibrate(str(case), str(out), driver=DRIVER, log=lambda s: None)
        assert r["hertz_run"]["at_rest"], r["hertz_run"]
        kn[a] = r["contact"]["kn"]["force_weighted_mean"]
        prof = r["height_profile_pp"]
        print(a, kn[a], [round(p["kn_force_weighted_mean"]) for p in prof])
        if a == 4.0:
            assert prof[0]["kn_force_weighted_mean"] > prof[-1]["kn_force_weighted_mean"]
    assert kn[4.0] > kn[1.0]
    # the command-line tool on the packing just made: same numbers, JSON written
    p = subprocess.run([sys.executable, os.path.join(ROOT, "scripts", "calibrate_stiffness"),
                        str(tmp_path / "col4.0.toml"), "--out", str(tmp_path / "cli"), "--packing",
                        str(tmp_path / "out4.0" / "packing" / "packing.restart"), "--driver", DRIVER],
                       capture_output=True, text=True)
    assert p.returncode == 0, p.stdout + p.stderr
    j = json.loads((tmp_path / "cli" / "stiffness.json").read_text())
    assert j["contact"]["kn"]["force_weighted_mean"] == pytest.approx(kn[4.0], rel=1e-9)
