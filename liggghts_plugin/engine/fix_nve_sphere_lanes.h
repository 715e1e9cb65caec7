// SPDX-License-Identifier: GPL-2.0-or-later
//
//   fix ID group nve/sphere/lanes
//
// The engines' own `fix nve/sphere` for 3-d spheres (velocity Verlet: half
// kick of v and omega, drift of x; then the second half kick), the same
// operations on every grain in the same order. The engines' loops are
// scalar, with two divisions a grain and half step (dtf / m and
// dtf / (0.4 r^2 m)); here those are computed first for all grains, in
// vector lanes, and the updates read them. A division rounds the same in a
// lane as alone, so the results are those of `nve/sphere` to the bit
// (tests/dem/test_nve_sphere_lanes.py, both engines). No dipole update, no
// 2-d discs: for those, `nve/sphere`.
#pragma once

#include <vector>

#include "fix.h"

namespace LAMMPS_NS {

class FixNVESphereLanes : public Fix {
 public:
  FixNVESphereLanes(LAMMPS* lmp, int narg, char** arg);
  int setmask() override;
  void init() override;
  void initial_integrate(int vflag) override;
  void final_integrate() override;
  void reset_dt() override;

 private:
  int grains() const;
  double dtv_ = 0, dtf_ = 0;
  std::vector<double> factors_;  // each grain's dtf / m, then dtf / (0.4 r^2 m)
};

}  // namespace LAMMPS_NS
