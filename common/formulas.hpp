// SPDX-License-Identifier: GPL-2.0-or-later
//
// The closed-form physics shared by the case library, the DEM styles, the
// SPH wall and the tests: one definition of each formula.
//
// Contact of two spheres (or a sphere and a wall) with a linear spring kn
// and a viscous dashpot gamma_n: the overlap obeys the damped oscillator
//   m_eff x'' + gamma_n x' + kn x = 0,
// whose half period is the contact time and whose velocity ratio over it is
// the restitution coefficient e = exp(-gamma_n t_c / (2 m_eff)).
#pragma once

#include <cmath>

// the grain's inertia and K0 have their own headers; here for the callers
#include "common/earth_pressure_at_rest_Jaky1944.hpp"
#include "common/sphere_inertia.hpp"

namespace collapse {
namespace formulas {

constexpr double kPi = 3.14159265358979323846;

// gamma_n = 2 sqrt(m_eff kn) (-ln e) / sqrt(pi^2 + ln^2 e): the dashpot that
// makes a contact rebound with restitution e (force = -gamma_n v_n).
inline double damping_coefficient(double meff, double kn, double e) {
  if (e >= 1.0) return 0.0;
  const double le = std::log(e);
  return 2.0 * std::sqrt(meff * kn) * (-le) / std::sqrt(kPi * kPi + le * le);
}

// The prefactor c of gamma_n = c sqrt(m_eff), so that a contact loop needs
// no logarithm per contact.
inline double damping_prefactor(double kn, double e) { return damping_coefficient(1.0, kn, e); }

// t_c = pi / sqrt(kn/m_eff - (gamma_n / (2 m_eff))^2): the half period of
// the damped oscillator, the duration of a contact.
inline double contact_time(double meff, double kn, double gamma_n) {
  const double g = gamma_n / (2.0 * meff);
  return kPi / std::sqrt(kn / meff - g * g);
}

// Radius of the expanding confining cylinder at time t: r(t) = r_i + u_r t.
inline double wall_radius(double r_i, double u_r, double t) { return r_i + u_r * t; }

}  // namespace formulas
}  // namespace collapse
