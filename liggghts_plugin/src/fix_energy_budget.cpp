// SPDX-License-Identifier: GPL-2.0-or-later
#include "fix_energy_budget.h"

#include <mpi.h>

#include <cstring>

#include "atom.h"
#include "error.h"
#include "fix_rotational_resistance.h"
#include "fix_wall_expanding_cylinder.h"
#include "force.h"
#include "modify.h"
#include "pair_gran_lsd.h"
#include "update.h"

namespace LAMMPS_NS {

FixEnergyBudget::FixEnergyBudget(LAMMPS* lmp, int narg, char** arg) : Fix(lmp, narg, arg) {
  int iarg = 3;
  while (iarg < narg) {
    if (strcmp(arg[iarg], "zref") == 0 && iarg + 1 < narg) { zref_ = force->numeric(FLERR, arg[iarg + 1]); iarg += 2; }
    else if (strcmp(arg[iarg], "gravity") == 0 && iarg + 1 < narg) { g_ = force->numeric(FLERR, arg[iarg + 1]); iarg += 2; }
    else if (strcmp(arg[iarg], "offset") == 0 && iarg + 4 < narg) {
      for (int q = 0; q < 4; ++q) offset_[q] = force->numeric(FLERR, arg[iarg + 1 + q]);
      iarg += 5;
    }
    else error->all(FLERR, "Illegal fix energy/budget command: fix ID group energy/budget [zref Z0] [gravity G] [offset F D R W]");
  }
  scalar_flag = 1;
  vector_flag = 1;
  size_vector = 13;
  global_freq = 1;
  extscalar = 0;
  extvector = 0;
  for (double& x : v_) x = 0;
}

int FixEnergyBudget::setmask() { return 0; }

void FixEnergyBudget::init() {
  walls_.clear();
  rotres_.clear();
  for (int i = 0; i < modify->nfix; i++) {
    Fix* f = modify->fix[i];
    if (strcmp(f->style, "wall/expanding_cylinder") == 0 || strcmp(f->style, "wall/base_plane") == 0)
      walls_.push_back(f);
    if (strcmp(f->style, "rotational/resistance") == 0) rotres_.push_back(f);
  }
  step_ = -1;
}

void FixEnergyBudget::reduce() {
  double loc[13] = {0};
  double** x = atom->x;
  double** v = atom->v;
  double** w = atom->omega;
  double* r = atom->radius;
  double* m = atom->rmass;
  int* mask = atom->mask;
  for (int i = 0; i < atom->nlocal; i++) {
    if (!(mask[i] & groupbit)) continue;
    loc[0] += m[i] * g_ * (x[i][2] - zref_);
    loc[1] += 0.5 * m[i] * (v[i][0] * v[i][0] + v[i][1] * v[i][1] + v[i][2] * v[i][2]);
    loc[2] += 0.2 * m[i] * r[i] * r[i] * (w[i][0] * w[i][0] + w[i][1] * w[i][1] + w[i][2] * w[i][2]);
  }
  PairGranLSDBase* pair = dynamic_cast<PairGranLSDBase*>(force->pair);
  if (pair) {
    double t[4];
    pair->local_tallies(t);
    loc[3] += t[3];
    loc[4] += t[0];
    loc[5] += t[1] + t[2];
    loc[9] = t[3]; loc[10] = t[0]; loc[11] = t[1]; loc[12] = t[2];
  }
  for (Fix* f : walls_) {
    double t[4];
    static_cast<FixWallExpandingCylinder*>(f)->local_tallies(t);
    loc[7] += t[0];
    loc[4] += t[1];
    loc[5] += t[2];
    loc[3] += t[3];
  }
  MPI_Allreduce(loc, v_, 13, MPI_DOUBLE, MPI_SUM, world);
  for (Fix* f : rotres_) v_[6] += f->compute_scalar();  // already global
  for (int q = 0; q < 4; ++q) v_[4 + q] += offset_[q];
  v_[8] = v_[0] + v_[1] + v_[2] + v_[3] + v_[4] + v_[5] + v_[6] - v_[7];
  step_ = update->ntimestep;
}

double FixEnergyBudget::compute_scalar() { return compute_vector(8); }

double FixEnergyBudget::compute_vector(int n) {
  if (step_ != update->ntimestep) reduce();
  if (n < 0 || n >= 13) return 0.0;
  return v_[n];
}

}  // namespace LAMMPS_NS
