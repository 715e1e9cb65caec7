// SPDX-License-Identifier: GPL-2.0-or-later
//
//   fix ID group weight/lanes magnitude vector x y z
//
// The grains' weight m g: the engines' own `fix gravity magnitude vector x
// y z` for atoms with per-atom masses, the same force on every grain of the
// group. The engines' loop adds m a_c to all three force components of a
// grain and sums the gravitational energy in the same pass, a serial chain;
// here the force components whose acceleration is not zero are added in
// loops of their own (a force summed from +0 is never -0, so adding
// m * 0 = +0 changes no bit and is left out), and the energy is summed only
// when it is asked for (compute_scalar, from the positions at that time,
// which the step's second half does not move). The forces are those of
// `fix gravity` to the bit (tests/dem/test_weight_lanes.py, both engines).
//
// Not named gravity/...: both engines find their gravity fix by the prefix
// of its style name (fix insert/*, pour, multisphere) and read it as their
// own class; the insertion of the packing keeps `fix gravity`.
#pragma once

#include "fix.h"

namespace LAMMPS_NS {

class FixWeightLanes : public Fix {
 public:
  FixWeightLanes(LAMMPS* lmp, int narg, char** arg);
  int setmask() override;
  void init() override;
  void setup(int vflag) override;
  void post_force(int vflag) override;
  double compute_scalar() override;

 private:
  double acc_[3] = {0, 0, 0};  // magnitude times the unit direction (fix gravity's xacc, yacc, zacc)
};

}  // namespace LAMMPS_NS
