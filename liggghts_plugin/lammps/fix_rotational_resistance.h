// SPDX-License-Identifier: GPL-2.0-or-later
//
// LAMMPS adapter of the rotational resistance (contact/rotational_resistance.hpp,
// contact/rotational_resistance_pass.hpp), the same command as in LIGGGHTS:
//
//   fix ID group rotational/resistance FACTOR [dt_ref DT|step]
//
// With `dt_ref DT`: a viscous torque, FACTOR per reference step DT, exact
// over each half step after each half kick (post_integrate, end_of_step);
// `dt_ref step` (default): omega *= FACTOR once per step at end_of_step.
// Global scalar: the cumulative rotational kinetic energy removed,
// MPI-summed (extensive); zero when the fix is created.
#pragma once

#include "fix.h"

namespace LAMMPS_NS {

class FixRotationalResistance : public Fix {
 public:
  FixRotationalResistance(LAMMPS* lmp, int narg, char** arg);
  int setmask() override;
  void init() override;
  void post_integrate() override;
  void end_of_step() override;
  double compute_scalar() override;

 private:
  void after_kick(bool second_kick);
  double factor_ = 1;
  double dt_ref_ = 0;         // s; 0: the run's own step
  double removed_local_ = 0;  // this process, cumulative
};

}  // namespace LAMMPS_NS
