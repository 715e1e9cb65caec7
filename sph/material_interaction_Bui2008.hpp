// SPDX-License-Identifier: GPL-2.0-or-later
//
// The SPH interaction of two material particles i, j (Bui et al. 2008, the
// seed's Eqs. 1-2), with W_ij the kernel and grad_i W_ij = F(r) x_ij:
//   continuity  d rho_i/dt += m_j v_ij . grad_i W_ij                       (Eq. 1)
//   momentum    d v_i/dt   += m_j (sigma_i/rho_i^2 + sigma_j/rho_j^2 - Pi_ij I) grad_i W_ij
//                                                                           (Eq. 2)
//   velocity gradient  L_i -= (m_j/rho_j) v_ij (x) grad_i W_ij   (for the stress rate)
// Pi_ij: artificial_viscosity_Monaghan1992.hpp; the optional artificial
// stress f_ij^n (R_i + R_j) joins the stress sum (artificial_stress_Gray2001.hpp).
// Each pair is visited once and acts on both particles (equal and opposite
// forces). The same building blocks (pair geometry, stress force, velocity
// gradient) serve the boundary pairs of ghost_base_Bui2008.hpp and
// dynamic_boundary_Crespo2007.hpp. Everything here is inline: the pair loop
// (pair_loop.cpp) composes these functions, per feature set, into one loop at
// compile time. The views, the kernel and the viscosity are taken by value:
// copies local to the loop, which the compiler keeps in registers (through a
// reference, every store into the rate buffers could alias them).
#pragma once

#include <cmath>
#include <cstdint>

#include "sph/artificial_stress_Gray2001.hpp"
#include "sph/artificial_viscosity_Monaghan1992.hpp"

namespace sph {

// The arrays of one stage (predictor or corrector) that the pair functions
// read. Material: positions P, velocities V, densities R, sigma/rho^2 sr2,
// 1/rho inv_rho. Extras (mirrors [0, nm), then wall particles): positions ep,
// velocities ev, densities erho, 1/rho einv, sigma/rho^2 of the mirrors esr2,
// -p/rho^2 of the wall particles wq, wall normals wn. Artificial stress R of
// the material and the mirrors, and whether it is non-zero (tens).
struct StageView {
  const double *P = nullptr, *V = nullptr, *R = nullptr, *sr2 = nullptr, *inv_rho = nullptr;
  const double *ep = nullptr, *ev = nullptr, *erho = nullptr, *einv = nullptr, *esr2 = nullptr;
  const double *wq = nullptr, *wn = nullptr;
  const double *asR = nullptr, *easR = nullptr;
  const uint8_t *astens = nullptr, *eastens = nullptr;
  long nm = 0;         // number of mirrors (the first wall particle's extra index)
  double m = 0;        // particle mass
  double supp2 = 0;    // squared kernel support
};

// Particle i as its pairs see it.
struct ParticleI {
  double x[3], v[3], rho, inv_rho, T[6];  // T = sigma_i / rho_i^2
  ParticleI(const StageView& s, long i) {
    for (int d = 0; d < 3; ++d) {
      x[d] = s.P[3 * i + d];
      v[d] = s.V[3 * i + d];
    }
    rho = s.R[i];
    inv_rho = s.inv_rho[i];
    for (int c = 0; c < 6; ++c) T[c] = s.sr2[6 * i + c];
  }
};

// The rates of particle i summed over its pairs: acceleration a, density
// rate dr, velocity gradient l (row-major).
struct RatesI {
  double a[3] = {0, 0, 0};
  double dr = 0;
  double l[9] = {0, 0, 0, 0, 0, 0, 0, 0, 0};
};

// Per-thread stage sums of the energy tallies (powers, W) and the base force.
struct StagePowers {
  double av = 0;         // artificial viscosity dissipation
  double wall = 0;       // work of the cylinder's wall particles
  double mirror_fz = 0;  // vertical force of the mirrors (per unit mass)
  double mirror = 0;     // work of the mirrors (base)
  double as = 0;         // work of the artificial stress
};

// x_ij, r_ij and grad_i W_ij of a pair; false when beyond the support.
struct PairGeometry {
  double d[3], r2, r, g[3];
  template <class Kern>
  bool set(const Kern& kern, const double* xi, const double* xj, double supp2) {
    d[0] = xi[0] - xj[0];
    d[1] = xi[1] - xj[1];
    d[2] = xi[2] - xj[2];
    r2 = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
    if (r2 >= supp2) return false;
    r = std::sqrt(r2);
    const double F = kern.F(r);
    g[0] = F * d[0];
    g[1] = F * d[1];
    g[2] = F * d[2];
    return true;
  }
};

inline double dot3(const double a[3], const double b[3]) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

// S = T_i + T_j (Voigt order xx, yy, zz, xy, xz, yz).
inline void stress_sum(const double* Ti, const double* Tj, double S[6]) {
  for (int c = 0; c < 6; ++c) S[c] = Ti[c] + Tj[c];
}

// f = m S g (S symmetric, Voigt order).
inline void stress_force(double m, const double S[6], const double g[3], double f[3]) {
  f[0] = m * (S[0] * g[0] + S[3] * g[1] + S[4] * g[2]);
  f[1] = m * (S[3] * g[0] + S[1] * g[1] + S[5] * g[2]);
  f[2] = m * (S[4] * g[0] + S[5] * g[1] + S[2] * g[2]);
}

// L -= c u (x) g, c = m_j / rho_j.
inline void add_velocity_gradient(double* L, double c, const double u[3], const double g[3]) {
  L[0] -= c * u[0] * g[0]; L[1] -= c * u[0] * g[1]; L[2] -= c * u[0] * g[2];
  L[3] -= c * u[1] * g[0]; L[4] -= c * u[1] * g[1]; L[5] -= c * u[1] * g[2];
  L[6] -= c * u[2] * g[0]; L[7] -= c * u[2] * g[1]; L[8] -= c * u[2] * g[2];
}

// The material pairs of particle i (its half list nb[0, count), j > i):
// adds the pair terms to i's sums ri and to j's rows of the thread's
// buffers acc, drho, L.
template <class Kern, bool AV, bool AS>
[[gnu::always_inline]] inline void material_pairs(const Kern kern, const ArtificialViscosityMonaghan1992 av,
                           const ArtificialStressGray2001& as, const StageView s, long i, const ParticleI pi,
                           const int* nb, int count, RatesI& ri, double* acc, double* drho, double* L,
                           StagePowers& pw) {
  const double m = s.m;
  for (int k = 0; k < count; ++k) {
    const int j = nb[k];
    PairGeometry q;
    if (!q.set(kern, pi.x, s.P + 3 * j, s.supp2)) continue;
    const double u[3] = {pi.v[0] - s.V[3 * j], pi.v[1] - s.V[3 * j + 1], pi.v[2] - s.V[3 * j + 2]};
    const double ug = dot3(u, q.g);
    double S[6];
    stress_sum(pi.T, s.sr2 + 6 * j, S);
    if (AS && (s.astens[i] | s.astens[j])) {  // only where there is tension (rare in a granular column)
      // its power on the pair: m (a_i . v_i) m + m (a_j . v_j) m = m^2 (A g) . u
      pw.as += m * m * as.add_pair(as.factor(kern.W(q.r)), s.asR + 6 * i, s.asR + 6 * j, q.g, u, S);
    }
    if constexpr (AV) {
      const double Pi = av.Pi(dot3(u, q.d), q.r2, pi.rho, s.R[j]);
      S[0] -= Pi;
      S[1] -= Pi;
      S[2] -= Pi;
      pw.av += m * m * Pi * ug;
    }
    double f[3];
    stress_force(m, S, q.g, f);
    for (int d = 0; d < 3; ++d) {
      ri.a[d] += f[d];
      acc[3 * j + d] -= f[d];
    }
    ri.dr += m * ug;
    drho[j] += m * ug;
    add_velocity_gradient(ri.l, m * s.inv_rho[j], u, q.g);
    add_velocity_gradient(L + 9 * j, m * pi.inv_rho, u, q.g);
  }
}

}  // namespace sph
