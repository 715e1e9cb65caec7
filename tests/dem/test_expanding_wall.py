# SPDX-License-Identifier: GPL-2.0-or-later
"""fix wall/expanding_cylinder:
 A. the radius is exactly r0 + u t (rate form and equal-style variable form);
    a sphere pushed outwards against the wall follows it (radial speed u,
    steady overlap F/kn) although the wall moves 1000 neighbour skins while
    the neighbour list is never rebuilt;
 B. a settling, then confined and released column of ~650 spheres: no sphere
    centre outside the wall at any output, wall overlap below 5% of d."""
import numpy as np
import demtest as T

d, rho, kn, kt, e, mu = 1e-3, 2650.0, 1000.0, 800.0, 0.75, 0.445
m = T.sphere_mass(d, rho)
tc = T.contact_time(m, kn, T.gamma_n(m, kn, e))
dt = tc / 50
R0, u, F = 3e-3, 0.05, 2e-3
fails = []
for form in ("rate", "variable"):
    radius = f"radius {R0} rate {u}" if form == "rate" else "radius v_R"
    nsteps = int(0.02 / dt)
    script = T.HEADER.format(boundary="f f f") + f"""
region box block -0.01 0.01 -0.01 0.01 -0.01 0.01
create_box 1 box
neighbor 1e-6 bin
neigh_modify delay 0 every 1000000 check no
pair_style gran model lsd kn {kn} kt {kt} e {e} mu {mu}
pair_coeff * *
timestep {dt!r}
create_atoms 1 single {R0 - d / 2 - 1e-6!r} 0 0
set atom 1 diameter {d} density {rho}
velocity all set {u} 0 0
variable R equal {R0}+{u}*step*dt
fix w all wall/expanding_cylinder {radius} center 0 0 kn {kn} kt {kt} e {e} mu {mu}
fix push all addforce {F} 0 0
fix integr all nve/sphere
variable x equal x[1]
variable vx equal vx[1]
thermo_style custom step v_x v_vx f_w[1] f_w[7] f_w[2]
thermo_modify format float %.17g
thermo 100
run {nsteps}
"""
    _, th = T.run(script)
    t = th["Step"] * dt
    rad_err = np.max(np.abs(th["w[1]"] - (R0 + u * t))) / R0
    T.check_le(f"[{form}] radius - (r0 + u t), max rel.", rad_err, 1e-12, fails)
    half = len(t) // 2
    T.check(f"[{form}] contacts kept (min over run)", float(np.min(th["w[7]"][1:])), 1.0, 0.0, fails)
    T.check(f"[{form}] particle radial speed = u", float(np.mean(th["vx"][half:])), u, 0.01, fails)
    overlap = th["x"][half:] + d / 2 - th["w[1]"][half:]
    T.check(f"[{form}] steady overlap = F/kn", float(np.mean(overlap)), F / kn, 0.01, fails)
    T.check(f"[{form}] wall radial force = F", float(np.mean(th["w[2]"][half:])), F, 0.01, fails)
    moved = th["w[1]"][-1] - R0
    T.check_le(f"[{form}] skin / wall displacement (no rebuild)", 1e-6 / moved, 1e-2, fails)

# B: a column
rng = np.random.default_rng(3)
atoms, vel = [], []
a = 1.02 * d
for k in range(19):
    for i in range(-4, 5):
        for j in range(-4, 5):
            p = np.array([i * a, j * a, (k + 0.6) * a])
            if np.hypot(p[0], p[1]) < 4e-3 - 0.6 * d:
                atoms.append((d, rho) + tuple(p))
                vel.append(tuple(rng.normal(0, 0.1, 3)) + (0, 0, 0))
T.write_data(f"{T.TMP}/demtest_column.data", (-0.02, 0.02, -0.02, 0.02, -0.001, 0.03), atoms, vel)
Rc = 4e-3
nsteps_settle, nsteps_expand = int(0.05 / dt), int(0.1 / dt)
script = T.HEADER.format(boundary="f f f") + f"""
read_data {T.TMP}/demtest_column.data
neighbor {0.1 * d} bin
neigh_modify delay 0
pair_style gran model lsd kn {kn} kt {kt} e {e} mu {mu}
pair_coeff * *
timestep {dt!r}
fix grav all gravity 9.81 vector 0 0 -1
fix w all wall/expanding_cylinder radius v_R center 0 0 base 0 kn {kn} kt {kt} e {e} mu {mu}
variable R equal {Rc}+{u}*(step>{nsteps_settle})*(step-{nsteps_settle})*dt
fix integr all nve/sphere
variable rp atom sqrt(x*x+y*y)
compute rmax all reduce max v_rp
thermo_style custom step atoms c_rmax f_w[1] f_w[7] f_w[8]
thermo_modify format float %.17g
thermo 200
run {nsteps_settle + nsteps_expand}
"""
_, th = T.run(script)
n = th["Atoms"][0]
print("spheres:", int(n))
T.check_le("atoms lost", th["Atoms"][0] - th["Atoms"][-1], 0, fails)
T.check_le("max (r_centre - R) over all outputs (must be < 0)", float(np.max(th["rmax"] - th["w[1]"])), -0.4 * d, fails)
T.check_le("max wall overlap / d", float(np.max(th["rmax"] + d / 2 - th["w[1]"])) / d, 0.05, fails)
T.check_le("-(cylinder contacts during settling)", -float(th["w[7]"][len(th["w[7]"]) // 4]), -1, fails)
T.finish(fails)
