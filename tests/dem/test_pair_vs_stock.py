# SPDX-License-Identifier: GPL-2.0-or-later
"""pair gran model lsd (tallies off and on) against stock LIGGGHTS
`model hooke/stiffness tangential history` on a small compressed periodic
packing with random velocities and spins: forces and torques agree to 1e-10
relative (max-norm), positions after 1000 steps to 1e-6 d."""
import os
import numpy as np
import demtest as T

d, rho, kn, kt, e, mu, tdamp = 1e-3, 2650.0, 1000.0, 800.0, 0.7, 0.4, 0.5
nx = 6
atoms, vel, L = T.jiggled_block(nx, d, rho)
T.write_data(f"{T.TMP}/demtest_cmp.data", (0, L, 0, L, 0, L), atoms, vel)
m = T.sphere_mass(d, rho)
meff = m / 2
gn = T.gamma_n(meff, kn, e)
tc = T.contact_time(meff, kn, gn)
dt = tc / 50

STOCK = f"""pair_style gran model hooke/stiffness tangential history
pair_coeff * *
fix m1 all property/global kn peratomtypepair 1 {kn!r}
fix m2 all property/global kt peratomtypepair 1 {kt!r}
fix m3 all property/global gamman peratomtypepair 1 {gn / meff!r}
fix m4 all property/global gammat peratomtypepair 1 {tdamp * gn / meff!r}
fix m5 all property/global coefficientFriction peratomtypepair 1 {mu!r}
"""
OURS = f"""pair_style gran model lsd kn {kn!r} kt {kt!r} e {e!r} mu {mu!r} tdamp {tdamp!r} keep_history on tallies {{tallies}}
pair_coeff * *
"""
FMT = '"%d' + ' %.17g' * 9 + '"'


def script(pair):
    s = T.HEADER.format(boundary="p p p") + f"""read_data {T.TMP}/demtest_cmp.data
neighbor {0.1 * d!r} bin
neigh_modify delay 0
{pair}
timestep {dt!r}
fix integr all nve/sphere
thermo 100
"""
    steps = [0, 1, 9, 90, 900]
    done = 0
    for n in steps:
        done += n
        s += f"run {n}\nwrite_dump all custom dump.{done} id x y z fx fy fz tqx tqy tqz modify sort id format {FMT}\n"
    return s


def load(wd, step):
    return np.loadtxt(os.path.join(wd, "dump.%d" % step), skiprows=9)


runs = {"stock": script(STOCK), "lsd-notally": script(OURS.format(tallies="off")),
        "lsd-tally": script(OURS.format(tallies="on"))}
dirs = {k: T.run(v)[0] for k, v in runs.items()}
fails = []
for name in ("lsd-notally", "lsd-tally"):
    for step in (0, 1, 10, 100):
        A, B = load(dirs[name], step), load(dirs["stock"], step)
        for cols, what in (((4, 5, 6), "force"), ((7, 8, 9), "torque")):
            ref = np.max(np.abs(B[:, cols]))
            err = np.max(np.abs(A[:, cols] - B[:, cols])) / ref
            T.check_le("%s vs stock: %s at step %d (max rel. diff)" % (name, what, step), err, 1e-10, fails)
    A, B = load(dirs[name], 1000), load(dirs["stock"], 1000)
    dx = np.abs(A[:, 1:4] - B[:, 1:4])
    dx = np.minimum(dx, L - dx)  # periodic images
    T.check_le("%s vs stock: positions at step 1000 (max diff / d)" % name, np.max(dx) / d, 1e-6, fails)
    moved = np.max(np.abs(load(dirs["stock"], 1000)[:, 1:4] - load(dirs["stock"], 0)[:, 1:4]))
print("largest displacement in 1000 steps: %.3g d" % (moved / d))
T.finish(fails)
