// SPDX-License-Identifier: GPL-2.0-or-later
#include "sph/run.hpp"

#include <atomic>
#include <chrono>
#include <csignal>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>
#include <memory>
#include <stdexcept>

#include "common/disk_space.hpp"
#include "common/end_of_run.hpp"
#include "common/formulas.hpp"
#include "common/output.hpp"
#include "common/progress.hpp"

namespace sph {

namespace {
// Requests to change the thread count (SIGUSR1: one thread more, SIGUSR2:
// one fewer), taken between two steps. The run is the same to the bit on
// any thread count up to the solver's parts (thread_share.hpp), so
// scripts/compare can give a run a core that another run has left, at any
// step.
std::atomic<int> g_thread_requests{0};
static_assert(std::atomic<int>::is_always_lock_free, "a signal handler may only touch a lock-free atomic");
extern "C" void on_more_threads(int) { g_thread_requests.fetch_add(1); }
extern "C" void on_fewer_threads(int) { g_thread_requests.fetch_sub(1); }
}  // namespace

SolverParams solver_params(const collapse::Case& c, int threads) {
  const collapse::SphParams& s = c.sph;
  SolverParams p;
  p.kernel = s.kernel == collapse::Kernel::wendland_c2 ? KernelKind::wendland_c2 : KernelKind::cubic_spline;
  p.dx = s.dx;
  p.h = s.h;
  p.rho0 = s.density;
  p.mass = s.particle_mass;
  p.K = s.bulk_modulus;
  p.G = s.shear_modulus;
  p.alpha_phi = s.alpha_phi;
  p.k_c = s.k_c;
  p.sin_psi = std::sin(s.dilatancy_angle * M_PI / 180.0);
  p.plastic = true;
  p.tension_treatment = s.tension_treatment;
  p.av_alpha = s.av_alpha;
  p.av_beta = s.av_beta;
  p.artificial_stress = s.artificial_stress;
  p.sound_speed = s.sound_speed;
  p.cfl = s.cfl;
  p.gravity = c.gravity;
  p.base = s.base == collapse::SlipCondition::free_slip ? GhostBaseBui2008::Base::free_slip
                                                       : GhostBaseBui2008::Base::no_slip;
  p.base_repulsion_D = base_repulsion_strength(c.gravity, s.column_top);
  p.base_repulsion_r0 = base_repulsion_range(s.dx);
  // rough (no-slip) base: Coulomb friction of the walls' angle; free slip: none
  p.base_friction = s.base == collapse::SlipCondition::no_slip ? c.wall.mu : 0.0;
  p.wall = c.wall.kind == collapse::WallKind::expanding_cylinder;
  p.wall_free_slip = s.wall_slip == collapse::SlipCondition::free_slip;
  // a sliding (free-slip) cylinder resists with Coulomb friction
  p.wall_friction = p.wall_free_slip ? c.wall.mu : 0.0;
  p.t_max_expected = c.run.t_max;
  p.threads = threads;
  DynamicBoundaryCrespo2007::Params& w = p.wall_params;
  w.r_i = c.geometry.r_i;
  w.speed = c.wall.speed;
  w.dx = s.dx;
  w.layers = s.wall_layers;
  const double reach = 2.0 * s.h + p.skin_over_h * s.h;
  w.z_min = -std::ceil(reach / s.dx) * s.dx;
  w.z_max = c.wall.height;
  w.rho0 = s.density;
  w.K = s.bulk_modulus;
  w.K0 = collapse::formulas::earth_pressure_at_rest_jaky(s.friction_angle);
  w.gravity = c.gravity;
  w.h_i = s.column_top;   // the lattice's column: its lateral stress ends at its top
  return p;
}

void initial_state(const collapse::Case& c, std::vector<double>& pos, std::vector<double>& sig) {
  const auto pts = collapse::sph_lattice(c.geometry.r_i, c.geometry.h_i, c.sph.dx);
  const double K0 = collapse::formulas::earth_pressure_at_rest_jaky(c.sph.friction_angle);
  pos.resize(3 * pts.size());
  sig.assign(6 * pts.size(), 0.0);
  for (std::size_t i = 0; i < pts.size(); ++i) {
    pos[3 * i] = pts[i].x;
    pos[3 * i + 1] = pts[i].y;
    pos[3 * i + 2] = pts[i].z;
    // geostatic stress of the column the lattice makes (its top, not the
    // nominal h_i: the two differ when h_i/dx is not an integer)
    const double szz = -c.sph.density * c.gravity * (c.sph.column_top - pts[i].z);
    sig[6 * i + 0] = K0 * szz;
    sig[6 * i + 1] = K0 * szz;
    sig[6 * i + 2] = szz;
  }
}

std::string checkpoint_path(const std::string& output) { return output + ".ckpt"; }

namespace {

const char kRunMagic[8] = {'S', 'P', 'H', 'R', 'U', 'N', '0', '2'};

struct RunCounters {
  long next_out = 1;  // index of the next output
  uint64_t rows = 0;
  int64_t frames = 0;
  collapse::EndOfRunState end;  // the end-of-run rule's state
};

void write_checkpoint(const std::string& path, const RunCounters& rc, const Solver& s) {
  const std::string tmp = path + ".tmp";
  // room first (the last checkpoint's size, or 512 bytes a particle): a
  // checkpoint that cannot be written whole is not started
  std::error_code ec;
  const auto last = std::filesystem::file_size(path, ec);
  collapse::require_space(tmp, ec ? s.size() * 512u + (64u << 10) : last + last / 10 + (64u << 10));
  {
    std::ofstream os(tmp, std::ios::binary | std::ios::trunc);
    os.write(kRunMagic, 8);
    os.write(reinterpret_cast<const char*>(&rc), sizeof(rc));
    s.save(os);
    if (!os) throw std::runtime_error("cannot write checkpoint " + tmp);
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0)
    throw std::runtime_error("cannot rename checkpoint to " + path);
}

void read_checkpoint(const std::string& path, RunCounters& rc, Solver& s) {
  std::ifstream is(path, std::ios::binary);
  if (!is) throw std::runtime_error("cannot resume: no checkpoint " + path);
  char magic[8];
  is.read(magic, 8);
  if (!is || std::string(magic, 8) != std::string(kRunMagic, 8))
    throw std::runtime_error("cannot resume: " + path + " is not an SPH run checkpoint");
  is.read(reinterpret_cast<char*>(&rc), sizeof(rc));
  s.load(is);
}

// One run of a case: the solver, the output file, the end-of-run rule and
// the counters a checkpoint carries.
class CaseRun {
 public:
  CaseRun(const collapse::Case& c, const RunOptions& opt)
      : c_(c),
        opt_(opt),
        wall_start_(std::chrono::steady_clock::now()),
        solver_(solver_params(c, opt.threads)),
        E_pi_(c.sph.potential_energy),
        interval_(c.run.output_interval),
        t_max_(c.run.t_max),
        n_outputs_max_(static_cast<long>(std::ceil(t_max_ / interval_ - 1e-9))),
        ckpt_(checkpoint_path(opt.output)),
        end_rule_(collapse::EndOfRunParams{E_pi_, c.run.settle_ke_fraction, c.run.settle_pe_fraction,
                                           c.run.settle_min_time, c.run.settle_window, c.run.release_gap}) {
    std::vector<double> pos, sig;
    initial_state(c, pos, sig);
    solver_.set_particles(pos, {}, sig);
    res_.particles = static_cast<long>(solver_.size());
  }

  RunResult run() {
    start();
    collapse::install_interrupt_handlers();
    std::signal(SIGUSR1, on_more_threads);
    std::signal(SIGUSR2, on_fewer_threads);
    collapse::Progress progress("sph " + c_.name, t_max_);
    try {
      while (rc_.next_out <= n_outputs_max_) {
        if (const int d = g_thread_requests.exchange(0)) take_thread_request(d);
        if (!advance()) break;
        if (opt_.progress) progress.update(solver_.time(), solver_.steps());
        if (at_output_ && output()) break;
        if (collapse::interrupt_requested() || (opt_.max_steps >= 0 && solver_.steps() >= opt_.max_steps)) {
          status_ = "interrupted";
          message_ = collapse::interrupt_requested() ? "interrupted by signal"
                                                     : "step limit " + std::to_string(opt_.max_steps) + " reached";
          break;
        }
      }
    } catch (const collapse::NoSpace& e) {
      // stopped before the write that would not fit: the output keeps its
      // last complete frame, the checkpoint its last complete state
      status_ = "failed";
      message_ = std::string("no space: ") + e.what();
    }
    if (opt_.progress) progress.finish(solver_.time(), solver_.steps());
    finish();
    return res_;
  }

 private:
  double elapsed() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start_).count();
  }

  // A fresh output with the initial row and frame, or the checkpoint's state.
  void start() {
    if (opt_.resume) {
      read_checkpoint(ckpt_, rc_, solver_);
      end_rule_.set_state(rc_.end);
      out_ = collapse::OutputWriter::reopen(opt_.output, rc_.rows, static_cast<int>(rc_.frames));
      return;
    }
    const std::vector<std::string> unavailable = {"rotational_energy", "dissipated_rotational_resistance"};
    const std::vector<std::string> extras = {
        "constraint_corrections", "neighbour_builds",         "max_speed",
        "base_force",             "dissipated_flow",          "dissipated_return_mapping",
        "dissipated_base_friction", "base_work",              "dissipated_viscosity",
        "artificial_stress_work", "dissipated_wall_friction"};
    out_ = std::make_unique<collapse::OutputWriter>(opt_.output, "sph", c_, unavailable, extras);
    const Energies e = write_row();
    write_frame();
    deposit_complete(e);
  }

  // The thread count changed by d (signals), within 1 .. the solver's parts.
  void take_thread_request(int d) {
    const int before = solver_.threads(), now = solver_.set_threads(before + d);
    if (now != before)
      std::cerr << "\nsph: from step " << solver_.steps() << " on " << now << " thread" << (now > 1 ? "s" : "")
                << " (was " << before << "; the same run to the bit on 1 to " << solver_.sum_parts() << ")\n";
  }

  // One step, shortened to land on the next output time. False when the
  // state diverged.
  bool advance() {
    const double target = std::min(rc_.next_out * interval_, t_max_);
    double dt = solver_.stable_dt();
    at_output_ = false;
    if (solver_.time() + dt >= target - 1e-9 * dt) {
      dt = target - solver_.time();
      at_output_ = true;
    }
    if (!(dt > 0.0)) {  // already there (round-off)
      dt = 0.0;
      at_output_ = true;
    }
    if (dt > 0.0 && !solver_.step(dt)) {
      status_ = "diverged";
      message_ = solver_.divergence().message;
      std::cerr << "\nsph: " << message_ << "\n";
      return false;
    }
    return true;
  }

  // The output at an output time: the series row, the energy guard, the end
  // of the run, frames and checkpoints. True when the run stops here.
  bool output() {
    const long k = rc_.next_out++;
    const Energies e = write_row();
    const bool final_time = rc_.next_out > n_outputs_max_;
    if (e.kinetic > 10.0 * E_pi_ || !std::isfinite(e.kinetic)) {
      status_ = "diverged";
      message_ = "diverged at step " + std::to_string(solver_.steps()) + " (t = " + std::to_string(solver_.time()) +
                 " s): kinetic energy " + std::to_string(e.kinetic) + " J exceeds 10 E_pi = " +
                 std::to_string(10.0 * E_pi_) + " J (runaway energy)";
      std::cerr << "\nsph: " << message_ << "\n";
      return true;
    }
    const bool complete = deposit_complete(e);
    const bool stop = final_time || (complete && c_.run.end == collapse::EndCondition::settled);
    if (k % c_.run.frame_every == 0 || stop) write_frame();
    if (stop) return true;
    if (c_.run.checkpoint_every > 0 && k % c_.run.checkpoint_every == 0) {
      write_checkpoint(ckpt_, rc_, solver_);
      solver_.request_rebuild();
    }
    return false;
  }

  Energies write_row() {
    const Energies e = solver_.energies();
    collapse::SeriesRow row;
    row.time = solver_.time();
    row.potential_energy = e.potential;
    row.kinetic_energy = e.kinetic;
    row.elastic_energy = e.elastic;
    row.dissipated_friction = solver_.dissipated_plastic();
    // the numerical terms: viscous dissipation less the artificial stress's work
    row.dissipated_damping = solver_.dissipated_viscosity() - solver_.artificial_stress_work();
    row.wall_work = solver_.wall_work();
    row.wall_radius = solver_.wall_radius();
    // extras: cumulative count of safety-net corrections, neighbour builds, max speed, ...
    out_->append_series(row, {static_cast<double>(solver_.corrections()),
                              static_cast<double>(solver_.neighbour_builds()), solver_.max_speed(),
                              solver_.base_force(), solver_.dissipated_flow(), solver_.dissipated_return_mapping(),
                              solver_.dissipated_base_friction(), solver_.base_work(), solver_.dissipated_viscosity(),
                              solver_.artificial_stress_work(), solver_.dissipated_wall_friction()});
    ++rc_.rows;
    out_->update_progress(solver_.steps(), res_.particles, elapsed());
    return e;
  }

  void write_frame() {
    solver_.gather(solver_.position(), 3, fpos_);
    solver_.gather(solver_.velocity(), 3, fvel_);
    solver_.gather(solver_.density(), 1, frho_);
    solver_.gather(solver_.stress(), 6, fsig_);
    solver_.gather(solver_.plastic_strain(), 1, feps_);
    std::vector<collapse::FrameField> fields = {
        {"density", 1, frho_.data()}, {"stress", 6, fsig_.data()}, {"plastic_strain", 1, feps_.data()}};
    out_->write_frame(solver_.time(), solver_.steps(), solver_.size(), fpos_.data(), fvel_.data(), fields);
    ++rc_.frames;
  }

  // the deposit is complete at this output (docs/metrics.md, "End of a run")
  bool deposit_complete(const Energies& e) {
    const bool done = end_rule_.update(solver_.time(), e.potential, e.kinetic, solver_.wall_clearance());
    rc_.end = end_rule_.state();
    return done;
  }

  // The status, end time and counters into the output and the result.
  void finish() {
    if (status_ == "completed") {
      const bool settled = end_rule_.settled();
      const double t_f = settled ? end_rule_.t_f() : solver_.time();
      out_->set_attribute("t_f", t_f);
      out_->set_attribute("settled", settled ? 1.0 : 0.0);
      res_.t_f = t_f;
      res_.settled = settled;
      out_->update_progress(solver_.steps(), res_.particles, elapsed());
      out_->set_status(collapse::RunStatus::completed, message_);
    } else if (status_ == "failed") {
      out_->set_status(collapse::RunStatus::failed, message_);   // within the space reserve
    } else if (status_ == "diverged") {
      out_->update_progress(solver_.steps(), res_.particles, elapsed());
      out_->set_status(collapse::RunStatus::diverged, message_);
    } else {
      // Resumable. On a signal the checkpoint is brought up to the state
      // reached (a resumed run then differs from an uninterrupted one by
      // round-off only: its first neighbour build reorders the particles); a
      // step limit acts like a kill: --resume continues from the last
      // periodic checkpoint and reproduces the uninterrupted run exactly.
      if (collapse::interrupt_requested()) write_checkpoint(ckpt_, rc_, solver_);
      out_->update_progress(solver_.steps(), res_.particles, elapsed());
      out_->set_status(collapse::RunStatus::interrupted, message_);
    }
    res_.status = status_;
    res_.message = message_;
    res_.t_end = solver_.time();
    res_.steps = solver_.steps();
    res_.wall_seconds = elapsed();
    res_.pairs = solver_.pairs_processed();
  }

  const collapse::Case& c_;
  const RunOptions& opt_;
  const std::chrono::steady_clock::time_point wall_start_;
  RunResult res_;
  Solver solver_;
  const double E_pi_, interval_, t_max_;
  const long n_outputs_max_;
  const std::string ckpt_;
  collapse::EndOfRun end_rule_;
  RunCounters rc_;
  std::unique_ptr<collapse::OutputWriter> out_;
  std::vector<double> fpos_, fvel_, frho_, fsig_, feps_;
  std::string status_ = "completed", message_;
  bool at_output_ = false;
};

}  // namespace

RunResult run_case(const collapse::Case& c, const RunOptions& opt) { return CaseRun(c, opt).run(); }

}  // namespace sph
