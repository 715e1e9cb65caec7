# SPDX-License-Identifier: GPL-2.0-or-later
"""fix nve/sphere/lanes is the engine's fix nve/sphere for 3-d spheres,
written to run in vector lanes: the same operations in the same order, so
the same trajectory to the bit. 216 spheres of three sizes and two densities on a loose lattice, given
pseudo-random velocities, collide under gravity (friction gives them spins) in a
periodic box; 20 of them are outside the integrated group and must not
move. (Three masses and radii: with one, a wrong rounding of dtf / m or
of the rotational factor could be right by chance for that one value.)
Both runs print, every 100 steps to 17 digits, the kinetic and
rotational energies, the centre of mass and its velocity, and single
atoms' coordinates: every value of every row must be equal, and the
integrated atoms must have moved. Engine-neutral (run on LAMMPS too,
tests/lammps)."""
import numpy as np
import demtest as T


def run(integrator):
    scene, _ = T.colliding_mixture()
    script = scene + f"""
fix grav all gravity 9.81 vector 0 0 -1
fix integr rest {integrator}
variable z3 equal z[3]
thermo_style custom step {T.MIXTURE_THERMO} v_z3
thermo_modify format float %.17g
thermo 100
run 2000
"""
    return T.run(script)[1]


stock = run("nve/sphere")
lanes = run("nve/sphere/lanes")
fails = []
cols = T.MIXTURE_COLUMNS + ["v_z3"]
for c in cols:
    a, b = np.asarray(stock[c]), np.asarray(lanes[c])
    T.check("rows of " + c, float(len(b)), float(len(a)), 0.0, fails)
    T.check_le("max |nve/sphere/lanes - nve/sphere| of " + c,
               float(np.max(np.abs(a - b))) if len(a) == len(b) else 1.0, 0.0, fails)
T.check_le("frozen atom 3 moved (x)", float(np.ptp(lanes["v_x3"])) + float(np.ptp(lanes["v_z3"])), 0.0, fails)
T.check("integrated atom 50 moved", float(np.ptp(lanes["v_x50"]) > 1e-5), 1.0, 0.0, fails)
T.check("the spheres spin (friction)", float(lanes["c_erot"][-1] > 0), 1.0, 0.0, fails)
T.finish(fails)
