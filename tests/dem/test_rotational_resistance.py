# SPDX-License-Identifier: GPL-2.0-or-later
"""fix rotational/resistance on a free spinning sphere, to round-off:

- per step (no dt_ref, today's rule): omega = FACTOR^n omega0 after n steps;
- as a rate (dt_ref DT): omega(t) = FACTOR^(t/DT) omega0 at two different
  steps dt (and across a change of step within one run), so the decay no
  longer depends on the step;
- the tally equals the rotational energy lost in every case."""
import numpy as np
import demtest as T

d, rho, f = 1e-3, 2650.0, 0.95
w0 = np.array([10.0, -20.0, 30.0])
m = T.sphere_mass(d, rho)
I = 0.4 * m * (d / 2) ** 2
T.write_data(f"{T.TMP}/demtest_rotres.data", (-0.01, 0.01, -0.01, 0.01, -0.01, 0.01),
             [(d, rho, 0.0, 0.0, 0.0)], [(0, 0, 0) + tuple(w0)])


def spin(runs, option=""):
    """runs: [(dt, steps), ...] in sequence. Returns the thermo dict."""
    body = ""
    for dt, n in runs:
        body += f"timestep {dt!r}\nthermo {n}\nrun {n}\n"
    script = T.HEADER.format(boundary="f f f") + f"""
read_data {T.TMP}/demtest_rotres.data
neighbor 0.0002 bin
neigh_modify delay 0
pair_style gran model lsd kn 1000 kt 800 e 0.75 mu 0.5
pair_coeff * *
fix integr all nve/sphere
fix rr all rotational/resistance {f} {option}
variable wx equal omegax[1]
variable wy equal omegay[1]
variable wz equal omegaz[1]
compute erot all erotate/sphere
thermo_style custom step v_wx v_wy v_wz f_rr c_erot
thermo_modify format float %.17g
""" + body
    return T.run(script)[1]


def check_decay(label, th, decay, fails):
    """decay: the expected omega(end)/omega0."""
    w = np.array([th["wx"][-1], th["wy"][-1], th["wz"][-1]])
    for k, name in enumerate("xyz"):
        T.check(f"{label}: omega_{name} = decay omega0", w[k], decay * w0[k], 1e-12, fails)
    lost = 0.5 * I * np.dot(w0, w0) * (1 - decay ** 2)
    T.check(f"{label}: tally = rotational energy lost", th["rr"][-1], lost, 1e-12, fails)
    T.check(f"{label}: tally = E_rot(0) - E_rot(end)", th["rr"][-1], th["erot"][0] - th["erot"][-1], 1e-12, fails)
    return w


fails = []
# the seed's rule: FACTOR every step, whatever the step (also "dt_ref step")
n = 200
check_decay("per step", spin([(1e-6, n)]), f ** n, fails)
check_decay("dt_ref step", spin([(1e-6, n)], "dt_ref step"), f ** n, fails)

# the rate: FACTOR per reference step DT, the same decay in time at any dt
DT = 1e-6
t_end = 2e-4  # 200 reference steps
runs = {"dt = DT/4": [(DT / 4, 800)], "dt = 2 DT/5": [(0.4 * DT, 500)],
        "dt = DT/4 then 2 DT/5": [(DT / 4, 400), (0.4 * DT, 250)]}
finals = []
for label, r in runs.items():
    t = sum(dt * k for dt, k in r)
    assert abs(t - t_end) < 1e-12 * t_end
    finals.append(check_decay(label, spin(r, f"dt_ref {DT!r}"), f ** (t / DT), fails))
for k, name in enumerate("xyz"):
    T.check(f"omega_{name}(t) the same at dt = DT/4 and 2 DT/5", finals[1][k], finals[0][k], 1e-12, fails)
T.finish(fails)
