#!/bin/sh
# SPDX-License-Identifier: GPL-2.0-or-later
# Installs the Debian packages the project needs (only those missing),
# configures and builds it in build/. Idempotent: fast when nothing changed.
# Used by ./run.sh and ./test.sh.
set -eu
cd "$(dirname "$0")/.."

PACKAGES="build-essential cmake git pkg-config
  liggghts libliggghts-dev mpi-default-dev mpi-default-bin
  libeigen3-dev libhdf5-dev libtomlplusplus-dev nlohmann-json3-dev
  libgtest-dev pybind11-dev python3-dev
  python3 python3-numpy python3-h5py python3-matplotlib python3-scipy python3-pytest"
# LAMMPS (lammps-collapse); dpkg-dev unpacks its source package (below)
PACKAGES="$PACKAGES lammps liblammps-dev dpkg-dev"
# the LIGGGHTS tutorials, run by tests/dem/test_stock_tutorials.py
PACKAGES="$PACKAGES liggghts-doc"
# scripts/render (tests/python/test_render.py): ParaView's pvbatch, an X
# server for it to draw into, ffmpeg for the movies. Measured 2026-12-21 on
# top of the packages above: 178 packages, 84 MB download, 809 MiB installed,
# 66 - 71 s (apt-get install --no-install-recommends)
PACKAGES="$PACKAGES python3-paraview xvfb ffmpeg"

missing=""
for p in $PACKAGES; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing="$missing $p"
  fi
done
if [ -n "$missing" ]; then
  echo "setup: installing Debian packages:$missing"
  SUDO=""
  if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends $missing
fi

# LAMMPS headers: Debian's liblammps-dev installs headers that include
# LAMMPS' bundled fmt v7 (not packaged) and lacks the GRANULAR package's
# headers; both are in the Debian source package of the same version.
# A deb-src entry is derived from the machine's own deb822 apt sources, and
# the source unpacked once into third_party/lammps-src (ignored by git).
# Any failure here only means the LAMMPS target is skipped by CMake.
lammps_source() {
  dest=third_party/lammps-src
  if [ -f "$dest/src/fmt/format.h" ]; then return 0; fi
  ver=$(dpkg-query -W -f='${source:Version}' liblammps-dev 2>/dev/null) || return 1
  SUDO=""
  if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
  list=/etc/apt/sources.list.d/collapse-deb-src.sources
  if ! apt-get source --print-uris -qq "lammps=$ver" >/dev/null 2>&1; then
    tmp=$(mktemp)
    for f in /etc/apt/sources.list.d/*.sources; do
      [ -f "$f" ] && [ "$f" != "$list" ] || continue
      sed 's/^Types:.*/Types: deb-src/' "$f" >> "$tmp" && echo >> "$tmp"
    done
    [ -s "$tmp" ] && $SUDO install -m 644 "$tmp" "$list"
    # one-line style sources: each `deb` line again as `deb-src`
    : > "$tmp"
    for f in /etc/apt/sources.list /etc/apt/sources.list.d/*.list; do
      [ -f "$f" ] && sed -n 's/^deb \(.*\)/deb-src \1/p' "$f" >> "$tmp"
    done
    [ -s "$tmp" ] && $SUDO install -m 644 "$tmp" "${list%.sources}.list"
    rm -f "$tmp"
    $SUDO apt-get update -qq || return 1
  fi
  work=third_party/lammps-src.tmp
  rm -rf "$work" && mkdir -p "$work"
  (cd "$work" && apt-get source -qq "lammps=$ver" >/dev/null 2>&1) || { rm -rf "$work"; return 1; }
  srcdir=$(find "$work" -mindepth 1 -maxdepth 1 -type d -name 'lammps-*' | head -n 1)
  [ -n "$srcdir" ] && [ -f "$srcdir/src/fmt/format.h" ] || { rm -rf "$work"; return 1; }
  rm -rf "$dest" && mv "$srcdir" "$dest" && rm -rf "$work"
}
if ! lammps_source; then
  echo "setup: the LAMMPS source package could not be obtained: lammps-collapse will not be built"
fi

# A LAMMPS with the PLUGIN package (Debian's has none), for the test that
# loads the project's styles with `plugin load` (tests/lammps/
# test_plugin_load.py): built once from the same source package, with only
# the packages the styles need, as a shared library (a static LAMMPS ignores
# `plugin load`), into third_party/lammps-plugin-build (ignored by git) and
# reused while its stamp (version and options) matches. Only with
# --plugin-lammps (./test.sh); measured 2026-12-21 on the 2-core machine:
# 224 s with the other core free. A failure only means that test is skipped.
PLUGIN_LAMMPS_OPTIONS="-DCMAKE_BUILD_TYPE=Release -DPKG_GRANULAR=on -DPKG_PLUGIN=on -DBUILD_MPI=on
  -DBUILD_OMP=off -DBUILD_SHARED_LIBS=on -DBUILD_TOOLS=off -DWITH_JPEG=off -DWITH_PNG=off -DWITH_FFMPEG=off
  -DWITH_GZIP=off -DLAMMPS_MACHINE="
plugin_lammps() {
  src=third_party/lammps-src
  dest=third_party/lammps-plugin-build
  [ -f "$src/cmake/CMakeLists.txt" ] || return 1
  stamp="$(dpkg-query -W -f='${source:Version}' liblammps-dev 2>/dev/null) $PLUGIN_LAMMPS_OPTIONS"
  if [ -x "$dest/lmp" ] && [ "$(cat "$dest/collapse-stamp" 2>/dev/null)" = "$stamp" ]; then return 0; fi
  echo "setup: building a LAMMPS with the PLUGIN package in $dest (once; about 4 min on 2 cores)"
  t0=$(date +%s)
  rm -rf "$dest"
  # shellcheck disable=SC2086  (the options are words)
  cmake -S "$src/cmake" -B "$dest" $PLUGIN_LAMMPS_OPTIONS > "$dest.log" 2>&1 &&
    cmake --build "$dest" --target lmp -j"$(nproc)" >> "$dest.log" 2>&1 || return 1
  printf '%s' "$stamp" > "$dest/collapse-stamp"
  echo "setup: $dest/lmp built in $(( $(date +%s) - t0 )) s"
}
if [ "${1:-}" = "--plugin-lammps" ] && ! plugin_lammps; then
  echo "setup: the LAMMPS with PLUGIN could not be built (third_party/lammps-plugin-build.log): lammps.plugin_load will be skipped"
fi

# OpenMPI refuses to start as root unless told (CI runs as root).
if [ "$(id -u)" -eq 0 ]; then
  export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
fi

# configured anew also when a configuration was interrupted (a cache
# without its Makefile: the build would stop at "No rule to make target")
if [ ! -f build/CMakeCache.txt ] || [ ! -f build/Makefile ]; then
  cmake -S . -B build -DCMAKE_BUILD_TYPE=Release
fi
cmake --build build -j"$(nproc)"
