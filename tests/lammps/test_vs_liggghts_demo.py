# SPDX-License-Identifier: GPL-2.0-or-later
# LIGGGHTS_REFERENCE: needs liggghts-collapse
"""lammps-collapse against liggghts-collapse on the demo a = 1.0 column
(tests/data/demo_fast/a1.0.toml, the demo set as it was until
2026-12-21, 744 spheres, run until settled), from the same
packing: the LIGGGHTS packing is written as a data file (LIGGGHTS
write_data), read by LAMMPS (read_data, write_restart) and handed to
lammps-collapse with `-var packfile`. Both engines do the same arithmetic
(tested in test_pair_vs_liggghts.py and test_wall.py), but their neighbour
lists sum the contact forces in another order, and the round-off grows
through the chaotic collapse: the final height h_f, the runout r_f and
dE/E_pi (scripts/collapse/metrics.py) of the two engines differ like two
random packings of the column. The tolerance is three standard deviations
of the difference of two such runs, sqrt(2) x 3 sigma, with sigma the
scatter of liggghts-collapse runs with dem.seed 12345 ... 12349, measured
2026-12-16 with the exact-rate rotational resistance (the case's default)
and demo t_max 1.5 s: sigma = 4.1 % (h_f), 0.57 % (r_f), 0.69 % (dE/E_pi),
from the means 3.41 mm, 9.46 mm, 0.584. (The largest difference from the
case's seed among four others, the earlier tolerance, was 9.4 %, 1.5 %,
1.4 %: a maximum of few samples, exceeded by chance: LAMMPS against
LIGGGHTS from the packings of seeds 12345, 12346, 12347 gave dE/E_pi
+2.0 %, +1.3 %, -1.0 %, h_f +7.5 %, +8.6 %, +4.3 %.) A systematic
difference, such as one engine without rotational resistance, moves
dE/E_pi by far more.
The energy budget of the LAMMPS run closes within 1 % of E_pi."""
import os
import shutil
import subprocess
import sys
import tempfile

import h5py
import numpy as np
import demtest as T
import lammpstest as L

SRC = os.environ.get("COLLAPSE_SOURCE_DIR", os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", ".."))
sys.path.insert(0, os.path.join(SRC, "scripts"))
from collapse.metrics import run_metrics  # noqa: E402  (the one definition of h_f and r_f)

SIGMA = {"h_f": 0.041, "r_f": 0.0057, "dE_over_Epi": 0.0069}  # one seed's scatter, above
NOISE = {k: 3 * 2 ** 0.5 * v for k, v in SIGMA.items()}  # 3 sigma of a difference
base = tempfile.mkdtemp(prefix="lammpstest_demo_")
# the demo column with the seed's viscous rotational resistance, with which
# SIGMA was measured (the material's model is EPSD since 2026-12-20; the two
# engines' EPSD is compared in tests/dem/test_rolling_between_plates.py and
# the budget test)
case = os.path.join(base, "demo_a1.0_seed_viscous.toml")
with open(case, "w") as f:
    f.write(f'include = "{os.path.join(os.path.abspath(SRC), "tests", "data", "demo_fast", "a1.0.toml")}"\n'
            '[dem]\nrolling_resistance = "seed_viscous"\nrolling_friction = 0.0\nrolling_damping = 0.0\n')
lig, lmp = os.path.join(base, "liggghts"), os.path.join(base, "lammps")
os.makedirs(lmp)


def run(cmd, cwd=None):
    p = subprocess.run(cmd, capture_output=True, text=True, cwd=cwd)
    assert p.returncode == 0, " ".join(cmd) + "\n" + p.stdout[-3000:] + p.stderr[-3000:]
    return p


run([L.LIGGGHTS, "-case", case, "-out", lig, "-echo", "none"])
# the hand-over: LIGGGHTS restart -> data file -> LAMMPS restart
_, _ = L.run("liggghts", L.header("liggghts") + f"""read_restart {lig}/packing.restart
pair_style gran model lsd kn 1 kt 1 e 0.5 mu 0
pair_coeff * *
write_data {base}/packing.data
""")
_, _ = L.run("lammps", L.header("lammps") + f"""read_data {base}/packing.data
write_restart {lmp}/packing.restart
""")
shutil.copy(os.path.join(lig, "packing.json"), lmp)
run([L.LAMMPS, "-case", case, "-out", lmp, "-echo", "none", "-var", "packfile", os.path.join(lmp, "packing.restart")])

m = {k: run_metrics(os.path.join(d, "dem.h5"), with_history=False) for k, d in (("liggghts", lig), ("lammps", lmp))}
fails = []
print("%-10s %8s %8s %8s %8s %s" % ("engine", "h_f/h_i", "r_f/r_i", "dE/E_pi", "t_f", "particles"))
for k, v in m.items():
    print("%-10s %8.4f %8.4f %8.4f %8.4f %d" % (k, v["h_f"] / v["h_i"], v["r_f"] / v["r_i"], v["dE_over_Epi"],
                                              v["t_f"], v["particles"]))
T.check("particles", m["lammps"]["particles"], m["liggghts"]["particles"], 0.0, fails)
T.check("settled", m["lammps"]["settled"], 1.0, 0.0, fails)
for k in ("h_f", "r_f", "dE_over_Epi"):
    T.check("%s, LAMMPS vs LIGGGHTS (3 sigma of two packings: %.3g %%)" % (k, 100 * NOISE[k]), m["lammps"][k], m["liggghts"][k],
            NOISE[k], fails)
with h5py.File(os.path.join(lmp, "dem.h5")) as f:
    s = f["series"]
    b = s["energy_balance"][:]
    E_pi = float(s["potential_energy"][0])
T.check_le("LAMMPS: max |budget(t) - budget(0)| / E_pi", float(np.max(np.abs(b - b[0]))) / E_pi, 0.01, fails)
T.finish(fails)
