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

template <bool Plastic, bool Tension>
struct PredictorCorrector {
  // The acceleration of particle i: the pair forces, gravity, the base
  // repulsion and the Coulomb friction of the base and of the cylinder, at
  // the start-of-step state (predictor) or the half-step state (corrector).
  static void acceleration(const SolverParams& p, const ParticleState& s, const StageRates& r, long i, double dt,
                           bool predictor, double a[3], StepTallies& tl) {
    const double* acc = r.acc[0].data();
    const double* x = predictor ? &s.pos[3 * i] : &s.pos_h[3 * i];
    const double* v = predictor ? &s.vel[3 * i] : &s.vel_h[3 * i];
    const double rep = base_repulsion(x[2], p.base_repulsion_D, p.base_repulsion_r0);
    a[0] = acc[3 * i];
    a[1] = acc[3 * i + 1];
    a[2] = acc[3 * i + 2] - p.gravity + rep;
    base_friction(p.base_friction, p.dx, x[2], r.mirror_az[i] + rep, v, p.mass, dt, predictor, a[0], a[1],
                  tl.base_friction);
    const double mu_wall = p.wall ? p.wall_friction : 0.0;
    wall_friction(mu_wall, r.wall_an[i], x, v, p.mass, dt, predictor, a[0], a[1], a[2], tl.wall_friction);
    if (!predictor && rep != 0.0) tl.repulsion += p.mass * rep * s.vel_h[3 * i + 2];
  }

  // y_{1/2} = y_n + dt/2 f(y_n), then the return mapping.
  static void predict(const UpdateContext& c, ParticleState& s, const StageRates& r, long i, double dt,
                      const double a[3]) {
    const double hdt = 0.5 * dt;
    const double rho_min = c.p.rho_min_fraction * c.p.rho0;
    double rate[6];
    c.dp.template stress_rate<Plastic>(&s.sig[6 * i], &r.L[0][9 * i], rate);
    for (int d = 0; d < 3; ++d) s.pos_h[3 * i + d] = s.pos[3 * i + d] + hdt * s.vel[3 * i + d];
    for (int d = 0; d < 3; ++d) s.vel_h[3 * i + d] = s.vel[3 * i + d] + hdt * a[d];
    s.rho_h[i] = std::max(rho_min, s.rho[i] + hdt * r.drho[0][i]);
    double* sh = &s.sig_h[6 * i];
    for (int k = 0; k < 6; ++k) sh[k] = s.sig[6 * i + k] + hdt * rate[k];
    if constexpr (Plastic) c.dp.template return_map<Tension>(sh);
  }

  // y_{n+1} = y_n + dt f(y_{1/2}), the safety nets, the return mapping and
  // its tallies.
  static void correct(const UpdateContext& c, ParticleState& s, const StageRates& r, long i, double dt,
                      const double a[3], double wall_r, StepTallies& tl) {
    const double rho_min = c.p.rho_min_fraction * c.p.rho0;
    double rate[6];
    const double ld = c.dp.template stress_rate<Plastic>(&s.sig_h[6 * i], &r.L[0][9 * i], rate);
    double* x = &s.pos[3 * i];
    double* v = &s.vel[3 * i];
    for (int d = 0; d < 3; ++d) {
      x[d] += dt * s.vel_h[3 * i + d];
      const double u = x[d] - s.ref_pos[3 * i + d];
      tl.disp2 = std::max(tl.disp2, u * u);  // per component bound, checked in finish()
    }
    for (int d = 0; d < 3; ++d) v[d] += dt * a[d];
    // The density (only the particle volume m/rho in this model) may not
    // fall below rho_min: continuity would otherwise drain it in a thin
    // spreading layer or for a particle flying off, and m/rho, sigma/rho^2
    // blow up. Below about 0.8 rho0 a granular material has lost contact.
    s.rho[i] = std::max(rho_min, s.rho[i] + dt * r.drho[0][i]);
    // Safety nets (counted): no particle below the base, none through the
    // confining wall.
    if (clamp_above_base(x, v)) tl.corrections += 1.0;
    if (c.p.wall && c.wall.clamp(wall_r, x, v)) tl.corrections += 1.0;
    double* sg = &s.sig[6 * i];
    for (int k = 0; k < 6; ++k) sg[k] += dt * rate[k];
    if constexpr (Plastic) plastic_step(c.dp, c.p.mass, s, i, ld, dt, tl);
    const double v2 = v[0] * v[0] + v[1] * v[1] + v[2] * v[2];
    tl.vmax2 = std::max(tl.vmax2, v2);
    tl.bad += v2 + s.rho[i] + sg[0] + sg[1] + sg[2] + sg[3] + sg[4] + sg[5];
  }

  // The return mapping of the corrected stress, the dissipation of the flow
  // rule (plastic multiplier rate ld at the half-step stress) and of the
  // return mapping, and the accumulated plastic strain.
  static void plastic_step(const DruckerPragerBui2008& dp, double m, ParticleState& s, long i, double ld, double dt,
                           StepTallies& tl) {
    const double* sh = &s.sig_h[6 * i];
    double* sg = &s.sig[6 * i];
    double deps = 0.0;
    if (ld > 0.0) {
      const double sqJ2 = std::sqrt(J2_of(sh));
      tl.plastic += ld * (sqJ2 + 3.0 * dp.sin_psi * trace6(sh)) * m / s.rho_h[i];
      deps += dt * ld / std::sqrt(3.0);
    }
    double before[6];
    for (int c = 0; c < 6; ++c) before[c] = sg[c];
    if (dp.return_map<Tension>(sg)) {
      const double V = m / s.rho[i];
      // Dissipation of the return mapping: the final stress on the plastic
      // strain increment C^-1 : (trial - final), i.e. b(final, trial - final).
      // The elastic energy difference w(trial) - w(final) would also count
      // 1/2 (trial - final) : C^-1 : (trial - final), energy the stress
      // power never supplied (at a stress-free apex, all of the difference).
      double d[6];
      for (int c = 0; c < 6; ++c) d[c] = before[c] - sg[c];
      tl.return_map += dp.energy_product(sg, d) * V / dt;
      deps += std::sqrt(2.0 / 3.0) * std::sqrt(2.0 * J2_of(d)) / (2.0 * dp.G);
    }
    s.eps_p[i] += deps;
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

  // One half of the step for every material particle (an even split over
  // the threads; each particle's update reads and writes only its own rows),
  // then the wall particles' density.
  static UpdateFlags run(const UpdateContext& c, ParticleState& s, const StageRates& r, Tallies& all, double dt,
                         bool predictor) {
    const int T = c.threads;
    std::vector<StepTallies> part(T);
    const double wall_r = c.p.wall ? c.wall.radius(c.t + dt) : 0.0;
#pragma omp parallel num_threads(T)
    {
      const int t = omp_get_thread_num();
      const ThreadShare share = even_share(static_cast<long>(s.n), T, t);
      StepTallies tl;
      for (long i = share.b; i < share.e; ++i) {
        double a[3];
        acceleration(c.p, s, r, i, dt, predictor, a, tl);
        if (predictor) predict(c, s, r, i, dt, a);
        else correct(c, s, r, i, dt, a, wall_r, tl);
      }
      part[t] = tl;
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
