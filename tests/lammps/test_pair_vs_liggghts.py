# SPDX-License-Identifier: GPL-2.0-or-later
# LIGGGHTS_REFERENCE: needs liggghts-collapse
"""LAMMPS `pair_style gran/lsd` against the LIGGGHTS `pair_style gran model
lsd` on one configuration: a compressed periodic packing of 216 spheres with
random velocities and spins, tangential dashpot on. With the same lever-arm
convention (`lever_arm contact`, r - delta/2 as LIGGGHTS) forces and
torques agree to 1e-10 relative (max-norm) at steps 0, 1, 10 and 100 and
positions after 1000 steps to 1e-6 d, for tallies on and off and for
newton_pair on (LAMMPS only). The energy tallies agree to 1e-9. With LAMMPS'
own convention (`lever_arm radius`) the difference is the lever arm alone:
see test_lever_arm.py."""
import os

import numpy as np
import demtest as T
import lammpstest as L

d, rho, kn, kt, e, mu, tdamp = 1e-3, 2650.0, 1000.0, 800.0, 0.7, 0.4, 0.5
nx = 6
atoms, vel, box = T.jiggled_block(nx, d, rho)
data = os.path.abspath("pair_vs_liggghts.data")
T.write_data(data, (0, box, 0, box, 0, box), atoms, vel)
m = T.sphere_mass(d, rho)
gn = T.gamma_n(m / 2, kn, e)
dt = T.contact_time(m / 2, kn, gn) / 50
FMT = '"%d' + ' %.17g' * 9 + '"'


def script(engine, tallies="on", newton="off"):
    s = L.header(engine, boundary="p p p", newton=newton) + f"read_data {data}\n"
    s += f"neighbor {0.1 * d!r} bin\nneigh_modify delay 0\n"
    s += L.pair(engine, kn, kt, e, mu, tdamp, tallies)
    s += f"timestep {dt!r}\nfix integr all nve/sphere\nfix eb all energy/budget\n"
    s += "thermo_style custom step f_eb[10] f_eb[11] f_eb[12] f_eb[13]\nthermo_modify format float %.17g\nthermo 100\n"
    done = 0
    for n in (0, 1, 9, 90, 900):
        done += n
        s += f"run {n}\nwrite_dump all custom dump.{done} id x y z fx fy fz tqx tqy tqz modify sort id format line {FMT}\n"
    return s


def load(wd, step):
    return np.loadtxt(os.path.join(wd, "dump.%d" % step), skiprows=9)


# LIGGGHTS' write_dump takes `format STRING`, LAMMPS' `format line STRING`
lig_script = script("liggghts").replace("format line", "format")
ref_dir, ref_th = L.run("liggghts", lig_script)
runs = {"tallies on": ("on", "off"), "tallies off": ("off", "off"), "newton on": ("on", "on")}
fails = []
for name, (tallies, newton) in runs.items():
    wd, th = L.run("lammps", script("lammps", tallies, newton))
    for step in (0, 1, 10, 100):
        A, B = load(wd, step), load(ref_dir, step)
        for cols, what in (((4, 5, 6), "force"), ((7, 8, 9), "torque")):
            err = np.max(np.abs(A[:, cols] - B[:, cols])) / np.max(np.abs(B[:, cols]))
            T.check_le("%s: %s at step %d vs LIGGGHTS (max rel. diff)" % (name, what, step), err, 1e-10, fails)
    A, B = load(wd, 1000), load(ref_dir, 1000)
    dx = np.abs(A[:, 1:4] - B[:, 1:4])
    dx = np.minimum(dx, box - dx)
    T.check_le("%s: positions at step 1000 vs LIGGGHTS (max diff / d)" % name, np.max(dx) / d, 1e-6, fails)
    if tallies == "on":
        for c, what in (("f_eb[10]", "elastic"), ("f_eb[11]", "friction"), ("f_eb[12]", "normal damping"),
                        ("f_eb[13]", "tangential damping")):
            ref = ref_th[c][-1]
            T.check("%s: pair %s tally after 1000 steps vs LIGGGHTS" % (name, what), th[c][-1], ref, 1e-9, fails)
T.finish(fails)
