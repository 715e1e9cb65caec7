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

Asserted: every thermo line (the budget's and the wall's columns at every
output) identical in the three, at least MIN_THERMO lines; the final
write_data identical in its Atoms and Velocities sections (every position,
velocity and angular velocity to the last digit); and those final positions
equal, as doubles, to the last frame of the driver's own dem.h5. Skipped
(status 77) only when the LAMMPS with PLUGIN is absent."""
import os
import re
import shutil
import subprocess
import sys
import tempfile

import h5py
import numpy as np

SRC = os.path.abspath(os.environ.get("COLLAPSE_SOURCE_DIR",
                                     os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..")))
BUILD = os.path.abspath(os.environ.get("COLLAPSE_BUILD_DIR", os.path.join(SRC, "build")))
LAMMPS = os.environ.get("LAMMPS_COLLAPSE") or os.path.join(BUILD, "bin", "lammps-collapse")
PLUGIN = os.environ.get("COLLAPSE_LAMMPS_PLUGIN") or os.path.join(BUILD, "lib", "libcollapse_lammps_plugin.so")
PLUGIN_LMP = os.environ.get("COLLAPSE_PLUGIN_LMP") or os.path.join(SRC, "third_party", "lammps-plugin-build",
                                                                    "lmp")
LAMMPS_TREE = os.environ.get("COLLAPSE_LAMMPS_SOURCE") or os.path.join(SRC, "third_party", "lammps-src")
MIN_THERMO = 20
STYLES = {"gran/lsd", "rotational/resistance", "wall/expanding_cylinder", "wall/base_plane", "energy/budget"}


def run(cmd, cwd):
    p = subprocess.run(cmd, capture_output=True, text=True, cwd=cwd)
    assert p.returncode == 0, " ".join(cmd) + "\n" + p.stdout[-3000:] + p.stderr[-3000:]
    return p


def driver_script(log):
    """The driver's collapse as an input script: its `variable NAME string
    VALUE` commands before the collapse script's first command, then that
    script, then its `run` commands in order."""
    lines, runs, in_script = [], [], False
    with open(log) as f:
        for line in f:
            s = line.strip()
            if s.startswith("atom_style"):
                in_script = True
            if not in_script and re.match(r"variable \S+ string \S+$", s):
                lines.append(s)
            elif in_script and re.match(r"run \d+( pre no post no)?$", s):
                runs.append(s)
    assert lines and runs, f"{log}: no variables or no run commands (was the driver run with -echo log?)"
    return "\n".join(lines + ["include ${scripts}/collapse.in"] + runs) + "\n"


def thermo_lines(log):
    """The rows of numbers under each thermo header."""
    rows = []
    with open(log) as f:
        for line in f:
            if re.match(r"^\s*\d+(\s+[-+0-9.eE]+)+\s*$", line):
                rows.append(line.rstrip())
    return rows


def sections(data, names=("Atoms", "Velocities")):
    out, cur = {}, None
    with open(data) as f:
        for line in f:
            s = line.strip()
            head = s.split("#")[0].strip()
            if head in names:
                cur = head
                out[cur] = []
            elif cur and s and re.match(r"^[A-Z][a-z]", s):
                cur = None
            elif cur and s:
                out[cur].append(s)
    return out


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
        thermo[k] = thermo_lines(os.path.join(d, "log.lammps"))
        data[k] = sections(os.path.join(d, "final.data"))
    ref = thermo["lammps-collapse"]
    fails = []
    print(f"{len(script.splitlines())} commands, {len(ref)} thermo lines, "
          f"{len(data['lammps-collapse'].get('Atoms', []))} atoms")
    if len(ref) < MIN_THERMO:
        fails.append(f"only {len(ref)} thermo lines (< {MIN_THERMO})")
    for k in variants:
        if thermo[k] != ref:
            bad = next(i for i, (a, b) in enumerate(zip(thermo[k] + [""], ref + [""])) if a != b)
            fails.append(f"{k}: thermo line {bad} differs: {thermo[k][bad:bad + 1]} vs {ref[bad:bad + 1]}")
        for sec in ("Atoms", "Velocities"):
            if data[k].get(sec) != data["lammps-collapse"].get(sec) or not data[k].get(sec):
                fails.append(f"{k}: final {sec} differ from lammps-collapse's")
    # the same state as the driver's own last frame
    atoms = sorted((int(s.split()[0]), [float(v) for v in s.split()[4:7]]) for s in data["lammps-collapse"]["Atoms"])
    x = np.array([a[1] for a in atoms])
    with h5py.File(os.path.join(drv, "dem.h5"), "r") as f:
        last = sorted(f["frames"].keys())[-1]
        xh = f["frames"][last]["position"][...]
    if x.shape != xh.shape or not np.array_equal(x, xh):
        d = np.max(np.abs(x - xh)) if x.shape == xh.shape else float("nan")
        fails.append(f"final positions differ from the driver's dem.h5 frame {last} (max |dx| = {d:.3g} m)")
    else:
        print(f"final positions equal to the driver's dem.h5 frame {last} ({x.shape[0]} grains)")
    for k in variants:
        print(f"{k:28s} {len(thermo[k])} thermo lines, last: {thermo[k][-1].split()}")
    if fails:
        print("FAIL:\n  " + "\n  ".join(fails))
        sys.exit(1)
    shutil.rmtree(work, ignore_errors=True)
    print("PASS")


if __name__ == "__main__":
    main()
