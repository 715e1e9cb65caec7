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
#include <vector>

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
  // a pair out of contact clears its history (and flag) only when its flag
  // is set: in both engines a flag of 0 means a zero history (the loop
  // clears the two together, and the engines' history fixes give a pair
  // they do not carry over a flag of 0 and zero values)
  bool keep_history = false;  // LIGGGHTS' option: a pair out of contact keeps its history
  bool lever_contact = true;  // lever arm r - delta/2 (else r)
  bool apply = true;          // add forces and torques (LIGGGHTS' computeflag)
  bool update_history = true;
  double dt = 0;
  bool virial = false;        // call the engine's virial tally
  // the engine's count of neighbour builds when the list was handed over
  // (Neighbor::ncalls; -1: unknown), and which pair style holds it (a
  // number no other pair style of the process has): they tell the split
  // traversal when its flat copy of the list is stale (FlatList)
  long long list_builds = -1;
  long long list_owner = 0;
};

// What a pass saw of its list: neighbours visited and pairs that touched.
struct PairLoopStats {
  long neighbours = 0, touching = 0;
};

namespace pair_loop_detail {

// The geometry of the touching pair (i, j) from its distance vector and
// centre distance r: unit normal, overlap, lever arms to the contact point.
[[gnu::always_inline]] inline void geometry(double delx, double dely, double delz, double r, double radi,
                                            double radj, bool lever_contact, ContactKinematics& k) {
  const double rinv = 1.0 / r;
  k.en[0] = delx * rinv;
  k.en[1] = dely * rinv;
  k.en[2] = delz * rinv;
  k.deltan = (radi + radj) - r;
  if (lever_contact) {
    k.cri = radi - 0.5 * k.deltan;
    k.crj = radj - 0.5 * k.deltan;
  } else {
    k.cri = radi;
    k.crj = radj;
  }
}

// The grains' velocities, as the contact reads them.
inline void velocities(const PairLoopView& d, int i, int j, double vrel[3], double omega_i[3], double omega_j[3]) {
  vrel[0] = d.v[3 * i] - d.v[3 * j];
  vrel[1] = d.v[3 * i + 1] - d.v[3 * j + 1];
  vrel[2] = d.v[3 * i + 2] - d.v[3 * j + 2];
  omega_i[0] = d.omega[3 * i]; omega_i[1] = d.omega[3 * i + 1]; omega_i[2] = d.omega[3 * i + 2];
  omega_j[0] = d.omega[3 * j]; omega_j[1] = d.omega[3 * j + 1]; omega_j[2] = d.omega[3 * j + 2];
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

// The touching pairs of the split traversal, gathered from the lists in
// their list order and computed kBatch at a time: their inputs laid out
// lane by lane (one array per value), so that the law's arithmetic runs in
// the CPU's vector lanes, several contacts at once (contact_lanes); then
// the results added to the grains, the histories and the tallies in the
// same order as one contact at a time would (flush). A contact reads
// only positions, velocities and its own history, never a force, so the
// forces and histories are the same to the bit.
constexpr int kBatch = 64;

// One contact's tallies, each add kept apart, for flush to add to
// the pass's tally in the law's own order (the same sums to the bit): the
// law adds to each dissipation at most once a contact, to the elastic
// energy once a spring (normal, tangential, rolling).
struct LaneTally {
  static constexpr bool enabled = true;
  double friction = 0, damping_normal = 0, damping_tangential = 0, rolling_plastic = 0, rolling_damping = 0;
  double elastic[3] = {0, 0, 0};
  int n_elastic = 0;
  void add_friction(double w, double e) { friction = w * e; }
  void add_damping_normal(double w, double e) { damping_normal = w * e; }
  void add_damping_tangential(double w, double e) { damping_tangential = w * e; }
  void add_elastic(double w, double e) { elastic[n_elastic++] = w * e; }
  void add_rolling_plastic(double w, double e) { rolling_plastic = w * e; }
  void add_rolling_damping(double w, double e) { rolling_damping = w * e; }
};

struct alignas(64) ContactBatch {
  // the law's inputs, lane by lane
  double del[3][kBatch], rsq[kBatch], radi[kBatch], radj[kBatch];
  double vrel[3][kBatch], omega_i[3][kBatch], omega_j[3][kBatch];
  double gamma[kBatch], weight[kBatch];
  double kr[kBatch], inv_kr[kBatch], lever[kBatch], cr[kBatch];  // the rolling constants
  double hist[6][kBatch];                                        // the history, in and out
  // its results
  double F[3][kBatch], torque_i[3][kBatch], torque_j[3][kBatch];
  double t_friction[kBatch], t_damping_normal[kBatch], t_damping_tangential[kBatch];
  double t_rolling_plastic[kBatch], t_rolling_damping[kBatch], t_elastic[3][kBatch];
  // where they go
  int i[kBatch], j[kBatch];
  bool owns_j[kBatch];
  double* shear[kBatch];
  int n = 0;
};

// The law on the batch's n contacts, lane by lane. The same operations on
// each contact as compute() does alone (no contraction, no reassociation:
// -ffp-contract=off, no -ffast-math), its branches taken as selects.
// (Update and LeverContact as template arguments: GCC 12 vectorises no
// select on a condition that is the same for every lane.)
template <bool Rolling, bool Update, bool LeverContact, bool Tallied>
[[gnu::noinline]] void contact_lanes(const LinearSpringDashpot& law, ContactBatch& b, double dt) {
  constexpr int nh = Rolling ? 6 : 3;
  const int n = b.n;
  // the law's constants in registers, not behind a pointer the batch might
  // alias; its rolling resistance known to be on when compiled in (the
  // loop<true, ...> runs only then), so that compute() has no branch on it
  LinearSpringDashpot lw = law;
  lw.rolling.enabled = Rolling;
  for (int q = 0; q < n; ++q) {
    ContactKinematics k;
    geometry(b.del[0][q], b.del[1][q], b.del[2][q], std::sqrt(b.rsq[q]), b.radi[q], b.radj[q], LeverContact, k);
    for (int c = 0; c < 3; ++c) {
      k.vrel[c] = b.vrel[c][q];
      k.omega_i[c] = b.omega_i[c][q];
      k.omega_j[c] = b.omega_j[c][q];
    }
    if constexpr (Rolling) k.rolling = {b.kr[q], b.inv_kr[q], b.lever[q], b.cr[q]};
    double s[6];
    for (int c = 0; c < nh; ++c) s[c] = b.hist[c][q];
    ContactResult res;
    if constexpr (Tallied) {
      LaneTally t;
      lw.template compute<LaneTally, Rolling>(k, b.gamma[q], s, dt, Update, res, t, b.weight[q]);
      b.t_friction[q] = t.friction;
      b.t_damping_normal[q] = t.damping_normal;
      b.t_damping_tangential[q] = t.damping_tangential;
      b.t_rolling_plastic[q] = t.rolling_plastic;
      b.t_rolling_damping[q] = t.rolling_damping;
      for (int c = 0; c < 3; ++c) b.t_elastic[c][q] = t.elastic[c];
    } else {
      NoTally t;
      lw.template compute<NoTally, Rolling>(k, b.gamma[q], s, dt, Update, res, t, b.weight[q]);
    }
    for (int c = 0; c < nh; ++c) b.hist[c][q] = s[c];
    for (int c = 0; c < 3; ++c) {
      b.F[c][q] = res.F[c];
      b.torque_i[c][q] = res.torque_i[c];
      b.torque_j[c][q] = res.torque_j[c];
    }
  }
}

// The batch computed and its results added, in its order; then emptied.
template <bool Rolling, class Tally, class VirialTally>
void flush(const PairLoopView& d, const LinearSpringDashpot& law, ContactBatch& b, Tally& tally,
           VirialTally& tally_virial) {
  constexpr int nh = Rolling ? 6 : 3;
  constexpr bool tallied = Tally::enabled;
  if (d.lever_contact) {
    if (d.update_history) contact_lanes<Rolling, true, true, tallied>(law, b, d.dt);
    else contact_lanes<Rolling, false, true, tallied>(law, b, d.dt);
  } else {
    if (d.update_history) contact_lanes<Rolling, true, false, tallied>(law, b, d.dt);
    else contact_lanes<Rolling, false, false, tallied>(law, b, d.dt);
  }
  for (int q = 0; q < b.n; ++q) {
    if (d.update_history)
      for (int c = 0; c < nh; ++c) b.shear[q][c] = b.hist[c][q];
    if (d.apply) {
      ContactResult res;
      for (int c = 0; c < 3; ++c) {
        res.F[c] = b.F[c][q];
        res.torque_i[c] = b.torque_i[c][q];
        res.torque_j[c] = b.torque_j[c][q];
      }
      add_forces(d, b.i[q], b.j[q], b.owns_j[q], res);
    }
    if constexpr (tallied) {
      // each sum in the law's order; a term the law did not add is +0 here
      tally.damping_normal += b.t_damping_normal[q];
      tally.elastic += b.t_elastic[0][q];
      tally.elastic += b.t_elastic[1][q];
      tally.friction += b.t_friction[q];
      tally.damping_tangential += b.t_damping_tangential[q];
      if constexpr (Rolling) {
        tally.rolling_plastic += b.t_rolling_plastic[q];
        tally.rolling_damping += b.t_rolling_damping[q];
        tally.elastic += b.t_elastic[2][q];
      }
    }
    if (d.virial) {
      const double F[3] = {b.F[0][q], b.F[1][q], b.F[2][q]};
      tally_virial(b.i[q], b.j[q], F, b.del[0][q], b.del[1][q], b.del[2][q]);
    }
  }
  b.n = 0;
}

// The list's pairs one after the other across the grains i, in list
// order (ilist order, then each i's jj order): the split traversal walks
// them in one loop whose length does not change with i (a grain has 3.7
// neighbours in the half list of a packed column, and a loop over each
// grain's few neighbours ends at a count no predictor learns, about twice a
// grain). Made anew when the engine has built its list since (list_builds),
// when another pair style hands over its list (list_owner), or when the
// list's arrays or its number of grains are not those it was made from;
// with list_builds unknown (-1), at every pass.
struct FlatList {
  long long builds = -1, owner = 0;
  const int* ilist = nullptr;
  int* const* firstneigh = nullptr;
  int inum = -1;
  std::vector<int> i, jj, j;  // per pair: its i, its place in i's list, j (the engine's bits stripped)
};

inline const FlatList& flat_list(const PairLoopView& d) {
  static thread_local FlatList fl;
  if (d.list_builds >= 0 && fl.builds == d.list_builds && fl.owner == d.list_owner && fl.ilist == d.ilist &&
      fl.firstneigh == d.firstneigh && fl.inum == d.inum)
    return fl;
  fl.i.clear(), fl.jj.clear(), fl.j.clear();
  for (int ii = 0; ii < d.inum; ++ii) {
    const int i = d.ilist[ii];
    const int* const jlist = d.firstneigh[i];
    for (int jj = 0; jj < d.numneigh[i]; ++jj) {
      fl.i.push_back(i);
      fl.jj.push_back(jj);
      fl.j.push_back(jlist[jj] & d.neighmask);
    }
  }
  fl.builds = d.list_builds, fl.owner = d.list_owner, fl.ilist = d.ilist, fl.firstneigh = d.firstneigh, fl.inum = d.inum;
  return fl;
}

// The pairs of the flat list taken kSlots at a time by the split traversal.
constexpr int kSlots = 128;

// The loop, with the rolling resistance compiled in (Rolling) or out, and
// one of two traversals of the list (Split), which do the same operations
// on the same values in the same order for every force and history (the
// choice changes no bit, only the time):
//   - grain by grain in one pass (Split = false): each neighbour tested
//     and, if it touches, its contact computed; a pair apart forgets its
//     history. The branch on "touches" is predicted well when nearly all
//     neighbours touch or nearly none do (bench_dem's fcc block: none);
//   - over the flat list (FlatList), in blocks of kSlots pairs, two passes
//     each (Split = true):
//     1. which pairs touch, without a branch (their distances kept for
//        pass 2), and which of those that do not must forget their history
//        (a contact that has just opened, rare); their histories cleared;
//     2. the touching ones' inputs gathered into the ContactBatch, which is
//        computed lane by lane whenever it is full, and at the end.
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
  // or has no flags; else those flagged in contact
  const int may_clear = !d.keep_history && d.contact_flag ? 1 : 0;

  // what the law needs of the touching pair (i, j) besides its
  // kinematics: gamma_n (cached per m_eff), the rolling constants (in
  // k.rolling, cached per pair of radii and masses), the tally weight;
  // flags the contact and returns its history
  auto pair_constants = [&](int i, double radi, int* cflags, double* hist, int jj, int j, double radj,
                            bool& owns_j) __attribute__((always_inline)) {
    double* const shear = hist ? &hist[d.stride * jj + d.offset] : nullptr;
    if (cflags) cflags[jj] = 1;
    double mi, mj;
    pl::masses(d, i, j, mi, mj);
    double meff = mi * mj / (mi + mj);
    if (d.freeze_bit) {  // (no load of the masks when no group is frozen)
      if (d.mask[i] & d.freeze_bit) meff = mj;
      if (d.mask[j] & d.freeze_bit) meff = mi;
    }
    if (rolling && (radi != cached_ri || radj != cached_rj || mi != cached_mi || mj != cached_mj)) {
      cached_ri = radi, cached_rj = radj, cached_mi = mi, cached_mj = mj;
      k.rolling = law.rolling.constants(law.normal.kn, radi * radj / (radi + radj),
                                        rolling_inertia(mi, radi, mj, radj));
    }
    if (meff != cached_meff) {
      cached_meff = meff;
      cached_gamma = law.damping.gamma(meff);
    }
    // a pair across a process boundary with newton off is computed on both
    owns_j = d.newton_pair || j < d.nlocal;
    return shear;
  };
  // the history of the jj-th neighbour of i, apart, forgotten
  auto forget = [&](int* cflags, double* hist, int jj) __attribute__((always_inline)) {
    cflags[jj] = 0;
    double* const shear = &hist[d.stride * jj + d.offset];
    for (int c = 0; c < d.size; ++c) shear[c] = 0.0;
  };

  if constexpr (!Split) {
    for (int ii = 0; ii < d.inum; ii++) {
      const int i = d.ilist[ii];
      const double xi = x[3 * i], yi = x[3 * i + 1], zi = x[3 * i + 2];
      const double radi = d.radius[i];
      int* const cflags = d.contact_flag ? d.contact_flag[i] : nullptr;
      double* const hist = d.history ? d.history[i] : nullptr;
      const int* const jlist = d.firstneigh[i];
      const int jnum = d.numneigh[i];
      stats.neighbours += jnum;
      for (int jj = 0; jj < jnum; jj++) {
        const int j = jlist[jj] & d.neighmask;
        const double delx = xi - x[3 * j], dely = yi - x[3 * j + 1], delz = zi - x[3 * j + 2];
        const double rsq = delx * delx + dely * dely + delz * delz;
        const double radsum = radi + d.radius[j];
        if (rsq >= radsum * radsum) {  // apart: the pair forgets its history
          if (may_clear && cflags[jj] != 0) forget(cflags, hist, jj);
          continue;
        }
        ++stats.touching;
        const double radj = d.radius[j];
        bool owns_j;
        double* const shear = pair_constants(i, radi, cflags, hist, jj, j, radj, owns_j);
        pl::geometry(delx, dely, delz, std::sqrt(rsq), radi, radj, d.lever_contact, k);
        pl::velocities(d, i, j, k.vrel, k.omega_i, k.omega_j);
        law.template compute<Tally, Rolling>(k, cached_gamma, shear, d.dt, d.update_history, res, tally,
                                             owns_j ? 1.0 : 0.5);
        if (d.apply) pl::add_forces(d, i, j, owns_j, res);
        if (d.virial) tally_virial(i, j, res.F, delx, dely, delz);
      }
    }
  } else {
    // the split traversal's batch (thread_local: one per thread, allocated once)
    static thread_local ContactBatch batch_store;
    ContactBatch& b = batch_store;
    b.n = 0;
    const FlatList& fl = flat_list(d);
    const int npairs = static_cast<int>(fl.i.size());
    stats.neighbours = npairs;
    const int* const fi = fl.i.data();
    const int* const fjj = fl.jj.data();
    const int* const fj = fl.j.data();
    for (int k0 = 0; k0 < npairs; k0 += kSlots) {
      const int kn = npairs - k0 < kSlots ? npairs - k0 : kSlots;
      int touching[kSlots], forgotten[kSlots];
      double bdel[3][kSlots], brsq[kSlots];
      int nt = 0, nf = 0;
      // 1. which touch; which of the others forget
      for (int q = 0; q < kn; ++q) {
        const int p = k0 + q;
        const int i = fi[p], j = fj[p];
        const double dx = x[3 * i] - x[3 * j], dy = x[3 * i + 1] - x[3 * j + 1], dz = x[3 * i + 2] - x[3 * j + 2];
        const double rsq = dx * dx + dy * dy + dz * dz;
        const double radsum = d.radius[i] + d.radius[j];
        const int apart = rsq >= radsum * radsum;
        const int flagged = may_clear ? static_cast<int>(d.contact_flag[i][fjj[p]] != 0) : 0;
        bdel[0][nt] = dx;
        bdel[1][nt] = dy;
        bdel[2][nt] = dz;
        brsq[nt] = rsq;
        touching[nt] = p;
        forgotten[nf] = p;
        nt += 1 - apart;
        nf += apart & flagged;
      }
      for (int q = 0; q < nf; ++q) {
        const int p = forgotten[q];
        forget(d.contact_flag[fi[p]], d.history[fi[p]], fjj[p]);
      }
      stats.touching += nt;
      // 2. the contacts, into the batch
      for (int q = 0; q < nt; ++q) {
        const int p = touching[q];
        const int i = fi[p], jj = fjj[p], j = fj[p];
        const int qb = b.n;
        const double radi = d.radius[i], radj = d.radius[j];
        bool owns_j;
        double* const shear = pair_constants(i, radi, d.contact_flag ? d.contact_flag[i] : nullptr,
                                             d.history ? d.history[i] : nullptr, jj, j, radj, owns_j);
        b.del[0][qb] = bdel[0][q];
        b.del[1][qb] = bdel[1][q];
        b.del[2][qb] = bdel[2][q];
        b.rsq[qb] = brsq[q];
        b.radi[qb] = radi;
        b.radj[qb] = radj;
        double vrel[3], omega_i[3], omega_j[3];
        pl::velocities(d, i, j, vrel, omega_i, omega_j);
        for (int c = 0; c < 3; ++c) {
          b.vrel[c][qb] = vrel[c];
          b.omega_i[c][qb] = omega_i[c];
          b.omega_j[c][qb] = omega_j[c];
        }
        b.gamma[qb] = cached_gamma;
        b.weight[qb] = owns_j ? 1.0 : 0.5;
        if constexpr (Rolling) {
          b.kr[qb] = k.rolling.kr;
          b.inv_kr[qb] = k.rolling.inv_kr;
          b.lever[qb] = k.rolling.lever;
          b.cr[qb] = k.rolling.cr;
        }
        constexpr int nh = Rolling ? 6 : 3;
        for (int c = 0; c < nh; ++c) b.hist[c][qb] = shear[c];
        b.i[qb] = i;
        b.j[qb] = j;
        b.owns_j[qb] = owns_j;
        b.shear[qb] = shear;
        if (++b.n == kBatch) pl::flush<Rolling>(d, law, b, tally, tally_virial);
      }
    }
    if (b.n > 0) pl::flush<Rolling>(d, law, b, tally, tally_virial);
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
