// SPDX-License-Identifier: GPL-2.0-or-later
//
// Rotational resistance as a rate (contact/rotational_resistance_pass.hpp)
// against the exact solution of d(omega)/dt = T/I - lambda omega,
// lambda = -ln(FACTOR)/dt_ref, for a sphere under a constant torque T from
// rest:  omega(t) = T/(I lambda) (1 - exp(-lambda t)).
// The passes are driven as velocity Verlet drives them: a half kick
// T dt/(2I), the half pass (post_integrate), the step's forces (they see
// this omega: the mid-step spin), the second half kick and half pass
// (end_of_step).
#include <gtest/gtest.h>

#include <cmath>

#include "contact/rotational_resistance_pass.hpp"

namespace {

using collapse::contact::rotational_resistance_half_pass;
using collapse::contact::rotational_resistance_per_step_pass;

constexpr double kFactor = 0.95;
constexpr double kRadius = 1.6e-4, kMass = 4.5e-8;
constexpr double kInertia = 0.4 * kMass * kRadius * kRadius;
constexpr double kTorque[3] = {2e-9, -1e-9, 3e-9};  // N m

struct Spin {
  double omega[3] = {0, 0, 0}, torque[3] = {kTorque[0], kTorque[1], kTorque[2]};
  double mid[3] = {0, 0, 0};  // the spin the last step's forces saw
  double removed = 0, work = 0;
};

void kick(Spin& s, double dt) {  // a half kick, and the energy it adds exactly
  double e0 = 0, e1 = 0;
  for (int c = 0; c < 3; ++c) {
    e0 += s.omega[c] * s.omega[c];
    s.omega[c] += kTorque[c] * 0.5 * dt / kInertia;
    e1 += s.omega[c] * s.omega[c];
  }
  s.work += 0.5 * kInertia * (e1 - e0);
}

// n steps of dt with the rate form of reference step dt_ref > 0, or the
// seed's per-step multiplication (dt_ref = 0), as the fix applies them.
Spin drive(double dt, long n, double dt_ref) {
  Spin s;
  double* w[1] = {s.omega};
  double* t[1] = {s.torque};
  const double r[1] = {kRadius}, m[1] = {kMass};
  const int mask[1] = {1};
  for (long k = 0; k < n; ++k) {
    kick(s, dt);
    if (dt_ref > 0) s.removed += rotational_resistance_half_pass(1, w, t, r, m, mask, 1, kFactor, dt, dt_ref);
    for (int c = 0; c < 3; ++c) s.mid[c] = s.omega[c];
    kick(s, dt);
    if (dt_ref > 0) s.removed += rotational_resistance_half_pass(1, w, t, r, m, mask, 1, kFactor, dt, dt_ref);
    else s.removed += rotational_resistance_per_step_pass(1, w, r, m, mask, 1, kFactor);
  }
  return s;
}

}  // namespace

// The rate form follows the exact solution at any step, also with the step
// 40 times the reference step (lambda dt = 2), to round-off, at the end of
// each step and at its middle (where the step's forces read omega).
TEST(RotationalResistanceRate, ConstantTorqueFollowsTheExactSolution) {
  const double dt_ref = 1e-7, lambda = -std::log(kFactor) / dt_ref, t_end = 2e-5;
  for (double dt : {1e-7, 5e-7, 4e-6}) {
    const long n = std::lround(t_end / dt);
    Spin s = drive(dt, n, dt_ref);
    for (int c = 0; c < 3; ++c) {
      const double steady = kTorque[c] / (kInertia * lambda);
      const double exact = steady * (1 - std::exp(-lambda * n * dt));
      const double exact_mid = steady * (1 - std::exp(-lambda * (n - 0.5) * dt));
      EXPECT_NEAR(s.omega[c], exact, 1e-12 * std::fabs(exact)) << "dt " << dt << " component " << c;
      EXPECT_NEAR(s.mid[c], exact_mid, 1e-12 * std::fabs(exact)) << "mid-step, dt " << dt << " component " << c;
    }
  }
}

// A free spin decays by FACTOR^(dt/dt_ref) a step, two half passes making
// one step factor (to round-off).
TEST(RotationalResistanceRate, FreeSpinDecaysAtTheRate) {
  const double dt_ref = 1e-7, dt = 4e-6;
  double omega[3] = {100.0, -50.0, 20.0}, torque[3] = {0, 0, 0};
  double* w[1] = {omega};
  double* t[1] = {torque};
  const double r[1] = {kRadius}, m[1] = {kMass};
  const int mask[1] = {1};
  for (int k = 0; k < 10; ++k) {
    rotational_resistance_half_pass(1, w, t, r, m, mask, 1, kFactor, dt, dt_ref);
    rotational_resistance_half_pass(1, w, t, r, m, mask, 1, kFactor, dt, dt_ref);
  }
  EXPECT_NEAR(omega[0], 100.0 * std::pow(kFactor, 10 * dt / dt_ref), 1e-12 * 100.0 * std::pow(kFactor, 400));
}

// The seed's per-step multiplication under the same torque turns at
// T dt/I f/(1 - f) at the end of the step: with f = FACTOR every step its
// spin depends on dt.
TEST(RotationalResistanceRate, PerStepSpinDependsOnTheStep) {
  for (double dt : {1e-7, 4e-6}) {
    Spin s = drive(dt, 4000, 0);
    const double steady = kTorque[2] * dt / kInertia * kFactor / (1 - kFactor);
    EXPECT_NEAR(s.omega[2], steady, 1e-9 * steady) << "dt " << dt;
  }
}

// The tally is the rotational kinetic energy the passes removed; with the
// torque's work added it closes the rotational budget: W_T - removed = E_rot.
TEST(RotationalResistanceRate, TallyClosesTheRotationalBudget) {
  Spin s = drive(5e-7, 200, 1e-7);
  double e = 0;
  for (double c : s.omega) e += 0.5 * kInertia * c * c;
  EXPECT_GT(s.removed, 0.5 * s.work);  // a strongly damped spin: most of the work is removed
  EXPECT_NEAR(s.work - s.removed, e, 1e-12 * s.work);
}
