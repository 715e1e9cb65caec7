# SPDX-License-Identifier: GPL-2.0-or-later
"""Checkpoint and resume: a collapse stopped by SIGTERM is marked
`interrupted`, writes a checkpoint, and `-resume` continues it to t_max in
the same HDF5 file: same output times as an uninterrupted run, energy
budget closed across the resume (1% of E_p(0)), final potential energy
within 2% of the uninterrupted run's."""
import os
import shutil
import signal
import subprocess
import tempfile
import time

import h5py
import numpy as np
import demtest as T

case = os.path.join(os.path.dirname(os.path.abspath(__file__)), "cases", "resume_column.toml")
base = tempfile.mkdtemp(prefix="demtest_resume_")
a, b = os.path.join(base, "a"), os.path.join(base, "b")
cmd = lambda out: [T.DRIVER, "-case", case, "-out", out, "-echo", "none", "-screen", "none"]
p = subprocess.run(cmd(a), capture_output=True, text=True)
assert p.returncode == 0, p.stderr[-2000:]
os.makedirs(b)
for fn in ("packing.restart", "packing.key", "packing.json"):
    shutil.copy(os.path.join(a, fn), b)
proc = subprocess.Popen(cmd(b), stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
ck = os.path.join(b, "checkpoint.txt")
t0 = time.time()
while time.time() - t0 < 120:
    if os.path.exists(ck) and float(open(ck).read().split()[2]) >= 8:
        break
    time.sleep(0.05)
proc.send_signal(signal.SIGTERM)
err = proc.communicate()[1]
fails = []
with h5py.File(os.path.join(b, "dem.h5")) as f:
    st = f.attrs["status"]
    rows_at_stop = len(f["series/time"])
T.check("interrupted run: status interrupted", 1.0 if st == "interrupted" else 0.0, 1.0, 0.0, fails)
T.check("interrupted run: exit code 1", proc.returncode, 1, 0.0, fails)
p = subprocess.run(cmd(b) + ["-resume"], capture_output=True, text=True)
T.check("resumed run: exit code 0", p.returncode, 0, 0.0, fails)
sa, sb = {}, {}
with h5py.File(os.path.join(a, "dem.h5")) as f:
    sa = {k: f["series"][k][:] for k in f["series"]}
    fa = sorted(round(float(g.attrs["time"]), 9) for g in f["frames"].values())
with h5py.File(os.path.join(b, "dem.h5")) as f:
    sb = {k: f["series"][k][:] for k in f["series"]}
    fb = sorted(round(float(g.attrs["time"]), 9) for g in f["frames"].values())
    stb = f.attrs["status"]
print("stopped after %d rows; rows %d / %d, frames %d / %d" % (rows_at_stop, len(sb["time"]), len(sa["time"]), len(fb), len(fa)))
T.check("resumed run: status completed", 1.0 if stb == "completed" else 0.0, 1.0, 0.0, fails)
T.check("same number of rows", len(sb["time"]), len(sa["time"]), 0.0, fails)
T.check_le("same output times", float(np.max(np.abs(sb["time"] - sa["time"]))), 1e-12, fails)
# (the interrupted run also has the frame written when it stopped)
T.check("every frame time of the uninterrupted run present", 1.0 if set(fa) <= set(fb) else 0.0, 1.0, 0.0, fails)
tot = sb["energy_balance"]
T.check_le("budget drift across the resume / E_p(0)", float(np.max(np.abs(tot - tot[0]))) / sb["potential_energy"][0], 0.01, fails)
T.check_le("wall radius continuous (max jump / expected step)",
           float(np.max(np.abs(np.diff(sb["wall_radius"]) - np.diff(sa["wall_radius"])))), 1e-12, fails)
T.check("final potential energy vs uninterrupted run", sb["potential_energy"][-1], sa["potential_energy"][-1], 0.02, fails)
T.finish(fails)
