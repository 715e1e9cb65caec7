// SPDX-License-Identifier: GPL-2.0-or-later
//
// Cubic B-spline smoothing kernel in 3D (Monaghan and Lattanzio 1985).
//   W(r, h) = 1/(pi h^3) * { 1 - 3/2 q^2 + 3/4 q^3      0 <= q < 1
//                            1/4 (2 - q)^3              1 <= q < 2
//                            0                          q >= 2 },  q = r/h.
#pragma once

#include <cmath>

namespace sph {

struct KernelCubicSpline {
  static constexpr double support_radius_over_h = 2.0;
  double h = 1, inv_h = 1, sigma = 1, support = 2, support2 = 4;

  KernelCubicSpline() = default;
  explicit KernelCubicSpline(double h_) { set_h(h_); }
  void set_h(double h_) {
    h = h_;
    inv_h = 1.0 / h;
    sigma = 1.0 / (M_PI * h * h * h);
    support = support_radius_over_h * h;
    support2 = support * support;
  }

  double W(double r) const {
    const double q = r * inv_h;
    if (q < 1.0) return sigma * (1.0 - 1.5 * q * q + 0.75 * q * q * q);
    if (q < 2.0) {
      const double t = 2.0 - q;
      return sigma * 0.25 * t * t * t;
    }
    return 0.0;
  }
  // dW/dr
  double dW(double r) const {
    const double q = r * inv_h;
    if (q < 1.0) return sigma * inv_h * (-3.0 * q + 2.25 * q * q);
    if (q < 2.0) {
      const double t = 2.0 - q;
      return -0.75 * sigma * inv_h * t * t;
    }
    return 0.0;
  }
  // F(r) = (dW/dr) / r, so that grad_i W_ij = F(r) (x_i - x_j). Finite at r -> 0.
  // Branch-free (both pieces computed, one selected: the same value as a
  // branch), so that the pair loop vectorises across neighbours; the outer
  // piece's 1/r is not used where r -> 0.
  double F(double r) const {
    const double q = r * inv_h;
    const double t = 2.0 - q;
    const double inner = sigma * inv_h * inv_h * (-3.0 + 2.25 * q);
    const double outer = -0.75 * sigma * inv_h * t * t / r;
    return q < 1.0 ? inner : (q < 2.0 ? outer : 0.0);
  }
};

}  // namespace sph
