# SPDX-License-Identifier: GPL-2.0-or-later
"""What a scene does not need is left out. dem.tallies = false runs the pair
and the walls with the NoTally policy: the trajectory is bit-for-bit the one
with tallies (same arithmetic), the dissipation and elastic tallies stay 0.
dem.rotational_resistance = 1 adds no fix at all (the collapse log has no
`fix rr`) and the rotational-resistance tally stays 0. The packing is
shared by the tallies variants (tallies are not in its fingerprint)."""
import os
import shutil
import subprocess
import tempfile

import h5py
import numpy as np
import demtest as T

here = os.path.dirname(os.path.abspath(__file__))
base = tempfile.mkdtemp(prefix="demtest_switches_")


def run(name, pack_from=None):
    out = os.path.join(base, name)
    os.makedirs(out)
    if pack_from:
        for fn in ("packing.restart", "packing.key", "packing.json"):
            shutil.copy(os.path.join(base, pack_from, fn), out)
    p = subprocess.run([T.DRIVER, "-case", os.path.join(here, "cases", name + ".toml"), "-out", out,
                        "-screen", "none"],  # the log echoes the commands
                       capture_output=True, text=True)
    assert p.returncode == 0, p.stderr[-3000:]
    with h5py.File(os.path.join(out, "dem.h5"), "r") as f:
        s = {k: f["series"][k][:] for k in f["series"]}
        last = sorted(f["frames"])[-1]
        x = f["frames"][last]["position"][:]
    log = open(os.path.join(out, "log.collapse.liggghts")).read()
    return dict(s=s, x=x, log=log, err=p.stderr)


on = run("switches_on")
off = run("switches_tallies_off", pack_from="switches_on")
rr = run("switches_rotres_off")
fails = []
T.check("tallies off reused the packing", float("reusing" in off["err"]), 1.0, 0.0, fails)
T.check_le("tallies off: max |x - x(tallies on)|", float(np.max(np.abs(off["x"] - on["x"]))), 0.0, fails)
for k in ("dissipated_friction", "dissipated_damping", "elastic_energy", "wall_work"):
    T.check_le("tallies off: max |%s|" % k, float(np.max(np.abs(off["s"][k]))), 0.0, fails)
T.check("tallies on: friction tallied", float(on["s"]["dissipated_friction"][-1] > 0), 1.0, 0.0, fails)
executed = [l for l in rr["log"].splitlines() if l.startswith("fix ") and "rotational/resistance" in l]
T.check("rotres 1: no rotational/resistance fix", len(executed), 0, 0.0, fails)
T.check_le("rotres 1: rotational-resistance tally", float(np.max(np.abs(rr["s"]["dissipated_rotational_resistance"]))), 0.0, fails)
executed_on = [l for l in on["log"].splitlines() if l.startswith("fix rr all rotational/resistance")]
T.check("rotres 0.95: the fix is there", float(len(executed_on) > 0), 1.0, 0.0, fails)
T.finish(fails)
