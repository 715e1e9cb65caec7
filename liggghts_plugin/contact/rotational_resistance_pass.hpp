// SPDX-License-Identifier: GPL-2.0-or-later
//
// One step of rotational resistance over the particles, independent of
// LIGGGHTS/LAMMPS (the factors: rotational_resistance.hpp). It runs at the
// end of the step, on the integrator's omega, which holds this step's
// torque impulse T dt / I (I = 2/5 m r^2, solid spheres):
//
//   - per step (the seed's rule, exact = false): omega *= f;
//   - as a rate (exact = true): omega = f (omega - T dt/I) + g T dt/I, the
//     exact solution of the viscous torque over the step for a torque
//     constant within it (the end-of-step torque stands for the step's).
//
// The rotational kinetic energy removed, sum I (|omega_before|^2 -
// |omega_after|^2) / 2, is returned for the tally: whatever the pass does
// to omega is tallied exactly.
#pragma once

#include "contact/rotational_resistance.hpp"

namespace collapse {
namespace contact {

inline double rotational_resistance_pass(int n, double** omega, double** torque, const double* radius,
                                         const double* rmass, const int* mask, int groupbit, double f,
                                         double dt, bool exact) {
  const double g = exact ? rotational_resistance_impulse_factor(f) : f;
  double removed = 0;
  for (int i = 0; i < n; i++) {
    if (!(mask[i] & groupbit)) continue;
    const double inertia = 0.4 * rmass[i] * radius[i] * radius[i];
    const double k = (g - f) * dt / inertia;   // 0 per step
    double before = 0, after = 0;
    for (int c = 0; c < 3; ++c) {
      const double w = omega[i][c];
      const double w_new = f * w + k * torque[i][c];
      before += w * w;
      after += w_new * w_new;
      omega[i][c] = w_new;
    }
    removed += 0.5 * inertia * (before - after);
  }
  return removed;
}

}  // namespace contact
}  // namespace collapse
