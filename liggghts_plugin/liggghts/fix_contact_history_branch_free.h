// SPDX-License-Identifier: GPL-2.0-or-later
//
// LIGGGHTS' contact-history fix (`fix contacthistory`, which every granular
// pair style with history creates) with its pre_exchange written without
// data-dependent branches: the same per-atom partner lists and histories,
// to the bit, in less time.
//
// Why. Before the atoms move between neighbour builds (pre_exchange), the
// engine's fix copies every touching pair's history from the neighbour list
// into per-atom arrays (each atom's partners' tags and histories, the
// pair's history negated for the partner where a history value is
// antisymmetric), so that it survives the exchange and the sort; the next
// build takes it back. It walks the list twice and branches on every
// neighbour's contact flag, which is touching or not in no order a
// predictor learns: on the paper a = 2.0 column 2.5 % of a collapse step and
// 8 % of the pouring (docs/results/speed.md).
//
// What. The same two walks in the same order, so that every partner is
// stored at the same place: the first counts the partners with the flag
// added as 0 or 1 (no branch); the second takes each grain's touching
// neighbours, found branch-free in list order, and stores them as the
// engine does. The pages are taken in the engine's order.
#pragma once

#include <vector>

#include "fix_contact_history.h"

namespace LAMMPS_NS {

class FixContactHistoryBranchFree : public FixContactHistory {
 public:
  FixContactHistoryBranchFree(LAMMPS* lmp, int narg, char** arg) : FixContactHistory(lmp, narg, arg) {}
  void pre_exchange() override;

 private:
  std::vector<int> touching_;  // one grain's touching neighbours (list positions)
};

}  // namespace LAMMPS_NS
