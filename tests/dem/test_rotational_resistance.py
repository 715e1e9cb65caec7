# SPDX-License-Identifier: GPL-2.0-or-later
"""fix rotational/resistance: a free spinning sphere has omega = FACTOR^n
omega0 after n steps, and the tally equals the rotational energy lost, both
to round-off."""
import numpy as np
import demtest as T

d, rho, f, n = 1e-3, 2650.0, 0.95, 200
w0 = np.array([10.0, -20.0, 30.0])
T.write_data("/tmp/demtest_rotres.data", (-0.01, 0.01, -0.01, 0.01, -0.01, 0.01),
             [(d, rho, 0.0, 0.0, 0.0)], [(0, 0, 0) + tuple(w0)])
script = T.HEADER.format(boundary="f f f") + f"""
read_data /tmp/demtest_rotres.data
neighbor 0.0002 bin
neigh_modify delay 0
pair_style gran model lsd kn 1000 kt 800 e 0.75 mu 0.5
pair_coeff * *
timestep 1e-6
fix integr all nve/sphere
fix rr all rotational/resistance {f}
variable wx equal omegax[1]
variable wy equal omegay[1]
variable wz equal omegaz[1]
compute erot all erotate/sphere
thermo_style custom step v_wx v_wy v_wz f_rr c_erot
thermo_modify format float %.17g
thermo {n}
run {n}
"""
_, th = T.run(script)
m = T.sphere_mass(d, rho)
I = 0.4 * m * (d / 2) ** 2
w = np.array([th["wx"][-1], th["wy"][-1], th["wz"][-1]])
fails = []
for k, name in enumerate("xyz"):
    T.check("omega_%s after %d steps = f^n omega0" % (name, n), w[k], f ** n * w0[k], 1e-12, fails)
lost = 0.5 * I * np.dot(w0, w0) * (1 - f ** (2 * n))
T.check("tally = rotational energy lost", th["rr"][-1], lost, 1e-12, fails)
T.check("tally = E_rot(0) - E_rot(n) (compute erotate/sphere)", th["rr"][-1],
        th["erot"][0] - th["erot"][-1], 1e-12, fails)
T.finish(fails)
