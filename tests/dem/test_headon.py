# SPDX-License-Identifier: GPL-2.0-or-later
"""Head-on impact of two equal spheres (pair gran model lsd): restitution
within 1% of e, contact duration within 2% of the damped oscillator's
(m_eff = m/2) whose restitution is e, integrated in demtest (not the
styles' closed form)."""
import demtest as T

d, rho, kn, kt, e, mu = 1e-3, 2650.0, 1000.0, 800.0, 0.6, 0.445
m = T.sphere_mass(d, rho)
meff = m / 2
tc = T.impact_for_restitution(meff, kn, e)
dt = tc / 1000.0
v0 = 0.25
script = T.impact_box(-0.01, kn, kt, e, mu, dt) + f"""create_atoms 1 single {-d / 2 - 1e-5!r} 0 0
create_atoms 1 single {d / 2 + 1e-5!r} 0 0
set group all diameter {d} density {rho}
velocity all set {v0} 0 0
group two id 2
velocity two set {-v0} 0 0
fix integr all nve/sphere
variable vrel equal vx[2]-vx[1]
variable gap equal x[2]-x[1]-{d}
thermo_style custom step v_vrel v_gap
thermo_modify format float %.16g
thermo 1
run {int((2e-5 / (2 * v0) + 1.6 * tc) / dt) + 50}
"""
_, th = T.run(script)
gap = th["v_gap"]
idx = [i for i in range(len(gap)) if gap[i] < 0]
first, last = idx[0], idx[-1]
assert last < len(gap) - 1
fails = []
T.check("restitution (sphere-sphere head-on)", -th["v_vrel"][last + 1] / th["v_vrel"][first - 1], e, 0.01, fails)
T.check("contact duration (sphere-sphere)", (last - first + 1) * dt, tc, 0.02, fails)
T.finish(fails)
