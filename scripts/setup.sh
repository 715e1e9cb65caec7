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

# OpenMPI refuses to start as root unless told (CI runs as root).
if [ "$(id -u)" -eq 0 ]; then
  export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
fi

if [ ! -f build/CMakeCache.txt ]; then
  cmake -S . -B build -DCMAKE_BUILD_TYPE=Release
fi
cmake --build build -j"$(nproc)"
