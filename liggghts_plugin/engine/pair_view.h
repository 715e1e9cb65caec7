// SPDX-License-Identifier: GPL-2.0-or-later
//
// The part of a PairLoopView (contact/pair_loop.hpp) that both engines hold
// under the same names: the per-atom arrays, the half neighbour list, the
// step. Each engine's pair style adds its history, masses and conventions.
#pragma once

#include "atom.h"
#include "contact/pair_loop.hpp"
#include "force.h"
#include "lammps.h"
#include "neigh_list.h"
#include "update.h"

namespace collapse {
namespace engine {

inline contact::PairLoopView pair_view(LAMMPS_NS::LAMMPS* lmp, LAMMPS_NS::NeighList* list, int neighmask) {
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
  d.dt = lmp->update->dt;
  return d;
}

}  // namespace engine
}  // namespace collapse
