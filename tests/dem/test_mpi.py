# SPDX-License-Identifier: GPL-2.0-or-later
"""A column collapse run to t = 0.5 s (past the wall's release) on 2 MPI
processes against 1: same final potential energy (the deposit's mean
height, what dE/E_pi measures), runout (r_99, the radius holding 99 % of
the mass) and total dissipation (friction + damping + rotational
resistance, at the end), same particle count, energy budget closed on
both (within 1 % of E_pi). The packing is made once (np 1) and reused.

The two runs are the same physics with a different summation order, so
their trajectories part by round-off growth (granular flow is chaotic): a
quantity of one grain cannot be compared, and the deposits are two
realisations of one flow. Each build gives one pair, reproducible, so a
tolerance must hold for the scatter of realisations, not for one pair.
Measured 2026-12-16 on this case, three packings (seeds 12345-12347), each
collapsed on 1, 2 and 3 processes, with LIGGGHTS and with LAMMPS (18 runs,
12 degrees of freedom), the pooled scatter within a packing: sigma 0.58 %
on E_pf, 0.57 % on the dissipation, 0.48 % on r_99, 1.13 % on the
threshold runout r_f (a few grains at r_i/d_p = 4; not compared here).
The tolerances are three sigma of a difference of two runs, 3 sqrt(2)
sigma: 2.5 % on E_pf and the dissipation, 2.0 % on r_99. (With the
earlier 2 % on the threshold runout, 1.3 sigma of a difference, about one
build in five would fail without a bug; one did, at 2.2 %.) The centre
height h_f is the second-highest grain top of one column: measured 4.47
and 4.38 mm (0.1 d_p apart) on this case."""
import os
import shutil
import subprocess
import tempfile

import sys

import h5py
import numpy as np
import demtest as T

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "scripts"))
from collapse.metrics import run_metrics  # noqa: E402  (the one definition of h_f and r_f)

case = os.path.join(os.path.dirname(os.path.abspath(__file__)), "cases", "mpi_column.toml")
env = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1")
res = {}
base = tempfile.mkdtemp(prefix="demtest_mpi_")
for np_ in (1, 2):
    out = os.path.join(base, "np%d" % np_)
    os.makedirs(out)
    if np_ == 2:  # same packing for both
        for fn in ("packing.restart", "packing.key", "packing.json"):
            shutil.copy(os.path.join(base, "np1", fn), out)
    cmd = [T.DRIVER, "-case", case, "-out", out, "-echo", "none"]
    if np_ > 1:
        cmd = ["mpirun", "--oversubscribe", "-np", str(np_)] + cmd
    p = subprocess.run(cmd, capture_output=True, text=True, env=env)
    print(p.stderr.splitlines()[-1] if p.stderr else "")
    assert p.returncode == 0, p.stdout[-3000:] + p.stderr[-3000:]
    with h5py.File(os.path.join(out, "dem.h5")) as f:
        s = f["series"]
        m = run_metrics(os.path.join(out, "dem.h5"), with_history=False)
        res[np_] = dict(settled=f.attrs["settled"], E_pf=m["E_pf"], r_99=m["r_99"], n=int(f.attrs["particles"]),
                        budget=s["energy_balance"][:], ep0=s["potential_energy"][0],
                        E_d=float(s["dissipated_friction"][-1] + s["dissipated_damping"][-1]
                                  + s["dissipated_rotational_resistance"][-1]))
fails = []
T.check("particles np2 = np1", res[2]["n"], res[1]["n"], 0.0, fails)
# 3 sqrt(2) sigma of the measured scatter of realisations (docstring)
T.check("final potential energy np2 vs np1", res[2]["E_pf"], res[1]["E_pf"], 0.025, fails)
T.check("runout r_99 np2 vs np1", res[2]["r_99"], res[1]["r_99"], 0.020, fails)
T.check("total dissipation np2 vs np1", res[2]["E_d"], res[1]["E_d"], 0.025, fails)
for k in (1, 2):
    b = res[k]["budget"]
    T.check_le("np%d: budget drift / E_p(0)" % k, float(np.max(np.abs(b - b[0]))) / res[k]["ep0"], 0.01, fails)
T.finish(fails)
