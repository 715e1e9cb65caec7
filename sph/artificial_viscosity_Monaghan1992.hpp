// SPDX-License-Identifier: GPL-2.0-or-later
//
// Monaghan's artificial viscosity (Monaghan 1992, "Smoothed particle
// hydrodynamics", Annu. Rev. Astron. Astrophys. 30), the pair pressure
//   Pi_ij = (-alpha c mu_ij + beta mu_ij^2) / rho_ij   for approaching pairs,
//   mu_ij = h v_ij . x_ij / (r_ij^2 + 0.01 h^2),  rho_ij = (rho_i + rho_j)/2,
// and Pi_ij = 0 for separating pairs (v_ij . x_ij >= 0). It enters the pair
// term as -Pi_ij I next to sigma_i/rho_i^2 + sigma_j/rho_j^2; its power
// m_i m_j Pi_ij v_ij . grad_i W_ij is dissipated (tallied by the pair loops).
#pragma once

#include <algorithm>

namespace sph {

struct ArtificialViscosityMonaghan1992 {
  double alpha_c = 0.0;  // alpha times the sound speed c
  double beta = 0.0;
  double h = 0.0;
  double eta2 = 0.0;  // 0.01 h^2: keeps mu finite for close pairs

  ArtificialViscosityMonaghan1992() = default;
  ArtificialViscosityMonaghan1992(double alpha, double beta_, double c, double h_)
      : alpha_c(alpha * c), beta(beta_), h(h_), eta2(0.01 * h_ * h_) {}

  // Pi_ij for a pair with v_ij . x_ij = vr, |x_ij|^2 = r2. Branch-free
  // (approaching and separating pairs are mixed at random, and a branch cost
  // about a quarter of the material pair loop): for a separating pair vr is
  // clipped to 0, so mu = 0 and Pi = -0 exactly, the same as skipping it.
  // mu (beta mu - alpha c) / rho_ij with mu = h ur / A, A = r^2 + eta^2, is
  // taken over one division, h ur (beta h ur - alpha c A) 2 / (A^2 (rho_i +
  // rho_j)): the same formula, rounded otherwise; 2 % fewer seconds a step
  // on the paper a = 2.0 column than two divisions.
  double Pi(double vr, double r2, double rho_i, double rho_j) const {
    const double ur = std::min(vr, 0.0);
    const double A = r2 + eta2;
    const double hu = h * ur;
    return hu * (beta * hu - alpha_c * A) * 2.0 / (A * A * (rho_i + rho_j));
  }
};

}  // namespace sph
