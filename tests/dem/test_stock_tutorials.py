# SPDX-License-Identifier: GPL-2.0-or-later
"""The LIGGGHTS tutorials of Debian's liggghts-doc (packing, contactModels
in.newModels, cohesion in.cohesion) through Debian's stock `liggghts` and
through liggghts-collapse: the thermo output must be the same, line for
line (header and every step's line, to the last digit), with at least
MIN_LINES lines per tutorial, and so must the final state (a write_data
appended to the input: every atom's position and velocity).

Shortened for speed, identically for both executables
(stock_examples.cut_runs): every `run` longer than CAP steps, every
`run N upto` and `run ${var}` (packing's `run ${growts}`, `run ${relaxts}`)
becomes `run CAP`, and `thermo N` becomes `thermo THERMO_EVERY`; each
tutorial still inserts, grows or settles its grains and writes its dumps
(into a private copy of its folder). Skipped (status 77) only when the
tutorials (package liggghts-doc, installed by scripts/setup.sh) or the
stock `liggghts` are absent."""
import os

import stock_examples as S

TUTORIALS = os.environ.get("LIGGGHTS_TUTORIALS", "/usr/share/doc/liggghts/examples/LIGGGHTS/Tutorials_public")
EXAMPLES = [("packing", "in.packing"), ("contactModels", "in.newModels"), ("cohesion", "in.cohesion")]
CAP, THERMO_EVERY, MIN_LINES = 5000, 100, 50
DRIVER = S.driver_path("LIGGGHTS_COLLAPSE", "liggghts-collapse")


def main():
    S.run_comparison("liggghts", "liggghts", TUTORIALS, EXAMPLES, "the Debian package liggghts-doc "
                    "(scripts/setup.sh installs it)", CAP, THERMO_EVERY, MIN_LINES, DRIVER, compressed=True)


if __name__ == "__main__":
    main()
