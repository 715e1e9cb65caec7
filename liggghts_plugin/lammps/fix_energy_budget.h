// SPDX-License-Identifier: GPL-2.0-or-later
//
// LAMMPS adapter of the energy budget (contact/energy_budget.hpp):
//
//   fix ID group energy/budget [zref Z0] [gravity G] [offset F D R W]
//
// Same global vector and scalar as the LIGGGHTS fix: 1 E_p 2 E_k 3 E_rot
// 4 elastic (pair + walls) 5 friction 6 damping 7 rotational resistance
// 8 wall work 9 balance 1+...+7 - 8; 10-13 the pair's own elastic,
// friction, normal and tangential damping. It finds pair_style gran/lsd and
// the project's wall and rotational-resistance fixes itself.
#pragma once

#include <vector>

#include "contact/energy_budget.hpp"
#include "fix.h"

namespace LAMMPS_NS {

class FixWallExpandingCylinder;

class FixEnergyBudget : public Fix {
 public:
  FixEnergyBudget(LAMMPS* lmp, int narg, char** arg);
  int setmask() override;
  void init() override;
  double compute_scalar() override;
  double compute_vector(int n) override;

 private:
  void reduce();
  double zref_ = 0, g_ = 9.81;
  collapse::contact::CumulativeBudget offset_;
  double v_[collapse::contact::kBudgetSize];
  bigint step_ = -1;
  std::vector<FixWallExpandingCylinder*> walls_;
  std::vector<Fix*> rotres_;
};

}  // namespace LAMMPS_NS
