# SPDX-License-Identifier: GPL-2.0-or-later
"""The granular neighbour list built over compact bins
(liggghts_plugin/liggghts/neighbor_compact_bins.h) is the engine's list to
the bit:

- COLLAPSE_NEIGHBOR_BUILD=check builds every list both ways and compares
  every neighbour, contact flag and history; on the small EPSD column (its
  pouring and its collapse, one process) and on the MPI column (two
  processes, so with ghost neighbours) the run completes and reports
  hundreds of builds compared;
- the small EPSD column poured and collapsed with the compact build (the
  default) and with the engine's (COLLAPSE_NEIGHBOR_BUILD=engine) gives the
  same dem.h5: every frame's positions, velocities and spins and every
  series, to the bit;
- a value that is none of compact, engine, check stops the driver before
  any work, naming the variable, the value and the allowed values."""
import os
import re
import subprocess
import tempfile

import h5py
import numpy as np
import demtest as T

here = os.path.dirname(os.path.abspath(__file__))
base = tempfile.mkdtemp(prefix="demtest_neighbor_")
EPSD = os.path.join(here, "cases", "small_column_epsd.toml")
MPI = os.path.join(here, "cases", "mpi_column.toml")


def run(case, name, mode, nproc=1):
    out = os.path.join(base, name)
    env = dict(os.environ, COLLAPSE_NEIGHBOR_BUILD=mode)
    cmd = [T.DRIVER, "-case", case, "-out", out, "-screen", "none"]
    if nproc > 1:
        env.update(OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1")
        cmd = ["mpirun", "--oversubscribe", "-np", str(nproc), "-x", "COLLAPSE_NEIGHBOR_BUILD"] + cmd
    p = subprocess.run(cmd, env=env, capture_output=True, text=True, timeout=300)
    return out, p


def checked_builds(out):
    """The builds compared, per log (pouring, collapse)."""
    n = []
    for log in ("log.packing.liggghts", "log.collapse.liggghts"):
        text = open(os.path.join(out, log)).read()
        m = re.findall(r"COLLAPSE_NEIGHBOR_BUILD=check: (\d+) neighbour builds compared", text)
        n.append(int(m[-1]) if m else 0)
    return n


def datasets(path):
    d = {}
    with h5py.File(path, "r") as f:
        f.visititems(lambda k, o: d.__setitem__(k, o[()]) if isinstance(o, h5py.Dataset) else None)
    return d


fails = []
for case, name, nproc in ((EPSD, "epsd_check", 1), (MPI, "mpi_check", 2)):
    out, p = run(case, name, "check", nproc)
    T.check("%s: the run completes" % name, float(p.returncode), 0.0, 0.0, fails)
    if p.returncode != 0:
        print(p.stdout[-2000:] + p.stderr[-2000:])
        continue
    pour, collapse = checked_builds(out)
    print("%s: %d builds compared in the pouring, %d in the collapse" % (name, pour, collapse))
    T.check("%s: builds compared in the pouring >= 100" % name, float(pour >= 100), 1.0, 0.0, fails)
    T.check("%s: builds compared in the collapse >= 100" % name, float(collapse >= 100), 1.0, 0.0, fails)

compact, pc = run(EPSD, "epsd_compact", "compact")
engine, pe = run(EPSD, "epsd_engine", "engine")
T.check("compact and engine runs complete", float(pc.returncode + pe.returncode), 0.0, 0.0, fails)
if pc.returncode == 0 and pe.returncode == 0:
    a, b = datasets(os.path.join(compact, "dem.h5")), datasets(os.path.join(engine, "dem.h5"))
    T.check("the same datasets", float(sorted(a) == sorted(b)), 1.0, 0.0, fails)
    frames = [k for k in a if k.startswith("frames/")]
    T.check("frames compared >= 8", float(len(frames) >= 8), 1.0, 0.0, fails)
    differ = [k for k in a if k in b and not np.array_equal(a[k], b[k], equal_nan=True)]
    print("datasets compared: %d, differing: %s" % (len(a), differ[:5]))
    T.check("datasets differing from the engine's build", float(len(differ)), 0.0, 0.0, fails)

out, p = run(EPSD, "bad", "fast")
msg = p.stderr + p.stdout
T.check("COLLAPSE_NEIGHBOR_BUILD=fast: nonzero exit", float(p.returncode != 0), 1.0, 0.0, fails)
T.check("the message names the variable, the value, the choices",
        float(all(s in msg for s in ("COLLAPSE_NEIGHBOR_BUILD", "'fast'", "compact", "engine", "check"))), 1.0, 0.0,
        fails)
T.check("no output written", float(not os.path.exists(os.path.join(out, "dem.h5"))), 1.0, 0.0, fails)
T.finish(fails)
