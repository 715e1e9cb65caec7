// SPDX-License-Identifier: GPL-2.0-or-later
#include "sph/solver.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <istream>
#include <limits>
#include <ostream>
#include <sstream>
#include <stdexcept>

#include "sph/kernel_cubic_spline.hpp"
#include "sph/kernel_wendland_c2.hpp"
#include "sph/thread_share.hpp"

namespace sph {

// ---------------------------------------------------------------- solver
Solver::Solver(const SolverParams& p) : p_(p) {
  dp_.K = p.K;
  dp_.G = p.G;
  dp_.alpha_phi = p.alpha_phi;
  dp_.k_c = p.k_c;
  dp_.sin_psi = p.sin_psi;
  support_ = 2.0 * p.h;
  av_ = ArtificialViscosityMonaghan1992(p.av_alpha, p.av_beta, p.sound_speed, p.h);
  if (p.artificial_stress > 0) {
    if (p.kernel == KernelKind::wendland_c2) as_.setup(KernelWendlandC2(p.h), p.artificial_stress, p.dx);
    else as_.setup(KernelCubicSpline(p.h), p.artificial_stress, p.dx);
  }
  cutoff_ = support_ + p.skin_over_h * p.h;
  threads_ = std::max(1, p.threads);
  parts_ = sph::sum_parts(threads_);
  ghosts_.setup(p.base, p.periodic_x, p.Lx, p.periodic_y, p.Ly, p.gravity);
  if (p.wall) {
    const double r_max = p.wall_params.r_i + p.wall_params.speed * p.t_max_expected;
    wall_.setup(p.wall_params, std::min(r_max, 50.0 * p.wall_params.r_i + 1.0));
  }
  rates_fn_ = pair_loop(p);
  update_fn_ = predictor_corrector(p);
}

Solver::~Solver() = default;

int Solver::set_threads(int threads) {
  threads_ = std::min(std::max(threads, 1), parts_);
  return threads_;
}

void Solver::set_particles(const std::vector<double>& pos, const std::vector<double>& vel,
                           const std::vector<double>& sig) {
  const std::size_t n = pos.size() / 3;
  ParticleState& s = state_;
  s.n = n;
  s.pos = pos;
  s.vel = vel.empty() ? std::vector<double>(3 * n, 0.0) : vel;
  s.sig = sig.empty() ? std::vector<double>(6 * n, 0.0) : sig;
  s.rho.assign(n, p_.rho0);
  s.eps_p.assign(n, 0.0);
  s.id.resize(n);
  for (std::size_t i = 0; i < n; ++i) s.id[i] = static_cast<long>(i);
  s.pos_h.resize(3 * n);
  s.vel_h.resize(3 * n);
  s.rho_h.resize(n);
  s.sig_h.resize(6 * n);
  s.ref_pos = s.pos;
  size_buffers();
  reserve_extras();
  need_rebuild_ = true;
}

// The rates (per part), the neighbour search's arrays and the pair lists
// for the state's particle count.
void Solver::size_buffers() {
  const std::size_t n = state_.n;
  StageRates& r = rates_;
  r.rec.assign(kRecord * n, 0.0);
  r.mirror_az.assign(n, 0.0);
  r.wall_an.assign(n, 0.0);
  r.acc.assign(parts_, std::vector<double>(3 * n));
  r.drho.assign(parts_, std::vector<double>(n));
  r.L.assign(parts_, std::vector<double>(9 * n));
  r.power.assign(parts_, StagePowers());
  if (p_.artificial_stress > 0) {
    r.asR.assign(6 * n, 0.0);
    r.astens.assign(n, 0);
  }
  search_.size(n, parts_);
}

// Capacity of the boundary particles' arrays: mirrors (at most 8 per
// particle with periodic images), the wall's particles (its current size
// with a margin for the refills).
void Solver::reserve_extras() {
  const std::size_t n = state_.n;
  std::size_t cap_m = (p_.periodic_x || p_.periodic_y) ? 8 * n : n;
  std::size_t cap_w = 0;
  if (p_.wall) cap_w = 4 * wall_.size() + 1024;
  std::size_t cap = cap_m + cap_w;
  ExtraParticles& x = extras_;
  x.msrc.reserve(cap_m);
  x.mxf.reserve(cap_m);
  x.pos.reserve(3 * cap);
  x.vel.reserve(3 * cap);
  x.rho.reserve(cap);
  x.sig.reserve(6 * cap);
  x.sr2.reserve(6 * cap);
  if (p_.artificial_stress > 0) {
    x.asR.reserve(6 * cap);
    x.astens.reserve(cap);
  }
  x.inv_rho.reserve(cap);
  x.norm.reserve(3 * cap_w);
  x.wq.reserve(cap_w);
  search_.reserve_extras(cap);
  rates_.wdrho.assign(parts_, {});
  for (auto& w : rates_.wdrho) w.reserve(cap_w);
}

double Solver::max_speed() const {
  const ParticleState& s = state_;
  double v2 = 0;
  for (std::size_t i = 0; i < s.n; ++i)
    v2 = std::max(v2, s.vel[3 * i] * s.vel[3 * i] + s.vel[3 * i + 1] * s.vel[3 * i + 1] +
                          s.vel[3 * i + 2] * s.vel[3 * i + 2]);
  return std::sqrt(v2);
}

double Solver::stable_dt() const {
  return p_.cfl * p_.h / (p_.sound_speed + max_speed());
}

double Solver::wall_radius() const { return p_.wall ? wall_.radius(t_) : 0.0; }

double Solver::wall_clearance() const {
  const ParticleState& s = state_;
  if (!p_.wall) return std::numeric_limits<double>::infinity();
  double rmax = 0;
  for (std::size_t i = 0; i < s.n; ++i)
    rmax = std::max(rmax, std::hypot(s.pos[3 * i], s.pos[3 * i + 1]));
  return wall_.radius(t_) - (rmax + 0.5 * p_.dx);
}

Energies Solver::energies() const {
  const ParticleState& s = state_;
  Energies e;
  double v2 = 0, z = 0, el = 0;
  for (std::size_t i = 0; i < s.n; ++i) {
    v2 += s.vel[3 * i] * s.vel[3 * i] + s.vel[3 * i + 1] * s.vel[3 * i + 1] + s.vel[3 * i + 2] * s.vel[3 * i + 2];
    z += s.pos[3 * i + 2];
    el += dp_.energy_density(&s.sig[6 * i]) / s.rho[i];
  }
  e.kinetic = 0.5 * p_.mass * v2;
  e.potential = p_.mass * p_.gravity * z;
  e.elastic = p_.mass * el;
  return e;
}

void Solver::gather(const std::vector<double>& field, int comps, std::vector<double>& out) const {
  const ParticleState& s = state_;
  out.resize(s.n * comps);
  for (std::size_t i = 0; i < s.n; ++i)
    for (int c = 0; c < comps; ++c) out[s.id[i] * comps + c] = field[i * comps + c];
}

// Every boundary particle's row depends on its own source only, so the
// rows are split between the threads (the same values for any split): on
// two threads this was 4.5 % of the main thread's time while the other
// waited (paper a = 2.0 column, 2026-12-23).
void Solver::refresh_extras(double t, bool half, bool all) {
  const ParticleState& s = state_;
  ExtraParticles& ex = extras_;
  const bool mirrors = ex.nm > 0, wall = p_.wall && ex.nw > 0;
  const long nm = static_cast<long>(ex.nm);
#pragma omp parallel num_threads(threads_) if (threads_ > 1)
  {
    const int T = omp_get_num_threads(), u = omp_get_thread_num();
    if (mirrors) {
      const ThreadShare ms = even_share(nm, T, u);
      const long b = ms.b, e = ms.e;
      ghosts_.refresh(b, e, ex.msrc.data(), ex.mxf.data(), s.x(half).data(), s.v(half).data(),
                      s.density(half).data(), s.stress(half).data(), ex.pos.data(), ex.vel.data(), ex.rho.data(),
                      ex.sig.data());
      for (long k = b; k < e; ++k) {
        const double ir = 1.0 / ex.rho[k];
        ex.inv_rho[k] = ir;
        for (int c = 0; c < 6; ++c) ex.sr2[6 * k + c] = ex.sig[6 * k + c] * ir * ir;
      }
      if (p_.artificial_stress > 0)
        for (long k = b; k < e; ++k) ex.astens[k] = as_.tensor(&ex.sig[6 * k], ex.rho[k], &ex.asR[6 * k]);
    }
    if (wall) {
      wall_.kinematics(t, T, u, all, ex.pos.data() + 3 * ex.nm, ex.vel.data() + 3 * ex.nm, ex.norm.data());
      wall_.pair_state(half, T, u, ex.rho.data() + ex.nm, ex.inv_rho.data() + ex.nm, ex.wq.data());
    }
  }
}

// The boundary particles (ghosts of the base, the wall's) and their arrays.
void Solver::size_extras() {
  const ParticleState& s = state_;
  ExtraParticles& ex = extras_;
  ghosts_.select(s.n, s.pos.data(), cutoff_, ex.msrc, ex.mxf);
  ex.nm = ex.msrc.size();
  ex.nw = p_.wall ? wall_.size() : 0;
  const std::size_t ne = ex.nm + ex.nw;
  ex.pos.resize(3 * ne);
  ex.vel.resize(3 * ne);
  ex.rho.resize(ne);
  ex.sig.resize(6 * ex.nm);
  ex.sr2.resize(6 * ex.nm);
  if (p_.artificial_stress > 0) {
    ex.asR.resize(6 * ex.nm);
    ex.astens.resize(ex.nm);
  }
  ex.inv_rho.resize(ne);
  ex.norm.resize(3 * ex.nw);
  ex.wq.resize(ex.nw);
  for (auto& w : rates_.wdrho) w.resize(ex.nw);
}

void Solver::rebuild() {
  ++builds_;
  search_.sort_material(state_, cutoff_);
  size_extras();
  refresh_extras(t_, false, true);
  search_.bin_extras(extras_);
  // ---- pair lists
  search_.balance_parts(static_cast<long>(state_.n), parts_);
  search_.build_lists(state_, extras_, cutoff_ * cutoff_, parts_, threads_);
  state_.ref_pos = state_.pos;
  ref_wall_radius_ = wall_radius();
  need_rebuild_ = false;
}

bool Solver::check_state() {
  const ParticleState& s = state_;
  // names the first offending particle and quantity
  std::ostringstream msg;
  for (std::size_t i = 0; i < s.n; ++i) {
    const char* q = nullptr;
    double val = 0;
    for (int d = 0; d < 3 && !q; ++d)
      if (!std::isfinite(s.pos[3 * i + d])) { q = "position"; val = s.pos[3 * i + d]; }
    for (int d = 0; d < 3 && !q; ++d)
      if (!std::isfinite(s.vel[3 * i + d])) { q = "velocity"; val = s.vel[3 * i + d]; }
    if (!q && !std::isfinite(s.rho[i])) { q = "density"; val = s.rho[i]; }
    for (int c = 0; c < 6 && !q; ++c)
      if (!std::isfinite(s.sig[6 * i + c])) { q = "stress"; val = s.sig[6 * i + c]; }
    if (q) {
      msg << "diverged at step " << step_ << " (t = " << t_ << " s): particle " << s.id[i] << " has "
          << q << " = " << val;
      div_.message = msg.str();
      return false;
    }
  }
  // runaway speed
  std::size_t worst = 0;
  double v2max = -1;
  for (std::size_t i = 0; i < s.n; ++i) {
    const double v2 = s.vel[3 * i] * s.vel[3 * i] + s.vel[3 * i + 1] * s.vel[3 * i + 1] + s.vel[3 * i + 2] * s.vel[3 * i + 2];
    if (v2 > v2max) { v2max = v2; worst = i; }
  }
  msg << "diverged at step " << step_ << " (t = " << t_ << " s): particle " << s.id[worst]
      << " has velocity magnitude " << std::sqrt(v2max) << " m/s above the sound speed "
      << p_.sound_speed << " m/s (runaway kinetic energy)";
  div_.message = msg.str();
  return false;
}

bool Solver::step(double dt) {
  if (div_.diverged) return false;
  if (p_.wall) {
    if (wall_.update_rings(t_)) need_rebuild_ = true;
    const double skin = cutoff_ - support_;
    if (std::fabs(wall_.radius(t_) - ref_wall_radius_) > 0.5 * skin) need_rebuild_ = true;
  }
  if (need_rebuild_) rebuild();
  else refresh_extras(t_, false);
  rates_fn_(pair_context(), state_, extras_, search_.lists(), false, rates_);
  update_fn_(update_context(), state_, rates_, tallies_, dt, true);
  refresh_extras(t_ + 0.5 * dt, true);
  rates_fn_(pair_context(), state_, extras_, search_.lists(), true, rates_);
  const UpdateFlags f = update_fn_(update_context(), state_, rates_, tallies_, dt, false);
  if (f.rebuild) need_rebuild_ = true;
  if (f.diverged) div_.diverged = true;
  tallies_.viscosity += rates_.sum.av * dt;
  tallies_.wall += rates_.sum.wall * dt;
  tallies_.artificial_stress += rates_.sum.as * dt;
  tallies_.base_work += rates_.sum.mirror * dt;
  long pairs = 0;
  for (const auto& l : search_.lists().lists) pairs += static_cast<long>(l.size());
  pairs_processed_ += 2 * pairs;
  t_ += dt;
  ++step_;
  if (div_.diverged) return check_state();
  return true;
}

long Solver::listed_pairs() const {
  long n = 0;
  for (const auto& l : search_.lists().lists) n += static_cast<long>(l.size());
  return n;
}

long Solver::interacting_pairs() const {
  const ParticleState& s = state_;
  const ExtraParticles& ex = extras_;
  const double s2 = support_ * support_;
  long cnt = 0;
  const PairLists& pl = search_.lists();
  for (int t = 0; t < static_cast<int>(pl.lists.size()); ++t) {
    const std::vector<int>& list = pl.lists[t];
    for (long i = pl.range[t]; i < pl.range[t + 1]; ++i) {
      const int* nb = list.data() + pl.begin[i];
      const int cm = pl.n_mat[i], ce = pl.n_mirror[i] + pl.n_wall[i];
      for (int k = 0; k < cm + ce; ++k) {
        const int j = nb[k];
        const double* q = k < cm ? &s.pos[3 * j] : &ex.pos[3 * j];
        const double dx = s.pos[3 * i] - q[0], dy = s.pos[3 * i + 1] - q[1], dz = s.pos[3 * i + 2] - q[2];
        cnt += dx * dx + dy * dy + dz * dz < s2;
      }
    }
  }
  return cnt;
}

// ---------------------------------------------------------------- checkpoint
namespace {
const char kMagic[8] = {'S', 'P', 'H', 'C', 'K', 'P', '0', '4'};
template <class T>
void put(std::ostream& os, const T& v) { os.write(reinterpret_cast<const char*>(&v), sizeof(T)); }
template <class T>
void get(std::istream& is, T& v) { is.read(reinterpret_cast<char*>(&v), sizeof(T)); }
template <class T>
void put_vec(std::ostream& os, const std::vector<T>& v) {
  const uint64_t n = v.size();
  put(os, n);
  os.write(reinterpret_cast<const char*>(v.data()), static_cast<std::streamsize>(n * sizeof(T)));
}
template <class T>
void get_vec(std::istream& is, std::vector<T>& v) {
  uint64_t n = 0;
  get(is, n);
  v.resize(n);
  is.read(reinterpret_cast<char*>(v.data()), static_cast<std::streamsize>(n * sizeof(T)));
}
}  // namespace

void Solver::save(std::ostream& os) const {
  os.write(kMagic, 8);
  put(os, static_cast<uint64_t>(state_.n));
  put(os, t_);
  put(os, step_);
  put_vec(os, state_.pos);
  put_vec(os, state_.vel);
  put_vec(os, state_.rho);
  put_vec(os, state_.sig);
  put_vec(os, state_.eps_p);
  put_vec(os, state_.id);
  put(os, tallies_.flow);
  put(os, tallies_.return_map);
  put(os, tallies_.base_friction);
  put(os, tallies_.wall_friction);
  put(os, tallies_.base_work);
  put(os, tallies_.viscosity);
  put(os, tallies_.wall);
  put(os, tallies_.artificial_stress);
  put(os, pairs_processed_);
  put(os, tallies_.corrections);
  // the wall: each ring's particle count and angles, then the densities
  std::vector<int> rings;
  std::vector<double> angles, wrho;
  if (p_.wall) {
    for (const auto& ring : wall_.angles()) {
      rings.push_back(static_cast<int>(ring.size()));
      angles.insert(angles.end(), ring.begin(), ring.end());
    }
    wrho = wall_.density();
  }
  put_vec(os, rings);
  put_vec(os, angles);
  put_vec(os, wrho);
}

void Solver::load(std::istream& is) {
  char magic[8];
  is.read(magic, 8);
  if (!is || std::memcmp(magic, kMagic, 8) != 0) throw std::runtime_error("not an SPH checkpoint");
  uint64_t n = 0;
  get(is, n);
  if (n != state_.n) throw std::runtime_error("checkpoint particle count does not match the case");
  get(is, t_);
  get(is, step_);
  get_vec(is, state_.pos);
  get_vec(is, state_.vel);
  get_vec(is, state_.rho);
  get_vec(is, state_.sig);
  get_vec(is, state_.eps_p);
  get_vec(is, state_.id);
  get(is, tallies_.flow);
  get(is, tallies_.return_map);
  get(is, tallies_.base_friction);
  get(is, tallies_.wall_friction);
  get(is, tallies_.base_work);
  get(is, tallies_.viscosity);
  get(is, tallies_.wall);
  get(is, tallies_.artificial_stress);
  get(is, pairs_processed_);
  get(is, tallies_.corrections);
  std::vector<int> rings;
  std::vector<double> angles, wrho;
  get_vec(is, rings);
  get_vec(is, angles);
  get_vec(is, wrho);
  if (!is) throw std::runtime_error("checkpoint truncated");
  if (p_.wall) {
    std::vector<std::vector<double>> th;
    std::size_t q = 0;
    for (int n : rings) {
      if (n < 0 || q + n > angles.size()) throw std::runtime_error("checkpoint: wall rings do not match");
      th.emplace_back(angles.begin() + q, angles.begin() + q + n);
      q += n;
    }
    wall_.set_state(th, wrho);
  }
  need_rebuild_ = true;
}

}  // namespace sph
