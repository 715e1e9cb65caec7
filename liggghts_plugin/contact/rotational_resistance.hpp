// SPDX-License-Identifier: GPL-2.0-or-later
//
// Rotational resistance (Kermani et al. 2015) as a rate, header-only, no
// LIGGGHTS dependency (for a later LAMMPS port).
//
// The seed multiplies every angular velocity by FACTOR = 0.95 once per
// step. Taken literally its damping rate per second, -ln(FACTOR)/dt, depends
// on the numerical step. Here FACTOR belongs to a reference step dt_ref: a
// step of length dt multiplies omega by
//
//     f(dt) = FACTOR^(dt / dt_ref)
//
// so that any sequence of steps covering a time t multiplies omega by
// FACTOR^(t / dt_ref), whatever the steps are (the decay rate per second is
// -ln(FACTOR)/dt_ref). dt_ref = dt gives back the per-step rule exactly.
// The rotational kinetic energy removed in one step is
// (1 - f^2) I omega^2 / 2 with the f actually applied, so the tally is exact.
#pragma once

#include <cmath>

namespace collapse {
namespace contact {

// The factor applied to omega over one step of length dt. dt_ref <= 0 means
// "the run's own step": FACTOR itself, every step (the seed's rule).
inline double rotational_resistance_step_factor(double factor, double dt, double dt_ref) {
  if (!(dt_ref > 0) || dt == dt_ref) return factor;
  return std::pow(factor, dt / dt_ref);
}

// Fraction of the rotational kinetic energy removed by a step factor f
// (a free spin).
inline double rotational_resistance_energy_fraction(double f) { return 1.0 - f * f; }

// As a rate the resistance is a viscous torque, d(omega)/dt = T/I - lambda
// omega with lambda = -ln(FACTOR)/dt_ref. Over a step dt with the torque T
// constant its exact solution is
//
//     omega(dt) = f omega(0) + g (T dt / I),   f = exp(-lambda dt),
//                                              g = (1 - f) / (lambda dt),
//
// so a free spin decays by f (FACTOR^(dt/dt_ref), as above) and a grain
// under a steady torque turns at T/(I lambda) whatever the step. Merely
// multiplying the integrator's omega by f would damp the torque's impulse
// of the step by f as well: its steady spin, T dt/I f/(1 - f), is 3 times
// too slow at lambda dt = 2 (a reference step 40 times shorter than the
// step, as when softened contacts keep the seed's PFC step) and depends on
// dt. g(f) for the step factor f; 1 at f = 1 (no resistance).
inline double rotational_resistance_impulse_factor(double f) {
  const double x = -std::log(f);
  if (x < 1e-6) return 1.0 - 0.5 * x;  // (1 - e^-x)/x to O(x^2)
  return (1.0 - f) / x;
}

}  // namespace contact
}  // namespace collapse
