// SPDX-License-Identifier: GPL-2.0-or-later
//
// The part of a PairLoopView (contact/pair_loop.hpp) that both engines hold
// under the same names: the per-atom arrays, the half neighbour list, the
// step. Each engine's pair style adds its history, masses and conventions.
#pragma once

#include <atomic>

#include "atom.h"
#include "contact/pair_loop.hpp"
#include "force.h"
#include "lammps.h"
#include "neigh_list.h"
#include "neighbor.h"
#include "update.h"

namespace collapse {
namespace engine {

// A number for each pair style made in the process, none used twice (the
// owner of the lists it hands over, PairLoopView::list_owner: two engine
// instances one after the other count their builds from the same start).
inline long long next_list_owner() {
  static std::atomic<long long> n{0};
  return ++n;
}

inline contact::PairLoopView pair_view(LAMMPS_NS::LAMMPS* lmp, LAMMPS_NS::NeighList* list, int neighmask,
                                       long long list_owner) {
  contact::PairLoopView d;
  LAMMPS_NS::Atom* atom = lmp->atom;
  // the engines allocate a per-atom vector as one block (Memory::create /
  // grow), with a row pointer per atom: the loop indexes the block
  auto flat = [](double** a) { return a ? a[0] : nullptr; };
  d.x = flat(atom->x);
  d.v = flat(atom->v);
  d.f = flat(atom->f);
  d.omega = flat(atom->omega);
  d.torque = flat(atom->torque);
  d.radius = atom->radius;
  d.rmass = atom->rmass;
  d.mask = atom->mask;
  d.nlocal = atom->nlocal;
  d.newton_pair = lmp->force->newton_pair;
  d.inum = list->inum;
  d.ilist = list->ilist;
  d.numneigh = list->numneigh;
  d.firstneigh = list->firstneigh;
  d.neighmask = neighmask;
  d.list_builds = static_cast<long long>(lmp->neighbor->ncalls);
  d.list_owner = list_owner;
  d.dt = lmp->update->dt;
  return d;
}

}  // namespace engine
}  // namespace collapse
