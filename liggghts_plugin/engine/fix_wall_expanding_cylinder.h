// SPDX-License-Identifier: GPL-2.0-or-later
//
// The expanding cylindrical wall and flat base (the options, geometry and
// contact pass: contact/wall_expanding_cylinder.hpp, the law:
// contact/linear_spring_dashpot.hpp), the contact history per particle and
// the energy tallies: one source for LIGGGHTS and LAMMPS (engine/engine_api.h).
//
//   fix ID group wall/expanding_cylinder radius R0|v_name [rate UR] [start_step S]
//       [center CX CY] [zlo Z] [zhi Z] [base Z0]
//       kn KN kt KT e E mu MU [tdamp R] [rolling_friction MU_R [rolling_damping ETA_R]]
//       [tallies on|off]
//   fix ID group wall/base_plane z Z0 kn KN kt KT e E mu MU [tdamp R] [rolling_friction MU_R
//       [rolling_damping ETA_R]] [tallies on|off]
// rolling_friction > 0 turns on the EPSD rolling resistance on the wall contacts
// (contact/rolling_resistance_epsd_ai2011.hpp, R* = the particle radius).
//
// Cylinder: axis parallel to z through (CX, CY); radius r(t) = R0 + UR t
// with t = (step - S) * dt (constant time step; S default: the step at
// creation), or the value of an
// equal-style variable (its wall speed is then the finite difference of
// r over the step). Particles are confined to its inside; zlo/zhi limit the
// wall's extent (default unbounded). `base Z0` adds the plane z = Z0
// (particles above it) with the same law; wall/base_plane is the base alone.
// Contacts are found every step by a direct distance test on every particle
// of the group (no neighbour lists), so the wall may move any distance
// between re-neighbourings. The radial wall velocity enters the relative
// contact velocity; m_eff = particle mass (gamma from e with m_eff = m).
//
// Global vector (MPI-summed, cumulative where marked):
//   1 radius  2 total radial force on the cylinder (N, sum of the normal forces)
//   3 wall work on the particles (cumulative, J)  4 friction dissipated at the
//   walls (cumulative)  5 damping dissipated at the walls (cumulative)
//   6 elastic energy stored in the wall contacts  7 cylinder contacts
//   8 base contacts  9 total normal force on the base
// Global scalar: the wall work (3). Tallies start at zero when the fix is
// created (they are not stored in restart files). `tallies off`: the contact
// law runs with the NoTally policy (no energy bookkeeping; 3-6 stay 0).
#pragma once

#include "contact/energy_budget.hpp"
#include "contact/wall_expanding_cylinder.hpp"
#include "fix.h"

namespace LAMMPS_NS {

class FixWallExpandingCylinder : public Fix {
 public:
  FixWallExpandingCylinder(LAMMPS* lmp, int narg, char** arg);
  ~FixWallExpandingCylinder() override;
  int setmask() override;
  void init() override;
  void setup(int vflag) override;
  void post_force(int vflag) override;
  double compute_scalar() override;
  double compute_vector(int n) override;

  void grow_arrays(int nmax) override;
  void copy_arrays(int i, int j, int delflag) override;
  void set_arrays(int i) override;
  int pack_exchange(int i, double* buf) override;
  int unpack_exchange(int nlocal, double* buf) override;

  double radius() const { return radius_; }
  // Local (this process) values: work, friction, damping, elastic.
  collapse::contact::StyleTallies local_tallies() const;

 private:
  using Pass = collapse::contact::NearWallGrains::Pass;
  void apply(bool update);
  Pass near_wall_pass(bool update);
  double current_radius(double t) const;

  collapse::contact::ExpandingCylinderWalls walls_;
  int ivar_ = -1;
  bigint step0_ = 0;  // t = (step - step0) dt (constant dt)
  double radius_ = 0, wall_speed_ = 0;
  collapse::contact::RadiusFiniteDifference fd_;

  double work_ = 0;  // local cumulative
  collapse::contact::EnergyTally tally_;
  collapse::contact::WallStepSums sums_;  // this step, local

  double** shear_ = nullptr;  // per atom: the cylinder contact's history, then the base's
  int nhist_ = 6;              // values per atom (walls_.history_per_particle())
  collapse::contact::NearWallGrains near_;  // the grains near a wall, since near_built_
  bigint near_built_ = -1;                  // the engine's neighbour build they were listed at
  int near_nlocal_ = -1;
  double reduced_[9];
  bigint reduced_step_ = -1;
};

}  // namespace LAMMPS_NS
