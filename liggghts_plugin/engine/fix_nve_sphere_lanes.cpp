// SPDX-License-Identifier: GPL-2.0-or-later
#include "fix_nve_sphere_lanes.h"

#include <string>
#include <vector>

#include "atom.h"
#include "engine_api.h"
#include "error.h"
#include "force.h"
#include "lanes_fix.h"
#include "update.h"

namespace LAMMPS_NS {

namespace {

// The moment of inertia of a solid sphere, I = 0.4 m r^2 (the engines'
// prefactor for spheres).
constexpr double kInertiaPrefactor = 0.4;

// The half kick of n grains (and, with Drift, the drift of x by dtv v
// after it), the engines' nve/sphere arithmetic in its order:
//   v += (dtf / m) f;  x += dtv v;  omega += (dtf / 0.4 / (r r m)) torque.
// In two passes: the two factors of every grain first, a loop over the
// contiguous masses and radii that GCC runs in vector lanes (the divisions,
// which are most of the engines' scalar loop, at a fraction of their cost;
// a division rounds the same in a lane as alone), then the updates of the
// interleaved x, v, omega one grain after the other. Grains outside the
// group (mask & groupbit == 0) keep their values.
template <bool Drift>
void kick(int n, double* __restrict x, double* __restrict v, double* __restrict omega,
          const double* __restrict f, const double* __restrict torque, const double* __restrict radius,
          const double* __restrict rmass, const int* __restrict mask, int groupbit, double dtf,
          double dtv, std::vector<double>& factors) {
  const double dtfrotate = dtf / kInertiaPrefactor;
  if (factors.size() < 2 * static_cast<std::size_t>(n)) factors.resize(2 * static_cast<std::size_t>(n));
  double* __restrict const dtfm = factors.data();
  double* __restrict const dtirotate = factors.data() + n;
  for (int i = 0; i < n; ++i) {
    dtfm[i] = dtf / rmass[i];
    dtirotate[i] = dtfrotate / (radius[i] * radius[i] * rmass[i]);
  }
  for (int i = 0; i < n; ++i) {
    if (!(mask[i] & groupbit)) continue;
    double* const vi = v + 3 * i;
    vi[0] += dtfm[i] * f[3 * i];
    vi[1] += dtfm[i] * f[3 * i + 1];
    vi[2] += dtfm[i] * f[3 * i + 2];
    if (Drift) {
      x[3 * i] += dtv * vi[0];
      x[3 * i + 1] += dtv * vi[1];
      x[3 * i + 2] += dtv * vi[2];
    }
    double* const wi = omega + 3 * i;
    wi[0] += dtirotate[i] * torque[3 * i];
    wi[1] += dtirotate[i] * torque[3 * i + 1];
    wi[2] += dtirotate[i] * torque[3 * i + 2];
  }
}

}  // namespace

FixNVESphereLanes::FixNVESphereLanes(LAMMPS* lmp, int narg, char** arg) : Fix(lmp, narg, arg) {
  if (narg != 3) error->all(FLERR, "Illegal fix nve/sphere/lanes command: fix ID group nve/sphere/lanes (no keywords)");
  if (!collapse::engine::has_spheres(atom)) error->all(FLERR, "fix nve/sphere/lanes requires atom style sphere");
  time_integrate = 1;
}

int FixNVESphereLanes::setmask() { return FixConst::INITIAL_INTEGRATE | FixConst::FINAL_INTEGRATE; }

void FixNVESphereLanes::init() {
  collapse::engine::require_verlet_3d(lmp, "nve/sphere/lanes", "nve/sphere");
  const double* radius = atom->radius;
  const int* mask = atom->mask;
  for (int i = 0; i < atom->nlocal; i++)
    if ((mask[i] & groupbit) && radius[i] == 0.0)
      error->one(FLERR, "fix nve/sphere/lanes requires extended particles (a radius of 0 was found)");
  reset_dt();
}

void FixNVESphereLanes::reset_dt() {
  dtv_ = update->dt;
  dtf_ = 0.5 * update->dt * force->ftm2v;
}

// The atoms the fix integrates: nlocal, or nfirst when the group is the
// engine's first group (as nve/sphere).
int FixNVESphereLanes::grains() const {
  return igroup == atom->firstgroup ? atom->nfirst : atom->nlocal;
}

void FixNVESphereLanes::initial_integrate(int) {
  const int n = grains();
  if (n == 0) return;
  kick<true>(n, &atom->x[0][0], &atom->v[0][0], &atom->omega[0][0], &atom->f[0][0], &atom->torque[0][0],
             atom->radius, atom->rmass, atom->mask, groupbit, dtf_, dtv_, factors_);
}

void FixNVESphereLanes::final_integrate() {
  const int n = grains();
  if (n == 0) return;
  kick<false>(n, nullptr, &atom->v[0][0], &atom->omega[0][0], &atom->f[0][0], &atom->torque[0][0],
              atom->radius, atom->rmass, atom->mask, groupbit, dtf_, dtv_, factors_);
}

}  // namespace LAMMPS_NS
