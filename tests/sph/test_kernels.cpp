// SPDX-License-Identifier: GPL-2.0-or-later
// Kernel normalisation and gradient consistency on a cubic lattice.
#include <gtest/gtest.h>

#include <cmath>

#include "sph/kernel_cubic_spline.hpp"
#include "sph/kernel_wendland_c2.hpp"

namespace {

template <class K>
void check_lattice(double h_over_dx, double tol_norm, double tol_grad, double off) {
  const double dx = 1e-3;
  const K k(h_over_dx * dx);
  const double V = dx * dx * dx;
  const int n = 6;  // lattice -n..n covers the support 2h <= 4 dx plus the offset
  double sum = 0, gsum[3] = {0, 0, 0}, M[3][3] = {{0}};
  for (int i = -n; i <= n; ++i)
    for (int j = -n; j <= n; ++j)
      for (int l = -n; l <= n; ++l) {
        // particle a at an offset from the lattice, b on the lattice
        const double xa[3] = {off * 0.3 * dx, off * 0.1 * dx, -off * 0.2 * dx};
        const double xb[3] = {i * dx, j * dx, l * dx};
        double d[3], r2 = 0;
        for (int c = 0; c < 3; ++c) {
          d[c] = xa[c] - xb[c];
          r2 += d[c] * d[c];
        }
        const double r = std::sqrt(r2);
        sum += V * k.W(r);
        const double F = k.F(r);
        for (int a = 0; a < 3; ++a) {
          gsum[a] += V * F * d[a];
          // sum_b V (x_b - x_a) (x) grad_a W_ab = I
          for (int b = 0; b < 3; ++b) M[a][b] += V * (-d[a]) * F * d[b];
        }
      }
  EXPECT_NEAR(sum, 1.0, tol_norm) << "normalisation";
  for (int a = 0; a < 3; ++a) {
    EXPECT_NEAR(gsum[a] * dx, 0.0, tol_grad) << "sum of gradients (x dx)";
    for (int b = 0; b < 3; ++b) EXPECT_NEAR(M[a][b], a == b ? 1.0 : 0.0, tol_grad) << a << b;
  }
}

template <class K>
void check_derivative() {
  const K k(1.0);
  for (double r = 0.05; r < 2.0; r += 0.0731) {
    const double e = 1e-6;
    const double num = (k.W(r + e) - k.W(r - e)) / (2 * e);
    EXPECT_NEAR(k.dW(r), num, 1e-6) << r;
    EXPECT_NEAR(k.F(r) * r, k.dW(r), 1e-12) << r;
  }
  EXPECT_EQ(k.W(2.0), 0.0);
  EXPECT_EQ(k.F(2.01), 0.0);
  // radial integral 4 pi int r^2 W dr = 1
  double s = 0;
  const int N = 20000;
  for (int i = 0; i < N; ++i) {
    const double r = (i + 0.5) * 2.0 / N;
    s += 4 * M_PI * r * r * k.W(r) * 2.0 / N;
  }
  EXPECT_NEAR(s, 1.0, 1e-6);
}

}  // namespace

TEST(Kernels, CubicSplineDerivativeAndIntegral) { check_derivative<sph::KernelCubicSpline>(); }
TEST(Kernels, WendlandC2DerivativeAndIntegral) { check_derivative<sph::KernelWendlandC2>(); }
// Normalisation sum_b V W_ab = 1 on the lattice at the cases' h = 1.2 dx
// (measured 8.1e-4 off). Gradient consistency sum_b V (x_b - x_a) (x) grad W = I
// within 1e-3 needs h = 2 dx (measured 5e-5 cubic, 6e-4 Wendland on the
// lattice; 3e-4 / 1e-3 off it). At h = 1.2 dx the cubic spline's gradient
// consistency is only 1.8e-2 (on the lattice) / 6e-3 (off): asserted as such,
// it is a first-order error of every SPH code run with h = 1.2 dx.
TEST(Kernels, CubicSplineNormalisationAtCaseH) { check_lattice<sph::KernelCubicSpline>(1.2, 1e-3, 2e-2, 0.0); }
TEST(Kernels, CubicSplineOffLatticeAtCaseH) { check_lattice<sph::KernelCubicSpline>(1.2, 1.5e-3, 1e-2, 1.0); }
TEST(Kernels, CubicSplineConsistencyOnLattice) { check_lattice<sph::KernelCubicSpline>(2.0, 1e-3, 1e-3, 0.0); }
TEST(Kernels, CubicSplineConsistencyOffLattice) { check_lattice<sph::KernelCubicSpline>(2.0, 1e-3, 1e-3, 1.0); }
TEST(Kernels, WendlandC2ConsistencyOnLattice) { check_lattice<sph::KernelWendlandC2>(2.0, 1e-3, 1e-3, 0.0); }
TEST(Kernels, WendlandC2ConsistencyOffLattice) { check_lattice<sph::KernelWendlandC2>(2.0, 1e-3, 1.2e-3, 1.0); }
