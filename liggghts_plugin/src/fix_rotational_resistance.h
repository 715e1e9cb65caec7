// SPDX-License-Identifier: GPL-2.0-or-later
//
//   fix ID group rotational/resistance FACTOR
//
// Multiplies the angular velocity of every particle of the group by FACTOR
// once per step, at end_of_step (after the integrator's final half kick, so
// the value seen by output at that step is the damped one). The rotational
// kinetic energy removed, sum (1 - FACTOR^2) I omega^2 / 2 with I = 2/5 m r^2,
// is accumulated; global scalar = cumulative removed energy, summed over all
// processes (extensive); it starts at zero when the fix is created.
#pragma once

#include "fix.h"

namespace LAMMPS_NS {

class FixRotationalResistance : public Fix {
 public:
  FixRotationalResistance(LAMMPS* lmp, int narg, char** arg);
  int setmask() override;
  void init() override;
  void end_of_step() override;
  double compute_scalar() override;

 private:
  double factor_;
  double removed_local_ = 0;  // this process, cumulative
};

}  // namespace LAMMPS_NS
