// SPDX-License-Identifier: GPL-2.0-or-later
//
// Rotational resistance over the particles, independent of LIGGGHTS/LAMMPS
// (the factors: rotational_resistance.hpp).
//
//   - per step (the seed's rule): omega *= f once, at the end of the step;
//   - as a rate: after each of the velocity-Verlet integrator's two half
//     kicks, on the omega that holds that half kick's torque impulse
//     T dt/(2I) (I = 2/5 m r^2, solid spheres),
//
//         omega = h (omega - T dt/(2I)) + g(h) T dt/(2I),  h = f^(1/2),
//
//     the exact solution of the viscous torque over the half step for the
//     torque of the kick (rotational_resistance_impulse_factor). The two
//     halves make a symmetric splitting: over a whole step a free spin
//     decays by h h = f, and under a steady torque T the grain turns at
//     T/(I lambda) at the start, the middle and the end of the step. The
//     middle matters: it is the omega the contact forces of the step see.
//     With the whole step damped at its end only, the half kick before the
//     forces is undamped and a steady spin reaches the forces as
//     (1 + lambda dt/2) T/(I lambda): twice the rate at lambda dt = 2, the
//     paper cases' t_c/10 (the reference step 38 times shorter than the
//     step), a bias of first order in the step.
//
// The tally: for the per-step rule, the rotational kinetic energy the
// multiplication removes, sum I (|omega_before|^2 - |omega_after|^2) / 2
// (that rule is an impulse, and this is what it takes); for the rate form,
// the energy the viscous torque dissipates over the half step, the
// integral of lambda I |omega|^2 along the exact solution
// (ViscousDissipation, rotational_resistance.hpp). A free spin gives the
// same number both ways; under a torque the kinetic energy removed would
// also count the kick's own discretisation energy.
#pragma once

#include "common/formulas.hpp"
#include "contact/rotational_resistance.hpp"

namespace collapse {
namespace contact {

// The loop, compiled once per rule: the per-step rule reads no torque.
template <bool Exact>
double rotational_resistance_loop(int n, double** omega, double** torque, const double* radius,
                                  const double* rmass, const int* mask, int groupbit, double f,
                                  double dt) {
  const double g = Exact ? rotational_resistance_impulse_factor(f) : f;
  const ViscousDissipation dissipation(Exact ? f : 1.0);
  double removed = 0;
  for (int i = 0; i < n; i++) {
    if (!(mask[i] & groupbit)) continue;
    const double inertia = formulas::sphere_inertia(rmass[i], radius[i]);
    if (Exact) {
      // omega holds the half kick: the spin before it is omega - eps
      double start[3], eps[3];
      for (int c = 0; c < 3; ++c) {
        const double w = omega[i][c];
        eps[c] = dt / inertia * torque[i][c];
        start[c] = w - eps[c];
        omega[i][c] = f * w + (g - f) * dt / inertia * torque[i][c];  // = f start + g eps
      }
      removed += dissipation(inertia, start, eps);
    } else {
      double before = 0, after = 0;
      for (int c = 0; c < 3; ++c) {
        const double w = omega[i][c];
        const double w_new = f * w;
        before += w * w;
        after += w_new * w_new;
        omega[i][c] = w_new;
      }
      removed += 0.5 * inertia * (before - after);
    }
  }
  return removed;
}

// The seed's rule: omega *= f (f = FACTOR), once per step, at its end.
inline double rotational_resistance_per_step_pass(int n, double** omega, const double* radius,
                                                  const double* rmass, const int* mask, int groupbit,
                                                  double f) {
  return rotational_resistance_loop<false>(n, omega, nullptr, radius, rmass, mask, groupbit, f, 0.0);
}

// The rate form, one half: after a half kick of the step dt, with
// h = FACTOR^(dt / (2 dt_ref)) (call after each of the two half kicks).
inline double rotational_resistance_half_pass(int n, double** omega, double** torque, const double* radius,
                                              const double* rmass, const int* mask, int groupbit,
                                              double factor, double dt, double dt_ref) {
  const double h = rotational_resistance_step_factor(factor, 0.5 * dt, dt_ref);
  return rotational_resistance_loop<true>(n, omega, torque, radius, rmass, mask, groupbit, h, 0.5 * dt);
}

// What the engines' fixes do, in one place. The rate form (dt_ref > 0)
// acts after both half kicks (post_integrate and end_of_step), the seed's
// per-step rule (dt_ref <= 0: "step") at end_of_step only.
inline bool rotational_resistance_acts_mid_step(double dt_ref) { return dt_ref > 0; }

// The pass after a half kick (second_kick: the end_of_step one); returns
// the rotational kinetic energy removed.
inline double rotational_resistance_after_kick(bool second_kick, int n, double** omega, double** torque,
                                               const double* radius, const double* rmass, const int* mask,
                                               int groupbit, double factor, double dt, double dt_ref) {
  if (rotational_resistance_acts_mid_step(dt_ref))
    return rotational_resistance_half_pass(n, omega, torque, radius, rmass, mask, groupbit, factor, dt, dt_ref);
  return second_kick ? rotational_resistance_per_step_pass(n, omega, radius, rmass, mask, groupbit, factor) : 0.0;
}

}  // namespace contact
}  // namespace collapse
