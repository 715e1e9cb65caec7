# SPDX-License-Identifier: GPL-2.0-or-later
"""Packing porosity on the demo a = 1.0 column: within 0.01 of the case's
dem.porosity, the same in packing.json, in the root attribute
packing_porosity and recomputed from the first frame (1 - N V_p / (pi r_i^2 h),
h = 2 <z>), and reproducible from the seed (a second packing in another
directory gives the same porosity and positions). Measured independently
of that definition: the solid volume of the spheres between the base and
z = h (each sphere cut exactly by the two planes) over pi r_i^2 h; it
differs from the packing's porosity only by the top layer's spheres
crossing z = h, at most (1 - porosity) d / (2 h)."""
import json
import math
import os
import subprocess
import tempfile

import h5py
import numpy as np
import demtest as T


def solid_volume_between(z0, z1, zc, R):
    """Volume of the spheres (centre heights zc, radii R) between the planes z0 < z1."""
    a, b = np.clip(z0 - zc, -R, R), np.clip(z1 - zc, -R, R)
    return float(np.sum(np.pi * (R ** 2 * (b - a) - (b ** 3 - a ** 3) / 3.0)))


case = os.path.join(os.path.dirname(os.path.abspath(__file__)), "cases", "packing_demo_a1.0.toml")
base = tempfile.mkdtemp(prefix="demtest_packing_")
res = []
for k in range(2):
    out = os.path.join(base, "run%d" % k)
    p = subprocess.run([T.DRIVER, "-case", case, "-out", out, "-echo", "none", "-screen", "none"],
                       capture_output=True, text=True)
    assert p.returncode == 0, p.stderr[-3000:]
    with open(os.path.join(out, "packing.json")) as f:
        js = json.load(f)
    with h5py.File(os.path.join(out, "dem.h5"), "r") as f:
        attr = float(f.attrs["packing_porosity"])
        frames = sorted(f["frames"])
        x = f["frames"][frames[0]]["position"][:]
        radii = f["frames"][frames[0]]["radius"][:]
        d = 2 * float(radii[0])
    res.append(dict(js=js, attr=attr, x=x, d=d, radii=radii))
    print("run %d: porosity %.4f (target %.3f), mu_pack %.4f, %d tries" % (
        k, js["porosity"], js["target_porosity"], js["mu_pack"], len(js["tries"])))

resolved = json.loads(subprocess.run([T.DRIVER, "--check", case], capture_output=True, text=True).stdout)
fails = []
r0 = res[0]
target = resolved["dem"]["porosity"]
T.check("packing.json target = the case's dem.porosity", r0["js"]["target_porosity"], target, 1e-12, fails)
T.check_le("|porosity - target|", abs(r0["js"]["porosity"] - target), 0.01, fails)
T.check("root attribute = packing.json", r0["attr"], r0["js"]["porosity"], 1e-12, fails)
r_i = resolved["geometry"]["r_i"]
n = r0["x"].shape[0]
h = 2 * r0["x"][:, 2].mean()
phi_frame = 1 - n * math.pi / 6 * r0["d"] ** 3 / (math.pi * r_i ** 2 * h)
# frame 0 is written after the collapse script's setup (run 0): positions as packed
T.check("porosity from frame 0", phi_frame, r0["js"]["porosity"], 2e-3, fails)
phi_slab = 1 - solid_volume_between(0.0, h, r0["x"][:, 2], r0["radii"]) / (math.pi * r_i ** 2 * h)
print("porosity of the slab 0 < z < h from the sphere volumes: %.4f" % phi_slab)
T.check_le("|slab porosity - packing porosity| / ((1 - porosity) d / (2 h))",
           abs(phi_slab - r0["js"]["porosity"]) / ((1 - r0["js"]["porosity"]) * r0["d"] / (2 * h)), 1.0, fails)
T.check("particles = packing.json", n, r0["js"]["particles"], 0.0, fails)
T.check("reproducible porosity", res[1]["js"]["porosity"], r0["js"]["porosity"], 1e-12, fails)
T.check_le("reproducible positions (max |dx|)", float(np.max(np.abs(res[1]["x"] - r0["x"]))), 1e-12, fails)
T.finish(fails)
