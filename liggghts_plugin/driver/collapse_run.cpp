// SPDX-License-Identifier: GPL-2.0-or-later
#include "collapse_run.hpp"

#include <mpi.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <limits>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "atom.h"
#include "checkpoint.hpp"
#include "common/case.hpp"
#include "common/disk_space.hpp"
#include "common/end_of_run.hpp"
#include "common/output.hpp"
#include "common/output_lock.hpp"
#include "common/progress.hpp"
#include "contact/energy_budget.hpp"
#include "contact/wall_expanding_cylinder.hpp"
#include "engine.hpp"
#include "lammps.h"
#include "packing.hpp"

// Volume fraction of the packing's insertion region: LIGGGHTS' insert/pack
// places all spheres at random at 0.25; the LAMMPS packing picks random
// sites of a lattice, which needs a looser region (lammps/scripts/pack.in).
#ifndef COLLAPSE_INSERT_FRACTION
#define COLLAPSE_INSERT_FRACTION 0.25
#endif

namespace collapse {
namespace dem {

using contact::CumulativeBudget;
namespace budget = contact::budget;
namespace wall_vector = contact::wall_vector;

namespace {

bool is_prime(long n) {
  if (n < 2) return false;
  for (long d = 2; d * d <= n; ++d)
    if (n % d == 0) return false;
  return true;
}
// LIGGGHTS wants its random seeds prime and > 10000.
long prime_seed(long seed, int k) {
  long n = 10007 + (seed * 7919 + k * 104729) % 100000000;
  while (!is_prime(n)) ++n;
  return n;
}

// The insertion region of the packing and the simulation box.
struct Layout {
  double ins_r, ins_zlo, ins_zhi;  // insertion region above the base
  double box_r, box_zhi;           // the box (radius, top)
  double wall_speed;               // u_r, 0 without an expanding cylinder
};

Layout layout(const Case& c) {
  const DemParams& p = c.dem;
  const double r_i = c.geometry.r_i, h_i = c.geometry.h_i, d = p.d_p;
  const long n = p.n_particles;
  Layout g;
  // insertion region above the base, at volume fraction ins_fraction
  // (random placement without overlap): the denser, the shorter the fall
  const double ins_fraction = COLLAPSE_INSERT_FRACTION;
  g.ins_r = r_i - 0.5 * d * 1.01;
  const double vp = M_PI / 6 * d * d * d;
  const double ins_h = n * vp / (ins_fraction * M_PI * g.ins_r * g.ins_r);
  g.ins_zlo = 0.5 * d;
  g.ins_zhi = g.ins_zlo + ins_h;
  g.wall_speed = c.wall.kind == WallKind::expanding_cylinder ? c.wall.speed : 0.0;
  const double runout_guess = std::max(4.0 * r_i, r_i + 1.5 * g.wall_speed * c.run.t_max + 2 * r_i);
  g.box_r = std::max(runout_guess, 3.0 * h_i + r_i);
  g.box_zhi = std::max(g.ins_zhi, c.wall.height) + 2 * d;
  return g;
}

// The input scripts' variables (scripts/common.in, pack.in, collapse.in).
Vars case_variables(const Case& c, const Layout& g, const std::string& out_dir, const std::string& scripts_dir) {
  const DemParams& p = c.dem;
  const double r_i = c.geometry.r_i, h_i = c.geometry.h_i, d = p.d_p;
  const double rho = p.density * p.density_scale;
  const long n = p.n_particles;
  const double wall_speed = g.wall_speed, box_r = g.box_r, box_zhi = g.box_zhi;
  const double ins_r = g.ins_r, ins_zlo = g.ins_zlo, ins_zhi = g.ins_zhi;
  // the neighbour skin: a tenth of a grain; the lists hold pairs closer
  // than d + skin and are rebuilt when a grain has moved skin/2
  const double skin = 0.1 * d;
  Vars vars = {
      {"scripts", scripts_dir},
      {"packfile", out_dir + "/packing.restart"},
      {"dt", fmt(p.dt)},
      {"g", fmt(c.gravity)},
      {"d_p", fmt(d)},
      {"radius", fmt(0.5 * d)},
      {"volume_limit", fmt(0.5 * M_PI / 6 * d * d * d)},
      {"density", fmt(rho)},
      {"n_particles", std::to_string(n)},
      {"r_i", fmt(r_i)},
      {"h_i", fmt(h_i)},
      {"wall_height", fmt(c.wall.height)},
      {"wall_speed", fmt(wall_speed)},
      {"wall_kind", c.wall.kind == WallKind::expanding_cylinder ? "1" : "0"},
      // the contact springs (dem.stiffness_convention resolved by the case library)
      {"kn", fmt(p.kn_contact)},
      {"ks", fmt(p.ks_contact)},
      {"kn_wall", fmt(p.kn_wall_contact)},
      {"ks_wall", fmt(p.ks_wall_contact)},
      {"e", fmt(p.restitution)},
      {"e_wall", fmt(p.wall_restitution)},
      {"mu", fmt(p.mu)},
      {"mu_wall", fmt(c.wall.mu)},
      {"mu_pack", "0"},
      {"e_pack", fmt(std::min(p.restitution, 0.5))},
      // the packing's own step: 0.08 t_c (stable limit 0.1 t_c) unless the
      // case's is longer (the packing is an initial state at rest: its time
      // accuracy does not matter, only the resting state does)
      {"dt_pack", fmt(std::max(p.dt, 0.8 * p.dt_stable))},
      // the seed's viscous rotational resistance (fix rotational/resistance)
      // of the collapse: a factor of 1 means no fix (dem.rolling_resistance
      // epsd or none); the packing's is the seed's whatever the model
      {"rotres", p.rolling_resistance == collapse::RollingResistanceModel::seed_viscous
                     ? fmt(p.rotational_resistance)
                     : std::string("1")},
      {"rotres_pack", fmt(p.rotational_resistance)},
      // the EPSD rolling resistance of the collapse's pair and walls (mu_r 0: off)
      {"mu_r", p.rolling_resistance == collapse::RollingResistanceModel::epsd ? fmt(p.rolling_friction) : "0"},
      {"eta_r", p.rolling_resistance == collapse::RollingResistanceModel::epsd ? fmt(p.rolling_damping) : "0"},
      {"rolling_history", p.rolling_resistance == collapse::RollingResistanceModel::epsd ? "on" : "off"},
      // the reference step of the factor; "step": the factor every step, at
      // the packing's step and at the collapse's
      {"rotres_dt_ref", p.rotational_resistance_reference == collapse::RotationalResistanceReference::step
                            ? std::string("step")
                            : fmt(p.rotational_resistance_dt_ref)},
      {"tallies", p.tallies ? "on" : "off"},
      {"skin", fmt(skin)},
      // the neighbour bins: the full cutoff (d + skin), not the engines'
      // default of half of it. The box is 7 r_i wide for the runout and
      // mostly empty; with half-cutoff bins the stencil walks 125 bins per
      // grain, with full-cutoff bins 27. Measured on the paper a = 2 column
      // (38 923 grains, first 0.03 s of the collapse): 114 -> 132-139 steps/s.
      {"binsize", fmt(d + skin)},
      {"box_r", fmt(box_r)},
      {"box_zhi", fmt(box_zhi)},
      {"ins_r", fmt(ins_r)},
      {"ins_zlo", fmt(ins_zlo)},
      {"ins_zhi", fmt(ins_zhi)},
      {"seed1", std::to_string(prime_seed(p.seed, 1))},
      {"seed2", std::to_string(prime_seed(p.seed, 2))},
      {"seed3", std::to_string(prime_seed(p.seed, 3))},
  };
  return vars;
}

// The collapse: the engine advanced one output interval at a time, the
// HDF5 series and frames written on rank 0, checkpoints, the end-of-run rule.
class CollapseStage {
 public:
  CollapseStage(const Case& c, const std::string& out_dir, Instance& L, OutputWriter* out,
                const Checkpoint* resumed);
  // Runs to the end; the run's status and its message.
  RunStatus run(std::string& message);
  void finish(RunStatus status, const std::string& message);

 private:
  double wall_clearance();
  SeriesRow write_output(bool force_frame);
  bool room_for_output(bool force_frame, bool ckpt, std::string& message);
  void checkpoint();
  double wall_seconds() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start_).count();
  }

  const Case& c_;
  const std::string out_dir_;
  Instance& L;  // the engine running the collapse
  OutputWriter* out_;  // rank 0 only
  const int me_;
  const long particles_;
  const bool resume_;
  const long done0_;
  int n_out_;
  EndOfRun end_rule_;
  Progress progress_;
  const std::chrono::steady_clock::time_point t_start_;
};

CollapseStage::CollapseStage(const Case& c, const std::string& out_dir, Instance& L, OutputWriter* out,
                             const Checkpoint* resumed)
    : c_(c), out_dir_(out_dir), L(L), out_(out), me_(rank()), particles_(L.natoms()),
      resume_(resumed != nullptr), done0_(resumed ? resumed->step : 0),
      n_out_(resumed ? static_cast<int>(resumed->rows) : 0),
      end_rule_(EndOfRunParams{c.dem.potential_energy, c.run.settle_ke_fraction, c.run.settle_pe_fraction,
                               c.run.settle_min_time, c.run.settle_window, c.run.release_gap}),
      progress_("dem " + c.name, c.run.t_max), t_start_(std::chrono::steady_clock::now()) {
  if (resumed) end_rule_.set_state(resumed->end_rule);
}

// How far the cylinder's surface is beyond the material's edge,
// max (r + radius) over the grains (common/end_of_run.hpp); +inf without
// a cylinder.
double CollapseStage::wall_clearance() {
  if (c_.wall.kind != WallKind::expanding_cylinder) return std::numeric_limits<double>::infinity();
  LAMMPS_NS::Atom* atom = L.lmp->atom;
  double edge = 0.0;
  for (int i = 0; i < atom->nlocal; ++i)
    edge = std::max(edge, std::hypot(atom->x[i][0], atom->x[i][1]) + atom->radius[i]);
  MPI_Allreduce(MPI_IN_PLACE, &edge, 1, MPI_DOUBLE, MPI_MAX, MPI_COMM_WORLD);
  return L.fv("w", wall_vector::radius) - edge;
}

SeriesRow CollapseStage::write_output(bool force_frame) {
  SeriesRow row;
  row.time = L.time();
  row.potential_energy = L.fv("eb", budget::potential);
  row.kinetic_energy = L.fv("eb", budget::kinetic);
  row.rotational_energy = L.fv("eb", budget::rotational);
  row.elastic_energy = L.fv("eb", budget::elastic);
  row.dissipated_friction = L.fv("eb", budget::friction);
  row.dissipated_damping = L.fv("eb", budget::damping);
  row.dissipated_rotational_resistance = L.fv("eb", budget::rotational_resistance);
  row.wall_work = L.fv("eb", budget::wall_work);
  row.wall_radius = L.fv("w", wall_vector::radius);
  std::vector<double> ex = {L.fv("eb", budget::balance), L.fv("w", wall_vector::radial_force),
                            L.fv("w", wall_vector::cylinder_contacts), L.fv("w", wall_vector::base_contacts)};
  const bool frame = force_frame || (n_out_ % c_.run.frame_every == 0);
  Gathered g;
  if (frame) g = gather(L.lmp);
  if (me_ == 0) {
    out_->append_series(row, ex);
    if (frame) {
      std::vector<FrameField> fields = {{"radius", 1, g.r.data()},
                                        {"angular_velocity", 3, g.w.data()}};
      out_->write_frame(row.time, L.step(), g.n, g.x.data(), g.v.data(), fields);
    }
    out_->update_progress(L.step(), particles_, wall_seconds());
  }
  ++n_out_;
  return row;
}

// A checkpoint: the restart file, then (rank 0) the driver's state, each
// written to a temporary name and renamed, so a kill leaves the last
// complete checkpoint.
void CollapseStage::checkpoint() {
  const std::string f = out_dir_ + "/checkpoint.restart";
  L.cmd("write_restart " + f + ".new");
  Checkpoint st;
  st.step = L.step();
  st.start_step = L.step0;
  st.budget = CumulativeBudget{L.fv("eb", budget::friction), L.fv("eb", budget::damping),
                               L.fv("eb", budget::rotational_resistance), L.fv("eb", budget::wall_work)};
  st.end_rule = end_rule_.state();
  MPI_Barrier(MPI_COMM_WORLD);
  if (me_ == 0) {
    st.rows = out_->series_rows();
    st.frames = out_->frames();
    std::rename((f + ".new").c_str(), f.c_str());
    write_checkpoint_state(out_dir_, st);
  }
}

// Room for this output (the row, the frame if one is due, the checkpoint if
// one is due), asked by rank 0 before anything is written and told to every
// rank, so that all stop together (common/disk_space.hpp). False, with the
// reason in `message`, when it does not fit: the output keeps its last
// complete frame, the checkpoint directory its last complete checkpoint.
bool CollapseStage::room_for_output(bool force_frame, bool ckpt, std::string& message) {
  int room = 1;
  if (me_ == 0) {
    std::uint64_t need = 16u << 10;
    if (force_frame || (n_out_ % c_.run.frame_every == 0))
      need += OutputWriter::frame_bytes(static_cast<std::size_t>(particles_), 10);   // x, v, radius, omega
    if (ckpt) {   // the restart file: as large as the last one (or the packing's), 10 % more
      std::error_code ec;
      auto last = std::filesystem::file_size(out_dir_ + "/checkpoint.restart", ec);
      if (ec) last = std::filesystem::file_size(out_dir_ + "/packing.restart", ec);
      need += (ec ? static_cast<std::uint64_t>(particles_) * 400u : last + last / 10) + (64u << 10);
    }
    try {
      out_->require_room(need);
    } catch (const NoSpace& e) {
      room = 0;
      message = std::string("no space: ") + e.what();
    }
  }
  MPI_Bcast(&room, 1, MPI_INT, 0, MPI_COMM_WORLD);
  return room != 0;
}

// From the packing (or the checkpoint) to t_max or the end of the run.
RunStatus CollapseStage::run(std::string& message) {
  const double dt = c_.dem.dt;
  const long per_output = std::max(1L, static_cast<long>(std::lround(c_.run.output_interval / dt)));
  const long max_steps = static_cast<long>(std::ceil(c_.run.t_max / dt - 1e-9));
  L.cmd("run 0");
  if (!resume_) {
    const SeriesRow r0 = write_output(true);
    end_rule_.update(L.time(), r0.potential_energy, r0.kinetic_energy + r0.rotational_energy, wall_clearance());
  }
  RunStatus status = RunStatus::completed;
  long done = done0_;
  while (done < max_steps) {
    const long nrun = std::min(per_output, max_steps - done);
    L.cmd("run " + std::to_string(nrun) + " pre no post no");
    done += nrun;
    progress_.update(L.time(), L.step());
    const double ke = L.fv("eb", budget::kinetic) + L.fv("eb", budget::rotational);
    if (!std::isfinite(ke)) {
      status = RunStatus::diverged;
      message = "kinetic energy is not finite";
    }
    const bool last = done >= max_steps || status != RunStatus::completed;
    int stop_now = 0;
    // the same on every rank: the energies and the clearance are global
    const bool complete = end_rule_.update(L.time(), L.fv("eb", budget::potential), ke, wall_clearance());
    if (complete && c_.run.end == EndCondition::settled) stop_now = 1;
    if (interrupt_requested()) stop_now = 2;
    MPI_Allreduce(MPI_IN_PLACE, &stop_now, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
    if (stop_now == 2) {
      status = RunStatus::interrupted;
      message = "SIGINT/SIGTERM";
    }
    const bool ckpt = (c_.run.checkpoint_every > 0 && (n_out_ + 1) % c_.run.checkpoint_every == 0) || stop_now == 2;
    if (!room_for_output(last || stop_now != 0, ckpt, message)) {
      status = RunStatus::failed;
      break;
    }
    write_output(last || stop_now != 0);
    if (ckpt) checkpoint();
    if (last || stop_now) break;
  }
  return status;
}

void CollapseStage::finish(RunStatus status, const std::string& message) {
  progress_.finish(L.time(), L.step());
  leave_stages();
  if (me_ != 0) return;
  // The deposit metrics (h_f, r_f, ...) are defined once, in
  // scripts/collapse/metrics.py; the run records only what it knows.
  const bool settled = end_rule_.settled();
  out_->set_attribute("settled", settled ? 1.0 : 0.0);
  out_->set_attribute("t_f", settled ? end_rule_.t_f() : L.time());
  out_->update_progress(L.step(), particles_, wall_seconds());
  out_->set_status(status, message);
  std::cerr << COLLAPSE_PROGRAM ": " << to_string(status) << (end_rule_.settled() ? " (settled)" : "")
            << " at t = " << L.time() << " s; output " << out_->path() << "\n";
}

}  // namespace

namespace {

// One writer per output: rank 0 holds the output's lock for the whole run
// (common/output_lock.hpp), taken before anything is written. 0, or the
// exit status (the same on every rank).
int take_output_lock(int me, const std::string& out_dir, std::unique_ptr<OutputLock>& lock) {
  int lock_rc = 0;
  if (me == 0) {
    try {
      mkdirs(out_dir);
      lock = std::make_unique<OutputLock>(out_dir + "/dem.h5");
      if (!lock->taken_over().empty())
        std::cerr << COLLAPSE_PROGRAM ": took over the lock of " << out_dir
                  << "/dem.h5 left by a process that no longer holds it (" << lock->taken_over() << ")\n";
    } catch (const OutputLocked& e) {
      std::cerr << COLLAPSE_PROGRAM ": error: " << e.what() << "\n";
      lock_rc = 75;
    } catch (const std::exception& e) {
      std::cerr << COLLAPSE_PROGRAM ": error: " << e.what() << "\n";
      lock_rc = 2;
    }
  }
  MPI_Bcast(&lock_rc, 1, MPI_INT, 0, MPI_COMM_WORLD);
  return lock_rc;
}

int run_collapse(const Case& c, const std::string& out_dir, const std::string& scripts_dir,
                 const std::vector<char*>& liggghts_args, bool resume, const Checkpoint& ck, Vars vars,
                 const Packing& packing, int me);

}  // namespace

int run_case(const std::string& case_path, std::string out_dir, std::string scripts_dir,
             const std::vector<char*>& liggghts_args, const RunOptions& options) {
  const int me = rank();
  const bool resume = options.resume, overwrite = options.overwrite;
  Case c;
  try {
    c = load_case(case_path);
  } catch (const std::exception& e) {
    if (me == 0) std::cerr << COLLAPSE_PROGRAM ": " << e.what() << "\n";
    return 2;
  }
  if (me == 0)
    for (auto& w : c.warnings) std::cerr << "warning: " << w << "\n";
  stage_case(me, case_path);
  static const bool exit_hook = std::atexit(report_engine_exit) == 0;
  (void)exit_hook;
  if (out_dir.empty()) out_dir = "out/" + c.name;
  if (scripts_dir.empty()) {
    const char* env = getenv("COLLAPSE_DEM_SCRIPTS");
    scripts_dir = env ? env : COLLAPSE_DEM_SCRIPTS_DIR;
  }
  std::unique_ptr<OutputLock> lock;
  if (const int lock_rc = take_output_lock(me, out_dir, lock); lock_rc != 0) return lock_rc;
  if (!resume && !overwrite) {
    const std::string why = overwrite_refusal(out_dir + "/dem.h5", c);
    if (!why.empty()) {
      if (me == 0) std::cerr << COLLAPSE_PROGRAM ": error: " << why << "\n";
      return 2;
    }
  }
  MPI_Barrier(MPI_COMM_WORLD);

  const Layout g = layout(c);
  Vars vars = case_variables(c, g, out_dir, scripts_dir);

  // a resumed run: the checkpoint's state
  Checkpoint ck;
  if (resume && !read_checkpoint(out_dir, ck)) {
    if (me == 0) std::cerr << COLLAPSE_PROGRAM ": -resume: no usable checkpoint in " << out_dir << "\n";
    return 2;
  }
  PackingSetup pack_setup{};
  pack_setup.c = &c;
  pack_setup.vars = vars;
  pack_setup.out_dir = out_dir;
  pack_setup.scripts_dir = scripts_dir;
  pack_setup.args = liggghts_args;
  pack_setup.box_r = g.box_r;
  pack_setup.ins_zhi = g.ins_zhi;
  pack_setup.store = options.packing_store;
  const Packing packing = obtain_packing(pack_setup, resume);
  return run_collapse(c, out_dir, scripts_dir, liggghts_args, resume, ck, vars, packing, me);
}

namespace {

// The collapse stage: the engine from the packing (or the checkpoint), the
// output (rank 0), the run to its end.
int run_collapse(const Case& c, const std::string& out_dir, const std::string& scripts_dir,
                 const std::vector<char*>& liggghts_args, bool resume, const Checkpoint& ck, Vars vars,
                 const Packing& packing, int me) {

  // ------------------------------------------------------------ collapse
  install_interrupt_handlers();
  vars.push_back({"resume", resume ? "1" : "0"});
  vars.push_back({"off_f", fmt(ck.budget.friction)});
  vars.push_back({"off_d", fmt(ck.budget.damping)});
  vars.push_back({"off_r", fmt(ck.budget.rotational_resistance)});
  vars.push_back({"off_w", fmt(ck.budget.wall_work)});
  if (resume) {
    vars.push_back({"start_step", std::to_string(ck.start_step)});
    for (auto& kv : vars)
      if (kv.first == "packfile") kv.second = out_dir + "/checkpoint.restart";
  }
  const std::string collapse_log =
      out_dir + (resume ? "/log.resume." COLLAPSE_ENGINE : "/log.collapse." COLLAPSE_ENGINE);
  enter_stage("running the collapse", "dem.dt (or dem.dt_fraction), dem.kn, dem.kn_wall, wall.speed", collapse_log);
  Instance L(liggghts_args, collapse_log, vars);
  L.file(scripts_dir + "/collapse.in");
  L.set_origin();
  if (resume) L.step0 = ck.start_step;

  std::unique_ptr<OutputWriter> out;
  const std::vector<std::string> extras = {"energy_balance", "wall_radial_force", "wall_contacts",
                                           "base_contacts"};
  if (me == 0) {
    if (resume) {
      out = OutputWriter::reopen(out_dir + "/dem.h5", ck.rows, ck.frames);
    } else {
      out.reset(new OutputWriter(out_dir + "/dem.h5", "dem", c, {}, extras));
      out->set_attribute("packing_porosity", packing.porosity);
      out->set_attribute("packing_height", packing.height);
    }
    stage_output(out.get());
  }
  CollapseStage stage(c, out_dir, L, out.get(), resume ? &ck : nullptr);
  std::string message;
  const RunStatus status = stage.run(message);
  stage.finish(status, message);
  if (status == RunStatus::failed && message.rfind("no space", 0) == 0) {
    if (me == 0)
      std::cerr << COLLAPSE_PROGRAM ": error: " << message << "; "
                << no_space_advice(out_dir + "/dem.h5", std::filesystem::exists(out_dir + "/checkpoint.restart"),
                                   "-resume")
                << "\n";
    return 74;
  }
  return status == RunStatus::completed ? 0 : 1;
}

}  // namespace

}  // namespace dem
}  // namespace collapse
