#!/bin/sh
# SPDX-License-Identifier: GPL-2.0-or-later
# Set up and build, then run every test (C++ and Python) through CTest.
# Extra arguments go to ctest (e.g. ./test.sh -L sph, ./test.sh -R case).
set -eu
cd "$(dirname "$0")"
scripts/setup.sh --plugin-lammps
if [ "$(id -u)" -eq 0 ]; then export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1; fi
cd build
exec ctest --output-on-failure -j"$(nproc)" "$@"
