// SPDX-License-Identifier: GPL-2.0-or-later
#include "fix_rotational_resistance.h"

#include <mpi.h>

#include <cstring>
#include <string>

#include "atom.h"
#include "contact/rotational_resistance_pass.hpp"
#include "engine_api.h"
#include "error.h"
#include "update.h"

namespace LAMMPS_NS {

FixRotationalResistance::FixRotationalResistance(LAMMPS* lmp, int narg, char** arg)
    : Fix(lmp, narg, arg) {
  const std::string usage =
      "Illegal fix rotational/resistance command: fix ID group rotational/resistance FACTOR "
      "[dt_ref DT|step]";
  if (narg != 4 && narg != 6) error->all(FLERR, usage.c_str());
  factor_ = collapse::engine::numeric(lmp, FLERR, arg[3]);
  if (!(factor_ > 0 && factor_ <= 1))
    error->all(FLERR, (std::string("fix rotational/resistance: FACTOR ") + arg[3] + " out of range: allowed (0, 1]")
                          .c_str());
  if (narg == 6) {
    if (strcmp(arg[4], "dt_ref") != 0) error->all(FLERR, usage.c_str());
    if (strcmp(arg[5], "step") != 0) {
      dt_ref_ = collapse::engine::numeric(lmp, FLERR, arg[5]);
      if (!(dt_ref_ > 0))
        error->all(FLERR, (std::string("fix rotational/resistance: dt_ref ") + arg[5] +
                           " out of range: allowed > 0 (s) or step")
                              .c_str());
    }
  }
  nevery = 1;
  scalar_flag = 1;
  extscalar = 1;
  global_freq = 1;
  time_depend = 1;
}

int FixRotationalResistance::setmask() {
  return collapse::contact::rotational_resistance_acts_mid_step(dt_ref_)
             ? (FixConst::POST_INTEGRATE | FixConst::END_OF_STEP)
             : FixConst::END_OF_STEP;
}

void FixRotationalResistance::init() {
  if (!collapse::engine::has_spheres(atom)) error->all(FLERR, "fix rotational/resistance requires atom style sphere");
}

// After each half kick (contact/rotational_resistance_pass.hpp says which
// pass runs where).
void FixRotationalResistance::post_integrate() { after_kick(false); }
void FixRotationalResistance::end_of_step() { after_kick(true); }

void FixRotationalResistance::after_kick(bool second_kick) {
  removed_local_ += collapse::contact::rotational_resistance_after_kick(
      second_kick, atom->nlocal, atom->omega, atom->torque, atom->radius, atom->rmass, atom->mask, groupbit,
      factor_, update->dt, dt_ref_);
}

double FixRotationalResistance::compute_scalar() {
  double all = 0;
  MPI_Allreduce(&removed_local_, &all, 1, MPI_DOUBLE, MPI_SUM, world);
  return all;
}

}  // namespace LAMMPS_NS
