// SPDX-License-Identifier: GPL-2.0-or-later
// GoogleTest on the LIGGGHTS-independent contact law
// (liggghts_plugin/contact/linear_spring_dashpot.hpp).
#include <gtest/gtest.h>

#include <cmath>

#include "contact/linear_spring_dashpot.hpp"

using namespace collapse::contact;

namespace {

ContactKinematics normal_contact(double deltan, double vn) {
  ContactKinematics k{};
  k.en[0] = 0; k.en[1] = 0; k.en[2] = 1;
  k.deltan = deltan;
  k.vrel[2] = vn;
  k.cri = 5e-4; k.crj = 5e-4;
  return k;
}

// Integrates the relative motion of a head-on contact (velocity Verlet)
// with the law; returns restitution and contact time.
void head_on(double e, double kn, double meff, double& e_out, double& tc_out, double& dissipated,
             double& ke_in) {
  LinearSpringDashpot law;
  law.set(kn, 0.8 * kn, e, 0.5, 0.0);
  const double g = law.damping.gamma(meff);
  const double tc = contact_time(meff, kn, g);
  const double dt = tc / 2000;
  double x = 0, v = -1.0;  // x = -overlap (gap), v = d gap / dt
  ke_in = 0.5 * meff * v * v;
  double shear[3] = {0, 0, 0};
  EnergyTally tally;
  ContactResult r;
  double f = 0, t = 0, t_in = -1;
  for (int s = 0; s < 100000; ++s) {
    v += 0.5 * dt * f / meff;
    x += dt * v;
    if (x < 0) {
      if (t_in < 0) t_in = t;
      law.compute(normal_contact(-x, v), g, shear, dt, true, r, tally);
      f = r.F[2];
    } else {
      if (t_in >= 0) { tc_out = t - t_in; break; }
      f = 0;
    }
    v += 0.5 * dt * f / meff;
    t += dt;
  }
  e_out = v;  // incoming speed 1
  dissipated = tally.damping_normal;
}

}  // namespace

TEST(ContactLaw, DampingCoefficientFormula) {
  const double meff = 1e-6, kn = 1000, e = 0.75;
  const double le = std::log(e);
  EXPECT_NEAR(damping_coefficient(meff, kn, e),
              2 * std::sqrt(meff * kn) * (-le) / std::sqrt(M_PI * M_PI + le * le), 1e-18);
  LinearSpringDashpot law;
  law.set(kn, kn, e, 0.5, 0);
  EXPECT_NEAR(law.damping.gamma(meff) / damping_coefficient(meff, kn, e), 1.0, 1e-14);
}

TEST(ContactLaw, RestitutionDurationAndDampingTally) {
  for (double e : {0.3, 0.6, 0.75, 0.95}) {
    double e_out, tc, diss, ke;
    head_on(e, 1000, 7e-7, e_out, tc, diss, ke);
    LinearSpringDashpot law;
    law.set(1000, 800, e, 0.5, 0);
    const double tc_exact = contact_time(7e-7, 1000, law.damping.gamma(7e-7));
    EXPECT_NEAR(e_out / e, 1.0, 2e-3) << "e=" << e;
    EXPECT_NEAR(tc / tc_exact, 1.0, 2e-3) << "e=" << e;
    // energy lost by the pair = tallied viscous dissipation
    EXPECT_NEAR(diss / (ke * (1 - e_out * e_out)), 1.0, 5e-3) << "e=" << e;
  }
}

TEST(ContactLaw, CoulombCapAndFrictionTally) {
  LinearSpringDashpot law;
  law.set(1000, 800, 0.75, 0.4, 0.0);
  ContactKinematics k = normal_contact(1e-5, 0.0);  // Fn = 1e-2
  k.vrel[0] = 0.01;  // steady sliding along x
  k.cri = k.crj = 0;
  double shear[3] = {0, 0, 0};
  EnergyTally tally;
  ContactResult r;
  const double dt = 1e-6;
  double slid = 0;
  for (int s = 0; s < 20000; ++s) {
    law.compute(k, 0.0, shear, dt, true, r, tally);
    slid += 0.01 * dt;
  }
  const double Fn = 1000 * 1e-5;
  EXPECT_NEAR(r.F[0], -0.4 * Fn, 1e-15);  // capped
  const double spring = 0.4 * Fn / 800;   // stored displacement at the cap
  EXPECT_NEAR(tally.friction / (0.4 * Fn * (slid - spring)), 1.0, 1e-9);
}

TEST(ContactLaw, NoTallyGivesSameForces) {
  LinearSpringDashpot law;
  law.set(1000, 800, 0.7, 0.3, 0.5);
  ContactKinematics k = normal_contact(2e-6, -0.03);
  const double meff = 1e-6;
  k.vrel[0] = 0.02; k.vrel[1] = -0.01;
  k.omega_i[0] = 3; k.omega_j[1] = -2;
  double s1[3] = {1e-7, 0, 0}, s2[3] = {1e-7, 0, 0};
  EnergyTally t1;
  NoTally t2;
  ContactResult r1, r2;
  for (int s = 0; s < 50; ++s) {
    law.compute(k, law.damping.gamma(meff), s1, 1e-6, true, r1, t1);
    law.compute(k, law.damping.gamma(meff), s2, 1e-6, true, r2, t2);
    for (int q = 0; q < 3; ++q) {
      ASSERT_EQ(r1.F[q], r2.F[q]);
      ASSERT_EQ(r1.torque_i[q], r2.torque_i[q]);
      ASSERT_EQ(s1[q], s2[q]);
    }
  }
  EXPECT_GT(t1.elastic, 0);
}

// The cap test without the square root (contact/cap_test.hpp) never calls
// a contact inside its cap that the exact test fl(k fl(sqrt(s.s))) > F
// finds beyond it: on random springs, and on springs placed within a few
// ulps of the cap on either side (where a plain comparison of squares
// would disagree with the exact test).
TEST(ContactLaw, CapTestWithoutSquareRootAgreesWithTheExactTest) {
  using collapse::contact::surely_below_cap;
  unsigned long long state = 12345;
  auto uniform = [&state]() {  // 64-bit LCG, uniform in [0, 1)
    state = state * 6364136223846793005ull + 1442695040888963407ull;
    return static_cast<double>(state >> 11) * (1.0 / 9007199254740992.0);
  };
  long disagreements = 0, near = 0, skipped = 0;
  for (int n = 0; n < 2000000; ++n) {
    const double k = std::pow(10.0, 4 * uniform() - 2);     // 0.01 .. 100
    const double F = std::pow(10.0, 8 * uniform() - 8);     // 1e-8 .. 1
    const double s[3] = {uniform() - 0.5, uniform() - 0.5, uniform() - 0.5};
    double s2 = s[0] * s[0] + s[1] * s[1] + s[2] * s[2];
    // scale the spring to sit at the cap, then a few ulps off it (half the draws)
    double scale = F / (k * std::sqrt(s2));
    if (n % 2) scale *= 1.0 + (uniform() - 0.5) * 1e-14;
    else scale *= 0.5 + uniform();
    const double t[3] = {s[0] * scale, s[1] * scale, s[2] * scale};
    s2 = t[0] * t[0] + t[1] * t[1] + t[2] * t[2];
    const bool exact_beyond = k * std::sqrt(s2) > F;
    const bool skip = surely_below_cap(k * k * s2, F);
    if (skip) ++skipped;
    if (n % 2) ++near;
    if (skip && exact_beyond) ++disagreements;
  }
  EXPECT_EQ(disagreements, 0);
  EXPECT_GT(near, 900000);
  EXPECT_GT(skipped, 400000);  // the far-inside draws do skip the square root
}
