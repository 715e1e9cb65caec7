// SPDX-License-Identifier: GPL-2.0-or-later
//
// The project's LAMMPS styles and their creators, listed once for the
// driver's registration (register_styles.cpp) and the plugin (plugin.cpp).
#pragma once

#include <vector>

#include "fix_energy_budget.h"
#include "fix_nve_sphere_lanes.h"
#include "fix_rotational_resistance.h"
#include "fix_wall_expanding_cylinder.h"
#include "fix_weight_lanes.h"
#include "pair_gran_lsd.h"

namespace collapse {

template <class T>
LAMMPS_NS::Fix* lammps_fix_creator(LAMMPS_NS::LAMMPS* lmp, int narg, char** arg) {
  return new T(lmp, narg, arg);
}

struct LammpsStyle {
  const char* name;
  const char* info;
  LAMMPS_NS::Pair* (*pair)(LAMMPS_NS::LAMMPS*);                    // null for a fix
  LAMMPS_NS::Fix* (*fix)(LAMMPS_NS::LAMMPS*, int, char**);         // null for a pair
};

inline const std::vector<LammpsStyle>& lammps_styles() {
  using namespace LAMMPS_NS;
  static const std::vector<LammpsStyle> styles = {
      {"gran/lsd", "linear spring-dashpot + Coulomb friction with energy tallies",
       &create_pair_gran_lsd, nullptr},
      {"rotational/resistance", "omega *= FACTOR every step, tallies the energy removed", nullptr,
       &lammps_fix_creator<FixRotationalResistance>},
      {"wall/expanding_cylinder", "radially expanding cylinder (+ base) with the lsd law", nullptr,
       &lammps_fix_creator<FixWallExpandingCylinder>},
      {"wall/base_plane", "flat base with the lsd law", nullptr,
       &lammps_fix_creator<FixWallExpandingCylinder>},
      {"energy/budget", "every term of the DEM energy budget", nullptr,
       &lammps_fix_creator<FixEnergyBudget>},
      {"nve/sphere/lanes", "nve/sphere for 3-d spheres in vector lanes (the same bits)", nullptr,
       &lammps_fix_creator<FixNVESphereLanes>},
      {"weight/lanes", "fix gravity (vector style) for spheres, the forces to the bit", nullptr,
       &lammps_fix_creator<FixWeightLanes>},
  };
  return styles;
}

}  // namespace collapse
