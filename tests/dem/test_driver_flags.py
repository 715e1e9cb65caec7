# SPDX-License-Identifier: GPL-2.0-or-later
"""liggghts-collapse behaves like the stock liggghts executable: -in, -var,
-echo, -log, -screen work, stock granular styles (pair gran model hooke with
tangential history, fix wall/gran primitive) still run next to the
project's styles; --check prints the resolved case JSON."""
import json
import os
import subprocess
import tempfile

import demtest as T

wd = tempfile.mkdtemp(prefix="demtest_flags_")
script = T.HEADER.format(boundary="f f f") + """
region box block -0.01 0.01 -0.01 0.01 0 0.02
create_box 1 box
neighbor 0.0002 bin
neigh_modify delay 0
fix m1 all property/global youngsModulus peratomtype 5e6
fix m2 all property/global poissonsRatio peratomtype 0.3
fix m3 all property/global coefficientRestitution peratomtypepair 1 0.5
fix m4 all property/global coefficientFriction peratomtypepair 1 0.5
fix m5 all property/global characteristicVelocity scalar 1.0
pair_style gran model hooke tangential history
pair_coeff * *
timestep 1e-6
fix grav all gravity 9.81 vector 0 0 -1
create_atoms 1 single 0 0 ${z0}
set atom 1 diameter 0.001 density 2650
fix base all wall/gran model hooke tangential history primitive type 1 zplane 0.0
fix rr all rotational/resistance 0.9
fix integr all nve/sphere
variable z equal z[1]
thermo_style custom step v_z f_rr
thermo 1000
run 50000
print "FINAL_Z ${z}"
"""
open(os.path.join(wd, "in.flags"), "w").write(script)
p = subprocess.run([T.DRIVER, "-in", "in.flags", "-var", "z0", "0.0006", "-echo", "screen",
                    "-log", "mylog", "-screen", "myscreen"], cwd=wd, capture_output=True, text=True)
fails = []
T.check("exit code", p.returncode, 0, 0.0, fails)
screen = open(os.path.join(wd, "myscreen")).read()
log = open(os.path.join(wd, "mylog")).read()
T.check("-echo screen echoes commands to the -screen file", 1.0 if "pair_style gran model hooke" in screen else 0.0, 1.0, 0.0, fails)
T.check("-log file written", 1.0 if "FINAL_Z" in log else 0.0, 1.0, 0.0, fails)
z = float(log.split("FINAL_Z")[-1].split()[0])
# -var z0 took effect and the stock wall stopped the sphere: it rests on the plane (z ~ r)
T.check("sphere rests on the stock wall/gran plane (z = r)", z, 5e-4, 0.01, fails)
th = T.parse_thermo(log)
T.check("thermo read", len(th.get("Step", [])), 51, 0.0, fails)
case = os.path.join(os.environ.get("COLLAPSE_SOURCE_DIR", "."), "cases", "demo", "a0.55.toml")
c = subprocess.run([T.DRIVER, "--check", case], capture_output=True, text=True)
js = json.loads(c.stdout)
T.check("--check: derived n_particles", js["derived"]["dem"]["n_particles"], 409, 0.0, fails)
T.finish(fails)
