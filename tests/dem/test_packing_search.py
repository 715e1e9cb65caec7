# SPDX-License-Identifier: GPL-2.0-or-later
"""The porosity search from a first guess (dem.packing_friction_guess).

The demo a = 1.0 column packs at porosity 0.42 near mu_pack = 0.05 (its
search from 0 ends there). Started far on the loose side, at mu_pack = 0.3,
the first pouring must be looser than the target, and the search must come
down in friction and end within the tolerance (0.005) of the target: the
branch that the default start (0, the densest pouring) never takes."""
import json
import os
import subprocess
import tempfile

import demtest as T

here = os.path.dirname(os.path.abspath(__file__))
base = tempfile.mkdtemp(prefix="demtest_packing_search_")
case = os.path.join(base, "case.toml")
with open(case, "w") as f:
    f.write('include = "%s"\nname = "test_packing_search"\n[dem]\npacking_friction_guess = 0.3\n'
            % os.path.join(here, "cases", "packing_demo_a1.0.toml"))
out = os.path.join(base, "out")
p = subprocess.run([T.DRIVER, "-case", case, "-out", out, "-echo", "none", "-screen", "none"],
                   capture_output=True, text=True)
assert p.returncode == 0, p.stderr[-3000:]
with open(os.path.join(out, "packing.json")) as f:
    js = json.load(f)
tries = js["tries"]
print("tries:", ", ".join("mu %.4f -> %.4f" % (t["mu_pack"], t["porosity"]) for t in tries))
fails = []
T.check("first try at the guess", tries[0]["mu_pack"], 0.3, 1e-12, fails)
T.check_le("the guess is on the loose side: target - porosity", js["target_porosity"] - tries[0]["porosity"],
           0.0, fails)
T.check_le("the search went down in friction: mu of the result - 0.3", js["mu_pack"] - 0.3, -0.05, fails)
T.check_le("|porosity - target|", abs(js["porosity"] - js["target_porosity"]), 0.005, fails)
T.check_le("tries", len(tries), 6, fails)
T.finish(fails)
