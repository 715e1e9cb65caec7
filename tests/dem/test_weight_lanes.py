# SPDX-License-Identifier: GPL-2.0-or-later
"""fix weight/lanes is the engine's fix gravity (vector style) for spheres,
written to run in vector lanes: the same force on every grain, so the same
trajectory to the bit. 216 spheres of three sizes and two densities on a
loose lattice, given pseudo-random velocities, collide in a periodic box
(friction gives them spins); 20 of them are outside the group that feels
the weight. Two directions: straight down (0 0 -1, whose two zero
components weight/lanes leaves out) and a slanted one (0.3 -0.2 -1, all
three added). Both runs print, every 100 steps to 17 digits, the kinetic
and rotational energies, the centre of mass and its velocity, single
atoms' coordinates and velocity, and the fix's gravitational energy: every
value of every row must be equal, and the weight must have done something
(the centre of mass falls at a_z M_heavy / M_all, the weight being the
only external force). Engine-neutral (run on LAMMPS too, tests/lammps)."""
import numpy as np
import demtest as T


def run(style, direction):
    scene, dt = T.colliding_mixture()
    script = scene + f"""
fix grav rest {style} 9.81 vector {direction}
fix integr all nve/sphere
variable mh equal mass(rest)
variable ma equal mass(all)
thermo_style custom step {T.MIXTURE_THERMO} f_grav v_mh v_ma
thermo_modify format float %.17g
thermo 100
run 2000
"""
    return T.run(script)[1], dt


fails = []
cols = T.MIXTURE_COLUMNS + ["f_grav"]
for direction in ("0 0 -1", "0.3 -0.2 -1"):
    stock, dt = run("gravity", direction)
    lanes, _ = run("weight/lanes", direction)
    for c in cols:
        a, b = np.asarray(stock[c]), np.asarray(lanes[c])
        T.check(f"({direction}) rows of {c}", float(len(b)), float(len(a)), 0.0, fails)
        T.check_le(f"({direction}) max |weight/lanes - gravity| of {c}",
                   float(np.max(np.abs(a - b))) if len(a) == len(b) else 1.0, 0.0, fails)
    # the weight is the only external force: vcm_z(t) - vcm_z(0) = a_z t M_heavy / M_all
    g = [float(x) for x in direction.split()]
    a_z = 9.81 * g[2] / float(np.linalg.norm(g))
    t = (np.asarray(lanes["Step"], float) - lanes["Step"][0]) * dt
    expected = a_z * t[-1] * lanes["v_mh"][0] / lanes["v_ma"][0]
    T.check(f"({direction}) vcm_z(t) - vcm_z(0) = a_z t M_heavy / M_all", float(lanes["v_vc"][-1] - lanes["v_vc"][0]),
            float(expected), 1e-9, fails)
    T.check(f"({direction}) the spheres spin (friction)", float(lanes["c_erot"][-1] > 0), 1.0, 0.0, fails)
T.finish(fails)
