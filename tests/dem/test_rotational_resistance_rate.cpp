// SPDX-License-Identifier: GPL-2.0-or-later
//
// Rotational resistance as a rate (contact/rotational_resistance_pass.hpp)
// against the exact solution of d(omega)/dt = T/I - lambda omega,
// lambda = -ln(FACTOR)/dt_ref, for a sphere under a constant torque T from
// rest:  omega(t) = T/(I lambda) (1 - exp(-lambda t)).
// The pass is driven as the integrator drives it: every step adds the
// torque impulse T dt/I, then the pass runs.
#include <gtest/gtest.h>

#include <cmath>

#include "contact/rotational_resistance_pass.hpp"

namespace {

using collapse::contact::rotational_resistance_pass;
using collapse::contact::rotational_resistance_step_factor;

constexpr double kFactor = 0.95;
constexpr double kRadius = 1.6e-4, kMass = 4.5e-8;
constexpr double kInertia = 0.4 * kMass * kRadius * kRadius;
constexpr double kTorque[3] = {2e-9, -1e-9, 3e-9};  // N m

struct Spin {
  double omega[3] = {0, 0, 0}, torque[3] = {kTorque[0], kTorque[1], kTorque[2]};
  double removed = 0;
};

// n steps of dt with the rate form of reference step dt_ref (exact = true)
// or the per-step multiplication (exact = false).
Spin drive(double dt, long n, double dt_ref, bool exact) {
  Spin s;
  double* w[1] = {s.omega};
  double* t[1] = {s.torque};
  const double r[1] = {kRadius}, m[1] = {kMass};
  const int mask[1] = {1};
  const double f = rotational_resistance_step_factor(kFactor, dt, dt_ref);
  for (long k = 0; k < n; ++k) {
    for (int c = 0; c < 3; ++c) s.omega[c] += kTorque[c] * dt / kInertia;
    s.removed += rotational_resistance_pass(1, w, t, r, m, mask, 1, f, dt, exact);
  }
  return s;
}

}  // namespace

// The rate form follows the exact solution at any step, also with the step
// 40 times the reference step (lambda dt = 2), to round-off.
TEST(RotationalResistanceRate, ConstantTorqueFollowsTheExactSolution) {
  const double dt_ref = 1e-7, lambda = -std::log(kFactor) / dt_ref, t_end = 2e-5;
  for (double dt : {1e-7, 5e-7, 4e-6}) {
    const long n = std::lround(t_end / dt);
    Spin s = drive(dt, n, dt_ref, true);
    for (int c = 0; c < 3; ++c) {
      const double exact = kTorque[c] / (kInertia * lambda) * (1 - std::exp(-lambda * n * dt));
      EXPECT_NEAR(s.omega[c], exact, 1e-12 * std::fabs(exact)) << "dt " << dt << " component " << c;
    }
  }
}

// The seed's per-step multiplication under the same torque turns at
// T dt/I f/(1 - f): with f = FACTOR every step its spin depends on dt.
TEST(RotationalResistanceRate, PerStepSpinDependsOnTheStep) {
  for (double dt : {1e-7, 4e-6}) {
    Spin s = drive(dt, 4000, 0, false);
    const double steady = kTorque[2] * dt / kInertia * kFactor / (1 - kFactor);
    EXPECT_NEAR(s.omega[2], steady, 1e-9 * steady) << "dt " << dt;
  }
}

// The tally is the rotational kinetic energy the pass removed; with the
// torque's work added it closes the rotational budget: W_T - removed = E_rot.
TEST(RotationalResistanceRate, TallyClosesTheRotationalBudget) {
  const double dt = 5e-7, dt_ref = 1e-7;
  const long n = 200;
  Spin s;
  double* w[1] = {s.omega};
  double* t[1] = {s.torque};
  const double r[1] = {kRadius}, m[1] = {kMass};
  const int mask[1] = {1};
  const double f = rotational_resistance_step_factor(kFactor, dt, dt_ref);
  double work = 0;  // the integrator's kick: the energy it adds, exactly
  for (long k = 0; k < n; ++k) {
    double e0 = 0, e1 = 0;
    for (int c = 0; c < 3; ++c) {
      e0 += s.omega[c] * s.omega[c];
      s.omega[c] += kTorque[c] * dt / kInertia;
      e1 += s.omega[c] * s.omega[c];
    }
    work += 0.5 * kInertia * (e1 - e0);
    s.removed += rotational_resistance_pass(1, w, t, r, m, mask, 1, f, dt, true);
  }
  double e = 0;
  for (double c : s.omega) e += 0.5 * kInertia * c * c;
  EXPECT_GT(s.removed, 0.5 * work);  // a strongly damped spin: most of the work is removed
  EXPECT_NEAR(work - s.removed, e, 1e-12 * work);
}
