# SPDX-License-Identifier: GPL-2.0-or-later
"""One sphere dropped on the base (fix wall/base_plane): rebound restitution
within 1% of e, contact duration within 2% of the damped oscillator's
(m_eff = m) whose restitution is e, integrated in demtest (not the
styles' closed form)."""
import math
import demtest as T

d, rho, kn, kt, e, mu = 1e-3, 2650.0, 1000.0, 800.0, 0.75, 0.445
m = T.sphere_mass(d, rho)
tc = T.impact_for_restitution(m, kn, e)
dt = tc / 1000.0
v0 = 0.5
script = T.impact_box(-0.001, kn, kt, e, mu, dt) + f"""fix grav all gravity 9.81 vector 0 0 -1
create_atoms 1 single 0 0 {d / 2 + 1e-5!r}
set atom 1 diameter {d} density {rho}
velocity all set 0 0 {-v0}
fix base all wall/base_plane z 0 kn {kn} kt {kt} e {e} mu {mu}
fix integr all nve/sphere
variable vz equal vz[1]
thermo_style custom step v_vz f_base[8]
thermo_modify format float %.16g
thermo 1
run {int((2e-5 / v0 * 1e3 + 1.6 * tc) / dt) + 50}
"""
_, th = T.run(script)
c = th["f_base[8]"]
idx = [i for i in range(len(c)) if c[i] > 0.5]
first, last = idx[0], idx[-1]
assert last < len(c) - 1, "sphere still in contact at the end"
t_contact = (last - first + 1) * dt
v_in, v_out = th["v_vz"][first - 1], th["v_vz"][last + 1]
fails = []
T.check("restitution (sphere-base)", -v_out / v_in, e, 0.01, fails)
T.check("contact duration (sphere-base)", t_contact, tc, 0.02, fails)
T.finish(fails)
