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
from conftest import CALIBRATION_D, write_calibration_case
from hertz_mindlin_stiffness import calibrate, effective_modulus, hertz_secant

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
BIN = os.path.join(os.environ.get("COLLAPSE_BUILD_DIR", os.path.join(ROOT, "build")), "bin")
DRIVER = os.path.join(BIN, "liggghts-collapse")
pytestmark = pytest.mark.skipif(not os.path.exists(DRIVER), reason="liggghts-collapse not built")

D = CALIBRATION_D


def write_case(path, a, r_i):
    return write_calibration_case(path, a, r_i)


def write_pair(path, z1, z2, types):
    """A data file of two spheres of diameter D on the axis, centres at heights z1 and z2."""
    path.write_text(f"""LIGGGHTS data file

2 atoms
{types} atom types

{-10 * D!r} {10 * D!r} xlo xhi
{-10 * D!r} {10 * D!r} ylo yhi
{-D / 2!r} {10 * D!r} zlo zhi

Atoms

1 1 {D!r} 2650 0 0 {z1!r}
2 1 {D!r} 2650 0 0 {z2!r}
""")
    return path


def test_sphere_pair_gives_the_hertz_secant_stiffness(tmp_path):
    case = write_case(tmp_path / "pair.toml", 1.0, 10 * D)
    R = D / 2
    data = write_pair(tmp_path / "pair.data", R, 3 * R, types=1)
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


def test_overlaps_relieved_before_the_hertz_run(tmp_path):
    """A packing made with soft springs: grains overlapping each other by 2e-3 d, the base by 1e-3 d and
    the cylinder by 4e-4 d. After relieve_overlaps nothing overlaps, every grain shrank by the same amount
    (the pair overlap: the largest of 2e-3 d, 2 x 1e-3 d, 2 x 4e-4 d), and every grain kept its mass."""
    from hertz_mindlin_stiffness import relieve_overlaps
    import numpy as np

    R, r_i = D / 2, 10 * D
    rows = [(1, 0.0, 0.0, R), (2, 0.0, 0.0, 3 * R - 2e-3 * D),           # pair overlap 2e-3 d
            (3, 3 * D, 0.0, R - 1e-3 * D),                              # base overlap 1e-3 d
            (4, r_i - R + 4e-4 * D, 0.0, 5 * D)]                        # cylinder overlap 4e-4 d
    data = tmp_path / "soft.data"
    data.write_text("LIGGGHTS data file\n\n4 atoms\n2 atom types\n\n"
                    f"{-20 * D!r} {20 * D!r} xlo xhi\n{-20 * D!r} {20 * D!r} ylo yhi\n{-R!r} {20 * D!r} zlo zhi\n\n"
                    "Atoms\n\n" + "".join(f"{i} 1 {D!r} 2650 {x!r} {y!r} {z!r} 0 0 0\n" for i, x, y, z in rows)
                    + "\nVelocities\n\n" + "".join(f"{i} 0 0 0 0 0 0\n" for i, *_ in rows))
    shrink, worst = relieve_overlaps(data, r_i)
    assert worst["particle_particle"] == pytest.approx(2e-3 * D, rel=1e-9)
    assert worst["base"] == pytest.approx(1e-3 * D, rel=1e-9)
    assert worst["cylinder"] == pytest.approx(4e-4 * D, rel=1e-9)
    assert shrink == pytest.approx(2e-3 * D, rel=1e-9)
    lines = data.read_text().split("\n")
    atoms = [l.split() for l in lines[lines.index("Atoms") + 2:lines.index("Atoms") + 6]]
    d = np.array([float(a[2]) for a in atoms])
    rho = np.array([float(a[3]) for a in atoms])
    x = np.array([[float(v) for v in a[4:7]] for a in atoms])
    assert np.allclose(d, D - shrink, rtol=1e-12)
    assert np.allclose(rho * d ** 3, 2650 * D ** 3, rtol=1e-12)       # the mass kept
    assert np.linalg.norm(x[0] - x[1]) >= d[0] * (1 - 1e-12)          # no pair overlap
    assert np.all(x[:, 2] >= d / 2 * (1 - 1e-12))                      # none into the base
    assert np.all(r_i - np.hypot(x[:, 0], x[:, 1]) >= d / 2 * (1 - 1e-12))  # none into the cylinder
    assert "Velocities" in lines                                       # the rest of the file kept


def test_force_map_of_a_linear_pair_gives_the_hertz_secant(tmp_path):
    """The same stacked pair as above, at the equilibrium of the case's linear springs (pair overlap
    m g / kn, base overlap 2 m g / kn_wall): the force map reads the forces m g and 2 m g back from
    the overlaps and returns Hertz's secant stiffness at them (to round-off), and Mindlin's 8 G* a."""
    from hertz_mindlin_stiffness import effective_shear_modulus, mindlin_stiffness

    case = write_case(tmp_path / "pair.toml", 1.0, 10 * D)
    c = load_case(str(case))
    dv = c["derived"]["dem"]
    m, g, R = dv["mass"], c["gravity"], D / 2
    d_pair, d_base = m * g / dv["kn_contact"], 2 * m * g / dv["kn_wall_contact"]
    z1 = R - d_base
    z2 = z1 + 2 * R - d_pair
    data = write_pair(tmp_path / "pair.data", z1, z2, types=2)
    r = calibrate(str(case), str(tmp_path / "out"), packing=str(data), driver=DRIVER, method="force_map",
                  log=lambda s: None)
    E, nu = c["dem"]["youngs_modulus"], c["dem"]["poisson"]
    Es, Gs = effective_modulus(E, nu, E, nu), effective_shear_modulus(E, nu, E, nu)
    assert r["method"] == "force_map"
    assert r["contact"]["kn"]["contacts"] == 1 and r["wall_contacts"] == {"cylinder": 0, "base": 1}
    assert r["contact"]["kn"]["force_weighted_mean"] == pytest.approx(hertz_secant(m * g, Es, R / 2), rel=1e-9)
    assert r["contact"]["ks"]["force_weighted_mean"] == pytest.approx(mindlin_stiffness(m * g, Es, Gs, R / 2),
                                                                      rel=1e-9)
    Ew = c["dem"]["wall_youngs_modulus"]
    Esw = effective_modulus(E, nu, Ew, nu)
    assert r["contact"]["kn_wall"]["force_weighted_mean"] == pytest.approx(hertz_secant(2 * m * g, Esw, R),
                                                                           rel=1e-9)
