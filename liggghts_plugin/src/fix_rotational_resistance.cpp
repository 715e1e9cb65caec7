// SPDX-License-Identifier: GPL-2.0-or-later
#include "fix_rotational_resistance.h"

#include <mpi.h>

#include <cstring>

#include "atom.h"
#include "comm.h"
#include "error.h"
#include "fix.h"
#include "force.h"
#include "update.h"

#include "contact/rotational_resistance_pass.hpp"

namespace LAMMPS_NS {

FixRotationalResistance::FixRotationalResistance(LAMMPS* lmp, int narg, char** arg)
    : Fix(lmp, narg, arg) {
  const char* usage = "Illegal fix rotational/resistance command: fix ID group rotational/resistance FACTOR [dt_ref DT|step]";
  if (narg != 4 && narg != 6) error->all(FLERR, usage);
  factor_ = force->numeric(FLERR, arg[3]);
  if (!(factor_ > 0 && factor_ <= 1)) error->all(FLERR, "fix rotational/resistance: FACTOR must be in (0, 1]");
  if (narg == 6) {
    if (strcmp(arg[4], "dt_ref") != 0) error->all(FLERR, usage);
    if (strcmp(arg[5], "step") != 0) {
      dt_ref_ = force->numeric(FLERR, arg[5]);
      if (!(dt_ref_ > 0)) error->all(FLERR, "fix rotational/resistance: dt_ref must be > 0 (s) or step");
    }
  }
  nevery = 1;
  scalar_flag = 1;
  extscalar = 1;
  global_freq = 1;
  time_depend = 1;
}

// The rate form acts after both half kicks (post_integrate: the first,
// before the step's forces; end_of_step: the second); the seed's per-step
// rule once, at the end.
int FixRotationalResistance::setmask() {
  return dt_ref_ > 0 ? (FixConst::POST_INTEGRATE | FixConst::END_OF_STEP) : FixConst::END_OF_STEP;
}

void FixRotationalResistance::init() {
  if (!atom->sphere_flag) error->all(FLERR, "fix rotational/resistance requires atom style sphere");
}

void FixRotationalResistance::end_of_step() {
  using namespace collapse::contact;
  if (dt_ref_ > 0) {
    half_pass();
    return;
  }
  // per step (dt_ref "step"): the seed's multiplication
  removed_local_ += rotational_resistance_per_step_pass(atom->nlocal, atom->omega, atom->radius, atom->rmass,
                                                        atom->mask, groupbit, factor_);
}

void FixRotationalResistance::post_integrate() { half_pass(); }

// The exact viscous torque over the half step just kicked.
void FixRotationalResistance::half_pass() {
  using namespace collapse::contact;
  removed_local_ += rotational_resistance_half_pass(atom->nlocal, atom->omega, atom->torque, atom->radius,
                                                    atom->rmass, atom->mask, groupbit, factor_, update->dt,
                                                    dt_ref_);
}

double FixRotationalResistance::compute_scalar() {
  double all = 0;
  MPI_Allreduce(&removed_local_, &all, 1, MPI_DOUBLE, MPI_SUM, world);
  return all;
}

}  // namespace LAMMPS_NS
