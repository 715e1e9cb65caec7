// SPDX-License-Identifier: GPL-2.0-or-later
#include "register_styles.h"

#include <map>
#include <string>

#include "fix_contact_history_branch_free.h"
#include "fix_energy_budget.h"
#include "fix_nve_sphere_lanes.h"
#include "fix_weight_lanes.h"
#include "fix_rotational_resistance.h"
#include "fix_wall_expanding_cylinder.h"
#include "lammps.h"
#include "error.h"
#include "modify.h"
#include "neighbor_compact_bins.h"
#include "pair_gran_lsd.h"

namespace {

using LAMMPS_NS::Fix;
using LAMMPS_NS::LAMMPS;
using LAMMPS_NS::Modify;

// Modify::fix_map is private. Standard C++ allows naming a private member in
// the template arguments of an explicit instantiation ([temp.spec]/6 in
// C++17: "the usual access checking rules do not apply to names used to
// specify explicit instantiations"); the instantiated friend hands the
// member pointer out.
using FixCreatorFn = Fix* (*)(LAMMPS*, int, char**);
using FixMap = std::map<std::string, FixCreatorFn>;

struct FixMapTag {
  using type = FixMap* Modify::*;
  friend type member_pointer(FixMapTag);
};

template <typename Tag, typename Tag::type M>
struct PrivateMember {
  friend typename Tag::type member_pointer(Tag) { return M; }
};

template struct PrivateMember<FixMapTag, &Modify::fix_map>;

template <class T>
Fix* fix_creator(LAMMPS* lmp, int narg, char** arg) {
  return new T(lmp, narg, arg);
}

}  // namespace

namespace collapse {

void register_liggghts_styles(LAMMPS_NS::LAMMPS* lmp) {
  // the engine's Neighbor replaced, before any command has used it, by one
  // that builds the granular list with contact history over compact bins
  // (neighbor_compact_bins.h: the same list, to the bit)
  LAMMPS_NS::NeighborCompactBins::Mode mode;
  std::string why;
  if (!LAMMPS_NS::NeighborCompactBins::mode_from_environment(mode, why)) lmp->error->all(FLERR, why.c_str());
  LAMMPS_NS::Neighbor* const compact = new LAMMPS_NS::NeighborCompactBins(lmp, mode);
  delete lmp->neighbor;
  lmp->neighbor = compact;
  LAMMPS_NS::install_pair_gran_dispatch(lmp);
  FixMap& fixes = *(lmp->modify->*member_pointer(FixMapTag{}));
  fixes["rotational/resistance"] = &fix_creator<LAMMPS_NS::FixRotationalResistance>;
  fixes["wall/expanding_cylinder"] = &fix_creator<LAMMPS_NS::FixWallExpandingCylinder>;
  fixes["wall/base_plane"] = &fix_creator<LAMMPS_NS::FixWallExpandingCylinder>;
  fixes["energy/budget"] = &fix_creator<LAMMPS_NS::FixEnergyBudget>;
  fixes["nve/sphere/lanes"] = &fix_creator<LAMMPS_NS::FixNVESphereLanes>;
  fixes["weight/lanes"] = &fix_creator<LAMMPS_NS::FixWeightLanes>;
  // the engine's contact-history fix, which the granular pair styles with
  // history create by this name, with a branch-free pre_exchange (the same
  // partner lists and histories: fix_contact_history_branch_free.h)
  fixes["contacthistory"] = &fix_creator<LAMMPS_NS::FixContactHistoryBranchFree>;
}

void register_styles(LAMMPS_NS::LAMMPS* lmp) { register_liggghts_styles(lmp); }

}  // namespace collapse
