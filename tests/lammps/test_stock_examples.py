# SPDX-License-Identifier: GPL-2.0-or-later
"""LAMMPS examples of the Debian source package (unpacked by
scripts/setup.sh into third_party/lammps-src: pour/in.pour,
granular/in.pour.drum, granular/in.pour.flatwall) through Debian's stock
`lmp` and through lammps-collapse: the thermo output must be the same,
line for line (header and every step's line, to the last digit), with at
least MIN_LINES lines per example, and so must the final state (a
write_data appended to the input: every atom's position and velocity;
in.pour.flatwall's KinEng column prints -0 throughout, its temperature
compute having counted the degrees of freedom of an empty box).

Shortened for speed, identically for both executables
(tests/dem/stock_examples.py, cut_runs): every `run` longer than CAP steps
becomes `run CAP` (in.pour: 25000 + 25000 -> 2000 + 2000; in.pour.drum:
2000 + 3000 -> 2000 + 2000; in.pour.flatwall: 5000 -> 2000), and
`thermo N` becomes `thermo THERMO_EVERY`; each example still pours its
grains and, for in.pour and the drum, enters its second stage (the chute
tilt, the turned and rotating drum). Skipped (status 77) only when the
examples (the LAMMPS source package) or the stock `lmp` are absent."""
import os

import stock_examples as S

EXAMPLES_DIR = os.environ.get("LAMMPS_EXAMPLES") or os.path.join(
    os.environ.get("COLLAPSE_SOURCE_DIR", "."), "third_party", "lammps-src", "examples")
EXAMPLES = [("pour", "in.pour"), ("granular", "in.pour.drum"), ("granular", "in.pour.flatwall")]
CAP, THERMO_EVERY, MIN_LINES = 2000, 100, 20
DRIVER = S.driver_path("LAMMPS_COLLAPSE", "lammps-collapse")


def main():
    S.run_comparison("lmp", "lammps", EXAMPLES_DIR, EXAMPLES, "the Debian source package of lammps, which "
                    "scripts/setup.sh unpacks into third_party/lammps-src", CAP, THERMO_EVERY, MIN_LINES, DRIVER)


if __name__ == "__main__":
    main()
