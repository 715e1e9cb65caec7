# SPDX-License-Identifier: GPL-2.0-or-later
"""Stability on stiff and extreme cases (CTest label `stability`).

Each case in tests/data/stability/ is small and short. With each solver it
either runs stably or is refused before it starts with a message giving the
limit; nothing in between. "Stably" means:

- the run completes (status `completed`), no NaN or inf in any series;
- the energy budget closes: E_p + E_k + E_rot + E_el + all dissipation
  - wall work (the work of the cylinder, and for SPH of the ghost base too)
  stays within 1% of E_pi of its initial value, for both solvers; and for
  SPH the mechanical energy E_p + E_k + E_el - wall work never exceeds its
  initial value by more than 1% of E_pi;
- mass is conserved (the particle count of every frame is the initial one);
- no particle goes through the base (z >= -tolerance) and, while the wall
  confines, none ends outside it.
"""
import math
import os
import subprocess
from pathlib import Path

import h5py
import numpy as np
import pytest

from collapse.case import CaseError, load_case

DATA = Path(__file__).resolve().parents[1] / "data" / "stability"
CASES = sorted(p for p in DATA.glob("*.toml") if not p.name.startswith("_"))
SOLVERS = ["dem", "sph"]
# Cases that exercise one solver only.
ONLY = {"sph_phi5": "sph", "sph_phi45": "sph", "sph_cohesion": "sph", "sph_cohesion_as": "sph",
        "dem_frictionless": "dem", "dem_e0.1": "dem", "dem_e1": "dem",
        "step_above_limit_dem": "dem", "step_above_limit_sph": "sph"}
TIMEOUT = 600


def expectations(path):
    return [l.split("# expect:", 1)[1].strip() for l in path.read_text().splitlines() if l.startswith("# expect:")]


def run(solver, case, bin_dir, out_dir):
    env = dict(os.environ, OMP_NUM_THREADS="2")
    if os.geteuid() == 0:
        env.update(OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1")
    if solver == "sph":
        out = out_dir / "sph.h5"
        cmd = [str(bin_dir / "sph"), str(case), "-o", str(out)]
    else:
        out = out_dir / "dem" / "dem.h5"
        cmd = [str(bin_dir / "liggghts-collapse"), "-case", str(case), "-out", str(out_dir / "dem")]
    r = subprocess.run(cmd, capture_output=True, text=True, timeout=TIMEOUT, cwd=out_dir, env=env)
    return r, out


def check_stable(solver, case, out):
    c = load_case(case)
    with h5py.File(out, "r") as f:
        assert f.attrs["status"] == "completed", f"status {f.attrs['status']}: {f.attrs.get('status_message', '')}"
        s = {k: f["series"][k][:] for k in f["series"]}
        for k, v in s.items():
            assert np.all(np.isfinite(v)), f"series {k} has NaN/inf"
        assert len(s["time"]) >= 2
        E_pi = s["potential_energy"][0]
        assert E_pi > 0
        budget = (s["potential_energy"] + s["kinetic_energy"] + s["rotational_energy"] + s["elastic_energy"]
                  + s["dissipated_friction"] + s["dissipated_damping"] + s["dissipated_rotational_resistance"]
                  - s["wall_work"])
        drift = np.max(np.abs(budget - budget[0])) / E_pi
        assert drift < 0.01, f"{solver} energy budget drifts by {drift:.3%} of E_pi"
        if solver == "sph":
            mech = s["potential_energy"] + s["kinetic_energy"] + s["elastic_energy"] - s["wall_work"]
            rise = np.max(mech - mech[0]) / E_pi
            assert rise < 0.01, f"SPH mechanical energy rises by {rise:.3%} of E_pi"
        frames = sorted(f["frames"])
        n0 = f["frames"][frames[0]]["position"].shape[0]
        size = c["dem"]["d_p"] if solver == "dem" else c["sph"]["dx"]
        for name in frames:
            fr = f["frames"][name]
            x = fr["position"][:]
            assert x.shape[0] == n0, f"frame {name}: {x.shape[0]} particles, started with {n0}"
            assert np.all(np.isfinite(x))
            assert x[:, 2].min() >= -0.25 * size, f"frame {name}: a particle went through the base"
            if c["wall"]["kind"] == "expanding_cylinder":
                t = fr.attrs["time"]
                R = c["geometry"]["r_i"] + c["wall"]["speed"] * t
                inside = x[:, 2] < c["derived"]["wall"]["height"]
                r = np.hypot(x[inside, 0], x[inside, 1])
                assert r.max() <= R + 0.25 * size, f"frame {name}: a particle is outside the wall ({r.max()} > {R})"


@pytest.mark.parametrize("solver", SOLVERS)
@pytest.mark.parametrize("case", CASES, ids=lambda p: p.stem)
def test_stable_or_refused(case, solver, bin_dir, tmp_path):
    if ONLY.get(case.stem, solver) != solver:
        pytest.skip(f"{case.stem} is a {ONLY[case.stem]} case")
    exe = bin_dir / ("sph" if solver == "sph" else "liggghts-collapse")
    if not exe.exists():
        pytest.skip(f"{exe.name} not built")
    expect = expectations(case)
    r, out = run(solver, case, bin_dir, tmp_path)
    if expect:  # must be refused before it starts
        with pytest.raises(CaseError):
            load_case(case)
        assert r.returncode != 0
        for x in expect:
            assert x in r.stderr, f"{x!r} not in {r.stderr!r}"
        assert not out.exists(), "a refused case must not write output"
        return
    assert r.returncode == 0, f"{solver} failed on {case.name}:\n{r.stderr[-3000:]}"
    check_stable(solver, case, out)
