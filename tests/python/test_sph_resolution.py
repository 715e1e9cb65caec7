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
then resolution-independent to within a few per cent, and "differences
shrink" is no longer a test of it.

What one run of a rung is worth, measured 2026-12-24 (eight realisations
of each rung: the runs on 1, 2, 3 and 4 threads, whose rate rows are
summed in another order, of the code before and after the wall pairs'
velocity gradient went into lanes of its own; the physics is the same,
the round-off is not). Mean, standard deviation over the eight:

| metric | r_i/dx = 6 | 8 | 10 | 8 - 6 | 10 - 8 |
|---|---|---|---|---|---|
| r_f / r_i | 1.5155, 0.27 % | 1.5076, 0.50 % | 1.5306, 0.37 % | -0.52 +- 0.55 % | +1.50 +- 0.44 % |
| r_99 / r_i | 1.4923, 0.12 % | 1.5977, 0.22 % | 1.6490, 0.13 % | +6.39 +- 0.27 % | +3.11 +- 0.26 % |
| dE / E_pi | 0.5570, 0.05 % | 0.5701, 0.07 % | 0.5708, 0.06 % | +2.29 +- 0.12 % | +0.12 +- 0.12 % |

(differences relative to the r_i/dx = 10 value of the same realisation;
each realisation is this test's three cases run with `sph ... --threads T`
and OMP_NUM_THREADS=T, T = 1 to 4, about 5 min on the two cores. Since
e9e4f19 the sums are taken in fixed parts, so a run on 1 or 2 threads is
one realisation; 3 and 4 threads still give others.)
The runout at its threshold moves by 0.4 % from one realisation to
another (the outermost crossing of a thin tail), as much as it moves
between rungs: the old bound, the two finest rungs within 2 %, failed two
of the eight realisations (2.13 %, 2.05 %) with nothing changed but the
order of the sums. So the runout's rungs are bounded by what they measure,
each neighbouring pair within 3 % (the mean plus three standard
deviations of either difference is under 2.8 %); the runout with a dx
threshold that this test was written against moved 9 % from r_i/dx = 6 to
8 and fails it. What converges above the noise is tested for converging:
the differences of r_99 (the radius of 99 % of the mass, no threshold)
and of dE/E_pi must shrink (6.4 -> 3.1 % and 2.3 -> 0.1 %, each by more
than ten of its standard deviations).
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
    r99 = [x["r99_over_ri"] for x in m]
    dE = [x["dE_over_Epi"] for x in m]
    print("r_f/r_i", rf, "r_99/r_i", r99, "dE/E_pi", dE)
    for k, (a, b) in enumerate(((6, 8), (8, 10))):
        assert abs(rf[k + 1] - rf[k]) < 0.03 * rf[2], f"runout at r_i/dx = {a} and {b} more than 3 % apart: {rf}"
    assert abs(r99[2] - r99[1]) < abs(r99[1] - r99[0]), f"r_99 differences do not shrink: {r99}"
    assert abs(dE[2] - dE[1]) < abs(dE[1] - dE[0]), f"dissipation differences do not shrink: {dE}"
