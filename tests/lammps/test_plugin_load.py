# SPDX-License-Identifier: GPL-2.0-or-later
"""`plugin load` in a real LAMMPS: a LAMMPS 29 Sep 2021 built with the
PLUGIN package from Debian's source package (`scripts/setup.sh
--plugin-lammps`, which ./test.sh runs: third_party/lammps-plugin-build/lmp)
loads the project's styles and runs the demo a = 1.0 collapse to the same
result, to the bit, as lammps-collapse.

The collapse is the one the driver runs on the demo a = 1.0 column as it
was until 2026-12-21 (tests/data/demo_fast/a1.0.toml: 744 grains, qs =
5e-3, a 10 s run; the quasi-static demo's takes 3 times longer):
`lammps-collapse -case tests/data/demo_fast/a1.0.toml -echo log` records
its variables and its sequence of `run` commands in log.collapse.lammps; the test writes them as an ordinary
input script (the variables, `include ${scripts}/collapse.in`, the runs, a
`write_data`) and runs it

  1. in that lmp after `plugin load` of the project's plugin
     (build/lib/libcollapse_lammps_plugin.so),
  2. in that lmp after `plugin load` of the plugin built by the stand-alone
     CMake project for any LAMMPS tree (liggghts_plugin/lammps/plugin/,
     LAMMPS_SOURCE_DIR = that tree's src/), configured and built here,
  3. through lammps-collapse (Debian's LAMMPS, the styles registered by the
     driver).

Asserted, by the stock examples' comparison (tests/dem/stock_examples.py):
every thermo line (the budget's and the wall's columns at every output)
identical in the three, at least MIN_THERMO lines, and the final write_data
identical after its banner line (every position, velocity and angular
velocity to the last digit); and those final positions equal, as doubles,
to the last frame of the driver's own dem.h5. Skipped
(status 77) only when the LAMMPS with PLUGIN is absent."""
import os
import re
import shutil
import subprocess
import sys
import tempfile

import h5py
import numpy as np

import stock_examples as S  # thermo_lines, compare: as the stock examples' tests compare runs

SRC = os.path.abspath(os.environ.get("COLLAPSE_SOURCE_DIR",
                                     os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..")))
BUILD = os.path.abspath(os.environ.get("COLLAPSE_BUILD_DIR", os.path.join(SRC, "build")))
LAMMPS = os.environ.get("LAMMPS_COLLAPSE") or os.path.join(BUILD, "bin", "lammps-collapse")
PLUGIN = os.environ.get("COLLAPSE_LAMMPS_PLUGIN") or os.path.join(BUILD, "lib", "libcollapse_lammps_plugin.so")
PLUGIN_LMP = os.environ.get("COLLAPSE_PLUGIN_LMP") or os.path.join(SRC, "third_party", "lammps-plugin-build",
                                                                    "lmp")
LAMMPS_TREE = os.environ.get("COLLAPSE_LAMMPS_SOURCE") or os.path.join(SRC, "third_party", "lammps-src")
MIN_THERMO = 20
sys.path.insert(0, os.path.join(SRC, "scripts"))
from collapse.driver_log import driver_runs, driver_variables  # noqa: E402
STYLES = {"gran/lsd", "rotational/resistance", "wall/expanding_cylinder", "wall/base_plane", "energy/budget",
          "nve/sphere/lanes", "weight/lanes"}


def run(cmd, cwd):
    p = subprocess.run(cmd, capture_output=True, text=True, cwd=cwd)
    assert p.returncode == 0, " ".join(cmd) + "\n" + p.stdout[-3000:] + p.stderr[-3000:]
    return p


def driver_script(log):
    """The driver's collapse as an input script: its variables, the collapse
    script, its `run` commands in order (collapse.driver_log)."""
    v, runs = driver_variables(log), driver_runs(log)
    assert v and runs, f"{log}: no variables or no run commands (was the driver run with -echo log?)"
    return "\n".join([f"variable {k} string {x}" for k, x in v.items()] + ["include ${scripts}/collapse.in"]
                     + runs) + "\n"


def atoms_positions(data):
    """Every atom's position from a write_data file of atom style sphere, by atom id."""
    rows, inside = [], False
    with open(data) as f:
        for line in f:
            s = line.split("#")[0].strip()
            if s == "Atoms":
                inside = True
            elif inside and s and s[0].isalpha():
                break
            elif inside and s:
                w = s.split()
                rows.append((int(w[0]), [float(x) for x in w[4:7]]))
    return np.array([x for _i, x in sorted(rows)])


def standalone_plugin(work):
    """The plugin built by liggghts_plugin/lammps/plugin/ against the tree's src/."""
    b = os.path.join(work, "standalone")
    run(["cmake", "-S", os.path.join(SRC, "liggghts_plugin", "lammps", "plugin"), "-B", b,
         "-DLAMMPS_SOURCE_DIR=" + os.path.join(LAMMPS_TREE, "src")], work)
    run(["cmake", "--build", b, "-j", str(os.cpu_count() or 1)], work)
    return os.path.join(b, "libcollapse_lammps_plugin.so")


def main():
    if not os.access(PLUGIN_LMP, os.X_OK):
        print(f"skipped: no LAMMPS with PLUGIN at {PLUGIN_LMP} (scripts/setup.sh --plugin-lammps builds it)")
        sys.exit(77)
    work = tempfile.mkdtemp(prefix="lammps_plugin_load_")
    drv = os.path.join(work, "driver")
    run([LAMMPS, "-case", os.path.join(SRC, "tests", "data", "demo_fast", "a1.0.toml"), "-out", drv, "-echo", "log"], work)
    script = driver_script(os.path.join(drv, "log.collapse.lammps"))
    variants = {"plugin (project build)": ("plugin load " + PLUGIN + "\nplugin list\n", [PLUGIN_LMP]),
                "plugin (stand-alone build)": ("plugin load " + standalone_plugin(work) + "\nplugin list\n",
                                               [PLUGIN_LMP]),
                "lammps-collapse": ("", [LAMMPS])}
    thermo, data = {}, {}
    for k, (head, exe) in variants.items():
        d = os.path.join(work, re.sub(r"\W+", "_", k))
        os.makedirs(d)
        with open(os.path.join(d, "in.collapse"), "w") as f:
            f.write(head + script + "write_data final.data\n")
        p = run(exe + ["-in", "in.collapse", "-echo", "none", "-log", "log.lammps"], d)
        if head:  # `plugin list`: the five styles, each by its name
            listed = set(re.findall(r"^\s*\d+: (?:pair|fix) style plugin (\S+)", p.stdout, re.M))
            assert listed == STYLES, f"{k}: the plugin registered {sorted(listed)}, not {sorted(STYLES)}:\n" + p.stdout[:2000]
        with open(os.path.join(d, "log.lammps")) as f:
            thermo[k] = S.thermo_lines(f.read())
        with open(os.path.join(d, "final.data")) as f:
            data[k] = f.read()
    print(f"{len(script.splitlines())} commands, {len(thermo['lammps-collapse'])} thermo lines")
    for k in variants:  # every thermo line and the final data file (after its banner) the same
        S.compare(k, thermo["lammps-collapse"], thermo[k], MIN_THERMO, data["lammps-collapse"], data[k])
        print(f"{k:28s} {len(thermo[k])} thermo lines, last: {thermo[k][-1].split()}")
    # the same state as the driver's own last frame
    x = atoms_positions(os.path.join(work, "lammps_collapse", "final.data"))
    with h5py.File(os.path.join(drv, "dem.h5"), "r") as f:
        last = sorted(f["frames"].keys())[-1]
        xh = f["frames"][last]["position"][...]
    same = x.shape == xh.shape and np.array_equal(x, xh)
    assert same, (f"final positions differ from the driver's dem.h5 frame {last} (max |dx| = "
                  f"{np.max(np.abs(x - xh)) if x.shape == xh.shape else float('nan'):.3g} m)")
    print(f"final positions equal to the driver's dem.h5 frame {last} ({x.shape[0]} grains)")
    shutil.rmtree(work, ignore_errors=True)
    print("PASS")


if __name__ == "__main__":
    main()
