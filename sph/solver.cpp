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

namespace sph {

namespace {

inline void thread_range(long n, int T, int t, long& b, long& e) {
  b = n * t / T;
  e = n * (t + 1) / T;
}

}  // namespace

// ---------------------------------------------------------------- pair loop
// One stage's rates: for every material particle the material pairs
// (material_interaction_Bui2008.hpp), the mirror pairs of the base
// (ghost_base_Bui2008.hpp) and the wall pairs of the cylinder
// (dynamic_boundary_Crespo2007.hpp), composed at compile time for the
// features that are on. Each thread sums into its own buffers over the pair
// lists of its particle range; the buffers are then reduced in thread order
// (deterministic for a given thread count).
template <class Kern, bool AV, bool AS, bool Wall, bool FreeSlip>
struct RatesKernel {
  static StageView view(const Solver& s, bool half) {
    StageView v;
    v.P = half ? s.pos_h_.data() : s.pos_.data();
    v.V = half ? s.vel_h_.data() : s.vel_.data();
    v.R = half ? s.rho_h_.data() : s.rho_.data();
    v.sr2 = s.sr2_.data();
    v.inv_rho = s.inv_rho_.data();
    v.ep = s.epos_.data();
    v.ev = s.evel_.data();
    v.erho = s.erho_.data();
    v.einv = s.einv_rho_.data();
    v.esr2 = s.esr2_.data();
    v.wq = s.wq_.data();
    v.wn = s.enorm_.data();
    if constexpr (AS) {
      v.asR = s.asR_.data();
      v.easR = s.easR_.data();
      v.astens = s.astens_.data();
      v.eastens = s.eastens_.data();
    }
    v.nm = static_cast<long>(s.nm_);
    v.m = s.p_.mass;
    return v;
  }

  // The stage's per-particle terms of the thread's even share [b, e): 1/rho,
  // sigma/rho^2, the artificial stress R; and the thread's zeroed buffers.
  static void prepare(Solver& s, bool half, int t, long b, long e) {
    const double* R = half ? s.rho_h_.data() : s.rho_.data();
    const double* S = half ? s.sig_h_.data() : s.sig_.data();
    for (long i = b; i < e; ++i) {
      const double ir = 1.0 / R[i];
      s.inv_rho_[i] = ir;
      const double ir2 = ir * ir;
      for (int c = 0; c < 6; ++c) s.sr2_[6 * i + c] = S[6 * i + c] * ir2;
      if constexpr (AS) s.astens_[i] = s.as_.tensor(S + 6 * i, R[i], &s.asR_[6 * i]);
    }
    const long n = static_cast<long>(s.n_);
    std::fill(s.tacc_[t].begin(), s.tacc_[t].begin() + 3 * n, 0.0);
    std::fill(s.tdrho_[t].begin(), s.tdrho_[t].begin() + n, 0.0);
    std::fill(s.tL_[t].begin(), s.tL_[t].begin() + 9 * n, 0.0);
    if constexpr (Wall) std::fill(s.twdrho_[t].begin(), s.twdrho_[t].begin() + s.nw_, 0.0);
  }

  // The pairs of thread t's own pair lists: the particle range the lists were
  // built for (balanced by pair work), not the even split. The tallies go
  // to s.tpower_[t] (pw, a local that is not returned, stays in registers).
  static void pairs(Solver& s, const StageView v, const Kern kern, int t) {
    const ArtificialViscosityMonaghan1992 av = s.av_;
    const ArtificialStressGray2001& as = s.as_;
    double* acc = s.tacc_[t].data();
    double* drho = s.tdrho_[t].data();
    double* L = s.tL_[t].data();
    double* wdrho = Wall ? s.twdrho_[t].data() : nullptr;
    const int* list = s.pl_.lists[t].data();
    StagePowers pw;
    for (long i = s.pl_.range[t]; i < s.pl_.range[t + 1]; ++i) {
      const ParticleI pi(v, i);
      RatesI ri;
      const int* nb = list + s.pl_.begin[i];
      const int cm = s.pl_.n_mat[i], cg = s.pl_.n_mirror[i];
      material_pairs<Kern, AV, AS>(kern, av, as, v, i, pi, nb, cm, ri, acc, drho, L, pw);
      s.mirror_az_[i] = mirror_pairs<Kern, AV, AS>(kern, av, as, v, i, pi, nb + cm, cg, ri, pw);
      if constexpr (Wall) {
        const int cw = s.pl_.n_wall[i];
        double wax = 0.0, way = 0.0;
        wall_pairs<Kern, AV, FreeSlip>(kern, av, v, pi, nb + cm + cg, cw, ri, wdrho, pw, wax, way);
        s.wall_an_[i] = wall_normal_force(cw, pi.x[0], pi.x[1], wax, way);
      }
      for (int d = 0; d < 3; ++d) acc[3 * i + d] += ri.a[d];
      drho[i] += ri.dr;
      for (int c = 0; c < 9; ++c) L[9 * i + c] += ri.l[c];
    }
    pw.mirror_fz *= v.m;
    s.tpower_[t] = pw;
  }

  // Adds the other threads' buffers into thread 0's, rows [b, e) (and the
  // thread's even share of the wall particles), in thread order.
  static void reduce(Solver& s, int t, long b, long e) {
    const int T = s.threads_;
    double* acc0 = s.tacc_[0].data();
    double* drho0 = s.tdrho_[0].data();
    double* L0 = s.tL_[0].data();
    for (long i = b; i < e; ++i) {
      for (int u = 1; u < T; ++u) {
        const double* a = s.tacc_[u].data();
        const double* d = s.tdrho_[u].data();
        const double* l = s.tL_[u].data();
        acc0[3 * i] += a[3 * i];
        acc0[3 * i + 1] += a[3 * i + 1];
        acc0[3 * i + 2] += a[3 * i + 2];
        drho0[i] += d[i];
        for (int c = 0; c < 9; ++c) L0[9 * i + c] += l[9 * i + c];
      }
    }
    if constexpr (Wall) {
      long wb, we;
      thread_range(static_cast<long>(s.nw_), T, t, wb, we);
      double* w0 = s.twdrho_[0].data();
      for (long w = wb; w < we; ++w)
        for (int u = 1; u < T; ++u) w0[w] += s.twdrho_[u][w];
    }
  }

  static void run(Solver& s, bool half) {
    const Kern kern(s.p_.h);
    StageView v = view(s, half);
    v.supp2 = kern.support2;
    const int T = s.threads_;
#pragma omp parallel num_threads(T)
    {
      const int t = omp_get_thread_num();
      long b, e;
      thread_range(static_cast<long>(s.n_), T, t, b, e);
      prepare(s, half, t, b, e);
#pragma omp barrier
      pairs(s, v, kern, t);
#pragma omp barrier
      if (T > 1) reduce(s, t, b, e);
    }
    StagePowers sum;
    for (int u = 0; u < T; ++u) {
      const StagePowers& p = s.tpower_[u];
      sum.av += p.av;
      sum.wall += p.wall;
      sum.mirror_fz += p.mirror_fz;
      sum.mirror += p.mirror;
      sum.as += p.as;
    }
    s.stage_as_power_ = sum.as;
    s.stage_mirror_power_ = sum.mirror;
    s.mirror_force_z_ = sum.mirror_fz;
    s.stage_av_power_ = sum.av;
    s.stage_wall_power_ = sum.wall;
  }
};


struct Dispatch {
  template <class Kern, bool AV, bool AS, bool Wall>
  static Solver::RatesFn slip(const SolverParams& p) {
    if (p.wall_free_slip) return &RatesKernel<Kern, AV, AS, Wall, true>::run;
    return &RatesKernel<Kern, AV, AS, Wall, false>::run;
  }
  template <class Kern, bool AV, bool AS>
  static Solver::RatesFn wall(const SolverParams& p) {
    if (p.wall) return slip<Kern, AV, AS, true>(p);
    return &RatesKernel<Kern, AV, AS, false, false>::run;
  }
  template <class Kern, bool AV>
  static Solver::RatesFn as(const SolverParams& p) {
    if (p.artificial_stress > 0) return wall<Kern, AV, true>(p);
    return wall<Kern, AV, false>(p);
  }
  template <class Kern>
  static Solver::RatesFn av(const SolverParams& p) {
    if (p.av_alpha > 0 || p.av_beta > 0) return as<Kern, true>(p);
    return as<Kern, false>(p);
  }
  static Solver::RatesFn rates(const SolverParams& p) {
    if (p.kernel == KernelKind::wendland_c2) return av<KernelWendlandC2>(p);
    return av<KernelCubicSpline>(p);
  }
};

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
  ghosts_.setup(p.base, p.periodic_x, p.Lx, p.periodic_y, p.Ly, p.gravity);
  if (p.wall) {
    const double r_max = p.wall_params.r_i + p.wall_params.speed * p.t_max_expected;
    wall_.setup(p.wall_params, std::min(r_max, 50.0 * p.wall_params.r_i + 1.0));
  }
  rates_fn_ = Dispatch::rates(p);
  update_fn_ = predictor_corrector(p);
}

Solver::~Solver() = default;

void Solver::set_particles(const std::vector<double>& pos, const std::vector<double>& vel,
                           const std::vector<double>& sig) {
  n_ = pos.size() / 3;
  pos_ = pos;
  vel_ = vel.empty() ? std::vector<double>(3 * n_, 0.0) : vel;
  sig_ = sig.empty() ? std::vector<double>(6 * n_, 0.0) : sig;
  rho_.assign(n_, p_.rho0);
  eps_p_.assign(n_, 0.0);
  id_.resize(n_);
  for (std::size_t i = 0; i < n_; ++i) id_[i] = static_cast<long>(i);
  pos_h_.resize(3 * n_);
  vel_h_.resize(3 * n_);
  rho_h_.resize(n_);
  sig_h_.resize(6 * n_);
  ref_pos_ = pos_;
  sr2_.resize(6 * n_);
  inv_rho_.resize(n_);
  mirror_az_.assign(n_, 0.0);
  wall_an_.assign(n_, 0.0);
  tacc_.assign(threads_, std::vector<double>(3 * n_));
  tdrho_.assign(threads_, std::vector<double>(n_));
  tL_.assign(threads_, std::vector<double>(9 * n_));
  tpower_.assign(threads_, StagePowers());
  if (p_.artificial_stress > 0) {
    asR_.assign(6 * n_, 0.0);
    astens_.assign(n_, 0);
  }
  cell_of_.resize(n_);
  order_.resize(n_);
  scratch_.reserve(std::max<std::size_t>(9 * n_, 64));
  scratch_id_.reserve(n_);
  pl_.lists.assign(threads_, {});
  for (auto& l : pl_.lists) l.reserve(64 * (n_ / threads_ + 1));
  pl_.begin.resize(n_);
  pl_.n_mat.resize(n_);
  pl_.n_mirror.resize(n_);
  pl_.n_wall.resize(n_);
  pl_.range.resize(threads_ + 1);
  // extras capacity: mirrors (at most 8 per particle with periodic images), wall
  std::size_t cap_m = (p_.periodic_x || p_.periodic_y) ? 8 * n_ : n_;
  std::size_t cap_w = 0;
  if (p_.wall) {
    // capacity reserved by the wall itself; ask for its current size x margin
    cap_w = 4 * wall_.size() + 1024;
  }
  std::size_t cap = cap_m + cap_w;
  msrc_.reserve(cap_m);
  mxf_.reserve(cap_m);
  epos_.reserve(3 * cap);
  evel_.reserve(3 * cap);
  erho_.reserve(cap);
  esig_.reserve(6 * cap);
  esr2_.reserve(6 * cap);
  if (p_.artificial_stress > 0) {
    easR_.reserve(6 * cap);
    eastens_.reserve(cap);
  }
  einv_rho_.reserve(cap);
  enorm_.reserve(3 * cap_w);
  wq_.reserve(cap_w);
  ecell_of_.reserve(cap);
  eorder_.reserve(cap);
  twdrho_.assign(threads_, {});
  for (auto& w : twdrho_) w.reserve(cap_w);
  need_rebuild_ = true;
}

double Solver::max_speed() const {
  double v2 = 0;
  for (std::size_t i = 0; i < n_; ++i)
    v2 = std::max(v2, vel_[3 * i] * vel_[3 * i] + vel_[3 * i + 1] * vel_[3 * i + 1] +
                          vel_[3 * i + 2] * vel_[3 * i + 2]);
  return std::sqrt(v2);
}

double Solver::stable_dt() const {
  return p_.cfl * p_.h / (p_.sound_speed + max_speed());
}

double Solver::wall_radius() const { return p_.wall ? wall_.radius(t_) : 0.0; }

double Solver::wall_clearance() const {
  if (!p_.wall) return std::numeric_limits<double>::infinity();
  double rmax = 0;
  for (std::size_t i = 0; i < n_; ++i)
    rmax = std::max(rmax, std::hypot(pos_[3 * i], pos_[3 * i + 1]));
  return wall_.radius(t_) - (rmax + 0.5 * p_.dx);
}

Energies Solver::energies() const {
  Energies e;
  double v2 = 0, z = 0, el = 0;
  for (std::size_t i = 0; i < n_; ++i) {
    v2 += vel_[3 * i] * vel_[3 * i] + vel_[3 * i + 1] * vel_[3 * i + 1] + vel_[3 * i + 2] * vel_[3 * i + 2];
    z += pos_[3 * i + 2];
    el += dp_.energy_density(&sig_[6 * i]) / rho_[i];
  }
  e.kinetic = 0.5 * p_.mass * v2;
  e.potential = p_.mass * p_.gravity * z;
  e.elastic = p_.mass * el;
  return e;
}

void Solver::gather(const std::vector<double>& field, int comps, std::vector<double>& out) const {
  out.resize(n_ * comps);
  for (std::size_t i = 0; i < n_; ++i)
    for (int c = 0; c < comps; ++c) out[id_[i] * comps + c] = field[i * comps + c];
}

void Solver::refresh_extras(double t, bool half) {
  if (nm_ > 0) {
    ghosts_.refresh(nm_, msrc_.data(), mxf_.data(), half ? pos_h_.data() : pos_.data(),
                    half ? vel_h_.data() : vel_.data(), half ? rho_h_.data() : rho_.data(),
                    half ? sig_h_.data() : sig_.data(), epos_.data(), evel_.data(), erho_.data(),
                    esig_.data());
    for (std::size_t k = 0; k < nm_; ++k) {
      const double ir = 1.0 / erho_[k];
      einv_rho_[k] = ir;
      for (int c = 0; c < 6; ++c) esr2_[6 * k + c] = esig_[6 * k + c] * ir * ir;
    }
    if (p_.artificial_stress > 0)
      for (std::size_t k = 0; k < nm_; ++k) eastens_[k] = as_.tensor(&esig_[6 * k], erho_[k], &easR_[6 * k]);
  }
  if (p_.wall && nw_ > 0) {
    wall_.kinematics(t, epos_.data() + 3 * nm_, evel_.data() + 3 * nm_, enorm_.data());
    wall_.pair_state(half, erho_.data() + nm_, einv_rho_.data() + nm_, wq_.data());
  }
}

// The material particles sorted by cell of a grid over them (a stable
// counting sort), every per-particle array permuted alike.
void Solver::sort_material_by_cell() {
  const long n = static_cast<long>(n_);
  // ---- grid over the material
  double lo[3] = {1e300, 1e300, 1e300}, hi[3] = {-1e300, -1e300, -1e300};
  for (long i = 0; i < n; ++i)
    for (int d = 0; d < 3; ++d) {
      lo[d] = std::min(lo[d], pos_[3 * i + d]);
      hi[d] = std::max(hi[d], pos_[3 * i + d]);
    }
  grid_.setup(lo, hi, cutoff_, cutoff_);
  const long nc = grid_.ncell;
  // ---- sort the material by cell (stable counting sort)
  cstart_.assign(nc + 1, 0);
  for (long i = 0; i < n; ++i) {
    int c[3] = {0, 0, 0};
    grid_.coords(&pos_[3 * i], c);
    cell_of_[i] = static_cast<int>(grid_.index(c));
    ++cstart_[cell_of_[i] + 1];
  }
  for (long c = 0; c < nc; ++c) cstart_[c + 1] += cstart_[c];
  {
    // order_[new] = old
    std::vector<long>& fill = ecstart_;  // reuse as cursor
    fill.assign(cstart_.begin(), cstart_.end() - 1);
    for (long i = 0; i < n; ++i) order_[fill[cell_of_[i]]++] = static_cast<int>(i);
  }
  auto permute = [&](std::vector<double>& a, int comps) {
    scratch_.resize(a.size());
    for (long k = 0; k < n; ++k)
      for (int c = 0; c < comps; ++c) scratch_[k * comps + c] = a[order_[k] * comps + c];
    std::copy(scratch_.begin(), scratch_.end(), a.begin());
  };
  permute(pos_, 3);
  permute(vel_, 3);
  permute(rho_, 1);
  permute(sig_, 6);
  permute(eps_p_, 1);
  scratch_id_.resize(n);
  for (long k = 0; k < n; ++k) scratch_id_[k] = id_[order_[k]];
  std::copy(scratch_id_.begin(), scratch_id_.end(), id_.begin());
  for (long i = 0; i < n; ++i) {
    int c[3] = {0, 0, 0};
    grid_.coords(&pos_[3 * i], c);
    cell_of_[i] = static_cast<int>(grid_.index(c));
  }
}

// The boundary particles (ghosts of the base, the wall's) and their arrays.
void Solver::size_extras() {
  ghosts_.select(n_, pos_.data(), cutoff_, msrc_, mxf_);
  nm_ = msrc_.size();
  nw_ = p_.wall ? wall_.size() : 0;
  const std::size_t ne = nm_ + nw_;
  epos_.resize(3 * ne);
  evel_.resize(3 * ne);
  erho_.resize(ne);
  esig_.resize(6 * nm_);
  esr2_.resize(6 * nm_);
  if (p_.artificial_stress > 0) {
    easR_.resize(6 * nm_);
    eastens_.resize(nm_);
  }
  einv_rho_.resize(ne);
  enorm_.resize(3 * nw_);
  wq_.resize(nw_);
  for (auto& w : twdrho_) w.resize(nw_);
}

// The boundary particles binned in the material's grid.
void Solver::bin_extras() {
  const long nc = grid_.ncell;
  const std::size_t ne = nm_ + nw_;
  ecell_of_.resize(ne);
  ecstart_.assign(nc + 1, 0);
  for (std::size_t k = 0; k < ne; ++k) {
    int c[3] = {0, 0, 0};
    if (grid_.coords(&epos_[3 * k], c)) {
      ecell_of_[k] = static_cast<int>(grid_.index(c));
      ++ecstart_[ecell_of_[k] + 1];
    } else {
      ecell_of_[k] = -1;
    }
  }
  for (long c = 0; c < nc; ++c) ecstart_[c + 1] += ecstart_[c];
  eorder_.resize(ecstart_[nc]);
  {
    std::vector<double>& cur = scratch_;
    cur.assign(ecstart_.begin(), ecstart_.end() - 1);
    for (std::size_t k = 0; k < ne; ++k)
      if (ecell_of_[k] >= 0) eorder_[static_cast<long>(cur[ecell_of_[k]]++)] = static_cast<int>(k);
  }
}

void Solver::rebuild() {
  ++builds_;
  sort_material_by_cell();
  size_extras();
  refresh_extras(t_, false);
  bin_extras();
  // ---- pair lists
  balance_thread_ranges();
  build_pair_lists(cutoff_ * cutoff_);
  ref_pos_ = pos_;
  ref_wall_radius_ = wall_radius();
  need_rebuild_ = false;
}

void Solver::balance_thread_ranges() {
  // Thread t builds and evaluates the pair lists of particles
  // [range[t], range[t+1]). An even split by particle count would give thread 0
  // the base layer with all its mirror pairs (54 % of the pair work with 2
  // threads on the paper's a = 2 column), so the split is by estimated pair
  // work instead: a particle's candidates are the material particles of its
  // 27 cells (half of them: half lists) and the extras there. From the cell
  // counts of the current state only, so a resumed run splits the same way.
  const long n = static_cast<long>(n_);
  const int T = threads_;
  pl_.range[0] = 0;
  pl_.range[T] = n;
  if (T == 1) return;
  const long nc = grid_.ncell;
  const int* d = grid_.dims;
  std::vector<long>& wcell = cell_work_;
  wcell.assign(nc, 0);
  for (int z = 0; z < d[2]; ++z)
    for (int y = 0; y < d[1]; ++y)
      for (int x = 0; x < d[0]; ++x) {
        long w = 0;
        for (int z2 = std::max(z - 1, 0); z2 <= std::min(z + 1, d[2] - 1); ++z2)
          for (int y2 = std::max(y - 1, 0); y2 <= std::min(y + 1, d[1] - 1); ++y2)
            for (int x2 = std::max(x - 1, 0); x2 <= std::min(x + 1, d[0] - 1); ++x2) {
              const long c = (static_cast<long>(z2) * d[1] + y2) * d[0] + x2;
              w += (cstart_[c + 1] - cstart_[c]) + 2 * (ecstart_[c + 1] - ecstart_[c]);
            }
        wcell[(static_cast<long>(z) * d[1] + y) * d[0] + x] = w;  // twice the estimate
      }
  long total = 0;
  for (long i = 0; i < n; ++i) total += wcell[cell_of_[i]];
  long acc = 0, i = 0;
  for (int t = 1; t < T; ++t) {
    const long target = total * t / T;
    while (i < n && acc + wcell[cell_of_[i]] <= target) acc += wcell[cell_of_[i++]];
    pl_.range[t] = i;
  }
}

void Solver::build_pair_lists(double cut2) {
  const int T = threads_;
#pragma omp parallel num_threads(T)
  {
    const int t = omp_get_thread_num();
    std::vector<int>& list = pl_.lists[t];
    list.clear();
    thread_local std::vector<int> walls;
    walls.clear();
    for (long i = pl_.range[t]; i < pl_.range[t + 1]; ++i) {
      int c[3] = {0, 0, 0};
      grid_.coords(&pos_[3 * i], c);
      const double xi = pos_[3 * i], yi = pos_[3 * i + 1], zi = pos_[3 * i + 2];
      pl_.begin[i] = static_cast<long>(list.size());
      int cm = 0, cg = 0;
      walls.clear();
      for (int pass = 0; pass < 2; ++pass) {
        for (int dz = -1; dz <= 1; ++dz) {
          const int z = c[2] + dz;
          if (z < 0 || z >= grid_.dims[2]) continue;
          for (int dy = -1; dy <= 1; ++dy) {
            const int y = c[1] + dy;
            if (y < 0 || y >= grid_.dims[1]) continue;
            for (int dx = -1; dx <= 1; ++dx) {
              const int x = c[0] + dx;
              if (x < 0 || x >= grid_.dims[0]) continue;
              const long cell = (static_cast<long>(z) * grid_.dims[1] + y) * grid_.dims[0] + x;
              if (pass == 0) {
                for (long j = std::max<long>(cstart_[cell], i + 1); j < cstart_[cell + 1]; ++j) {
                  const double ax = xi - pos_[3 * j], ay = yi - pos_[3 * j + 1], az = zi - pos_[3 * j + 2];
                  if (ax * ax + ay * ay + az * az < cut2) {
                    list.push_back(static_cast<int>(j));
                    ++cm;
                  }
                }
              } else {
                for (long q = ecstart_[cell]; q < ecstart_[cell + 1]; ++q) {
                  const int k = eorder_[q];
                  const double ax = xi - epos_[3 * k], ay = yi - epos_[3 * k + 1], az = zi - epos_[3 * k + 2];
                  if (ax * ax + ay * ay + az * az < cut2) {
                    if (static_cast<std::size_t>(k) < nm_) {
                      list.push_back(k);
                      ++cg;
                    } else {
                      walls.push_back(k);
                    }
                  }
                }
              }
            }
          }
        }
      }
      pl_.n_mat[i] = cm;
      pl_.n_mirror[i] = cg;
      pl_.n_wall[i] = static_cast<int>(walls.size());
      list.insert(list.end(), walls.begin(), walls.end());
    }
  }
}

bool Solver::check_state() {
  // names the first offending particle and quantity
  std::ostringstream msg;
  for (std::size_t i = 0; i < n_; ++i) {
    const char* q = nullptr;
    double val = 0;
    for (int d = 0; d < 3 && !q; ++d)
      if (!std::isfinite(pos_[3 * i + d])) { q = "position"; val = pos_[3 * i + d]; }
    for (int d = 0; d < 3 && !q; ++d)
      if (!std::isfinite(vel_[3 * i + d])) { q = "velocity"; val = vel_[3 * i + d]; }
    if (!q && !std::isfinite(rho_[i])) { q = "density"; val = rho_[i]; }
    for (int c = 0; c < 6 && !q; ++c)
      if (!std::isfinite(sig_[6 * i + c])) { q = "stress"; val = sig_[6 * i + c]; }
    if (q) {
      msg << "diverged at step " << step_ << " (t = " << t_ << " s): particle " << id_[i] << " has "
          << q << " = " << val;
      div_.message = msg.str();
      return false;
    }
  }
  // runaway speed
  std::size_t worst = 0;
  double v2max = -1;
  for (std::size_t i = 0; i < n_; ++i) {
    const double v2 = vel_[3 * i] * vel_[3 * i] + vel_[3 * i + 1] * vel_[3 * i + 1] + vel_[3 * i + 2] * vel_[3 * i + 2];
    if (v2 > v2max) { v2max = v2; worst = i; }
  }
  msg << "diverged at step " << step_ << " (t = " << t_ << " s): particle " << id_[worst]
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
  rates_fn_(*this, false);
  update_fn_(*this, dt, true);
  refresh_extras(t_ + 0.5 * dt, true);
  rates_fn_(*this, true);
  update_fn_(*this, dt, false);
  e_av_ += stage_av_power_ * dt;
  e_wall_ += stage_wall_power_ * dt;
  e_as_ += stage_as_power_ * dt;
  e_base_work_ += stage_mirror_power_ * dt;
  long pairs = 0;
  for (const auto& l : pl_.lists) pairs += static_cast<long>(l.size());
  pairs_processed_ += 2 * pairs;
  t_ += dt;
  ++step_;
  if (div_.diverged) return check_state();
  return true;
}

long Solver::listed_pairs() const {
  long n = 0;
  for (const auto& l : pl_.lists) n += static_cast<long>(l.size());
  return n;
}

long Solver::interacting_pairs() const {
  const double s2 = support_ * support_;
  long cnt = 0;
  for (int t = 0; t < threads_ && t < static_cast<int>(pl_.lists.size()); ++t) {
    const std::vector<int>& list = pl_.lists[t];
    for (long i = pl_.range[t]; i < pl_.range[t + 1]; ++i) {
      const int* nb = list.data() + pl_.begin[i];
      const int cm = pl_.n_mat[i], ce = pl_.n_mirror[i] + pl_.n_wall[i];
      for (int k = 0; k < cm + ce; ++k) {
        const int j = nb[k];
        const double* q = k < cm ? &pos_[3 * j] : &epos_[3 * j];
        const double dx = pos_[3 * i] - q[0], dy = pos_[3 * i + 1] - q[1], dz = pos_[3 * i + 2] - q[2];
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
  put(os, static_cast<uint64_t>(n_));
  put(os, t_);
  put(os, step_);
  put_vec(os, pos_);
  put_vec(os, vel_);
  put_vec(os, rho_);
  put_vec(os, sig_);
  put_vec(os, eps_p_);
  put_vec(os, id_);
  put(os, e_flow_);
  put(os, e_return_);
  put(os, e_base_friction_);
  put(os, e_wall_friction_);
  put(os, e_base_work_);
  put(os, e_av_);
  put(os, e_wall_);
  put(os, e_as_);
  put(os, pairs_processed_);
  put(os, corrections_);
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
  if (n != n_) throw std::runtime_error("checkpoint particle count does not match the case");
  get(is, t_);
  get(is, step_);
  get_vec(is, pos_);
  get_vec(is, vel_);
  get_vec(is, rho_);
  get_vec(is, sig_);
  get_vec(is, eps_p_);
  get_vec(is, id_);
  get(is, e_flow_);
  get(is, e_return_);
  get(is, e_base_friction_);
  get(is, e_wall_friction_);
  get(is, e_base_work_);
  get(is, e_av_);
  get(is, e_wall_);
  get(is, e_as_);
  get(is, pairs_processed_);
  get(is, corrections_);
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
