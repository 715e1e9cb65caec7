// SPDX-License-Identifier: GPL-2.0-or-later
//
// Artificial stress against the tensile instability (Gray, Monaghan and
// Swift 2001; Monaghan 2000 for fluids), as Bui et al. 2008 use it for
// cohesive soils.
//
// SPH with a bell-shaped kernel is unstable where the stress is tensile:
// particles under tension attract and clump in pairs (Swegle et al. 1995).
// The remedy adds to the pair term of the momentum equation a short-range
// repulsion that acts only along tensile principal directions:
//
//   dv_i/dt += sum_j m_j f_ij^n (R_i + R_j) . grad_i W_ij,
//   f_ij = W(r_ij) / W(dx),         n = W(0) / W(dx)
//
// where R_i is built in the principal frame of the stress sigma_i
// (eigenvalues s_a, unit eigenvectors e_a, tension positive):
//
//   R_i = sum_a r_a e_a (x) e_a,    r_a = -epsilon s_a / rho_i^2 if s_a > 0, else 0.
//
// f_ij is 1 at the lattice spacing and falls off quickly beyond it, so the
// term is a repulsion between particles closer than about dx that grows
// with the tension; a compressive state (every s_a <= 0, the granular
// column everywhere except at a cohesive free surface) gets R = 0 and the
// scheme is unchanged there. The exponent is n = W(0)/W(dx): 2.55 for the
// cubic spline at h = 1.2 dx.
//
// The force is not part of the continuum model: its work on the material
// is tallied (Solver::artificial_stress_work) so the energy budget still
// closes.
#pragma once

#include <Eigen/Eigenvalues>
#include <cmath>

namespace sph {

struct ArtificialStressGray2001 {
  double epsilon = 0.0;  // coefficient (sph.artificial_stress)
  double inv_W_dx = 0.0; // 1 / W(dx)
  double n = 0.0;        // W(0) / W(dx)

  template <class Kern>
  void setup(const Kern& kern, double eps, double dx) {
    epsilon = eps;
    const double w_dx = kern.W(dx);
    inv_W_dx = 1.0 / w_dx;
    n = kern.W(0.0) / w_dx;
  }

  // f_ij^n for a pair at distance r (kernel value w = W(r)).
  double factor(double w) const { return w > 0.0 ? std::exp(n * std::log(w * inv_W_dx)) : 0.0; }

  // Adds the artificial stress A = fn (R_i + R_j) of a pair to its summed
  // stress term S (Voigt order) and returns (A g) . w, the pair force's power
  // per m^2 for the velocity w it acts on.
  static double add_pair(double fn, const double* Ri, const double* Rj, const double g[3], const double w[3],
                         double S[6]) {
    const double axx = fn * (Ri[0] + Rj[0]), ayy = fn * (Ri[1] + Rj[1]), azz = fn * (Ri[2] + Rj[2]);
    const double axy = fn * (Ri[3] + Rj[3]), axz = fn * (Ri[4] + Rj[4]), ayz = fn * (Ri[5] + Rj[5]);
    S[0] += axx; S[1] += ayy; S[2] += azz;
    S[3] += axy; S[4] += axz; S[5] += ayz;
    return (axx * g[0] + axy * g[1] + axz * g[2]) * w[0] + (axy * g[0] + ayy * g[1] + ayz * g[2]) * w[1] +
           (axz * g[0] + ayz * g[1] + azz * g[2]) * w[2];
  }

  // R (xx, yy, zz, xy, xz, yz) of a particle with stress sig (same order)
  // and density rho. R = 0 unless a principal stress is tensile. Returns
  // whether R is non-zero.
  bool tensor(const double* sig, double rho, double* R) const {
    for (int c = 0; c < 6; ++c) R[c] = 0.0;
    // cheap exit for the common (compressive) state: no principal stress
    // is positive iff -sigma is positive semidefinite, i.e. all its
    // principal minors are >= 0 (diagonal, the three 2 x 2, determinant)
    const double a = -sig[0], b = -sig[1], c = -sig[2], d = -sig[3], e = -sig[4], f = -sig[5];
    if (a >= 0 && b >= 0 && c >= 0 && a * b - d * d >= 0 && a * c - e * e >= 0 && b * c - f * f >= 0 &&
        a * (b * c - f * f) - d * (d * c - f * e) + e * (d * f - b * e) >= 0)
      return false;
    Eigen::Matrix3d S;
    S << sig[0], sig[3], sig[4],
         sig[3], sig[1], sig[5],
         sig[4], sig[5], sig[2];
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es;
    es.computeDirect(S);
    const Eigen::Vector3d s = es.eigenvalues();
    const Eigen::Matrix3d& Q = es.eigenvectors();
    const double k = -epsilon / (rho * rho);
    bool any = false;
    for (int i = 0; i < 3; ++i) {
      if (s[i] <= 0.0) continue;
      any = true;
      const double r = k * s[i];
      const double ex = Q(0, i), ey = Q(1, i), ez = Q(2, i);
      R[0] += r * ex * ex;
      R[1] += r * ey * ey;
      R[2] += r * ez * ez;
      R[3] += r * ex * ey;
      R[4] += r * ex * ez;
      R[5] += r * ey * ez;
    }
    return any;
  }
};

}  // namespace sph
