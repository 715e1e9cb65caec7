# SPDX-License-Identifier: GPL-2.0-or-later
"""SPH: the deposit converges with resolution (issue: runout converges).

The demo column a = 1.0 as it was until 2026-12-21 (tests/data/demo_fast:
qs = 5e-3) at r_i/dx = 6, 8 and 10, accelerated where the
convergence study (scripts/convergence) shows it costs little: Courant
number 0.6 (under 1.2 % on every metric) and K/10 (under 3 %); the finest
run takes about a minute on one core, the other two run beside it. The
metrics are the project's one definition (collapse.metrics).

Measured before the runout threshold was common (it was dx, so r_f moved
out along the thin tail as dx fell) (r_i/dx: r_f/r_i, dE/E_pi):
4: 1.307, 0.506; 5: 1.357, 0.512; 6: 1.473, 0.524; 8: 1.605, 0.549;
10: 1.649, 0.563. With the common threshold t_r = max(d_p, dx) (the demo's
d_p = 0.95 mm at every rung here), the wall friction and the P-wave sound
speed: r_f/r_i 1.512, 1.515, 1.537 at r_i/dx = 6, 8, 10. The runout is
then resolution-independent to within the noise of the lattice sampling
(0.2 % and 1.5 % between rungs), so "differences shrink" is no longer a
test of it: the two finest rungs must agree within 2 %. Dissipation still
converges from above the noise: its differences must shrink.
"""
import os
import subprocess
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

from collapse.case import case_toml, load_case
from collapse.metrics import run_metrics

SOURCE = Path(__file__).resolve().parents[2]


def test_runout_and_dissipation_converge(bin_dir, tmp_path):
    base = load_case(SOURCE / "tests" / "data" / "demo_fast" / "a1.0.toml")
    r_i = base["geometry"]["r_i"]
    jobs = []
    for n in (10, 8, 6):  # finest first: it runs alone on one core
        f = tmp_path / f"res{n}.toml"
        f.write_text(case_toml(base, {"name": f"res{n}", "sph.dx": r_i / n, "sph.cfl": 0.6,
                                      "sph.bulk_modulus": base["sph"]["bulk_modulus"] / 10, "run.frame_every": 100,
                                      "run.checkpoint_every": 0}))
        jobs.append((f, tmp_path / f"res{n}.h5"))

    def run(job):
        case, out = job
        r = subprocess.run([str(bin_dir / "sph"), str(case), "-o", str(out), "--threads", "1", "--quiet"],
                           capture_output=True, text=True, timeout=600, env=dict(os.environ, OMP_NUM_THREADS="1"))
        assert r.returncode == 0, r.stderr[-2000:]
        return run_metrics(str(out), with_history=False)

    with ThreadPoolExecutor(2) as ex:
        m = list(ex.map(run, jobs))
    for x in m:
        assert x["status"] == "completed" and x["settled"] == 1
    m = m[::-1]  # coarse to fine
    rf = [x["rf_over_ri"] for x in m]
    dE = [x["dE_over_Epi"] for x in m]
    print("r_f/r_i", rf, "dE/E_pi", dE)
    assert abs(rf[2] - rf[1]) < 0.02 * rf[2], f"runout at r_i/dx = 8 and 10 more than 2 % apart: {rf}"
    assert abs(dE[2] - dE[1]) < abs(dE[1] - dE[0]), f"dissipation differences do not shrink: {dE}"
