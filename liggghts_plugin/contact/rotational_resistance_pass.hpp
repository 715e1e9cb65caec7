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

// The loop, compiled once per rule: the per-step rule reads no torque.
template <bool Exact>
double rotational_resistance_loop(int n, double** omega, double** torque, const double* radius,
                                  const double* rmass, const int* mask, int groupbit, double f,
                                  double dt) {
  const double g = Exact ? rotational_resistance_impulse_factor(f) : f;
  double removed = 0;
  for (int i = 0; i < n; i++) {
    if (!(mask[i] & groupbit)) continue;
    const double inertia = 0.4 * rmass[i] * radius[i] * radius[i];
    double before = 0, after = 0;
    for (int c = 0; c < 3; ++c) {
      const double w = omega[i][c];
      const double w_new = Exact ? f * w + (g - f) * dt / inertia * torque[i][c] : f * w;
      before += w * w;
      after += w_new * w_new;
      omega[i][c] = w_new;
    }
    removed += 0.5 * inertia * (before - after);
  }
  return removed;
}

inline double rotational_resistance_pass(int n, double** omega, double** torque, const double* radius,
                                         const double* rmass, const int* mask, int groupbit, double f,
                                         double dt, bool exact) {
  return exact ? rotational_resistance_loop<true>(n, omega, torque, radius, rmass, mask, groupbit, f, dt)
               : rotational_resistance_loop<false>(n, omega, torque, radius, rmass, mask, groupbit, f, dt);
}

}  // namespace contact
}  // namespace collapse
