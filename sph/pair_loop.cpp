// SPDX-License-Identifier: GPL-2.0-or-later
#include "sph/pair_loop.hpp"

#include <omp.h>

#include <algorithm>
#include <vector>

#include "sph/dynamic_boundary_Crespo2007.hpp"
#include "sph/ghost_base_Bui2008.hpp"
#include "sph/kernel_cubic_spline.hpp"
#include "sph/kernel_wendland_c2.hpp"
#include "sph/material_interaction_Bui2008.hpp"
#include "sph/thread_share.hpp"

namespace sph {

// One stage's rates: for every material particle the material pairs
// (material_interaction_Bui2008.hpp), the mirror pairs of the base
// (ghost_base_Bui2008.hpp) and the wall pairs of the cylinder
// (dynamic_boundary_Crespo2007.hpp), composed at compile time for the
// features that are on. The particles are split into parts (by pair work,
// thread_share.hpp), each with its pair lists and its buffers, into which
// its pairs sum; the buffers are then reduced in part order. A thread takes
// whole parts, so the rates are the same to the bit on any thread count up
// to the number of parts.
template <class Kern, bool AV, bool AS, bool Wall, bool FreeSlip>
struct RatesKernel {
  // The arrays of the stage, as the pair functions read them.
  static StageView view(const PairContext& c, const ParticleState& s, const ExtraParticles& x, const StageRates& r,
                        bool half) {
    StageView v;
    v.P = s.x(half).data();
    v.rec = r.rec.data();
    v.ep = x.pos.data();
    v.ev = x.vel.data();
    v.erho = x.rho.data();
    v.einv = x.inv_rho.data();
    v.esr2 = x.sr2.data();
    v.wq = x.wq.data();
    v.wn = x.norm.data();
    if constexpr (AS) {
      v.asR = r.asR.data();
      v.easR = x.asR.data();
      v.astens = r.astens.data();
      v.eastens = x.astens.data();
    }
    v.nm = static_cast<long>(x.nm);
    v.m = c.mass;
    return v;
  }

  // The stage's per-particle terms of the thread's even share [b, e): the
  // pair records (pair_record.hpp: with 1/rho and sigma/rho^2), the
  // artificial stress R.
  static void prepare(const PairContext& c, const ParticleState& s, bool half, long b, long e, StageRates& r) {
    const double* R = s.density(half).data();
    const double* S = s.stress(half).data();
    const double* X = s.x(half).data();
    const double* U = s.v(half).data();
    for (long i = b; i < e; ++i) {
      const double ir = 1.0 / R[i];
      const double ir2 = ir * ir;
      double sr2[6];
      for (int k = 0; k < 6; ++k) sr2[k] = S[6 * i + k] * ir2;
      MaterialRecord::write(r.rec.data() + kRecord * i, X + 3 * i, R[i], U + 3 * i, ir, sr2);
      if constexpr (AS) r.astens[i] = c.as.tensor(S + 6 * i, R[i], &r.asR[6 * i]);
    }
  }

  // The rows part t's pairs write (pl.range[t] .. pl.rows_end[t]) zeroed
  // where they add them (RateRows: its buffers below pl.split[t], part 0's
  // from there on), and its wall rows.
  static void zero(const PairLists& pl, std::size_t nw, int t, StageRates& r) {
    const long lo = pl.range[t], hi = pl.rows_end[t], split = pl.split[t];
    const auto clear = [&r](int u, long b, long e) {
      if (b >= e) return;
      std::fill(r.acc[u].begin() + 3 * b, r.acc[u].begin() + 3 * e, 0.0);
      std::fill(r.drho[u].begin() + b, r.drho[u].begin() + e, 0.0);
      std::fill(r.L[u].begin() + 9 * b, r.L[u].begin() + 9 * e, 0.0);
    };
    clear(t, lo, std::min(hi, split));
    clear(0, std::max(lo, split), hi);
    if constexpr (Wall) std::fill(r.wdrho[t].begin(), r.wdrho[t].begin() + nw, 0.0);
  }

  // The pairs of part t's pair lists: the particle range the lists were
  // built for (balanced by pair work), not the even split. The tallies go
  // to r.power[t] (pw, a local that is not returned, stays in registers),
  // when Powers: only the stage at y_{1/2} (half), whose powers the step's
  // energy budget integrates (the midpoint rule); at y_n they are left out
  // (but the wall's work, see wall_pairs), which changes nothing else: no
  // rate reads them. 1 % fewer seconds a step (paper a = 2.0 column, one
  // thread, 1.977 - 1.990 s -> 1.962 - 1.966 s per 300 steps), the same bits.
  template <bool Powers>
  static void pairs(const PairContext& c, const PairLists& pl, const StageView v, const Kern kern, int t,
                    StageRates& r) {
    const ArtificialViscosityMonaghan1992 av = c.av;
    const ArtificialStressGray2001& as = c.as;
    const RateRows rows{r.acc[t].data(), r.drho[t].data(), r.L[t].data(), r.acc[0].data(), r.drho[0].data(),
                        r.L[0].data(), pl.split[t]};
    double* wdrho = Wall ? r.wdrho[t].data() : nullptr;
    const int* list = pl.lists[t].data();
    StagePowers pw;
    for (long i = pl.range[t]; i < pl.range[t + 1]; ++i) {
      const ParticleI pi(v, i);
      RatesI ri;
      const int* nb = list + pl.begin[i];
      const int cm = pl.n_mat[i], cg = pl.n_mirror[i];
      material_pairs<Kern, AV, AS, Powers>(kern, av, as, v, i, pi, nb, cm, ri, rows, pw);
      r.mirror_az[i] = mirror_pairs<Kern, AV, AS, Powers>(kern, av, as, v, i, pi, nb + cm, cg, ri, pw);
      if constexpr (Wall) {
        const int cw = pl.n_wall[i];
        double wax = 0.0, way = 0.0;
        wall_pairs<Kern, AV, FreeSlip, Powers>(kern, av, v, pi, nb + cm + cg, cw, ri, wdrho, pw, wax, way);
        r.wall_an[i] = wall_normal_force(cw, pi.x[0], pi.x[1], wax, way);
      }
      double* const ai = rows.a(i);
      double* const li = rows.l(i);
      for (int d = 0; d < 3; ++d) ai[d] += ri.a[d];
      *rows.d(i) += ri.dr;
      for (int c = 0; c < 9; ++c) li[c] += ri.l[c];
    }
    pw.mirror_fz *= v.m;
    r.power[t] = pw;
  }

  // Sums the parts' buffers into part 0's, in part order, on the rows of
  // part t's range (and the part's even share of the wall particles): a
  // row takes the buffers of the parts whose pairs wrote it (range[u] <= i
  // < rows_end[u]), in part order, from +0. The others' rows, not cleared,
  // are left out; when every buffer was cleared whole they added +0, which
  // changes no sum here (a sum of the pair terms from +0 is never -0), so
  // the bits are the same. The first part that wrote a row added it into
  // part 0's buffers (no earlier part writes it: RateRows), where +0 + b is
  // b; the later parts' rows, in their own buffers, are added to it. The
  // range is cut where the set of parts that wrote its rows changes (at
  // the ranges' and rows_end's bounds, which the splits are among), and
  // each piece is added as whole arrays.
  static void reduce(const PairLists& pl, int P, std::size_t nw, int t, StageRates& r) {
    thread_local std::vector<long> cuts;
    cuts.assign({pl.range[t], pl.range[t + 1]});
    for (int u = 0; u < P; ++u)
      for (long c : {pl.range[u], pl.rows_end[u]})
        if (c > pl.range[t] && c < pl.range[t + 1]) cuts.push_back(c);
    std::sort(cuts.begin(), cuts.end());
    for (std::size_t k = 0; k + 1 < cuts.size(); ++k) {
      const long b = cuts[k], e = cuts[k + 1];
      bool first = true;
      for (int u = 0; u < P; ++u) {
        if (b < pl.range[u] || b >= pl.rows_end[u]) continue;  // (the same for every row of [b, e))
        if (first) {
          first = false;  // already in part 0's buffers
          continue;
        }
        const auto add = [b, e](std::vector<double>& to, const std::vector<double>& from, int comps) {
          double* dst = to.data() + comps * b;
          const double* src = from.data() + comps * b;
          for (long q = 0; q < comps * (e - b); ++q) dst[q] += src[q];
        };
        add(r.acc[0], r.acc[u], 3);
        add(r.drho[0], r.drho[u], 1);
        add(r.L[0], r.L[u], 9);
      }
    }
    if constexpr (Wall) {
      const ThreadShare ws = even_share(static_cast<long>(nw), P, t);
      double* w0 = r.wdrho[0].data();
      for (long w = ws.b; w < ws.e; ++w)
        for (int u = 1; u < P; ++u) w0[w] += r.wdrho[u][w];
    }
  }

  static void run(const PairContext& c, const ParticleState& s, const ExtraParticles& x, const PairLists& pl,
                  bool half, StageRates& r) {
    const Kern kern(c.h);
    StageView v = view(c, s, x, r, half);
    v.supp2 = kern.support2;
    const int T = c.threads, P = c.parts;
#pragma omp parallel num_threads(T)
    {
      const int t = omp_get_thread_num();
      const ThreadShare share = even_share(static_cast<long>(s.n), T, t);
      prepare(c, s, half, share.b, share.e, r);
      for_each_part_of_thread(P, T, t, [&](int u) { zero(pl, x.nw, u, r); });
#pragma omp barrier
      for_each_part_of_thread(P, T, t, [&](int u) {
        if (half) pairs<true>(c, pl, v, kern, u, r);
        else pairs<false>(c, pl, v, kern, u, r);
      });
#pragma omp barrier
      if (P > 1) for_each_part_of_thread(P, T, t, [&](int u) { reduce(pl, P, x.nw, u, r); });
    }
    StagePowers sum;
    for (int u = 0; u < P; ++u) {
      const StagePowers& p = r.power[u];
      sum.av += p.av;
      sum.wall += p.wall;
      sum.mirror_fz += p.mirror_fz;
      sum.mirror += p.mirror;
      sum.as += p.as;
    }
    r.sum = sum;
  }
};

// The instance of RatesKernel for the features of p: one branch per
// feature, taken once when the solver is set up.
struct Dispatch {
  template <class Kern, bool AV, bool AS, bool Wall>
  static RatesFn slip(const SolverParams& p) {
    if (p.wall_free_slip) return &RatesKernel<Kern, AV, AS, Wall, true>::run;
    return &RatesKernel<Kern, AV, AS, Wall, false>::run;
  }
  template <class Kern, bool AV, bool AS>
  static RatesFn wall(const SolverParams& p) {
    if (p.wall) return slip<Kern, AV, AS, true>(p);
    return &RatesKernel<Kern, AV, AS, false, false>::run;
  }
  template <class Kern, bool AV>
  static RatesFn as(const SolverParams& p) {
    if (p.artificial_stress > 0) return wall<Kern, AV, true>(p);
    return wall<Kern, AV, false>(p);
  }
  template <class Kern>
  static RatesFn av(const SolverParams& p) {
    if (p.av_alpha > 0 || p.av_beta > 0) return as<Kern, true>(p);
    return as<Kern, false>(p);
  }
  static RatesFn rates(const SolverParams& p) {
    if (p.kernel == KernelKind::wendland_c2) return av<KernelWendlandC2>(p);
    return av<KernelCubicSpline>(p);
  }
};

RatesFn pair_loop(const SolverParams& p) { return Dispatch::rates(p); }

}  // namespace sph
