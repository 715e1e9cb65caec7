# SPDX-License-Identifier: GPL-2.0-or-later
"""The Python view of a case (collapse.case.load_case, the C++ library
through its extension) against expectations computed here independently:
the seed paper's counts and stiffness, geometry by hand, the damped
oscillator integrated numerically, the SPH lattice counted with numpy."""
import json
import math
import subprocess
from pathlib import Path

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from collapse.case import CaseError, case_toml, load_case, load_schema

SOURCE = Path(__file__).resolve().parents[2]
CASES = sorted(p for p in (SOURCE / "cases").rglob("*.toml") if "base" not in p.parts)
IDS = [p.relative_to(SOURCE / "cases").as_posix() for p in CASES]


def test_there_are_cases():
    for a in ("a0.55", "a1.0", "a2.0"):
        assert f"paper/{a}.toml" in IDS and f"demo/{a}.toml" in IDS


@pytest.mark.parametrize("case", CASES, ids=IDS)
def test_shape_is_every_schema_key_plus_derived(case):
    c = load_case(case)
    specs, sections = load_schema()
    for full, spec in specs.items():
        if full == "include":
            continue
        assert (c[spec.section][spec.key] if spec.section else c[full]) is not None, full
    assert set(c) == {k for k in specs if "." not in k and k != "include"} | sections | {"derived", "warnings"}
    assert set(c["derived"]) == {"volume", "wall", "dem", "sph"}


@pytest.mark.parametrize("case", CASES[:3], ids=IDS[:3])
def test_same_as_the_command_line_check(case, bin_dir):
    """load_case is the library, not a copy: it returns what collapse-case --check prints."""
    r = subprocess.run([str(bin_dir / "collapse-case"), "--check", str(case)], capture_output=True, text=True,
                       timeout=60)
    assert r.returncode == 0, r.stderr
    assert json.loads(r.stdout) == load_case(case)


def test_paper_counts_match_the_seed():
    """The paper cases give the seed's particle counts: SPH 1884-6280, DEM
    about 10 700 and 39 000 (10000-40000 at porosity 0.42). At a = 2.0
    dx = r_i/10 gives 20 layers of 316: the seed's 6280. At a = 0.55 the
    seed's 1884 (6 layers of r_i/10 = 3.4 mm) does not fit h_i = 3.12 mm;
    the case uses dx = h_i/6 so that the lattice fills the column."""
    for set_name in ("paper", "paper_strict"):   # the fast set keeps the counts
        c = {a: load_case(SOURCE / f"cases/{set_name}/a{a}.toml")["derived"] for a in ("0.55", "2.0")}
        assert abs(c["2.0"]["sph"]["n_particles"] - 6280) / 6280 < 0.02
        assert 1884 <= c["0.55"]["sph"]["n_particles"] <= 1.2 * 1884
        assert abs(c["0.55"]["dem"]["n_particles"] - 10700) / 10700 < 0.02
        assert abs(c["2.0"]["dem"]["n_particles"] - 39000) / 39000 < 0.02


def test_paper_rotational_resistance_keeps_the_strict_rate():
    """cases/paper softens the contact springs (dem.stiffness_scale) but keeps
    Table 1 and with it the rotational resistance's reference step of the
    Table 1 material: the pfc_auto step of cases/paper_strict."""
    for a in ("0.55", "1.0", "2.0"):
        fast = load_case(SOURCE / f"cases/paper/a{a}.toml")
        strict = load_case(SOURCE / f"cases/paper_strict/a{a}.toml")
        assert fast["dem"]["stiffness_scale"] == 1e-3 and strict["dem"]["stiffness_scale"] == 1
        for k in ("kn", "ks", "kn_wall", "ks_wall"):
            assert fast["dem"][k] == strict["dem"][k]
            assert fast["derived"]["dem"][f"{k}_contact"] == pytest.approx(strict["dem"][k] / 1000, rel=1e-15)
        assert fast["dem"]["rotational_resistance_dt_ref"] == "pfc_auto"
        assert fast["derived"]["dem"]["rotational_resistance_dt_ref"] == strict["derived"]["dem"]["rotational_resistance_dt_ref"]


def test_table1_stiffness_in_paper_cases():
    table1 = {"0.55": (14500, 12000, 13000, 11000), "1.0": (17000, 14000, 15000, 12500),
              "2.0": (22000, 18000, 18000, 15000)}
    for a, k in table1.items():
        d = load_case(SOURCE / f"cases/paper_strict/a{a}.toml")["dem"]
        assert (d["kn"], d["ks"], d["kn_wall"], d["ks_wall"]) == k


def test_geometry_and_material_by_hand():
    c = load_case(SOURCE / "cases/paper_strict/a2.0.toml")
    d = c["derived"]
    r, h = c["geometry"]["r_i"], c["geometry"]["h_i"]
    assert r == 5.68e-3 and h == pytest.approx(2.0 * 5.68e-3, rel=1e-15)
    assert d["volume"] == pytest.approx(math.pi * r * r * h, rel=1e-14)
    m = 2650.0 * math.pi * 3.2e-4 ** 3 / 6
    assert d["dem"]["mass"] == pytest.approx(m, rel=1e-14)
    assert d["dem"]["inertia"] == pytest.approx(m * 1.6e-4 ** 2 * 2 / 5, rel=1e-14)
    n = 0.42
    assert d["dem"]["n_particles"] == round((1 - n) * d["volume"] / (math.pi * 3.2e-4 ** 3 / 6))
    # the P-wave speed: modulus K + 4G/3 = 3K(1 - nu)/(1 + nu) = 5e6 * 2.1 / 1.3 Pa
    assert d["sph"]["sound_speed"] == pytest.approx(math.sqrt(5.0e6 * 2.1 / 1.3 / 1540.0), rel=1e-14)
    assert d["sph"]["shear_modulus"] == pytest.approx(2.3077e6, rel=1e-4)
    qs = c["wall"]["speed"] * 3.2e-4 / (r * math.sqrt(9.81 * h))
    assert qs == pytest.approx(5e-4, rel=1e-12)
    assert d["sph"]["potential_energy"] == pytest.approx(1540 * 9.81 * d["volume"] * h / 2, rel=1e-14)


def damped_contact(meff, k, gamma):
    """Integrate m x'' = -k x - gamma x' from x = 0, x' = 1 until the overlap
    is gone: (contact time, rebound speed / impact speed)."""
    def rhs(_t, y):
        return [y[1], -(k * y[0] + gamma * y[1]) / meff]

    def leaves(t, y):
        return y[0] if t > 0 else 1.0
    leaves.terminal, leaves.direction = True, -1
    t_guess = math.pi * math.sqrt(meff / k)
    s = solve_ivp(rhs, (0, 3 * t_guess), [0.0, 1.0], events=leaves, rtol=1e-11, atol=1e-14 * t_guess,
                  max_step=t_guess / 200)
    return s.t_events[0][0], -s.y_events[0][0][1]


@pytest.mark.parametrize("case", ["paper/a0.55.toml", "demo/a2.0.toml"])
def test_contact_time_and_damping_from_the_oscillator(case):
    """gamma_n and t_c of the resolved case reproduce, on the damped
    oscillator of the contact springs (derived kn_contact: stiffness_scale
    and the convention applied) integrated here, the case's restitution and
    contact time."""
    c = load_case(SOURCE / "cases" / case)
    dem, d = c["dem"], c["derived"]["dem"]
    for meff, k, gamma, e, tc in ((0.5 * d["mass"], d["kn_contact"], d["gamma_n"], dem["restitution"], d["contact_time"]),
                                  (d["mass"], d["kn_wall_contact"], d["gamma_n_wall"], dem["wall_restitution"],
                                   d["contact_time_wall"])):
        t, ratio = damped_contact(meff, k, gamma)
        assert t == pytest.approx(tc, rel=1e-6)
        assert ratio == pytest.approx(e, rel=1e-6)
    assert d["dt_stable"] == pytest.approx(0.1 * min(d["contact_time"], d["contact_time_wall"]), rel=1e-15)


@pytest.mark.parametrize("case", CASES, ids=IDS)
def test_sph_lattice_counted_independently(case):
    """n_particles is the number of cell centres of the dx lattice inside the
    column, and the layers span h_i (within dx/10): a column short by a
    fraction of a layer would start with less potential energy than the DEM
    column it is compared with."""
    c = load_case(case)
    dx, r_i, h_i = c["sph"]["dx"], c["geometry"]["r_i"], c["geometry"]["h_i"]
    n = int(math.ceil(r_i / dx)) + 1
    x = (np.arange(-n, n) + 0.5) * dx
    per_layer = int(np.count_nonzero(x[:, None] ** 2 + x[None, :] ** 2 < r_i * r_i))
    layers = int(np.count_nonzero((np.arange(0, int(h_i / dx) + 2) + 0.5) * dx < h_i))
    assert c["derived"]["sph"]["n_particles"] == per_layer * layers
    assert abs(layers * dx - h_i) <= 0.1 * dx, f"{layers} layers of {dx} m span {layers * dx} m, h_i = {h_i} m"


def test_case_toml_round_trip(tmp_path):
    """A case written by case_toml (with an override) reads back to the same case but the override."""
    c = load_case(SOURCE / "cases/demo/a1.0.toml")
    f = tmp_path / "x.toml"
    f.write_text(case_toml(c, {"sph.cfl": 0.3}))
    d = load_case(f)
    assert d["sph"]["cfl"] == 0.3
    d["sph"]["cfl"] = c["sph"]["cfl"]
    for k in ("geometry", "wall", "run", "dem"):
        assert d[k] == c[k]
    with pytest.raises(CaseError, match="did you mean 'sph.cfl'"):
        case_toml(c, {"sph.clf": 0.3})


def test_errors_are_case_errors(tmp_path):
    f = tmp_path / "bad.toml"
    f.write_text('include = "%s"\n[geometry]\naspect_ratio = -1.0\n' % (SOURCE / "cases/base/material.toml"))
    with pytest.raises(CaseError) as e:
        load_case(f)
    assert str(e.value).startswith(f"{f}:3: geometry.aspect_ratio = -1 is out of range: allowed range")
    with pytest.raises(CaseError, match="cannot open case file"):
        load_case(tmp_path / "missing.toml")
