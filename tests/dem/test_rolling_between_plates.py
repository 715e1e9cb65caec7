# SPDX-License-Identifier: GPL-2.0-or-later
"""The rotational resistance's tally is the viscous torque's dissipation,
in the engine (LIGGGHTS here; tests/lammps runs it again on LAMMPS).

One sphere held between two 'plates' (two spheres of its size, not
integrated, their velocities fixed at +v and -v along x, overlapping it by
delta, no gravity) rolls without slip: in the steady state it turns at
omega = v / R_c (R_c = R - delta/2, the lever arm of the contact point),
its centre at rest, the tangential springs at a constant stretch. The
rotational resistance, a viscous torque of rate lambda (FACTOR per
reference step dt_ref), then dissipates lambda I omega^2 per second, and
the plates deliver the same power. At lambda dt = 0.03, 0.5 and 2 (the
paper cases run at about 2):

- over the steady part of the run, the tally's increase equals
  lambda I omega^2 t and the plates' work, within 1e-3;
- over the whole run, the plates' work (sum of F . v dt of every step)
  equals the tallies (rotational resistance, dashpots) plus the change of
  the stored energies (kinetic, rotational, elastic), within 1e-3.

Tallying the rotational kinetic energy the pass removes from the kicked
spin, as the project did before, overstates the dissipation by lambda
dt / 4 of it (+50 % at lambda dt = 2): both checks failed.

The same rolling with the EPSD rolling resistance instead (pair
rolling_friction MU_R, no fix): each contact rolls plastically at the
full-mobilisation torque M_m = mu_r R* F_n (R* = R/2, F_n = kn delta), so the
rolling plastic work is 2 M_m omega t (M_m times the plastic rotation), the
plates' power is the same, the steady spin is still v / R_c, and the
budget closes as above, at two wall speeds (the torque does not depend on
the speed)."""
import math

import numpy as np
import demtest as T

d, rho, kn, kt, mu, e = 1e-3, 2650.0, 1000.0, 800.0, 0.5, 0.7
R, delta, v = 0.5 * d, 1e-5, 1e-3
m = T.sphere_mass(d, rho)
I = 0.4 * m * R * R
Rc = R - 0.5 * delta
factor = 0.95
meff = 0.5 * m
dt = T.contact_time(meff, kn, 0.0) / 50
N, every = 6000, 50  # steps; sampling interval of the plates' power
T.write_data(f"{T.TMP}/demtest_plates.data", (-0.01, 0.01, -0.01, 0.01, -0.01, 0.01),
             [(d, rho, 0.0, 0.0, 0.0), (d, rho, 0.0, 0.0, d - delta), (d, rho, 0.0, 0.0, -(d - delta))],
             [(0, 0, 0, 0, 0, 0), (v, 0, 0, 0, 0, 0), (-v, 0, 0, 0, 0, 0)])
pair = (f"pair_style gran/lsd kn {kn!r} kt {kt!r} e {e!r} mu {mu!r} tdamp 1.0 lever_arm contact\n" if T.LAMMPS
        else f"pair_style gran model lsd kn {kn!r} kt {kt!r} e {e!r} mu {mu!r} tdamp 1.0\n")


def roll(lambda_dt, rolling=None):
    dt_ref = -math.log(factor) * dt / lambda_dt if lambda_dt else 0
    resistance = (f"fix rr grain rotational/resistance {factor!r} dt_ref {dt_ref!r}\n" if not rolling
                  else "variable rr equal f_eb[7]\n")
    law = pair.replace(" tdamp 1.0", f" tdamp 1.0 rolling_friction {rolling!r}") if rolling else pair
    script = T.HEADER.format(boundary="f f f") + f"""read_data {T.TMP}/demtest_plates.data
group grain id 1
group plates id 2 3
neighbor 0.0002 bin
neigh_modify delay 0
{law}pair_coeff * *
timestep {dt!r}
fix integr grain nve/sphere
fix eb all energy/budget
{resistance}compute om all property/atom omegay
variable wy equal c_om[1]
variable x1 equal x[1]
variable power equal -(fx[2]*vx[2]+fx[3]*vx[3])
fix pw all ave/time 1 {every} {every} v_power
thermo_style custom step v_wy v_x1 {"v_rr" if rolling else "f_rr"} f_pw f_eb[2] f_eb[3] f_eb[4] f_eb[5] f_eb[6] f_eb[14]
thermo_modify format float %.17g
thermo {every}
run {N}
"""
    th = T.run(script)[1]
    if rolling:
        th["f_rr"] = th["v_rr"]
    return th


fails = []
for lambda_dt in (0.03, 0.5, 2.0):
    lam = lambda_dt / dt
    th = roll(lambda_dt)
    omega = th["v_wy"]
    steps = th["Step"]
    label = f"lambda dt = {lambda_dt}"
    # the plates' power averaged over each interval of `every` steps,
    # reported at its end (the first row, step 0, is before any interval)
    work = np.concatenate(([0.0], np.cumsum(th["f_pw"][1:] * every * dt)))
    T.check(f"{label}: steady spin = v / R_c", omega[-1], v / Rc, 1e-6, fails)
    T.check_le(f"{label}: centre at rest (|x| / delta)", abs(th["v_x1"][-1]) / delta, 1e-6, fails)
    half = len(steps) // 2
    t_window = (steps[-1] - steps[half]) * dt
    tally = th["f_rr"][-1] - th["f_rr"][half]
    T.check(f"{label}: tally over the steady half = lambda I omega^2 t", tally, lam * I * omega[-1] ** 2 * t_window,
            1e-3, fails)
    T.check(f"{label}: tally over the steady half = plates' work", tally, work[-1] - work[half], 1e-3, fails)
    stored = th["f_eb[2]"] + th["f_eb[3]"] + th["f_eb[4]"]  # kinetic, rotational, elastic
    dissipated = th["f_eb[5]"] + th["f_eb[6]"] + th["f_rr"]  # friction, damping, rotational resistance
    T.check(f"{label}: plates' work = tallies + change of stored energy", work[-1],
            dissipated[-1] - dissipated[0] + stored[-1] - stored[0], 1e-3, fails)

mu_r = 0.1
M_m = mu_r * 0.5 * R * kn * delta
for speed in (50.0, 100.0):  # the rolling spring reaches its cap after 0.18 rad: 1800 steps at 50 v
    label = f"EPSD, plates at {speed:g} v"
    T.write_data(f"{T.TMP}/demtest_plates.data", (-0.01, 0.01, -0.01, 0.01, -0.01, 0.01),
                     [(d, rho, 0.0, 0.0, 0.0), (d, rho, 0.0, 0.0, d - delta), (d, rho, 0.0, 0.0, -(d - delta))],
                     [(0, 0, 0, 0, 0, 0), (speed * v, 0, 0, 0, 0, 0), (-speed * v, 0, 0, 0, 0, 0)])
    th = roll(0, rolling=mu_r)
    omega = th["v_wy"]
    steps = th["Step"]
    work = np.concatenate(([0.0], np.cumsum(th["f_pw"][1:] * every * dt)))
    T.check(f"{label}: steady spin = v / R_c", omega[-1], speed * v / Rc, 1e-6, fails)
    half = len(steps) // 2
    t_window = (steps[-1] - steps[half]) * dt
    tally = th["f_eb[14]"][-1] - th["f_eb[14]"][half]
    T.check(f"{label}: rolling plastic work = 2 M_m omega t", tally, 2 * M_m * omega[-1] * t_window, 1e-6, fails)
    T.check(f"{label}: rolling plastic work = plates' work", tally, work[-1] - work[half], 1e-3, fails)
    T.check(f"{label}: budget term 7 = the rolling plastic work", th["f_rr"][-1], th["f_eb[14]"][-1], 1e-12, fails)
    stored = th["f_eb[2]"] + th["f_eb[3]"] + th["f_eb[4]"]
    dissipated = th["f_eb[5]"] + th["f_eb[6]"] + th["f_rr"]
    T.check(f"{label}: plates' work = tallies + change of stored energy", work[-1],
            dissipated[-1] - dissipated[0] + stored[-1] - stored[0], 1e-3, fails)
T.finish(fails)
