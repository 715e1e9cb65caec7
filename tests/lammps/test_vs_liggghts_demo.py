# SPDX-License-Identifier: GPL-2.0-or-later
# LIGGGHTS_REFERENCE: needs liggghts-collapse
"""lammps-collapse against liggghts-collapse on the demo a = 1.0 column
(cases/demo/a1.0.toml, 744 spheres, run until settled), from the same
packing: the LIGGGHTS packing is written as a data file (LIGGGHTS
write_data), read by LAMMPS (read_data, write_restart) and handed to
lammps-collapse with `-var packfile`. Both engines do the same arithmetic
(tested in test_pair_vs_liggghts.py and test_wall.py), but their neighbour
lists sum the contact forces in another order, and the round-off grows
through the chaotic collapse: the final height h_f, the runout r_f and
dE/E_pi (scripts/collapse/metrics.py) must agree within the DEM
packing-noise floor of this column: the largest relative difference of
liggghts-collapse runs with dem.seed 12346 and 12347 from the case's seed
12345, with the common runout definition (threshold
t_r = d_p) and demo t_max 1.5 s: h_f 7.9 %, r_f 1.4 %, dE/E_pi 1.05 %.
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

NOISE = {"h_f": 0.079, "r_f": 0.014, "dE_over_Epi": 0.0105}  # the floor above
case = os.path.join(SRC, "cases", "demo", "a1.0.toml")
base = tempfile.mkdtemp(prefix="lammpstest_demo_")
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
    T.check("%s, LAMMPS vs LIGGGHTS (noise floor %.3g %%)" % (k, 100 * NOISE[k]), m["lammps"][k], m["liggghts"][k],
            NOISE[k], fails)
with h5py.File(os.path.join(lmp, "dem.h5")) as f:
    s = f["series"]
    b = s["energy_balance"][:]
    E_pi = float(s["potential_energy"][0])
T.check_le("LAMMPS: max |budget(t) - budget(0)| / E_pi", float(np.max(np.abs(b - b[0]))) / E_pi, 0.01, fails)
T.finish(fails)
