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

// What a pass saw of its list: neighbours visited and pairs that touched.
struct PairLoopStats {
  long neighbours = 0, touching = 0;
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

// The neighbours of i taken at a time by the split traversal.
constexpr int kBlock = 64;

// The loop, with the rolling resistance compiled in (Rolling) or out, and
// one of two traversals of i's list (Split), which do the same operations
// on the same values in the same order for every force and history (the
// choice changes no bit, only the time):
//   - in one pass (Split = false): each neighbour tested and, if it
//     touches, its contact computed; a pair apart forgets its history. The
//     branch on "touches" is predicted well when nearly all neighbours touch
//     or nearly none do (bench_dem's fcc block: none);
//   - in blocks of kBlock neighbours, two passes each (Split = true):
//     1. which neighbours touch, without a branch (their distance vectors
//        kept for pass 2), and which of those that do not must forget their
//        history (a contact that has just opened, rare; with LAMMPS' touch
//        array, which is cleared always, every one); their histories
//        cleared;
//     2. the touching ones' contacts, in list order.
//     In the packed column about half the neighbours touch (49 % of the
//     half list as the paper a = 2.0 column starts to collapse), in no
//     order a predictor could learn.
// Returns the neighbours and the touching pairs seen, from which
// pair_loop chooses the next pass's traversal.
template <bool Rolling, bool Split, class Tally, class VirialTally>
[[gnu::noinline]] PairLoopStats loop(const PairLoopView& d, const LinearSpringDashpot& law, Tally& tally,
                   VirialTally& tally_virial) {
  namespace pl = pair_loop_detail;
  double cached_meff = -1, cached_gamma = 0;
  ContactKinematics k;
  ContactResult res;
  constexpr bool rolling = Rolling;
  double cached_ri = -1, cached_rj = -1, cached_mi = -1, cached_mj = -1;  // of k.rolling
  const double* const x = d.x;
  PairLoopStats stats;
  // which pairs apart forget their history: none when the engine keeps it
  // or has no flags; else those flagged in contact (LIGGGHTS), or all
  // (LAMMPS' touch array, clear_only_flagged = false)
  const int may_clear = !d.keep_history && d.contact_flag ? 1 : 0;
  const int clear_all = d.clear_only_flagged ? 0 : 1;

  for (int ii = 0; ii < d.inum; ii++) {
    const int i = d.ilist[ii];
    const double xi = x[3 * i], yi = x[3 * i + 1], zi = x[3 * i + 2];
    const double radi = d.radius[i];
    int* const cflags = d.contact_flag ? d.contact_flag[i] : nullptr;
    double* const hist = d.history ? d.history[i] : nullptr;
    const int* const jlist = d.firstneigh[i];
    const int jnum = d.numneigh[i];
    stats.neighbours += jnum;

    // the contact of the touching pair (i, j), the jj-th neighbour of i
    auto contact = [&](int jj, int j, double delx, double dely, double delz, double rsq) __attribute__((always_inline)) {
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
    };
    // whether the jj-th neighbour, apart, must forget (0 or 1, no branch)
    auto must_forget = [&](int jj) __attribute__((always_inline)) {
      return may_clear ? (cflags[jj] != 0) | clear_all : 0;
    };
    // the history of the jj-th neighbour, apart, forgotten
    auto forget = [&](int jj) __attribute__((always_inline)) {
      cflags[jj] = 0;
      double* const shear = &hist[d.stride * jj + d.offset];
      for (int c = 0; c < d.size; ++c) shear[c] = 0.0;
    };

    if constexpr (!Split) {
      for (int jj = 0; jj < jnum; jj++) {
        const int j = jlist[jj] & d.neighmask;
        const double delx = xi - x[3 * j], dely = yi - x[3 * j + 1], delz = zi - x[3 * j + 2];
        const double rsq = delx * delx + dely * dely + delz * delz;
        const double radsum = radi + d.radius[j];
        if (rsq >= radsum * radsum) {  // apart: the pair forgets its history
          if (must_forget(jj)) forget(jj);
          continue;
        }
        ++stats.touching;
        contact(jj, j, delx, dely, delz, rsq);
      }
    } else {
      for (int jj0 = 0; jj0 < jnum; jj0 += kBlock) {
        const int kn = jnum - jj0 < kBlock ? jnum - jj0 : kBlock;
        int touching[kBlock], forgotten[kBlock];
        double bdel[3][kBlock], brsq[kBlock];
        int nt = 0, nf = 0;
        // 1. which touch; which of the others forget
        for (int q = 0; q < kn; ++q) {
          const int jj = jj0 + q;
          const int j = jlist[jj] & d.neighmask;
          const double dx = xi - x[3 * j], dy = yi - x[3 * j + 1], dz = zi - x[3 * j + 2];
          const double rsq = dx * dx + dy * dy + dz * dz;
          const double radsum = radi + d.radius[j];
          const int apart = rsq >= radsum * radsum;
          const int flagged = must_forget(jj);
          bdel[0][nt] = dx;
          bdel[1][nt] = dy;
          bdel[2][nt] = dz;
          brsq[nt] = rsq;
          touching[nt] = jj;
          forgotten[nf] = jj;
          nt += 1 - apart;
          nf += apart & flagged;
        }
        for (int q = 0; q < nf; ++q) forget(forgotten[q]);
        stats.touching += nt;
        // 2. the contacts
        for (int q = 0; q < nt; ++q) {
          const int jj = touching[q];
          contact(jj, jlist[jj] & d.neighmask, bdel[0][q], bdel[1][q], bdel[2][q], brsq[q]);
        }
      }
    }
  }
  return stats;
}

}  // namespace pair_loop_detail

// The traversal for a pass whose list touched as the last one did: split
// when between kSplitFrom and 1 - kSplitFrom of the neighbours touched (a
// branch on "touches" mispredicted about as often as the rarer case occurs
// costs more than the split's two stores per neighbour), one pass
// otherwise. Measured (2026-12-23, LIGGGHTS, bench_dem_column and
// bench_dem): the paper a = 2.0 column, about half touching, Pair 5.0 s a
// 1000 steps split against 5.8 - 5.9 s in one pass; bench_dem's fcc block,
// none touching, 0.23 s a 2000 steps in one pass against 0.33 - 0.40 s
// split. The bound 0.15 is an estimate, not a measured crossover (a list
// touching as LAMMPS' chute benchmark does, 14 %, runs in one pass).
constexpr double kSplitFrom = 0.15;
inline bool split_traversal(const PairLoopStats& last) {
  if (last.neighbours <= 0) return false;
  const double f = static_cast<double>(last.touching) / static_cast<double>(last.neighbours);
  return f > kSplitFrom && f < 1.0 - kSplitFrom;
}

// `tally_virial(i, j, F, delx, dely, delz)` is the engine's ev_tally_xyz.
// A law without rolling resistance runs the loop that has none compiled in.
// `last`: the pair style's record of its previous pass (the traversal is
// chosen from it and it is overwritten with this pass's).
template <class Tally, class VirialTally>
void pair_loop(const PairLoopView& d, const LinearSpringDashpot& law, Tally& tally, VirialTally&& tally_virial,
               PairLoopStats& last) {
  namespace pl = pair_loop_detail;
  const bool split = split_traversal(last);
  if (law.rolling.enabled)
    last = split ? pl::loop<true, true>(d, law, tally, tally_virial) : pl::loop<true, false>(d, law, tally, tally_virial);
  else
    last = split ? pl::loop<false, true>(d, law, tally, tally_virial) : pl::loop<false, false>(d, law, tally, tally_virial);
}

}  // namespace contact
}  // namespace collapse
