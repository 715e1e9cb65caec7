// SPDX-License-Identifier: GPL-2.0-or-later
//
// The initial column of the DEM collapse: the case's number of spheres
// poured into the closed cylinder r_i (the input script pack.in) and left to
// settle under gravity, with the packing friction mu_pack searched so that
// the porosity meets the case's dem.porosity. The result is
// OUT/packing.restart with OUT/packing.json (porosity, height, the tries)
// and OUT/packing.key, the fingerprint of everything that decides the
// packing: a later run whose fingerprint matches reuses the restart file.
//
// The packing store (-packings DIR): packings kept by the hash of their
// fingerprint, DIR/<engine>-<16 hex digits>/ holding the three files, so
// that every case, lever rung and case set that needs the same column (same
// geometry, grain, contact law of the settling, seed, porosity search,
// engine and number of processes) packs it once. A run finding its entry
// copies it into OUT; a run not finding it packs as above and stores the
// result. One process makes an entry (a lock on DIR/<entry>.lock; the
// others wait for it and then reuse it), and an entry appears complete or
// not at all (written under a temporary name, then renamed). The store is a
// cache: a failed write to it is a warning, never the run's failure.
#pragma once

#include <string>
#include <vector>

#include "engine.hpp"

namespace collapse {

struct Case;

namespace dem {

// What the packing needs from the driver.
struct PackingSetup {
  const Case* c = nullptr;
  Vars vars;                // the case's input-script variables
  std::string out_dir, scripts_dir;
  std::vector<char*> args;  // the engine's command-line arguments (-var overrides)
  double box_r = 0;         // radius of the simulation box
  double ins_zhi = 0;       // top of the insertion region
  std::string store;        // the packing store (-packings DIR); empty: none
};

// The packing's measured porosity and height (uniform column: twice the
// mean centre height).
struct Packing {
  double porosity = 0, height = 0;
};

// The packing for the collapse, on every rank: made when OUT/packing.restart
// is missing or its fingerprint differs, reused otherwise; read from
// OUT/packing.json without packing on a resumed run or when the command line
// gives `-var packfile FILE` (a packing made elsewhere). With a store
// (s.store), an OUT without the packing takes it from the store when the
// store has it, and stores the packing it makes.
Packing obtain_packing(const PackingSetup& s, bool resume);

}  // namespace dem
}  // namespace collapse
