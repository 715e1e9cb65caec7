# SPDX-License-Identifier: GPL-2.0-or-later
"""The packing store (-packings DIR, liggghts_plugin/driver/packing.hpp):
a packing is kept by the hash of its fingerprint and reused by every run
that needs the same column, and only by those.

On the small column (~1500 spheres, runs cut to 0.02 s):
  1. a first run packs and stores: one entry, its three files, no
     temporary left;
  2. a run of the same column at another wall speed (a lever rung: the
     wall does not change the packing) takes the packing from the store,
     packs nothing, and starts from the same bytes (packing.restart) and
     the same first frame (every position);
  3. a run with another seed makes a second entry (a changed input makes a
     new packing);
  4. two runs started together on a fresh store: one packs, the other
     waits for it and then reuses it (one writer per entry); both start
     from the same bytes.
"""
import filecmp
import os
import subprocess
import tempfile

import h5py
import numpy as np

import demtest as T

HERE = os.path.dirname(os.path.abspath(__file__))
SMALL = os.path.join(HERE, "cases", "small_column.toml")
base = tempfile.mkdtemp(prefix="demtest_store_")
failures = []


def case(name, qs=2e-2, seed=None):
    path = os.path.join(base, name + ".toml")
    with open(path, "w") as f:
        f.write(f'include = "{SMALL}"\nname = "{name}"\n[wall]\nquasi_static_number = {qs}\n'
                '[run]\nt_max = 0.02\noutput_interval = 0.01\n')
        if seed is not None:
            f.write(f"[dem]\nseed = {seed}\n")
    return path


def start(case_path, out, store):
    return subprocess.Popen([T.DRIVER, "-case", case_path, "-out", out, "-packings", store, "-echo", "none"],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)


def finish(p):
    out, err = p.communicate(timeout=600)
    assert p.returncode == 0, out[-2000:] + err[-2000:]
    return err


def run(case_path, out, store):
    return finish(start(case_path, out, store))


def entries(store):
    return sorted(e for e in os.listdir(store) if not e.endswith(".lock"))


def first_frame(out):
    with h5py.File(os.path.join(out, "dem.h5")) as f:
        g = f["frames"][sorted(f["frames"])[0]]
        return np.asarray(g["position"])


store = os.path.join(base, "packings")
a, b, c = (os.path.join(base, n) for n in ("a", "b", "c"))
err_a = run(case("store_a"), a, store)
T.check("run a stores its packing", int("stored the packing as" in err_a), 1, 0, failures)
T.check("entries after run a", len(entries(store)), 1, 0, failures)
entry = os.path.join(store, entries(store)[0])
T.check("entry holds restart, json and key",
        sum(os.path.exists(os.path.join(entry, f)) for f in ("packing.restart", "packing.json", "packing.key")), 3, 0,
        failures)
T.check("no temporary entry left", sum(e.endswith(".part") for e in os.listdir(store)), 0, 0, failures)

err_b = run(case("store_b", qs=4e-2), b, store)
T.check("run b (another wall speed) takes the stored packing", int("packing from the store" in err_b), 1, 0, failures)
T.check("run b packs nothing", int("packing with mu_pack" in err_b), 0, 0, failures)
T.check("run b's packing.restart is a's (bytes)",
        int(filecmp.cmp(os.path.join(a, "packing.restart"), os.path.join(b, "packing.restart"), shallow=False)), 1, 0,
        failures)
T.check_le("run b's first frame is a's (max |dx|, m)", float(np.max(np.abs(first_frame(a) - first_frame(b)))), 0.0,
           failures)

err_c = run(case("store_c", seed=777), c, store)
T.check("run c (another seed) packs", int("packing with mu_pack" in err_c), 1, 0, failures)
T.check("entries after run c", len(entries(store)), 2, 0, failures)

# two at once on a fresh store
store2 = os.path.join(base, "packings2")
p1 = start(case("store_d"), os.path.join(base, "d"), store2)
p2 = start(case("store_e", qs=4e-2), os.path.join(base, "e"), store2)
errs = [finish(p1), finish(p2)]
T.check("together: one packs", sum("packing with mu_pack" in e for e in errs), 1, 0, failures)
T.check("together: the other waits and reuses",
        sum("waiting for the packing store" in e and "packing from the store" in e for e in errs), 1, 0, failures)
T.check("together: same packing bytes",
        int(filecmp.cmp(os.path.join(base, "d", "packing.restart"), os.path.join(base, "e", "packing.restart"),
                        shallow=False)), 1, 0, failures)
T.check("together: entries", len(entries(store2)), 1, 0, failures)
T.finish(failures)
