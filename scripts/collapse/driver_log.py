# SPDX-License-Identifier: GPL-2.0-or-later
"""What a driver's engine log says of the collapse it ran (liggghts-collapse
or lammps-collapse with `-echo log`, log.collapse.<engine>): the variables
the driver derived from the case and the `run` commands it issued, so that
the same collapse can be run as an ordinary input script (the benchmark on
the collapse's state, scripts/bench_dem_column; the `plugin load` test)."""
import re


def driver_variables(log):
    """The driver's `variable NAME string VALUE` commands before the collapse
    script's first command (`atom_style`), in order: {NAME: VALUE}."""
    v = {}
    with open(log) as f:
        for line in f:
            if line.startswith("atom_style"):
                break
            m = re.match(r"variable (\S+) string (\S+)$", line.strip())
            if m and m.group(1) not in v:
                v[m.group(1)] = m.group(2)
    return v


def driver_runs(log):
    """The `run N [pre no post no]` commands after the collapse script's start, in order."""
    runs, inside = [], False
    with open(log) as f:
        for line in f:
            s = line.strip()
            if s.startswith("atom_style"):
                inside = True
            elif inside and re.match(r"run \d+( pre no post no)?$", s):
                runs.append(s)
    return runs
