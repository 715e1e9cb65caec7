// SPDX-License-Identifier: GPL-2.0-or-later
//
// Wendland C2 smoothing kernel in 3D (Wendland 1995), support radius 2h:
//   W(r, h) = 21/(16 pi h^3) (1 - q/2)^4 (2q + 1),  0 <= q < 2,  q = r/h.
#pragma once

#include <cmath>

namespace sph {

struct KernelWendlandC2 {
  static constexpr double support_radius_over_h = 2.0;
  double h = 1, inv_h = 1, sigma = 1, support = 2, support2 = 4;

  KernelWendlandC2() = default;
  explicit KernelWendlandC2(double h_) { set_h(h_); }
  void set_h(double h_) {
    h = h_;
    inv_h = 1.0 / h;
    sigma = 21.0 / (16.0 * M_PI * h * h * h);
    support = support_radius_over_h * h;
    support2 = support * support;
  }

  double W(double r) const {
    const double q = r * inv_h;
    if (q >= 2.0) return 0.0;
    const double t = 1.0 - 0.5 * q;
    const double t2 = t * t;
    return sigma * t2 * t2 * (2.0 * q + 1.0);
  }
  // dW/dr = sigma/h * (-5 q (1 - q/2)^3)
  double dW(double r) const {
    const double q = r * inv_h;
    if (q >= 2.0) return 0.0;
    const double t = 1.0 - 0.5 * q;
    return -5.0 * sigma * inv_h * q * t * t * t;
  }
  // (dW/dr)/r = -5 sigma / h^2 (1 - q/2)^3
  double F(double r) const {
    const double q = r * inv_h;
    if (q >= 2.0) return 0.0;
    const double t = 1.0 - 0.5 * q;
    return -5.0 * sigma * inv_h * inv_h * t * t * t;
  }
};

}  // namespace sph
