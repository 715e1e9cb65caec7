#!/bin/sh
# SPDX-License-Identifier: GPL-2.0-or-later
# The main job: set up and build, then compare DEM and SPH on the demo
# cases (three aspect ratios), write results/demo/ and print its summary.
set -eu
cd "$(dirname "$0")"
scripts/setup.sh
if [ "$(id -u)" -eq 0 ]; then export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1; fi
exec scripts/compare cases/demo "$@"
