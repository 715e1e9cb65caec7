# SPDX-License-Identifier: GPL-2.0-or-later
"""A sphere launched without spin along the base slides until it rolls.
Friction dissipated at the base (wall tally) = mu Fn x slip distance, with
the slip distance integrated from the trajectory (|v_x - r_c w_y| dt), and
equals the analytic m v0^2 / 7, each within 1%."""
import numpy as np
import demtest as T

d, rho, kn, kt, e, mu, g = 1e-3, 2650.0, 1000.0, 800.0, 0.75, 0.445, 9.81
m = T.sphere_mass(d, rho)
tc = T.contact_time(m, kn, T.gamma_n(m, kn, e))
dt = tc / 50.0
v0 = 0.1
t_slip = v0 / (3.5 * mu * g)
nsteps = int(1.5 * t_slip / dt)
z0 = d / 2 - m * g / kn
T.write_data(f"{T.TMP}/demtest_sliding.data", (-0.05, 0.05, -0.01, 0.01, -0.001, 0.01),
             [(d, rho, -0.02, 0.0, z0)], [(v0, 0, 0, 0, 0, 0)])
script = T.HEADER.format(boundary="f f f") + f"""
read_data {T.TMP}/demtest_sliding.data
neighbor 0.0002 bin
neigh_modify delay 0
pair_style gran model lsd kn {kn} kt {kt} e {e} mu {mu}
pair_coeff * *
timestep {dt!r}
fix grav all gravity {g} vector 0 0 -1
fix base all wall/base_plane z 0 kn {kn} kt {kt} e {e} mu {mu}
fix integr all nve/sphere
variable slip equal vx[1]-({d / 2}-({d / 2}-z[1]))*omegay[1]
variable fn equal f_base[9]
thermo_style custom step v_slip v_fn f_base[4] f_base[8]
thermo_modify format float %.16g
thermo 1
run {nsteps}
"""
_, th = T.run(script)
slip_dist = np.sum(np.abs(th["v_slip"][1:])) * dt
fn = np.mean(th["v_fn"][1:])
diss = th["f_base[4]"][-1]
fails = []
T.check("base contact kept", float(np.min(th["f_base[8]"])), 1.0, 0.0, fails)
T.check("rolling reached (1 + final slip speed / v0)", abs(th["v_slip"][-1]) / v0 + 1.0, 1.0, 1e-2, fails)
T.check("friction dissipated = mu Fn slip distance", diss, mu * fn * slip_dist, 0.01, fails)
T.check("friction dissipated = m v0^2 / 7", diss, m * v0 ** 2 / 7, 0.01, fails)
T.finish(fails)
