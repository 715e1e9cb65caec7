// SPDX-License-Identifier: GPL-2.0-or-later
//
// The few calls in which LIGGGHTS 3.8 and LAMMPS (29 Sep 2021, and the
// newer trees the plugin is built against) differ, for the styles written
// once in engine/ and compiled against each engine (the LAMMPS build
// defines COLLAPSE_ENGINE_LAMMPS). Everything else the fixes
// use (Fix, Atom, Update, Modify, error->all, memory->grow, MPI) has the same
// name and meaning in both.
#pragma once

#include <algorithm>

#include "atom.h"
#include "comm.h"
#include "fix.h"
#include "lammps.h"
#ifdef COLLAPSE_ENGINE_LAMMPS
#include "utils.h"
#else
#include "force.h"
#endif

namespace collapse {
namespace engine {

// A number argument of a style, parsed as the engine parses them (its
// error names the text).
inline double numeric(LAMMPS_NS::LAMMPS* lmp, const char* file, int line, const char* text) {
#ifdef COLLAPSE_ENGINE_LAMMPS
  return LAMMPS_NS::utils::numeric(file, line, text, false, lmp);
#else
  return lmp->force->numeric(file, line, const_cast<char*>(text));
#endif
}

// Finite-size spheres: what the fixes read of each atom (radius, mass,
// angular velocity, torque). Tested by the per-atom arrays rather than by
// `atom->sphere_flag`, which LAMMPS removed after 2021.
inline bool has_spheres(const LAMMPS_NS::Atom* atom) {
  return atom->radius_flag && atom->rmass_flag && atom->omega_flag && atom->torque_flag;
}

// A fix's per-atom arrays: grown with the atoms', and carried by an atom
// that migrates (n doubles each).
inline void add_per_atom_callback(LAMMPS_NS::Atom* atom, LAMMPS_NS::Comm* comm, LAMMPS_NS::Fix* fix,
                                  int n_exchange) {
#ifdef COLLAPSE_ENGINE_LAMMPS
  (void)comm;
  atom->add_callback(LAMMPS_NS::Atom::GROW);
  fix->maxexchange = n_exchange;
#else
  (void)fix;
  atom->add_callback(0);
  comm->maxexchange_fix = std::max(comm->maxexchange_fix, n_exchange);
#endif
}

inline void delete_per_atom_callback(LAMMPS_NS::Atom* atom, const char* fix_id) {
#ifdef COLLAPSE_ENGINE_LAMMPS
  atom->delete_callback(fix_id, LAMMPS_NS::Atom::GROW);
#else
  atom->delete_callback(fix_id, 0);
#endif
}

}  // namespace engine
}  // namespace collapse
