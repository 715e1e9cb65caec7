// SPDX-License-Identifier: GPL-2.0-or-later
// Artificial stress (Gray, Monaghan and Swift 2001):
//  - R is -epsilon/rho^2 times the tensile part of sigma in its principal
//    frame, zero for a compressive state; n = W(0)/W(dx) is 2.55 for the
//    cubic spline at h = 1.2 dx;
//  - the tensile instability: an elastic layer under uniform in-plane
//    tension, its lattice perturbed by 1e-3 dx, clumps without artificial
//    stress (particles pair up, the closest pair falls well below dx) and
//    keeps its lattice with it; the energy budget, with the artificial
//    stress's work tallied, closes in both.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include "elastic_box.hpp"
#include "sph/artificial_stress_Gray2001.hpp"
#include "sph/kernel_cubic_spline.hpp"
#include "sph/solver.hpp"

namespace {

// Rotation from three angles (Z-Y-X), row-major.
void rotation(double a, double b, double c, double Q[3][3]) {
  const double ca = std::cos(a), sa = std::sin(a), cb = std::cos(b), sb = std::sin(b), cc = std::cos(c),
               sc = std::sin(c);
  const double Rz[3][3] = {{ca, -sa, 0}, {sa, ca, 0}, {0, 0, 1}};
  const double Ry[3][3] = {{cb, 0, sb}, {0, 1, 0}, {-sb, 0, cb}};
  const double Rx[3][3] = {{1, 0, 0}, {0, cc, -sc}, {0, sc, cc}};
  double T[3][3] = {};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      for (int k = 0; k < 3; ++k) T[i][j] += Rz[i][k] * Ry[k][j];
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      Q[i][j] = 0;
      for (int k = 0; k < 3; ++k) Q[i][j] += T[i][k] * Rx[k][j];
    }
}

// Q diag(d) Q^T as (xx, yy, zz, xy, xz, yz)
void rotate(const double Q[3][3], const double d[3], double out[6]) {
  double M[3][3] = {};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      for (int a = 0; a < 3; ++a) M[i][j] += Q[i][a] * d[a] * Q[j][a];
  out[0] = M[0][0]; out[1] = M[1][1]; out[2] = M[2][2];
  out[3] = M[0][1]; out[4] = M[0][2]; out[5] = M[1][2];
}

}  // namespace

TEST(ArtificialStress, TensorIsTheTensilePrincipalPart) {
  const double dx = 1e-3;
  sph::ArtificialStressGray2001 as;
  const sph::KernelCubicSpline kern(1.2 * dx);
  as.setup(kern, 0.3, dx);
  EXPECT_NEAR(as.n, 2.548, 1e-3);  // W(0)/W(dx) at h = 1.2 dx
  EXPECT_NEAR(as.factor(kern.W(dx)), 1.0, 1e-14);
  const double rho = 1500;
  double Q[3][3];
  rotation(0.3, -1.1, 2.0, Q);
  const double principal[3] = {2e3, -1e3, 5e2};
  const double tensile[3] = {-0.3 * 2e3 / (rho * rho), 0.0, -0.3 * 5e2 / (rho * rho)};
  double sig[6], expect[6], R[6];
  rotate(Q, principal, sig);
  rotate(Q, tensile, expect);
  as.tensor(sig, rho, R);
  const double scale = 0.3 * 2e3 / (rho * rho);
  for (int c = 0; c < 6; ++c) EXPECT_NEAR(R[c], expect[c], 1e-12 * scale) << "component " << c;
  // compressive states (principal stresses all <= 0, rotated or not): R = 0
  const double comp[3] = {-2e3, -1e3, -5e2};
  rotate(Q, comp, sig);
  as.tensor(sig, rho, R);
  for (int c = 0; c < 6; ++c) EXPECT_EQ(R[c], 0.0) << "component " << c;
}

namespace {

struct LayerResult {
  double min_pair_over_dx = 0;
  double budget_drift_over_work = 0;  // |energy budget change| / peak kinetic energy
  double peak_kinetic = 0;
  double as_work = 0;
};

// An elastic layer 10 x 10 x 6 dx, periodic in x and y, on a free-slip
// base, without gravity, under uniform tension sigma_xx = sigma_yy = T =
// 0.01 K (the
// top is free: sigma_zz = 0 there and everywhere, an equilibrium of the
// lattice). Positions perturbed by 1e-3 dx. Runs 60 h/c.
LayerResult tension_layer(double epsilon) {
  const double dx = 1e-3;
  const int nxy = 10, nz = 6;
  sph::SolverParams p = sph_test::elastic_box(sph::KernelKind::cubic_spline, dx, 1.2, 1500, 1e6, 0.3, nxy);
  p.av_alpha = 0.1;
  p.artificial_stress = epsilon;
  const double cp = p.sound_speed;
  p.threads = 1;
  sph::Solver s(p);
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1e-3 * dx, 1e-3 * dx);
  const double T = 0.01 * p.K;
  std::vector<double> pos, sig;
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < nxy; ++j)
      for (int i = 0; i < nxy; ++i) {
        pos.insert(pos.end(), {(i + 0.5) * dx + u(rng), (j + 0.5) * dx + u(rng), (k + 0.5) * dx + u(rng)});
        sig.insert(sig.end(), {T, T, 0, 0, 0, 0});
      }
  s.set_particles(pos, {}, sig);
  auto budget = [&] {
    const sph::Energies e = s.energies();
    return e.kinetic + e.potential + e.elastic + s.dissipated_plastic() + s.dissipated_viscosity() -
           s.artificial_stress_work() - s.wall_work();
  };
  const double b0 = budget();
  LayerResult r;
  const double t_end = 60 * p.h / cp;
  double worst = 0;
  while (s.time() < t_end) {
    EXPECT_TRUE(s.step(std::min(s.stable_dt(), t_end - s.time()))) << s.divergence().message;
    if (s.divergence().diverged) break;
    r.peak_kinetic = std::max(r.peak_kinetic, s.energies().kinetic);
    worst = std::max(worst, std::fabs(budget() - b0));
  }
  const auto& x = s.position();
  double dmin = 1e300;
  const double L = nxy * dx;
  for (std::size_t a = 0; a < s.size(); ++a)
    for (std::size_t b = a + 1; b < s.size(); ++b) {
      double ddx = x[3 * a] - x[3 * b], ddy = x[3 * a + 1] - x[3 * b + 1];
      const double ddz = x[3 * a + 2] - x[3 * b + 2];
      ddx -= L * std::round(ddx / L);
      ddy -= L * std::round(ddy / L);
      dmin = std::min(dmin, std::sqrt(ddx * ddx + ddy * ddy + ddz * ddz));
    }
  r.min_pair_over_dx = dmin / dx;
  r.budget_drift_over_work = worst / std::max(r.peak_kinetic, 1e-300);
  r.as_work = s.artificial_stress_work();
  std::printf("epsilon %.2f: closest pair %.3f dx, peak kinetic energy %.3e J, artificial stress work %.3e J, "
              "budget drift %.2e of the peak kinetic energy\n",
              epsilon, r.min_pair_over_dx, r.peak_kinetic, r.as_work, r.budget_drift_over_work);
  return r;
}

}  // namespace

TEST(ArtificialStress, RemovesTheTensileInstability) {
  const LayerResult off = tension_layer(0.0);
  const LayerResult on = tension_layer(0.3);
  // Measured: closest pair 0.839 dx without, 0.994 dx with; peak kinetic
  // energy 5.5e-6 J without, 1.8e-9 J with; budget drift 0.9 % and 1.5 % of
  // the peak kinetic energy, with the artificial stress's work (-7.9e-9 J,
  // 4.4 times the peak kinetic energy) tallied. (Tension of 0.05 K needs
  // epsilon = 0.5; epsilon = 1 at 0.01 K is itself unstable: the term
  // pumps energy in.)
  EXPECT_LT(off.min_pair_over_dx, 0.9) << "without artificial stress the layer should clump";
  EXPECT_GT(on.min_pair_over_dx, 0.98) << "with artificial stress the lattice should hold";
  EXPECT_LT(on.peak_kinetic, 1e-2 * off.peak_kinetic);
  EXPECT_EQ(off.as_work, 0.0);
  EXPECT_LT(off.budget_drift_over_work, 0.02);
  EXPECT_GT(std::fabs(on.as_work), on.peak_kinetic) << "the tally should matter to the budget";
  EXPECT_LT(on.budget_drift_over_work, 0.02);
}
