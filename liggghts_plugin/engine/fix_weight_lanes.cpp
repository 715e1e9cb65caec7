// SPDX-License-Identifier: GPL-2.0-or-later
#include "fix_weight_lanes.h"

#include <cmath>
#include <cstring>

#include "atom.h"
#include "engine_api.h"
#include "error.h"
#include "lanes_fix.h"

namespace LAMMPS_NS {

FixWeightLanes::FixWeightLanes(LAMMPS* lmp, int narg, char** arg) : Fix(lmp, narg, arg) {
  if (narg != 8 || std::strcmp(arg[4], "vector") != 0)
    error->all(FLERR, "Illegal fix weight/lanes command: fix ID group weight/lanes magnitude vector x y z");
  if (!collapse::engine::has_spheres(atom)) error->all(FLERR, "fix weight/lanes requires atom style sphere");
  const double magnitude = collapse::engine::numeric(lmp, FLERR, arg[3]);
  const double dir[3] = {collapse::engine::numeric(lmp, FLERR, arg[5]), collapse::engine::numeric(lmp, FLERR, arg[6]),
                         collapse::engine::numeric(lmp, FLERR, arg[7])};
  // the engines' set_acceleration() for the vector style in 3-d, in its order
  const double length = std::sqrt(dir[0] * dir[0] + dir[1] * dir[1] + dir[2] * dir[2]);
  if (length == 0.0) error->all(FLERR, "fix weight/lanes: the direction vector (x y z) is 0 0 0");
  for (int c = 0; c < 3; ++c) acc_[c] = magnitude * (dir[c] / length);
  scalar_flag = 1;
  global_freq = 1;
  extscalar = 1;
}

int FixWeightLanes::setmask() { return FixConst::POST_FORCE; }

void FixWeightLanes::init() { collapse::engine::require_verlet_3d(lmp, "weight/lanes", "gravity"); }

void FixWeightLanes::setup(int vflag) { post_force(vflag); }

void FixWeightLanes::post_force(int) {
  const int n = atom->nlocal;
  double* __restrict const f = &atom->f[0][0];
  const double* __restrict const m = atom->rmass;
  const int* __restrict const mask = atom->mask;
  const int bit = groupbit;
  for (int c = 0; c < 3; ++c) {
    const double a = acc_[c];
    if (a == 0.0) continue;
    for (int i = 0; i < n; ++i)
      if (mask[i] & bit) f[3 * i + c] += m[i] * a;
  }
}

// The gravitational energy of the group, -sum m (a . x) (fix gravity's
// egrav, its terms in its order), summed over the processes.
double FixWeightLanes::compute_scalar() {
  const int n = atom->nlocal;
  double** x = atom->x;
  const double* m = atom->rmass;
  const int* mask = atom->mask;
  double e = 0.0;
  for (int i = 0; i < n; ++i)
    if (mask[i] & groupbit) e -= m[i] * (acc_[0] * x[i][0] + acc_[1] * x[i][1] + acc_[2] * x[i][2]);
  double all = 0.0;
  MPI_Allreduce(&e, &all, 1, MPI_DOUBLE, MPI_SUM, world);
  return all;
}

}  // namespace LAMMPS_NS
