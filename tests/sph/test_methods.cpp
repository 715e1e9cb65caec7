// SPDX-License-Identifier: GPL-2.0-or-later
// The pair loop (sph/pair_loop.cpp) and the integrator
// (sph/integrator_predictor_corrector.cpp) on states made by hand, without a
// Solver: each is handed a ParticleState, the rates and the tallies
// (sph/particle_state.hpp) and is checked against the equations it owns.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "sph/integrator_predictor_corrector.hpp"
#include "sph/kernel_cubic_spline.hpp"
#include "sph/material_interaction_Bui2008.hpp"
#include "sph/pair_loop.hpp"
#include "sph/pair_record.hpp"

namespace {

// A material of rho0 = 2000 kg/m^3 at dx = 1 mm, elastic, no boundaries.
sph::SolverParams params() {
  sph::SolverParams p;
  p.dx = 1e-3;
  p.h = 1.2e-3;
  p.rho0 = 2000;
  p.mass = p.rho0 * p.dx * p.dx * p.dx;
  p.K = 5e5;
  p.G = 2.3e5;
  p.plastic = false;
  p.sound_speed = 30;
  p.gravity = 9.81;
  p.wall = false;
  p.threads = 1;
  return p;
}

// n particles at pos, at rest, stress sig (n x 6), density rho0.
sph::ParticleState state(const std::vector<double>& pos, const std::vector<double>& sig, double rho0) {
  sph::ParticleState s;
  s.n = pos.size() / 3;
  s.pos = pos;
  s.vel.assign(3 * s.n, 0.0);
  s.rho.assign(s.n, rho0);
  s.sig = sig;
  s.eps_p.assign(s.n, 0.0);
  s.id.resize(s.n);
  for (std::size_t i = 0; i < s.n; ++i) s.id[i] = static_cast<long>(i);
  s.pos_h.resize(3 * s.n);
  s.vel_h.resize(3 * s.n);
  s.rho_h.resize(s.n);
  s.sig_h.resize(6 * s.n);
  s.ref_pos = pos;
  return s;
}

// Zeroed rates of n particles in T parts.
sph::StageRates rates(std::size_t n, int T) {
  sph::StageRates r;
  r.acc.assign(T, std::vector<double>(3 * n, 0.0));
  r.drho.assign(T, std::vector<double>(n, 0.0));
  r.L.assign(T, std::vector<double>(9 * n, 0.0));
  r.wdrho.assign(T, {});
  r.rec.assign(sph::kRecord * n, 0.0);
  r.mirror_az.assign(n, 0.0);
  r.wall_an.assign(n, 0.0);
  r.power.assign(T, sph::StagePowers());
  return r;
}

}  // namespace

// The velocity gradient's row update in vector lanes (the scatter's) is the
// element-wise one to the bit: the same product subtracted from each entry.
TEST(PairTerms, VelocityGradientRowIsElementWise) {
  const double u[3] = {0.3, -1.7e-3, 2.9}, g[3] = {-41.3, 7.77, 0.0123}, c = 0.61;
  double a[9], b[9];
  for (int k = 0; k < 9; ++k) a[k] = b[k] = 0.1 * (k + 1) - 0.37;
  sph::add_velocity_gradient(a, c, u, g);
  sph::add_velocity_gradient_row(b, c, u, g);
  for (int k = 0; k < 9; ++k) EXPECT_EQ(a[k], b[k]) << "entry " << k;
  EXPECT_NE(a[5], 0.1 * 6 - 0.37);  // and it did subtract something
}

// The records' transpose into columns (pair_record.hpp, the AVX-512 path
// when the build has it, as the solver's) gives every column's values in
// lane order: records with distinct values, neighbours repeated and out of
// order (as the padding lanes repeat i), from an offset base, and C below,
// at and above one 8-wide half of the record.
template <int C>
static void check_gather_columns() {
  const int nrec = 37, n = 24, base = 5, stride = 32;
  sph::RecordVector rec(sph::kRecord * nrec);
  for (std::size_t q = 0; q < rec.size(); ++q) rec[q] = 1.0 + 0.001 * static_cast<double>(q);
  int jj[n];
  for (int k = 0; k < n; ++k) jj[k] = base + (7 * k + 3) % nrec % (nrec - base);
  jj[n - 1] = jj[n - 2] = jj[0];
  alignas(64) double out[sph::kRecord * stride];
  for (double& o : out) o = -1.0;
  sph::gather_columns<C>(rec.data(), jj, base, n, out, stride);
  for (int c = 0; c < sph::kRecord; ++c)
    for (int k = 0; k < stride; ++k) {
      const double expected = (c < C && k < n) ? rec[sph::kRecord * (jj[k] - base) + c] : -1.0;
      EXPECT_EQ(out[c * stride + k], expected) << "C " << C << " column " << c << " lane " << k;
    }
}
TEST(PairTerms, RecordsTransposeIntoColumns) {
  check_gather_columns<sph::MaterialRecord::used>();
  check_gather_columns<5>();
  check_gather_columns<8>();
  check_gather_columns<sph::kRecord>();
}

// Two particles under isotropic pressure P, a distance dx apart on x, at
// rest: dv_0/dt = m (-2P/rho^2) grad_0 W_01 (seed Eq. 2, no viscosity at
// rest), equal and opposite on particle 1; no density rate at rest.
TEST(PairLoop, PressurePairIsEqualAndOpposite) {
  const sph::SolverParams p = params();
  const double P = 1000.0;
  const sph::ParticleState s = state({0, 0, 0, p.dx, 0, 0}, {-P, -P, -P, 0, 0, 0, -P, -P, -P, 0, 0, 0}, p.rho0);
  sph::ExtraParticles none;
  sph::PairLists pl;
  pl.lists = {{1}};  // the half list of particle 0: particle 1
  pl.begin = {0, 1};
  pl.n_mat = {1, 0};
  pl.n_mirror = {0, 0};
  pl.n_wall = {0, 0};
  pl.range = {0, 2};
  pl.rows_end = {2};  // the rows its pairs write: both particles
  pl.split = {0};
  sph::StageRates r = rates(2, 1);
  const sph::ArtificialViscosityMonaghan1992 av(p.av_alpha, p.av_beta, p.sound_speed, p.h);
  const sph::ArtificialStressGray2001 as;
  sph::pair_loop(p)({av, as, p.h, p.mass, 1, 1}, s, none, pl, false, r);

  const sph::KernelCubicSpline k(p.h);
  const double grad0 = k.F(p.dx) * (0.0 - p.dx);  // grad_0 W_01, x component
  const double expected = p.mass * (-2.0 * P / (p.rho0 * p.rho0)) * grad0;
  EXPECT_LT(expected, 0.0);  // compressed: pushed apart
  EXPECT_NEAR(r.acc[0][0], expected, 1e-12 * std::fabs(expected));
  EXPECT_EQ(r.acc[0][3], -r.acc[0][0]);
  for (int d : {1, 2, 4, 5}) EXPECT_EQ(r.acc[0][d], 0.0);
  EXPECT_EQ(r.drho[0][0], 0.0);
  EXPECT_EQ(r.drho[0][1], 0.0);
  EXPECT_EQ(r.sum.av, 0.0);
}

// The stage at y_n sums no powers, the stage at y_{1/2} does, and nothing
// else differs: three particles approaching each other under stress, the
// same state given as y_n and as y_{1/2}. The rates must be equal to the
// bit (a force or gradient term gated with the powers would differ), the
// viscous dissipation positive at y_{1/2} and zero at y_n.
TEST(PairLoop, PowersOnlyAtTheHalfStepAndNothingElseDiffers) {
  sph::SolverParams p = params();
  p.av_alpha = 0.5;
  const std::vector<double> pos = {0, 0, 0, 0.9 * p.dx, 0.1 * p.dx, 0, 0.2 * p.dx, 0.8 * p.dx, 0.3 * p.dx};
  const std::vector<double> sig = {-900, -1000, -1100, 30, -20, 10, -500, -700, -600, -40, 25, 5,
                                   -800, -850, -950, 15, 0, -12};
  sph::ParticleState s = state(pos, sig, p.rho0);
  s.vel = {0.02, 0.01, 0, -0.03, 0.005, 0.001, 0.004, -0.025, 0.01};
  s.rho = {2010, 1995, 2003};
  s.pos_h = s.pos;
  s.vel_h = s.vel;
  s.rho_h = s.rho;
  s.sig_h = s.sig;
  sph::ExtraParticles none;
  sph::PairLists pl;
  pl.lists = {{1, 2, 2}};  // particle 0: 1 and 2; particle 1: 2
  pl.begin = {0, 2, 3};
  pl.n_mat = {2, 1, 0};
  pl.n_mirror = {0, 0, 0};
  pl.n_wall = {0, 0, 0};
  pl.range = {0, 3};
  pl.rows_end = {3};
  pl.split = {0};
  const sph::ArtificialViscosityMonaghan1992 av(p.av_alpha, p.av_beta, p.sound_speed, p.h);
  const sph::ArtificialStressGray2001 as;
  sph::StageRates at_n = rates(3, 1), at_half = rates(3, 1);
  sph::pair_loop(p)({av, as, p.h, p.mass, 1, 1}, s, none, pl, false, at_n);
  sph::pair_loop(p)({av, as, p.h, p.mass, 1, 1}, s, none, pl, true, at_half);
  for (std::size_t k = 0; k < at_n.acc[0].size(); ++k) EXPECT_EQ(at_n.acc[0][k], at_half.acc[0][k]) << k;
  for (std::size_t k = 0; k < at_n.drho[0].size(); ++k) EXPECT_EQ(at_n.drho[0][k], at_half.drho[0][k]) << k;
  for (std::size_t k = 0; k < at_n.L[0].size(); ++k) EXPECT_EQ(at_n.L[0][k], at_half.L[0][k]) << k;
  EXPECT_NE(at_half.acc[0][0], 0.0);
  EXPECT_GT(at_half.sum.av, 0.0);
  EXPECT_EQ(at_n.sum.av, 0.0);
}

// One stress-free particle in free fall with a given density rate: the
// midpoint step is exact for a constant acceleration,
//   v_1 = v_0 - g dt,  x_1 = x_0 + dt (v_0 - g dt/2),  rho_1 = rho_0 + dt drho;
// the stress stays zero without a velocity gradient.
TEST(Integrator, FreeFallIsExactAndTallied) {
  const sph::SolverParams p = params();
  const sph::DruckerPragerBui2008 dp{};
  sph::DynamicBoundaryCrespo2007 no_wall;
  sph::ParticleState s = state({0, 0, 0.5}, std::vector<double>(6, 0.0), p.rho0);
  s.vel = {0.1, 0, 0};
  sph::StageRates r = rates(1, 1);
  r.drho[0][0] = 50.0;
  sph::Tallies tl;
  const double dt = 1e-4, skin = 0.1 * p.h;
  const sph::UpdateFn update = sph::predictor_corrector(p);
  const sph::UpdateContext c{p, dp, no_wall, 0.0, skin, 1, 1};
  const sph::UpdateFlags fp = update(c, s, r, tl, dt, true);
  EXPECT_FALSE(fp.rebuild || fp.diverged);
  EXPECT_DOUBLE_EQ(s.vel_h[2], -0.5 * p.gravity * dt);
  EXPECT_DOUBLE_EQ(s.rho_h[0], p.rho0 + 0.5 * dt * 50.0);
  const sph::UpdateFlags f = update(c, s, r, tl, dt, false);
  EXPECT_FALSE(f.rebuild || f.diverged);
  EXPECT_DOUBLE_EQ(s.vel[2], -p.gravity * dt);
  EXPECT_DOUBLE_EQ(s.pos[2], 0.5 - 0.5 * p.gravity * dt * dt);
  EXPECT_DOUBLE_EQ(s.pos[0], 0.1 * dt);
  EXPECT_DOUBLE_EQ(s.rho[0], p.rho0 + dt * 50.0);
  for (int k = 0; k < 6; ++k) EXPECT_EQ(s.sig[k], 0.0);
  EXPECT_EQ(tl.corrections, 0);
  EXPECT_EQ(tl.flow + tl.return_map + tl.base_friction + tl.base_work, 0.0);
}

// The corrector reports what the solver acts on: a displacement beyond half
// the skin since the neighbour build (rebuild), a speed above the sound
// speed (diverged); a particle below the base is put back and counted.
TEST(Integrator, ReportsRebuildDivergenceAndCorrections) {
  const sph::SolverParams p = params();
  const sph::DruckerPragerBui2008 dp{};
  sph::DynamicBoundaryCrespo2007 no_wall;
  const double dt = 1e-3, skin = 0.1 * p.h;
  const sph::UpdateFn update = sph::predictor_corrector(p);
  const sph::UpdateContext c{p, dp, no_wall, 0.0, skin, 1, 1};
  {
    sph::ParticleState s = state({0, 0, 0.5}, std::vector<double>(6, 0.0), p.rho0);
    s.vel_h = {skin / dt, 0, 0};  // moves one skin in the corrector
    sph::StageRates r = rates(1, 1);
    sph::Tallies tl;
    const sph::UpdateFlags f = update(c, s, r, tl, dt, false);
    EXPECT_TRUE(f.rebuild);
    EXPECT_FALSE(f.diverged);
  }
  {
    sph::ParticleState s = state({0, 0, 0.5}, std::vector<double>(6, 0.0), p.rho0);
    s.vel = {2.0 * p.sound_speed, 0, 0};
    sph::StageRates r = rates(1, 1);
    sph::Tallies tl;
    EXPECT_TRUE(update(c, s, r, tl, dt, false).diverged);
  }
  {
    sph::ParticleState s = state({0, 0, 1e-6}, std::vector<double>(6, 0.0), p.rho0);
    s.vel_h = {0, 0, -0.01};  // through the base in one step
    sph::StageRates r = rates(1, 1);
    sph::Tallies tl;
    update(c, s, r, tl, dt, false);
    EXPECT_GE(s.pos[2], 0.0);
    EXPECT_EQ(tl.corrections, 1);
  }
}
