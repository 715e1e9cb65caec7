// SPDX-License-Identifier: GPL-2.0-or-later
#include "sph/integrator_predictor_corrector.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "sph/ghost_base_Bui2008.hpp"  // base repulsion, base friction, base safety net
#include "sph/thread_share.hpp"

namespace sph {

namespace {

// Per-thread sums of the corrector: powers (W) of the flow rule, the return
// mapping, the base friction, the base repulsion and the wall friction; the
// largest squared speed and displacement component since the neighbour
// build; the finiteness probe; the safety-net corrections.
struct StepTallies {
  double plastic = 0, return_map = 0, base_friction = 0, repulsion = 0, wall_friction = 0;
  double vmax2 = 0, disp2 = 0, bad = 0, corrections = 0;
};

}  // namespace

// The constants of an update, copied into the update's loop as values (read
// through the context, GCC could not rule out that the loop's stores change
// them, and would not vectorise it).
struct UpdateConstants {
  double gravity, base_D, base_r0, mu_base, layer, mass, mu_wall, rho_min;
  bool wall;
  double wall_top, wall_speed, wall_r;
};

// One particle's contributions to the corrector's sums, kept apart per lane
// and added to the thread's StepTallies in particle order (the same sums as
// one particle at a time). Products that a sum would fuse with its multiply
// (-ffp-contract) are kept as their two factors, so that the sum does the
// same fused operation.
struct LaneTerms {
  double bf_a = 0, bf_b = 0;      // base friction power = bf_a * bf_b
  double wf_a = 0, wf_b = 0;      // wall friction power = wf_a * wf_b
  double rep_a = 0, rep_b = 0;    // base repulsion power = rep_a * rep_b
  double plastic = 0, return_map = 0, v2 = 0, disp2 = 0, bad = 0, corrections = 0;
};

template <bool Plastic, bool Tension>
struct PredictorCorrector {
  // The acceleration of a particle at x with velocity v (the start-of-step
  // state in the predictor, the half-step state in the corrector): the pair
  // forces acc, gravity, the base repulsion and the Coulomb friction of the
  // base (normal force mirror_az of its ghosts plus the repulsion) and of the
  // cylinder (normal force wall_an).
  [[gnu::always_inline]] static void acceleration(const UpdateConstants& k, const double acc[3], const double x[3],
                                                  const double v[3], double mirror_az, double wall_an, double dt,
                                                  bool predictor, double a[3], LaneTerms& lt) {
    const double rep = base_repulsion(x[2], k.base_D, k.base_r0);
    a[0] = acc[0];
    a[1] = acc[1];
    a[2] = acc[2] - k.gravity + rep;
    base_friction(k.mu_base, k.layer, x[2], mirror_az + rep, v, k.mass, dt, predictor, a[0], a[1], lt.bf_a, lt.bf_b);
    wall_friction(k.mu_wall, wall_an, x, v, k.mass, dt, predictor, a[0], a[1], a[2], lt.wf_a, lt.wf_b);
    if (!predictor && rep != 0.0) {
      lt.rep_a = k.mass * rep;
      lt.rep_b = v[2];
    }
  }

  // y_{1/2} = y_n + dt/2 f(y_n), then the return mapping.
  [[gnu::always_inline]] static void predict(const UpdateConstants& k, const DruckerPragerBui2008& dp, double dt,
                                             const double a[3], const double L[9], const double x[3],
                                             const double v[3], double rho, double drho, const double sig[6],
                                             double xh[3], double vh[3], double& rho_h, double sh[6]) {
    const double hdt = 0.5 * dt;
    double rate[6];
    dp.template stress_rate<Plastic>(sig, L, rate);
    for (int d = 0; d < 3; ++d) xh[d] = x[d] + hdt * v[d];
    for (int d = 0; d < 3; ++d) vh[d] = v[d] + hdt * a[d];
    rho_h = std::max(k.rho_min, rho + hdt * drho);
    for (int c = 0; c < 6; ++c) sh[c] = sig[c] + hdt * rate[c];
    if constexpr (Plastic) dp.template return_map<Tension>(sh);
  }

  // y_{n+1} = y_n + dt f(y_{1/2}), the safety nets, the return mapping and
  // its tallies. x, v, rho, sg, eps_p: y_n in, y_{n+1} out.
  [[gnu::always_inline]] static void correct(const UpdateConstants& k, const DruckerPragerBui2008& dp, double dt,
                                             const double a[3], const double L[9], const double vh[3],
                                             double rho_h, const double sh[6],
                                             const double ref[3], double drho, double x[3], double v[3],
                                             double& rho, double sg[6], double& eps_p, LaneTerms& lt) {
    double rate[6];
    const double ld = dp.template stress_rate<Plastic>(sh, L, rate);
    for (int d = 0; d < 3; ++d) {
      x[d] += dt * vh[d];
      const double u = x[d] - ref[d];
      lt.disp2 = std::max(lt.disp2, u * u);  // per component bound, checked in finish()
    }
    for (int d = 0; d < 3; ++d) v[d] += dt * a[d];
    // The density (only the particle volume m/rho in this model) may not
    // fall below rho_min: continuity would otherwise drain it in a thin
    // spreading layer or for a particle flying off, and m/rho, sigma/rho^2
    // blow up. Below about 0.8 rho0 a granular material has lost contact.
    rho = std::max(k.rho_min, rho + dt * drho);
    // Safety nets (counted): no particle below the base, none through the
    // confining wall.
    if (clamp_above_base(x, v)) lt.corrections += 1.0;
    if (k.wall && DynamicBoundaryCrespo2007::clamp_inside(k.wall_top, k.wall_speed, k.wall_r, x, v))
      lt.corrections += 1.0;
    for (int c = 0; c < 6; ++c) sg[c] += dt * rate[c];
    if constexpr (Plastic) plastic_step(dp, k.mass, sh, rho_h, rho, ld, dt, sg, eps_p, lt);
    const double v2 = v[0] * v[0] + v[1] * v[1] + v[2] * v[2];
    lt.v2 = v2;
    lt.bad = v2 + rho + sg[0] + sg[1] + sg[2] + sg[3] + sg[4] + sg[5];
  }

  // The return mapping of the corrected stress sg, the dissipation of the
  // flow rule (plastic multiplier rate ld at the half-step stress sh) and of
  // the return mapping, and the accumulated plastic strain.
  [[gnu::always_inline]] static void plastic_step(const DruckerPragerBui2008& dp, double m, const double sh[6],
                                                  double rho_h, double rho, double ld, double dt, double sg[6],
                                                  double& eps_p, LaneTerms& lt) {
    double deps = 0.0;
    if (ld > 0.0) {
      const double sqJ2 = std::sqrt(J2_of(sh));
      lt.plastic = ld * (sqJ2 + 3.0 * dp.sin_psi * trace6(sh)) * m / rho_h;
      deps += dt * ld / std::sqrt(3.0);
    }
    double before[6];
    for (int c = 0; c < 6; ++c) before[c] = sg[c];
    if (dp.return_map<Tension>(sg)) {
      const double V = m / rho;
      // Dissipation of the return mapping: the final stress on the plastic
      // strain increment C^-1 : (trial - final), i.e. b(final, trial - final).
      // The elastic energy difference w(trial) - w(final) would also count
      // 1/2 (trial - final) : C^-1 : (trial - final), energy the stress
      // power never supplied (at a stress-free apex, all of the difference).
      double d[6];
      for (int c = 0; c < 6; ++c) d[c] = before[c] - sg[c];
      lt.return_map = dp.energy_product(sg, d) * V / dt;
      deps += std::sqrt(2.0 / 3.0) * std::sqrt(2.0 * J2_of(d)) / (2.0 * dp.G);
    }
    eps_p += deps;
  }

  // The corrector's tallies: energies and corrections into the cumulative
  // ones, the neighbour-rebuild trigger and the divergence probe returned.
  static UpdateFlags finish(const UpdateContext& c, const std::vector<StepTallies>& part, double dt, Tallies& all) {
    StepTallies sum;
    for (const StepTallies& u : part) {
      sum.plastic += u.plastic;
      sum.vmax2 = std::max(sum.vmax2, u.vmax2);
      sum.disp2 = std::max(sum.disp2, u.disp2);
      sum.bad += u.bad;
      all.corrections += static_cast<long>(u.corrections);
      sum.return_map += u.return_map;
      sum.base_friction += u.base_friction;
      sum.repulsion += u.repulsion;
      sum.wall_friction += u.wall_friction;
    }
    all.wall_friction += sum.wall_friction * dt;
    all.flow += sum.plastic * dt;
    all.return_map += sum.return_map * dt;
    all.base_friction += sum.base_friction * dt;
    all.base_work += sum.repulsion * dt;
    UpdateFlags f;
    const double skin = c.skin;
    // |u| <= sqrt(3) max component; rebuild before anything moved skin/2
    if (3.0 * sum.disp2 > 0.25 * skin * skin) f.rebuild = true;
    const double cs = c.p.sound_speed;
    if (!std::isfinite(sum.bad) || !(sum.vmax2 <= cs * cs)) f.diverged = true;
    return f;
  }

  // The particles [b, e), kW at a time, in the CPU's vector lanes. A block
  // of kW particles is copied into columns (one array per component), its
  // updates computed over the columns (a loop GCC vectorises: each
  // iteration one particle, reading and writing only its own columns, its
  // branches taken as selects, the same operations and roundings as one
  // particle alone: no reassociation, no -ffast-math), and copied back; then
  // the lanes' terms are added to the thread's tallies in particle order.
  static constexpr int kW = 8;
  struct Block {
    // in: the rates and the state the update reads
    double acc[3][kW], L[9][kW], drho[kW], maz[kW], wan[kW];
    double x[3][kW], v[3][kW], rho[kW], sg[6][kW];     // y_n (the corrector: in and out)
    double xh[3][kW], vh[3][kW], rho_h[kW], sh[6][kW];  // y_{1/2} (the predictor: out)
    double ref[3][kW], eps_p[kW];
    // the corrector's terms
    double bf_a[kW], bf_b[kW], wf_a[kW], wf_b[kW], rep_a[kW], rep_b[kW];
    double plastic[kW], return_map[kW], v2[kW], disp2[kW], bad[kW], corrections[kW];
  };

  template <bool Predictor>
  [[gnu::noinline]] static void update_block(const UpdateConstants k, const DruckerPragerBui2008 dp, Block& B, int n,
                                             double dt) {
    for (int q = 0; q < n; ++q) {
      LaneTerms lt;
      double a[3], L[9], x[3], v[3], sg[6], xh[3], vh[3], sh[6];
      for (int c = 0; c < 9; ++c) L[c] = B.L[c][q];
      const double acc[3] = {B.acc[0][q], B.acc[1][q], B.acc[2][q]};
      if constexpr (Predictor) {
        for (int d = 0; d < 3; ++d) x[d] = B.x[d][q], v[d] = B.v[d][q];
        for (int c = 0; c < 6; ++c) sg[c] = B.sg[c][q];
        double rh;
        acceleration(k, acc, x, v, B.maz[q], B.wan[q], dt, true, a, lt);
        predict(k, dp, dt, a, L, x, v, B.rho[q], B.drho[q], sg, xh, vh, rh, sh);
        for (int d = 0; d < 3; ++d) B.xh[d][q] = xh[d], B.vh[d][q] = vh[d];
        B.rho_h[q] = rh;
        for (int c = 0; c < 6; ++c) B.sh[c][q] = sh[c];
      } else {
        double rf[3];
        for (int d = 0; d < 3; ++d) x[d] = B.x[d][q], v[d] = B.v[d][q], xh[d] = B.xh[d][q], vh[d] = B.vh[d][q];
        for (int d = 0; d < 3; ++d) rf[d] = B.ref[d][q];
        for (int c = 0; c < 6; ++c) sg[c] = B.sg[c][q], sh[c] = B.sh[c][q];
        double rn = B.rho[q], ep = B.eps_p[q];
        acceleration(k, acc, xh, vh, B.maz[q], B.wan[q], dt, false, a, lt);
        correct(k, dp, dt, a, L, vh, B.rho_h[q], sh, rf, B.drho[q], x, v, rn, sg, ep, lt);
        for (int d = 0; d < 3; ++d) B.x[d][q] = x[d], B.v[d][q] = v[d];
        B.rho[q] = rn;
        B.eps_p[q] = ep;
        for (int c = 0; c < 6; ++c) B.sg[c][q] = sg[c];
        B.bf_a[q] = lt.bf_a, B.bf_b[q] = lt.bf_b, B.wf_a[q] = lt.wf_a, B.wf_b[q] = lt.wf_b;
        B.rep_a[q] = lt.rep_a, B.rep_b[q] = lt.rep_b, B.plastic[q] = lt.plastic, B.return_map[q] = lt.return_map;
        B.v2[q] = lt.v2, B.disp2[q] = lt.disp2, B.bad[q] = lt.bad, B.corrections[q] = lt.corrections;
      }
    }
  }

  template <bool Predictor>
  static void update_range(const UpdateConstants& k, const DruckerPragerBui2008& dp, ParticleState& s,
                           const StageRates& r, long b, long e, double dt, StepTallies& tl) {
    const double* const acc = r.acc[0].data();
    const double* const Lr = r.L[0].data();
    const double* const drho = r.drho[0].data();
    const double* const maz = r.mirror_az.data();
    const double* const wan = r.wall_an.data();
    double* const pos = s.pos.data();
    double* const vel = s.vel.data();
    double* const rho = s.rho.data();
    double* const sig = s.sig.data();
    double* const pos_h = s.pos_h.data();
    double* const vel_h = s.vel_h.data();
    double* const rho_h = s.rho_h.data();
    double* const sig_h = s.sig_h.data();
    double* const eps_p = s.eps_p.data();
    const double* const ref = s.ref_pos.data();
    static thread_local Block B;
    for (long i0 = b; i0 < e; i0 += kW) {
      const int n = static_cast<int>(std::min<long>(kW, e - i0));
      for (int q = 0; q < n; ++q) {
        const long i = i0 + q;
        for (int c = 0; c < 9; ++c) B.L[c][q] = Lr[9 * i + c];
        for (int d = 0; d < 3; ++d) B.acc[d][q] = acc[3 * i + d];
        B.drho[q] = drho[i], B.maz[q] = maz[i], B.wan[q] = wan[i], B.rho[q] = rho[i];
        for (int d = 0; d < 3; ++d) B.x[d][q] = pos[3 * i + d], B.v[d][q] = vel[3 * i + d];
        for (int c = 0; c < 6; ++c) B.sg[c][q] = sig[6 * i + c];
        if constexpr (!Predictor) {
          for (int d = 0; d < 3; ++d)
            B.xh[d][q] = pos_h[3 * i + d], B.vh[d][q] = vel_h[3 * i + d], B.ref[d][q] = ref[3 * i + d];
          for (int c = 0; c < 6; ++c) B.sh[c][q] = sig_h[6 * i + c];
          B.rho_h[q] = rho_h[i], B.eps_p[q] = eps_p[i];
        }
      }
      update_block<Predictor>(k, dp, B, n, dt);
      for (int q = 0; q < n; ++q) {
        const long i = i0 + q;
        if constexpr (Predictor) {
          for (int d = 0; d < 3; ++d) pos_h[3 * i + d] = B.xh[d][q], vel_h[3 * i + d] = B.vh[d][q];
          rho_h[i] = B.rho_h[q];
          for (int c = 0; c < 6; ++c) sig_h[6 * i + c] = B.sh[c][q];
        } else {
          for (int d = 0; d < 3; ++d) pos[3 * i + d] = B.x[d][q], vel[3 * i + d] = B.v[d][q];
          rho[i] = B.rho[q];
          eps_p[i] = B.eps_p[q];
          for (int c = 0; c < 6; ++c) sig[6 * i + c] = B.sg[c][q];
          tl.base_friction += B.bf_a[q] * B.bf_b[q];
          tl.wall_friction += B.wf_a[q] * B.wf_b[q];
          tl.repulsion += B.rep_a[q] * B.rep_b[q];
          tl.disp2 = std::max(tl.disp2, B.disp2[q]);
          tl.corrections += B.corrections[q];
          tl.plastic += B.plastic[q];
          tl.return_map += B.return_map[q];
          tl.vmax2 = std::max(tl.vmax2, B.v2[q]);
          tl.bad += B.bad[q];
        }
      }
    }
  }

  // One half of the step for every material particle (an even split into
  // the parts, whose tallies are summed in part order, the threads taking
  // whole parts; each particle's update reads and writes only its own
  // rows), then the wall particles' density.
  static UpdateFlags run(const UpdateContext& c, ParticleState& s, const StageRates& r, Tallies& all, double dt,
                         bool predictor) {
    const int T = c.threads, P = c.parts;
    std::vector<StepTallies> part(P);
    UpdateConstants k;
    k.gravity = c.p.gravity;
    k.base_D = c.p.base_repulsion_D;
    k.base_r0 = c.p.base_repulsion_r0;
    k.mu_base = c.p.base_friction;
    k.layer = c.p.dx;
    k.mass = c.p.mass;
    k.mu_wall = c.p.wall ? c.p.wall_friction : 0.0;
    k.rho_min = c.p.rho_min_fraction * c.p.rho0;
    k.wall = c.p.wall;
    k.wall_top = c.p.wall ? c.wall.top() : 0.0;
    k.wall_speed = c.p.wall ? c.wall.speed() : 0.0;
    k.wall_r = c.p.wall ? c.wall.radius(c.t + dt) : 0.0;
#pragma omp parallel num_threads(T)
    {
      const int t = omp_get_thread_num();
      for_each_part_of_thread(P, T, t, [&](int u) {
        const ThreadShare share = even_share(static_cast<long>(s.n), P, u);
        StepTallies tl;
        if (predictor) update_range<true>(k, c.dp, s, r, share.b, share.e, dt, tl);
        else update_range<false>(k, c.dp, s, r, share.b, share.e, dt, tl);
        part[u] = tl;
      });
    }
    if (c.p.wall) c.wall.integrate_density(r.wdrho[0].data(), dt, predictor);
    if (!predictor) return finish(c, part, dt, all);
    return UpdateFlags();
  }
};

UpdateFn predictor_corrector(const SolverParams& p) {
  if (!p.plastic) return &PredictorCorrector<false, false>::run;
  if (p.tension_treatment) return &PredictorCorrector<true, true>::run;
  return &PredictorCorrector<true, false>::run;
}

}  // namespace sph
