// SPDX-License-Identifier: GPL-2.0-or-later
//
// The pair loop of the linear spring-dashpot law, written once for both
// engines. Over a half neighbour list (newton_pair off in LIGGGHTS, on or
// off in LAMMPS), for every pair that touches: the contact kinematics once
// (unit normal, overlap, relative velocity, lever arms to the contact
// point, effective mass), the law (contact/linear_spring_dashpot.hpp) with
// its history and tallies, and the force and torque on both grains. A pair
// that has come apart loses its history.
//
// Each engine's pair style (liggghts_plugin/liggghts/pair_gran_lsd.cpp,
// liggghts_plugin/lammps/pair_gran_lsd.cpp) only fills a PairLoopView with
// its own arrays and conventions and hands over its virial tally; the
// arithmetic is this file's, so both engines do the same operations in the
// same order.
#pragma once

#include <cmath>

#include "contact/linear_spring_dashpot.hpp"
#include "contact/rolling_resistance_epsd_ai2011.hpp"

namespace collapse {
namespace contact {

// What the loop reads and writes, as the engine holds it.
struct PairLoopView {
  // per atom: the vectors as flat blocks, atom i's at [3 i, 3 i + 3) (one
  // load fewer per access than the engines' row pointers)
  const double* x = nullptr;
  const double* v = nullptr;
  double* f = nullptr;
  const double* omega = nullptr;
  double* torque = nullptr;
  const double* radius = nullptr;
  const double* rmass = nullptr;          // per-atom mass; nullptr: mass[type]
  const double* mass = nullptr;           // per type
  const int* type = nullptr;
  const double* mass_override = nullptr;  // a value > 0 replaces the mass (LIGGGHTS' rigid bodies); may be nullptr
  const int* mask = nullptr;
  int freeze_bit = 0;                     // a frozen grain counts as infinitely heavy
  int nlocal = 0;
  bool newton_pair = false;
  // the half neighbour list; the engine's NEIGHMASK strips its special bits
  int inum = 0;
  const int* ilist = nullptr;
  const int* numneigh = nullptr;
  int* const* firstneigh = nullptr;
  int neighmask = 0;
  // contact flags and history per i (nullptr: none); the history of the
  // jj-th neighbour of i is history[i][stride jj + offset], `size` values
  int* const* contact_flag = nullptr;
  double* const* history = nullptr;
  int stride = 0, offset = 0, size = 0;
  // a pair out of contact: clear its history (and flag) only when its flag
  // was set (LIGGGHTS' fix contacthistory), or always (LAMMPS' touch array)
  bool clear_only_flagged = false;
  bool keep_history = false;  // LIGGGHTS' option: a pair out of contact keeps its history
  bool lever_contact = true;  // lever arm r - delta/2 (else r)
  bool apply = true;          // add forces and torques (LIGGGHTS' computeflag)
  bool update_history = true;
  double dt = 0;
  bool virial = false;        // call the engine's virial tally
};

namespace pair_loop_detail {

// The kinematics of the touching pair (i, j) at centre distance r.
inline void kinematics(const PairLoopView& d, int i, int j, double delx, double dely, double delz, double r,
                       double radsum, ContactKinematics& k) {
  const double rinv = 1.0 / r;
  k.en[0] = delx * rinv;
  k.en[1] = dely * rinv;
  k.en[2] = delz * rinv;
  k.deltan = radsum - r;
  k.vrel[0] = d.v[3 * i] - d.v[3 * j];
  k.vrel[1] = d.v[3 * i + 1] - d.v[3 * j + 1];
  k.vrel[2] = d.v[3 * i + 2] - d.v[3 * j + 2];
  k.omega_i[0] = d.omega[3 * i]; k.omega_i[1] = d.omega[3 * i + 1]; k.omega_i[2] = d.omega[3 * i + 2];
  k.omega_j[0] = d.omega[3 * j]; k.omega_j[1] = d.omega[3 * j + 1]; k.omega_j[2] = d.omega[3 * j + 2];
  if (d.lever_contact) {
    k.cri = d.radius[i] - 0.5 * k.deltan;
    k.crj = d.radius[j] - 0.5 * k.deltan;
  } else {
    k.cri = d.radius[i];
    k.crj = d.radius[j];
  }
}

// The grains' masses, the engine's way (per atom or per type, overridden by
// rigid bodies).
inline void masses(const PairLoopView& d, int i, int j, double& mi, double& mj) {
  if (d.rmass) { mi = d.rmass[i]; mj = d.rmass[j]; }
  else { mi = d.mass[d.type[i]]; mj = d.mass[d.type[j]]; }
  if (d.mass_override) {
    if (d.mass_override[i] > 0.0) mi = d.mass_override[i];
    if (d.mass_override[j] > 0.0) mj = d.mass_override[j];
  }
}

// Force and torque on i, and on j when this process owns its update.
inline void add_forces(const PairLoopView& d, int i, int j, bool owns_j, const ContactResult& res) {
  double* const fi = d.f + 3 * i;
  double* const ti = d.torque + 3 * i;
  fi[0] += res.F[0];
  fi[1] += res.F[1];
  fi[2] += res.F[2];
  ti[0] += res.torque_i[0];
  ti[1] += res.torque_i[1];
  ti[2] += res.torque_i[2];
  if (!owns_j) return;
  double* const fj = d.f + 3 * j;
  double* const tj = d.torque + 3 * j;
  fj[0] -= res.F[0];
  fj[1] -= res.F[1];
  fj[2] -= res.F[2];
  tj[0] += res.torque_j[0];
  tj[1] += res.torque_j[1];
  tj[2] += res.torque_j[2];
}

}  // namespace pair_loop_detail

namespace pair_loop_detail {

// The neighbours of i taken at a time (pair_loop_detail::loop).
constexpr int kBlock = 64;

// The loop, with the rolling resistance compiled in (Rolling) or out.
template <bool Rolling, class Tally, class VirialTally>
void loop(const PairLoopView& d, const LinearSpringDashpot& law, Tally& tally, VirialTally& tally_virial) {
  namespace pl = pair_loop_detail;
  double cached_meff = -1, cached_gamma = 0;
  ContactKinematics k;
  ContactResult res;
  constexpr bool rolling = Rolling;
  double cached_ri = -1, cached_rj = -1, cached_mi = -1, cached_mj = -1;  // of k.rolling
  const double* const x = d.x;

  for (int ii = 0; ii < d.inum; ii++) {
    const int i = d.ilist[ii];
    const double xi = x[3 * i], yi = x[3 * i + 1], zi = x[3 * i + 2];
    const double radi = d.radius[i];
    int* const cflags = d.contact_flag ? d.contact_flag[i] : nullptr;
    double* const hist = d.history ? d.history[i] : nullptr;
    const int* const jlist = d.firstneigh[i];
    const int jnum = d.numneigh[i];

    // i's list in blocks of kBlock neighbours, each in two passes:
    //   1. which neighbours touch, without a branch (in the packed column
    //      two in three do, in no order a branch predictor could learn), and
    //      the history of those that do not cleared;
    //   2. the touching ones' contacts, in list order.
    // The same operations on the same values as one pass would do, in the
    // same order for every force and history: bit-identical.
    for (int jj0 = 0; jj0 < jnum; jj0 += kBlock) {
      const int kn = jnum - jj0 < kBlock ? jnum - jj0 : kBlock;
      int touching[kBlock], apart[kBlock];
      double bdel[3][kBlock], brsq[kBlock];
      int nt = 0, na = 0;
      for (int q = 0; q < kn; ++q) {
        const int jj = jj0 + q;
        const int j = jlist[jj] & d.neighmask;
        const double dx = xi - x[3 * j], dy = yi - x[3 * j + 1], dz = zi - x[3 * j + 2];
        const double rsq = dx * dx + dy * dy + dz * dz;
        const double radsum = radi + d.radius[j];
        const int apart_now = rsq >= radsum * radsum;
        bdel[0][nt] = dx;
        bdel[1][nt] = dy;
        bdel[2][nt] = dz;
        brsq[nt] = rsq;
        touching[nt] = jj;
        apart[na] = jj;
        nt += 1 - apart_now;
        na += apart_now;
      }
      // apart: the pair forgets its history
      if (!d.keep_history && cflags) {
        for (int q = 0; q < na; ++q) {
          const int jj = apart[q];
          if (cflags[jj] || !d.clear_only_flagged) {
            cflags[jj] = 0;
            double* const shear = &hist[d.stride * jj + d.offset];
            for (int c = 0; c < d.size; ++c) shear[c] = 0.0;
          }
        }
      }
      // 2. the contacts
      for (int q = 0; q < nt; ++q) {
        const int jj = touching[q];
        const int j = jlist[jj] & d.neighmask;
        const double delx = bdel[0][q], dely = bdel[1][q], delz = bdel[2][q];
        const double rsq = brsq[q];
        const double radj = d.radius[j];
        const double radsum = radi + radj;
        double* const shear = hist ? &hist[d.stride * jj + d.offset] : nullptr;
        if (cflags) cflags[jj] = 1;

        pl::kinematics(d, i, j, delx, dely, delz, std::sqrt(rsq), radsum, k);
        double mi, mj;
        pl::masses(d, i, j, mi, mj);
        double meff = mi * mj / (mi + mj);
        if (d.mask[i] & d.freeze_bit) meff = mj;
        if (d.mask[j] & d.freeze_bit) meff = mi;
        k.meff = meff;
        if (rolling && (radi != cached_ri || radj != cached_rj || mi != cached_mi || mj != cached_mj)) {
          cached_ri = radi, cached_rj = radj, cached_mi = mi, cached_mj = mj;
          k.rolling = law.rolling.constants(law.normal.kn, radi * radj / radsum, rolling_inertia(mi, radi, mj, radj));
        }
        if (meff != cached_meff) {
          cached_meff = meff;
          cached_gamma = law.damping.gamma(meff);
        }

        // a pair across a process boundary with newton off is computed on both
        const bool owns_j = d.newton_pair || j < d.nlocal;
        law.template compute<Tally, Rolling>(k, cached_gamma, shear, d.dt, d.update_history, res, tally,
                                             owns_j ? 1.0 : 0.5);
        if (d.apply) pl::add_forces(d, i, j, owns_j, res);
        if (d.virial) tally_virial(i, j, res.F, delx, dely, delz);
      }
    }
  }
}

}  // namespace pair_loop_detail

// `tally_virial(i, j, F, delx, dely, delz)` is the engine's ev_tally_xyz.
// A law without rolling resistance runs the loop that has none compiled in.
template <class Tally, class VirialTally>
void pair_loop(const PairLoopView& d, const LinearSpringDashpot& law, Tally& tally, VirialTally&& tally_virial) {
  if (law.rolling.enabled) pair_loop_detail::loop<true>(d, law, tally, tally_virial);
  else pair_loop_detail::loop<false>(d, law, tally, tally_virial);
}

}  // namespace contact
}  // namespace collapse
