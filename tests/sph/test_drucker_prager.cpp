// SPDX-License-Identifier: GPL-2.0-or-later
// Return mapping and stress rate of the Drucker-Prager model (Bui et al. 2008).
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "common/case.hpp"
#include "sph/drucker_prager_Bui2008.hpp"

namespace {

sph::DruckerPragerBui2008 model(double phi_deg, double c) {
  sph::DruckerPragerBui2008 m;
  m.K = 5e6;
  m.G = 3 * m.K * (1 - 2 * 0.3) / (2 * (1 + 0.3));
  collapse::drucker_prager_constants(collapse::DpMatching::plane_strain, phi_deg, c, m.alpha_phi, m.k_c);
  m.sin_psi = 0;
  return m;
}

}  // namespace

TEST(DruckerPrager, ConstantsPlaneStrain) {
  const auto m = model(30, 100);
  const double t = std::tan(30 * M_PI / 180);
  EXPECT_NEAR(m.alpha_phi, t / std::sqrt(9 + 12 * t * t), 1e-12);
  EXPECT_NEAR(m.k_c, 300 / std::sqrt(9 + 12 * t * t), 1e-9);
}

TEST(DruckerPrager, RandomStatesEndOnOrInsideTheSurface) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1000, 1000);
  for (double c : {0.0, 200.0}) {
    const auto m = model(30, c);
    int outside = 0, inside = 0;
    for (int k = 0; k < 20000; ++k) {
      // mean stress from tensile to compressive, deviator up to twice the
      // yield limit at that mean stress
      double s[6];
      for (double& v : s) v = u(rng);
      const double p = 0.5 * (u(rng) - 600);  // -800 .. 200
      const double dtr = (s[0] + s[1] + s[2]) / 3;
      for (int d = 0; d < 3; ++d) s[d] -= dtr;
      const double lim = std::max(0.0, -m.alpha_phi * 3 * p + m.k_c);
      const double scale_dev = (0.5 + std::fabs(u(rng)) / 1000 * 1.5) * lim / std::sqrt(sph::J2_of(s));
      for (double& v : s) v *= scale_dev;
      for (int d = 0; d < 3; ++d) s[d] += p;
      double orig[6];
      std::copy(s, s + 6, orig);
      const double f0 = m.yield(s);
      const bool changed = m.return_map<true>(s);
      const double f = m.yield(s);
      const double scale = std::fabs(sph::trace6(orig)) + 1000;
      EXPECT_LE(f, 1e-9 * scale) << "after return mapping, state " << k;
      // tension: -alpha I1 + k_c >= 0 afterwards
      EXPECT_GE(-m.alpha_phi * sph::trace6(s) + m.k_c, -1e-9 * scale);
      if (f0 <= 0 && -m.alpha_phi * sph::trace6(orig) + m.k_c >= 0) {
        ++inside;
        EXPECT_FALSE(changed);
        for (int i = 0; i < 6; ++i) EXPECT_EQ(s[i], orig[i]) << "inside state changed";
      } else {
        ++outside;
        EXPECT_TRUE(changed);
        EXPECT_NEAR(f, 0.0, 1e-9 * scale) << "outside state must end on the surface";
      }
    }
    EXPECT_GT(inside, 1000);
    EXPECT_GT(outside, 1000);
  }
}

TEST(DruckerPrager, TensionCrackingGoesToTheApex) {
  for (double c : {0.0, 500.0}) {
    const auto m = model(30, c);
    double s[6] = {8000, 3000, 12000, 50, -20, 10};  // tensile
    ASSERT_LT(-m.alpha_phi * sph::trace6(s) + m.k_c, 0.0);
    m.return_map<true>(s);
    const double apex = m.k_c / m.alpha_phi;
    EXPECT_NEAR(sph::trace6(s), apex, 1e-9 * (1 + apex));
    EXPECT_NEAR(sph::J2_of(s), 0.0, 1e-12);  // at the apex the deviator vanishes
  }
  // Without the tension treatment the deviator is still removed (r clamped at 0),
  // but I1 stays tensile.
  const auto m = model(30, 0);
  double s[6] = {800, 300, 1200, 50, -20, 10};
  m.return_map<false>(s);
  EXPECT_NEAR(sph::trace6(s), 2300, 1e-9);
  EXPECT_NEAR(sph::J2_of(s), 0.0, 1e-9);
}

TEST(DruckerPrager, PlasticRateKeepsTheStateOnTheSurface) {
  // On the surface, a shearing strain rate: the consistency condition gives
  // d f / dt = 0 (to first order) with the plastic multiplier.
  const auto m = model(30, 0);
  double s[6] = {-1000, -1000, -1000, 0, 0, 0};
  // put a deviator on the surface: sqrt(J2) = -alpha I1
  const double target = -m.alpha_phi * sph::trace6(s);
  s[3] = target;  // J2 = s_xy^2 for a pure shear
  ASSERT_NEAR(m.yield(s), 0.0, 1e-9);
  const double L[9] = {0, 1.0, 0, 0, 0, 0, 0, 0, 0};  // dvx/dy = 1 (shear + spin)
  double rate[6];
  const double ld = m.stress_rate<true>(s, L, rate);
  EXPECT_GT(ld, 0.0);
  double s2[6];
  const double dt = 1e-9;
  for (int c = 0; c < 6; ++c) s2[c] = s[c] + dt * rate[c];
  EXPECT_NEAR(m.yield(s2) / dt, 0.0, 1e-3 * m.G);  // elastic rate would give ~ G/2
  double rate_el[6];
  EXPECT_EQ(m.stress_rate<false>(s, L, rate_el), 0.0);
  double s3[6];
  for (int c = 0; c < 6; ++c) s3[c] = s[c] + dt * rate_el[c];
  EXPECT_GT(m.yield(s3) / dt, 0.1 * m.G);
}

TEST(DruckerPrager, JaumannRotationKeepsInvariants) {
  const auto m = model(30, 0);
  double s[6] = {-1000, -500, -200, 100, -50, 30};
  // pure spin: L antisymmetric, the rate only rotates the stress
  const double L[9] = {0, 0.3, -0.2, -0.3, 0, 0.1, 0.2, -0.1, 0};
  double rate[6];
  m.stress_rate<false>(s, L, rate);
  EXPECT_NEAR(sph::trace6(rate), 0.0, 1e-9);
  // d(J2)/dt = s:ds = 0 for a rotation
  const double p = sph::trace6(s) / 3;
  const double sj = (s[0] - p) * rate[0] + (s[1] - p) * rate[1] + (s[2] - p) * rate[2] +
                    2 * (s[3] * rate[3] + s[4] * rate[4] + s[5] * rate[5]);
  EXPECT_NEAR(sj, 0.0, 1e-6);
}
