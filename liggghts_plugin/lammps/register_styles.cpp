// SPDX-License-Identifier: GPL-2.0-or-later
//
// Inserts the project's LAMMPS styles through the public Force::pair_map and
// Modify::fix_map of LAMMPS 29 Sep 2021:
//   pair  gran/lsd
//   fix   rotational/resistance, wall/expanding_cylinder, wall/base_plane,
//         energy/budget, nve/sphere/lanes
#include "../driver/register_styles.h"

#include "force.h"
#include "lammps.h"
#include "modify.h"
#include "style_table.h"

namespace collapse {

void register_styles(LAMMPS_NS::LAMMPS* lmp) {
  for (const auto& s : lammps_styles()) {
    if (s.pair) (*lmp->force->pair_map)[s.name] = s.pair;
    else (*lmp->modify->fix_map)[s.name] = s.fix;
  }
}

}  // namespace collapse
