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

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>

#include "sph/artificial_stress_Gray2001.hpp"
#include "sph/artificial_viscosity_Monaghan1992.hpp"
#include "sph/pair_record.hpp"

namespace sph {

// The arrays of one stage (predictor or corrector) that the pair functions
// read. Material: positions P and the pair records rec (pair_record.hpp:
// position, velocity, density, 1/rho, sigma/rho^2). Extras (mirrors [0, nm), then wall particles): positions ep,
// velocities ev, densities erho, 1/rho einv, sigma/rho^2 of the mirrors esr2,
// -p/rho^2 of the wall particles wq, wall normals wn. Artificial stress R of
// the material and the mirrors, and whether it is non-zero (tens).
struct StageView {
  const double *P = nullptr, *rec = nullptr;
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
    using MR = MaterialRecord;
    const double* r = s.rec + kRecord * i;
    for (int d = 0; d < 3; ++d) {
      x[d] = r[MR::x + d];
      v[d] = r[MR::v + d];
    }
    rho = r[MR::rho];
    inv_rho = r[MR::inv_rho];
    for (int c = 0; c < 6; ++c) T[c] = r[MR::sr2 + c];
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

// The same for a row of j's buffer in the scatter of material_pairs (pass
// 3), in two 4-lane vectors and one scalar: the same operations on every
// element (c u_a, then its product with g_b subtracted), so the same bits
// (tests/sph/test_methods.cpp). The pair loop's file is compiled without SLP
// vectorization, so this is written out: 4.6 % fewer seconds a step on the
// paper a = 2.0 column than element by element. The element-wise form stays
// for sums that live in registers (the mirror pairs' ri.l: 1.7 % slower
// through this one).
inline void add_velocity_gradient_row(double* L, double c, const double u[3], const double g[3]) {
  typedef double v4 __attribute__((vector_size(32)));
  const double cu0 = c * u[0], cu1 = c * u[1], cu2 = c * u[2];
  const v4 U0 = {cu0, cu0, cu0, cu1}, G0 = {g[0], g[1], g[2], g[0]};
  const v4 U1 = {cu1, cu1, cu2, cu2}, G1 = {g[1], g[2], g[0], g[1]};
  v4 L0, L1;
  std::memcpy(&L0, L, sizeof L0);
  std::memcpy(&L1, L + 4, sizeof L1);
  L0 -= U0 * G0;
  L1 -= U1 * G1;
  std::memcpy(L, &L0, sizeof L0);
  std::memcpy(L + 4, &L1, sizeof L1);
  L[8] -= cu2 * g[2];
}

// Where one part's pairs add the rate rows of their particles
// (pair_loop.cpp): a row below `split` into the part's own buffers (acc,
// drho, L), to be added to the other parts' in part order; a row from
// split on, which no earlier part writes, straight into part 0's buffers
// (acc0, drho0, L0), where the sums end. Part 0 has split = 0 and its own
// buffers are part 0's.
struct RateRows {
  double *acc, *drho, *L, *acc0, *drho0, *L0;
  long split;
  double* a(long j) const { return (j < split ? acc : acc0) + 3 * j; }
  double* d(long j) const { return (j < split ? drho : drho0) + j; }
  double* l(long j) const { return (j < split ? L : L0) + 9 * j; }
};

// The vectorised pair loops (material_pairs, and wall_pairs of
// dynamic_boundary_Crespo2007.hpp) take a particle's list in blocks of
// kPairBlock neighbours and SIMD vectors of kPairLanes.
constexpr int kPairBlock = 64, kPairLanes = 8;

// Their first pass: of the neighbours nb[0, count) (count <= kPairBlock),
// those whose positions (pos, three per particle) are within the squared
// support supp2 of (xi, yi, zi), in list order, into jj; returns their
// number. Branch-free: about a quarter of the listed pairs are in the
// skin, at random, and a branch on it would be mispredicted as often.
[[gnu::always_inline]] inline int within_support(const double* pos, double xi, double yi, double zi, double supp2,
                                                 const int* nb, int count, int* jj) {
  int n = 0;
  for (int k = 0; k < count; ++k) {
    const int j = nb[k];
    const double dx = xi - pos[3 * j], dy = yi - pos[3 * j + 1], dz = zi - pos[3 * j + 2];
    jj[n] = j;
    n += (dx * dx + dy * dy + dz * dz < supp2) ? 1 : 0;
  }
  return n;
}

// The material pairs of particle i (its half list nb[0, count), j > i):
// adds the pair terms to i's sums ri and to j's rows (rows: the part's
// buffers or part 0's). The list is taken in blocks of kPairBlock neighbours,
// each in three passes:
//   1. the neighbours within the support, in list order (branch-free: a
//      quarter of the listed pairs are in the skin, at random); 1b. their
//      records (pair_record.hpp) transposed into columns;
//   2. the pair terms of those neighbours, vectorised across them (`omp
//      simd`, kPairLanes lanes; i's sums are lane sums, added to ri once per
//      block, so they are summed in another order than pair by pair: the
//      results differ from a scalar loop's in round-off);
//   3. j's rows, one neighbour after the other (a scatter: the rows of a
//      block are distinct, but scattered stores do not vectorise well
//      across neighbours; within a row, j's nine velocity-gradient entries
//      are updated in vector lanes, add_velocity_gradient_row).
// Measured on the paper a = 2.0 column (one thread, 2026-12-21): 7 % fewer
// seconds a step than the scalar loop; gathers (-mtune-ctrl=use_gather)
// were 7 % slower than the compiler's element-wise loads, and copying j's
// data into columns in pass 1 element by element was 14 % slower; copied
// as whole records and transposed in registers (pass 1b), 12 % faster
// (pair_record.hpp).
// The artificial stress, where there is tension (rare in a granular
// column), is added in pass 3: the force is linear in the stress sum S, so
// its part m (f^n (R_i + R_j)) g is added to the force of pass 2.
template <class Kern, bool AV, bool AS, bool Powers>
[[gnu::always_inline]] inline void material_pairs(const Kern kern, const ArtificialViscosityMonaghan1992 av,
                           const ArtificialStressGray2001& as, const StageView s, long i, const ParticleI pi,
                           const int* nb, int count, RatesI& ri, const RateRows rows, StagePowers& pw) {
  const double m = s.m;
  const double mi = m * pi.inv_rho;  // m_i / rho_i, the coefficient of j's velocity gradient
  // array bases as locals (the vectoriser does not take them through the
  // by-value view)
  const double* const P = s.P;
  const double supp2 = s.supp2;
  int jj[kPairBlock + kPairLanes];
  double bf[3][kPairBlock + kPairLanes], bu[3][kPairBlock + kPairLanes], bg[3][kPairBlock + kPairLanes];
  double bdr[kPairBlock + kPairLanes], br[kPairBlock + kPairLanes], bc[kPairBlock + kPairLanes];
  for (int k0 = 0; k0 < count; k0 += kPairBlock) {
    const int kn = std::min(kPairBlock, count - k0);
    // 1. within the support
    const int n = within_support(P, pi.x[0], pi.x[1], pi.x[2], supp2, nb + k0, kn, jj);
    // padded to whole SIMD vectors with i itself: x_ii = 0 and v_ii = 0
    // give g = 0, u = 0 and Pi = 0, so its terms are exact zeros (no
    // scalar remainder loop); pass 3 takes the n real ones
    const int n_padded = (n + kPairLanes - 1) / kPairLanes * kPairLanes;
    for (int k = n; k < n_padded; ++k) jj[k] = static_cast<int>(i);
    // 1b. their records as columns (pair_record.hpp)
    using MR = MaterialRecord;
    constexpr int kCol = kPairBlock + kPairLanes;
    alignas(64) double col[MR::used][kCol];
    gather_columns<MR::used>(s.rec, jj, 0, n_padded, &col[0][0], kCol);
    // 2. the pair terms (the operations of PairGeometry, stress_force and
    // add_velocity_gradient, in their order)
    double a0 = 0, a1 = 0, a2 = 0, dr = 0, pav = 0;
#pragma omp simd simdlen(kPairLanes) reduction(+ : a0, a1, a2, dr, pav)
    for (int k = 0; k < n_padded; ++k) {
      const double d0 = pi.x[0] - col[MR::x][k], d1 = pi.x[1] - col[MR::x + 1][k], d2 = pi.x[2] - col[MR::x + 2][k];
      const double r2 = d0 * d0 + d1 * d1 + d2 * d2;
      const double r = std::sqrt(r2);
      const double F = kern.F(r);
      const double g0 = F * d0, g1 = F * d1, g2 = F * d2;
      const double u0 = pi.v[0] - col[MR::v][k], u1 = pi.v[1] - col[MR::v + 1][k], u2 = pi.v[2] - col[MR::v + 2][k];
      const double ug = u0 * g0 + u1 * g1 + u2 * g2;
      double S0 = pi.T[0] + col[MR::sr2][k], S1 = pi.T[1] + col[MR::sr2 + 1][k], S2 = pi.T[2] + col[MR::sr2 + 2][k];
      const double S3 = pi.T[3] + col[MR::sr2 + 3][k], S4 = pi.T[4] + col[MR::sr2 + 4][k],
                   S5 = pi.T[5] + col[MR::sr2 + 5][k];
      if constexpr (AV) {
        const double Pi = av.Pi(u0 * d0 + u1 * d1 + u2 * d2, r2, pi.rho, col[MR::rho][k]);
        S0 -= Pi;
        S1 -= Pi;
        S2 -= Pi;
        if constexpr (Powers) pav += m * m * Pi * ug;
      }
      const double f0 = m * (S0 * g0 + S3 * g1 + S4 * g2);
      const double f1 = m * (S3 * g0 + S1 * g1 + S5 * g2);
      const double f2 = m * (S4 * g0 + S5 * g1 + S2 * g2);
      a0 += f0;
      a1 += f1;
      a2 += f2;
      dr += m * ug;
      bc[k] = m * col[MR::inv_rho][k];
      bf[0][k] = f0; bf[1][k] = f1; bf[2][k] = f2;
      bu[0][k] = u0; bu[1][k] = u1; bu[2][k] = u2;
      bg[0][k] = g0; bg[1][k] = g1; bg[2][k] = g2;
      bdr[k] = m * ug;
      if constexpr (AS) br[k] = r;
    }
    // 2b. i's velocity gradient from the block's terms, in lanes of its own:
    // the same lane sums as in pass 2, so the same bits, with 9 fewer sums
    // live there (its 14, two 256-bit registers each at 8 lanes, had
    // spilled to the stack): 4 % fewer seconds a step on the paper a = 2.0
    // column, one thread. (Written here and again in wall_pairs: the loop as
    // one always-inline function for both was laid out by GCC 12 2.5 %
    // slower, 2.10 - 2.11 s against 2.05 - 2.06 s per 300 steps, 2026-12-24,
    // the same bits.)
    double l0 = 0, l1 = 0, l2 = 0, l3 = 0, l4 = 0, l5 = 0, l6 = 0, l7 = 0, l8 = 0;
#pragma omp simd simdlen(kPairLanes) reduction(+ : l0, l1, l2, l3, l4, l5, l6, l7, l8)
    for (int k = 0; k < n_padded; ++k) {
      const double c = bc[k];
      const double u0 = bu[0][k], u1 = bu[1][k], u2 = bu[2][k];
      const double g0 = bg[0][k], g1 = bg[1][k], g2 = bg[2][k];
      l0 -= c * u0 * g0; l1 -= c * u0 * g1; l2 -= c * u0 * g2;
      l3 -= c * u1 * g0; l4 -= c * u1 * g1; l5 -= c * u1 * g2;
      l6 -= c * u2 * g0; l7 -= c * u2 * g1; l8 -= c * u2 * g2;
    }
    ri.a[0] += a0; ri.a[1] += a1; ri.a[2] += a2;
    ri.dr += dr;
    ri.l[0] += l0; ri.l[1] += l1; ri.l[2] += l2;
    ri.l[3] += l3; ri.l[4] += l4; ri.l[5] += l5;
    ri.l[6] += l6; ri.l[7] += l7; ri.l[8] += l8;
    pw.av += pav;
    // 3. j's rows
    for (int k = 0; k < n; ++k) {
      const int j = jj[k];
      double f[3] = {bf[0][k], bf[1][k], bf[2][k]};
      const double u[3] = {bu[0][k], bu[1][k], bu[2][k]};
      const double g[3] = {bg[0][k], bg[1][k], bg[2][k]};
      if (AS && (s.astens[i] | s.astens[j])) {
        // its power on the pair: m (a_i . v_i) m + m (a_j . v_j) m = m^2 (A g) . u
        double SA[6] = {0, 0, 0, 0, 0, 0};
        const double p_as = as.add_pair(as.factor(kern.W(br[k])), s.asR + 6 * i, s.asR + 6 * j, g, u, SA);
        if constexpr (Powers) pw.as += m * m * p_as;
        double fa[3];
        stress_force(m, SA, g, fa);
        for (int d = 0; d < 3; ++d) {
          f[d] += fa[d];
          ri.a[d] += fa[d];
        }
      }
      double* const aj = rows.a(j);
      for (int d = 0; d < 3; ++d) aj[d] -= f[d];
      *rows.d(j) += bdr[k];
      add_velocity_gradient_row(rows.l(j), mi, u, g);
    }
  }
}

}  // namespace sph
