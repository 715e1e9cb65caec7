// SPDX-License-Identifier: GPL-2.0-or-later
#include "collapse_run.hpp"

#include <mpi.h>
#include <sys/stat.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <functional>
#include <iostream>
#include <limits>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "atom.h"
#include "common/case.hpp"
#include "common/end_of_run.hpp"
#include "common/output.hpp"
#include "common/progress.hpp"
#include "fix.h"
#include "input.h"
#include "lammps.h"
#include "modify.h"
#include "register_styles.h"
#include "update.h"

// The same workflow drives LIGGGHTS (liggghts-collapse) and LAMMPS
// (lammps-collapse); the build names the engine.
#ifndef COLLAPSE_ENGINE
#define COLLAPSE_ENGINE "liggghts"
#endif
#define COLLAPSE_PROGRAM COLLAPSE_ENGINE "-collapse"
#ifndef COLLAPSE_ENGINE_NAME
#define COLLAPSE_ENGINE_NAME "LIGGGHTS"
#endif
// Volume fraction of the packing's insertion region: LIGGGHTS' insert/pack
// places all spheres at random at 0.25; the LAMMPS packing picks random
// sites of a lattice, which needs a looser region (lammps/scripts/pack.in).
#ifndef COLLAPSE_INSERT_FRACTION
#define COLLAPSE_INSERT_FRACTION 0.25
#endif

namespace collapse {
namespace dem {

namespace {

int rank() {
  int r = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &r);
  return r;
}

std::string fmt(double v) {
  char b[64];
  snprintf(b, sizeof b, "%.17g", v);
  return b;
}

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

std::string read_text(const std::string& path) {
  std::ifstream f(path);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

bool file_exists(const std::string& p) {
  struct stat st;
  return stat(p.c_str(), &st) == 0;
}

void mkdirs(const std::string& p) {
  std::string cur;
  for (size_t i = 0; i < p.size(); ++i) {
    cur += p[i];
    if (p[i] == '/' || i + 1 == p.size()) mkdir(cur.c_str(), 0755);
  }
}

using Vars = std::vector<std::pair<std::string, std::string>>;

// A LIGGGHTS instance with our styles and the case variables.
struct Instance {
  LAMMPS_NS::LAMMPS* lmp = nullptr;
  Instance(const std::vector<char*>& user_args, const std::string& log, const Vars& vars) {
    std::vector<std::string> store;
    bool has_log = false;
    for (size_t i = 1; i < user_args.size(); ++i)
      if (!strcmp(user_args[i], "-log") || !strcmp(user_args[i], "-l")) has_log = true;
    store.push_back(user_args.empty() ? COLLAPSE_PROGRAM : user_args[0]);
    for (size_t i = 1; i < user_args.size(); ++i) store.push_back(user_args[i]);
    if (!has_log) {
      store.push_back("-log");
      store.push_back(log);
    }
    std::vector<char*> argv;
    for (auto& s : store) argv.push_back(const_cast<char*>(s.c_str()));
    int argc = static_cast<int>(argv.size());
    char** a = argv.data();
    // A second LAMMPS instance in one process makes libliggghts re-register
    // its contact-model factories, which prints hundreds of harmless
    // "Style collision" lines on std::cerr: silence std::cerr meanwhile.
    std::ostringstream sink;
    std::streambuf* old = std::cerr.rdbuf(sink.rdbuf());
    lmp = new LAMMPS_NS::LAMMPS(argc, a, MPI_COMM_WORLD);
    std::cerr.rdbuf(old);
    collapse::register_styles(lmp);
    // a variable given on the command line (-var NAME VALUE) overrides the case
    std::vector<std::string> user_vars;
    for (size_t i = 1; i + 1 < user_args.size(); ++i)
      if (!strcmp(user_args[i], "-var") || !strcmp(user_args[i], "-v")) user_vars.push_back(user_args[i + 1]);
    for (auto& kv : vars)
      if (std::find(user_vars.begin(), user_vars.end(), kv.first) == user_vars.end())
        cmd("variable " + kv.first + " string " + kv.second);
  }
  ~Instance() { delete lmp; }
  void cmd(const std::string& c) { lmp->input->one(c.c_str()); }
  void file(const std::string& path) { lmp->input->file(path.c_str()); }
  LAMMPS_NS::Fix* fix(const char* id) {
    int i = lmp->modify->find_fix(id);
    return i < 0 ? nullptr : lmp->modify->fix[i];
  }
  double fv(const char* id, int k) { return fix(id)->compute_vector(k); }
  // time and step relative to set_origin() (the packing's clock runs on)
  // (constant time step: t = step dt)
  long step() { return static_cast<long>(lmp->update->ntimestep) - step0; }
  double time() { return step() * lmp->update->dt; }
  void set_origin() { step0 = static_cast<long>(lmp->update->ntimestep); }
  long step0 = 0;
};

// Rank 0 receives all particles sorted by tag: x(3) v(3) omega(3) radius.
struct Gathered {
  std::vector<double> x, v, w, r;
  size_t n = 0;
};

Gathered gather(LAMMPS_NS::LAMMPS* lmp) {
  LAMMPS_NS::Atom* atom = lmp->atom;
  const int nl = atom->nlocal;
  std::vector<double> buf(static_cast<size_t>(nl) * 11);
  for (int i = 0; i < nl; ++i) {
    double* b = &buf[11 * i];
    b[0] = atom->tag[i];
    for (int q = 0; q < 3; ++q) {
      b[1 + q] = atom->x[i][q];
      b[4 + q] = atom->v[i][q];
      b[7 + q] = atom->omega[i][q];
    }
    b[10] = atom->radius[i];
  }
  int nprocs = 1, me = rank();
  MPI_Comm_size(MPI_COMM_WORLD, &nprocs);
  int cnt = nl * 11;
  std::vector<int> counts(nprocs), displs(nprocs);
  MPI_Gather(&cnt, 1, MPI_INT, counts.data(), 1, MPI_INT, 0, MPI_COMM_WORLD);
  std::vector<double> all;
  if (me == 0) {
    int tot = 0;
    for (int p = 0; p < nprocs; ++p) {
      displs[p] = tot;
      tot += counts[p];
    }
    all.resize(tot);
  }
  MPI_Gatherv(buf.data(), cnt, MPI_DOUBLE, all.data(), counts.data(), displs.data(), MPI_DOUBLE,
              0, MPI_COMM_WORLD);
  Gathered g;
  if (me != 0) return g;
  g.n = all.size() / 11;
  std::vector<size_t> order(g.n);
  for (size_t i = 0; i < g.n; ++i) order[i] = i;
  std::sort(order.begin(), order.end(), [&](size_t a, size_t b) { return all[11 * a] < all[11 * b]; });
  g.x.resize(3 * g.n);
  g.v.resize(3 * g.n);
  g.w.resize(3 * g.n);
  g.r.resize(g.n);
  for (size_t k = 0; k < g.n; ++k) {
    const double* b = &all[11 * order[k]];
    for (int q = 0; q < 3; ++q) {
      g.x[3 * k + q] = b[1 + q];
      g.v[3 * k + q] = b[4 + q];
      g.w[3 * k + q] = b[7 + q];
    }
    g.r[k] = b[10];
  }
  return g;
}

// Deposit shape from rank-0 data: height at the centre = mean of the five
// highest sphere tops (z + radius) within 2 d_p of the axis (one perched
// sphere does not decide it); runout = 99th percentile (and maximum) of
// r + radius over all spheres.
void deposit(const Gathered& g, double d_p, double& h_centre, double& r_f99, double& r_fmax,
             double& z_mean) {
  h_centre = r_f99 = r_fmax = z_mean = 0;
  if (g.n == 0) return;
  std::vector<double> rr(g.n), tops;
  for (size_t k = 0; k < g.n; ++k) {
    const double x = g.x[3 * k], y = g.x[3 * k + 1], z = g.x[3 * k + 2];
    const double rp = std::sqrt(x * x + y * y);
    rr[k] = rp + g.r[k];
    if (rp < 2 * d_p) tops.push_back(z + g.r[k]);
    z_mean += z;
  }
  z_mean /= static_cast<double>(g.n);
  std::sort(rr.begin(), rr.end());
  r_fmax = rr.back();
  r_f99 = rr[static_cast<size_t>(0.99 * (g.n - 1))];
  std::sort(tops.rbegin(), tops.rend());
  const size_t k = std::min<size_t>(5, tops.size());
  for (size_t q = 0; q < k; ++q) h_centre += tops[q] / static_cast<double>(k);
}

// LIGGGHTS ends the process on an error (Error::all: MPI_Finalize, then
// exit(1)). While the driver runs LIGGGHTS it records the stage and the case
// keys that decide it, so that such an exit is reported in the project's
// words, and an output file already started is marked failed.
struct LiggghtsStage {
  bool active = false;
  int rank = 0;
  std::string case_path, what, keys, log;
  OutputWriter* out = nullptr;
};
LiggghtsStage g_stage;
}  // namespace

void report_liggghts_exit();

namespace {

void enter_stage(const std::string& what, const std::string& keys, const std::string& log) {
  g_stage.active = true;
  g_stage.what = what;
  g_stage.keys = keys;
  g_stage.log = log;
}

// The first "ERROR..." line LIGGGHTS wrote to its log, without the source location.
std::string liggghts_error(const std::string& log) {
  std::ifstream f(log);
  std::string line;
  while (std::getline(f, line))
    if (line.rfind("ERROR", 0) == 0) {
      const size_t loc = line.rfind(" (");
      if (loc != std::string::npos && line.find(".cpp:", loc) != std::string::npos) line.erase(loc);
      return line;
    }
  return "";
}

// The case keys a LIGGGHTS error points to, from its text.
std::string keys_behind(const std::string& error, const std::string& stage_keys) {
  auto has = [&](const char* s) { return error.find(s) != std::string::npos; };
  if (has("Lost atoms") || has("Out of range"))
    return "dem.dt (or dem.dt_fraction), dem.kn, dem.kn_wall (a grain left the simulation: the step is too long for the contacts)";
  if (has("Volume expectancy") || has("region")) return "dem.d_p, geometry.r_i, geometry.h_i (the grain size against the column)";
  if (has("eighbor")) return "dem.d_p, dem.porosity (neighbour lists of the packing)";
  return stage_keys;
}

}  // namespace

void report_liggghts_exit() {
  if (!g_stage.active) return;
  std::fflush(stdout);  // LIGGGHTS' own ERROR line first
  g_stage.active = false;
  if (g_stage.rank != 0) return;
  const std::string error = liggghts_error(g_stage.log);
  const std::string msg = COLLAPSE_ENGINE_NAME " stopped the run while " + g_stage.what +
                          (error.empty() ? std::string("") : " (" + error + ")") +
                          "; the case keys behind this stage: " + keys_behind(error, g_stage.keys);
  std::cerr << COLLAPSE_PROGRAM ": error: " << g_stage.case_path << ": " << msg << "\n";
  if (g_stage.out) g_stage.out->set_status(RunStatus::failed, msg);
}


int run_case(const std::string& case_path, std::string out_dir, std::string scripts_dir,
             const std::vector<char*>& liggghts_args, bool resume, bool overwrite) {
  const int me = rank();
  Case c;
  try {
    c = load_case(case_path);
  } catch (const std::exception& e) {
    if (me == 0) std::cerr << COLLAPSE_PROGRAM ": " << e.what() << "\n";
    return 2;
  }
  if (me == 0)
    for (auto& w : c.warnings) std::cerr << "warning: " << w << "\n";
  g_stage.rank = me;
  g_stage.case_path = case_path;
  static const bool exit_hook = std::atexit(report_liggghts_exit) == 0;
  (void)exit_hook;
  if (out_dir.empty()) out_dir = "out/" + c.name;
  if (scripts_dir.empty()) {
    const char* env = getenv("COLLAPSE_DEM_SCRIPTS");
    scripts_dir = env ? env : COLLAPSE_DEM_SCRIPTS_DIR;
  }
  if (!resume && !overwrite) {
    const std::string why = overwrite_refusal(out_dir + "/dem.h5", c);
    if (!why.empty()) {
      if (me == 0) std::cerr << COLLAPSE_PROGRAM ": error: " << why << "\n";
      return 2;
    }
  }
  if (me == 0) mkdirs(out_dir);
  MPI_Barrier(MPI_COMM_WORLD);

  const DemParams& p = c.dem;
  const double r_i = c.geometry.r_i, h_i = c.geometry.h_i, d = p.d_p;
  const double rho = p.density * p.density_scale;
  const double E_pi = p.potential_energy;
  const long n = p.n_particles;
  // insertion region above the base, at volume fraction ins_fraction
  // (random placement without overlap): the denser, the shorter the fall
  const double ins_fraction = COLLAPSE_INSERT_FRACTION;
  const double ins_r = r_i - 0.5 * d * 1.01;
  const double vp = M_PI / 6 * d * d * d;
  const double ins_h = n * vp / (ins_fraction * M_PI * ins_r * ins_r);
  const double ins_zlo = 0.5 * d, ins_zhi = ins_zlo + ins_h;
  const double wall_speed = c.wall.kind == WallKind::expanding_cylinder ? c.wall.speed : 0.0;
  const double runout_guess = std::max(4.0 * r_i, r_i + 1.5 * wall_speed * c.run.t_max + 2 * r_i);
  const double box_r = std::max(runout_guess, 3.0 * h_i + r_i);
  const double box_zhi = std::max(ins_zhi, c.wall.height) + 2 * d;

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
      {"mu_wall", fmt(p.mu_wall)},
      {"mu_pack", "0"},
      {"e_pack", fmt(std::min(p.restitution, 0.5))},
      // the packing's own step: 0.08 t_c (stable limit 0.1 t_c) unless the
      // case's is longer (the packing is an initial state at rest: its time
      // accuracy does not matter, only the resting state does)
      {"dt_pack", fmt(std::max(p.dt, 0.8 * p.dt_stable))},
      {"rotres", fmt(p.rotational_resistance)},
      // the reference step of the factor; "step": the factor every step, at
      // the packing's step and at the collapse's
      {"rotres_dt_ref", p.rotational_resistance_reference == collapse::RotationalResistanceReference::step
                            ? std::string("step")
                            : fmt(p.rotational_resistance_dt_ref)},
      {"tallies", p.tallies ? "on" : "off"},
      {"skin", fmt(0.1 * d)},
      {"box_r", fmt(box_r)},
      {"box_zhi", fmt(box_zhi)},
      {"ins_r", fmt(ins_r)},
      {"ins_zlo", fmt(ins_zlo)},
      {"ins_zhi", fmt(ins_zhi)},
      {"seed1", std::to_string(prime_seed(p.seed, 1))},
      {"seed2", std::to_string(prime_seed(p.seed, 2))},
      {"seed3", std::to_string(prime_seed(p.seed, 3))},
  };

  // ------------------------------------------------------------ packing
  // The fingerprint: every variable plus the packing script's text.
  std::string key;
  for (auto& kv : vars)
    if (kv.first != "scripts" && kv.first != "packfile" && kv.first != "wall_speed" &&
        kv.first != "wall_kind" && kv.first != "wall_height" && kv.first != "box_r" &&
        kv.first != "tallies" && kv.first != "volume_limit")  // these do not change the packing
      key += kv.first + "=" + kv.second + "\n";
  key += "pack.in=" + std::to_string(std::hash<std::string>{}(read_text(scripts_dir + "/pack.in") +
                                                               read_text(scripts_dir + "/common.in")));
  key += "\nbox_r=" + fmt(box_r) + "\n";
  // the packing procedure of this driver (change the tag when it changes)
  key += "procedure=mu_pack search v3, target " + fmt(p.porosity) + "\n";
  for (size_t i = 1; i + 2 < liggghts_args.size(); ++i)  // -var overrides
    if (!strcmp(liggghts_args[i], "-var") || !strcmp(liggghts_args[i], "-v"))
      key += std::string("-var ") + liggghts_args[i + 1] + "=" + liggghts_args[i + 2] + "\n";
  const std::string keyfile = out_dir + "/packing.key";
  int reuse = 0;
  if (me == 0) reuse = file_exists(out_dir + "/packing.restart") && read_text(keyfile) == key;
  MPI_Bcast(&reuse, 1, MPI_INT, 0, MPI_COMM_WORLD);
  // -var packfile FILE: a packing made elsewhere (for instance by the other
  // engine, converted through a data file): no packing here; its porosity
  // and height are read from OUT/packing.json if there is one.
  bool packing_given = false;
  for (size_t i = 1; i + 2 < liggghts_args.size(); ++i)
    if ((!strcmp(liggghts_args[i], "-var") || !strcmp(liggghts_args[i], "-v")) &&
        !strcmp(liggghts_args[i + 1], "packfile"))
      packing_given = true;
  if (packing_given) reuse = 1;

  // a resumed run: the checkpoint's state (written by rank 0, see below)
  // step_rel start_step rows frames off_f off_d off_r off_w, then the
  // end-of-run rule's state: window start, its potential energy, t_f
  double ck[11] = {0, 0, 0, 0, 0, 0, 0, 0, -1, 0, -1};
  if (resume) {
    int ok = 0;
    if (me == 0) {
      std::ifstream f(out_dir + "/checkpoint.txt");
      for (double& v : ck) f >> v;
      ok = static_cast<bool>(f) &&
           file_exists(out_dir + "/checkpoint.restart") && file_exists(out_dir + "/dem.h5");
    }
    MPI_Bcast(&ok, 1, MPI_INT, 0, MPI_COMM_WORLD);
    if (!ok) {
      if (me == 0) std::cerr << COLLAPSE_PROGRAM ": -resume: no usable checkpoint in " << out_dir << "\n";
      return 2;
    }
    MPI_Bcast(ck, 11, MPI_DOUBLE, 0, MPI_COMM_WORLD);
    reuse = 1;  // no packing
  }

  double porosity = 0, h_pack = 0;
  if (!reuse) {
    if (me == 0) std::cerr << COLLAPSE_PROGRAM ": packing " << n << " spheres\n";
    // One packing with friction mu_pack (pair and walls) during the settling;
    // returns the porosity and writes the restart file `file`.
    const double t_fall = std::sqrt(2 * ins_zhi / c.gravity);
    // at rest: E_k + E_rot below this fraction of the collapse's settled threshold
    const double ke_rest_fraction = 0.1;
    long n_packed = n;
    auto pack_once = [&](double mu_pack, const std::string& file, double& phi, double& h,
                         double& t_pack) {
      Vars v = vars;
      for (auto& kv : v)
        if (kv.first == "mu_pack") kv.second = fmt(mu_pack);
      enter_stage("packing the column (mu_pack " + fmt(mu_pack) + ")", "dem.d_p, dem.porosity, dem.kn, dem.seed",
                  out_dir + "/log.packing." COLLAPSE_ENGINE);
      Instance L(liggghts_args, out_dir + "/log.packing." COLLAPSE_ENGINE, v);
      L.file(scripts_dir + "/pack.in");
      const long natoms = static_cast<long>(L.lmp->atom->natoms);
      if (natoms != n && me == 0)
        std::cerr << "warning: inserted " << natoms << " of " << n << " spheres\n";
      n_packed = natoms;
      const double dtp = L.lmp->update->dt;
      const long chunk = std::max(1L, static_cast<long>(std::lround(0.01 / dtp)));
      // by t_fall the highest sphere has reached the pile (it falls from
      // ins_zhi); from then on the kinetic energy decides
      const double t_min = t_fall, t_max_pack = std::max(1.0, 40 * t_fall);
      while (true) {
        L.cmd("run " + std::to_string(chunk) + " pre no post no");
        const double ke = L.fv("eb", 1) + L.fv("eb", 2);
        const double t = L.time();
        if ((t > t_min && ke < ke_rest_fraction * c.run.settle_ke_fraction * E_pi) || t > t_max_pack) break;
      }
      t_pack = L.time();
      L.cmd("write_restart " + file);
      Gathered g = gather(L.lmp);
      double buf[2] = {0, 0};
      if (me == 0) {
        double hc, rf, rm, zm;
        deposit(g, d, hc, rf, rm, zm);
        buf[1] = 2 * zm;  // uniform column: mean centre height = h/2
        buf[0] = 1 - g.n * vp / (M_PI * r_i * r_i * buf[1]);
      }
      MPI_Bcast(buf, 2, MPI_DOUBLE, 0, MPI_COMM_WORLD);
      phi = buf[0];
      h = buf[1];
    };
    // The packing friction is the control: mu_pack = 0 gives the densest
    // column this pouring makes; friction during the settling loosens it.
    // Regula falsi (Illinois) on mu_pack in [0, mu_pack_max] until
    // |porosity - target| <= packing_tolerance; every try starts from the
    // same insertion (same seeds), so the result is reproducible. A
    // -var mu_pack MU fixes the friction (one packing, no search).
    const double target = p.porosity;
    const double tol = 0.005;
    const double mu_max = 0.5;
    const int max_tries = 6;
    bool fixed_mu = false;
    double mu_fixed = 0;
    for (size_t i = 1; i + 2 < liggghts_args.size(); ++i)
      if ((!strcmp(liggghts_args[i], "-var") || !strcmp(liggghts_args[i], "-v")) &&
          !strcmp(liggghts_args[i + 1], "mu_pack")) {
        fixed_mu = true;
        mu_fixed = atof(liggghts_args[i + 2]);
      }
    const std::string packfile = out_dir + "/packing.restart";
    const std::string tryfile = out_dir + "/packing.try.restart";
    struct Try { double mu, phi, h, t; };
    std::vector<Try> tries;
    double best_err = 1e300;
    Try best{0, 0, 0, 0};
    auto attempt = [&](double mu) {
      Try t{mu, 0, 0, 0};
      pack_once(mu, tryfile, t.phi, t.h, t.t);
      tries.push_back(t);
      if (me == 0)
        std::cerr << COLLAPSE_PROGRAM ": packing with mu_pack " << mu << ": porosity " << t.phi
                  << " (target " << target << ")\n";
      const double err = std::fabs(t.phi - target);
      if (err < best_err) {
        best_err = err;
        best = t;
        if (me == 0) std::rename(tryfile.c_str(), packfile.c_str());
      }
      MPI_Barrier(MPI_COMM_WORLD);
      return t;
    };
    if (fixed_mu) {
      attempt(mu_fixed);
    } else {
      // mu_pack = 0 first; if that is too dense, a first guess from the
      // slope d(porosity)/d(mu_pack) ~ 0.3 measured near 0 on the demo and
      // stability columns, then secant steps, regula falsi (Illinois) once
      // the target is bracketed; mu_pack stays in [0, mu_max].
      Try a = attempt(0.0);
      if (a.phi < target - tol) {
        Try lo = a, hi{-1, 0, 0, 0};
        double mu = std::min(mu_max, std::max(0.01, (target - a.phi) / 0.3));
        int side = 0;
        double flo = lo.phi - target, fhi = 0;
        while (static_cast<int>(tries.size()) < max_tries && best_err > tol) {
          Try t = attempt(mu);
          const double ft = t.phi - target;
          if (hi.mu < 0 && ft > 0) {
            hi = t;
            fhi = ft;
          } else if (hi.mu < 0) {
            // not bracketed yet: secant through the last two dense tries
            const Try& q = tries[tries.size() - 2];
            const double slope = (t.phi - q.phi) / (t.mu - q.mu);
            lo = t;
            flo = ft;
            if (t.mu >= mu_max) break;
            mu = slope > 0.05 ? t.mu + (target - t.phi) / slope : 2 * t.mu;
            mu = std::min(mu_max, std::max(mu, 1.1 * t.mu));
            continue;
          } else if (ft < 0) {
            lo = t; flo = ft;
            if (side == -1) fhi *= 0.5;
            side = -1;
          } else {
            hi = t; fhi = ft;
            if (side == 1) flo *= 0.5;
            side = 1;
          }
          mu = (lo.mu * fhi - hi.mu * flo) / (fhi - flo);
          const double w = hi.mu - lo.mu;
          mu = std::min(std::max(mu, lo.mu + 0.05 * w), hi.mu - 0.05 * w);
        }
      }
    }
    if (me == 0) std::remove(tryfile.c_str());
    porosity = best.phi;
    h_pack = best.h;
    if (me == 0) {
      if (best_err > 0.01)
        std::cerr << "warning: packing porosity " << porosity << " is not within 0.01 of the target "
                  << target << "\n";
      std::ofstream(keyfile) << key;
      std::ofstream js(out_dir + "/packing.json");
      js << "{\"particles\": " << n_packed << ", \"porosity\": " << fmt(porosity)
         << ", \"height\": " << fmt(h_pack) << ", \"h_i\": " << fmt(h_i)
         << ", \"target_porosity\": " << fmt(target) << ", \"mu_pack\": " << fmt(best.mu)
         << ", \"settle_time\": " << fmt(best.t) << ", \"seed\": " << p.seed << ", \"tries\": [";
      for (size_t i = 0; i < tries.size(); ++i)
        js << (i ? ", " : "") << "{\"mu_pack\": " << fmt(tries[i].mu) << ", \"porosity\": "
           << fmt(tries[i].phi) << "}";
      js << "]}\n";
      std::cerr << COLLAPSE_PROGRAM ": packing done: " << n_packed << " spheres, porosity "
                << porosity << " (target " << target << ", mu_pack " << best.mu << "), height "
                << h_pack << " m (h_i " << h_i << " m)\n";
    }
  } else if (me == 0) {
    if (!resume && !packing_given) std::cerr << COLLAPSE_PROGRAM ": reusing " << out_dir << "/packing.restart\n";
    std::string js = read_text(out_dir + "/packing.json");
    auto num = [&](const char* k) {
      size_t pos = js.find(std::string("\"") + k + "\": ");
      return pos == std::string::npos ? 0.0 : atof(js.c_str() + pos + strlen(k) + 4);
    };
    porosity = num("porosity");
    h_pack = num("height");
  }
  MPI_Bcast(&porosity, 1, MPI_DOUBLE, 0, MPI_COMM_WORLD);
  MPI_Bcast(&h_pack, 1, MPI_DOUBLE, 0, MPI_COMM_WORLD);

  // ------------------------------------------------------------ collapse
  install_interrupt_handlers();
  vars.push_back({"resume", resume ? "1" : "0"});
  vars.push_back({"off_f", fmt(ck[4])});
  vars.push_back({"off_d", fmt(ck[5])});
  vars.push_back({"off_r", fmt(ck[6])});
  vars.push_back({"off_w", fmt(ck[7])});
  if (resume) {
    vars.push_back({"start_step", std::to_string(static_cast<long>(ck[1]))});
    for (auto& kv : vars)
      if (kv.first == "packfile") kv.second = out_dir + "/checkpoint.restart";
  }
  const std::string collapse_log =
      out_dir + (resume ? "/log.resume." COLLAPSE_ENGINE : "/log.collapse." COLLAPSE_ENGINE);
  enter_stage("running the collapse", "dem.dt (or dem.dt_fraction), dem.kn, dem.kn_wall, wall.speed", collapse_log);
  Instance L(liggghts_args, collapse_log, vars);
  L.file(scripts_dir + "/collapse.in");
  L.set_origin();
  if (resume) L.step0 = static_cast<long>(ck[1]);
  const long particles = static_cast<long>(L.lmp->atom->natoms);

  std::unique_ptr<OutputWriter> out;
  const std::vector<std::string> extras = {"energy_balance", "wall_radial_force", "wall_contacts",
                                           "base_contacts"};
  if (me == 0) {
    if (resume) {
      out = OutputWriter::reopen(out_dir + "/dem.h5", static_cast<size_t>(ck[2]), static_cast<int>(ck[3]));
    } else {
      out.reset(new OutputWriter(out_dir + "/dem.h5", "dem", c, {}, extras));
      out->set_attribute("packing_porosity", porosity);
      out->set_attribute("packing_height", h_pack);
    }
    g_stage.out = out.get();
  }
  Progress progress("dem " + c.name, c.run.t_max);
  const auto t_start = std::chrono::steady_clock::now();
  auto wall_seconds = [&]() {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
  };

  const long per_output = std::max(1L, static_cast<long>(std::lround(c.run.output_interval / p.dt)));
  const long max_steps = static_cast<long>(std::ceil(c.run.t_max / p.dt - 1e-9));
  int n_out = resume ? static_cast<int>(ck[2]) : 0;
  EndOfRun end_rule(EndOfRunParams{E_pi, c.run.settle_ke_fraction, c.run.settle_pe_fraction, c.run.settle_min_time,
                                   c.run.settle_window, c.run.release_gap});
  if (resume) end_rule.set_state(EndOfRunState{ck[8], ck[9], ck[10]});
  // How far the cylinder's surface is beyond the material's edge,
  // max (r + radius) over the grains (common/end_of_run.hpp); +inf without
  // a cylinder.
  auto wall_clearance = [&]() {
    if (c.wall.kind != WallKind::expanding_cylinder) return std::numeric_limits<double>::infinity();
    LAMMPS_NS::Atom* atom = L.lmp->atom;
    double edge = 0.0;
    for (int i = 0; i < atom->nlocal; ++i)
      edge = std::max(edge, std::hypot(atom->x[i][0], atom->x[i][1]) + atom->radius[i]);
    MPI_Allreduce(MPI_IN_PLACE, &edge, 1, MPI_DOUBLE, MPI_MAX, MPI_COMM_WORLD);
    return L.fv("w", 0) - edge;
  };

  auto write_output = [&](bool force_frame) {
    SeriesRow row;
    row.time = L.time();
    row.potential_energy = L.fv("eb", 0);
    row.kinetic_energy = L.fv("eb", 1);
    row.rotational_energy = L.fv("eb", 2);
    row.elastic_energy = L.fv("eb", 3);
    row.dissipated_friction = L.fv("eb", 4);
    row.dissipated_damping = L.fv("eb", 5);
    row.dissipated_rotational_resistance = L.fv("eb", 6);
    row.wall_work = L.fv("eb", 7);
    row.wall_radius = L.fv("w", 0);
    std::vector<double> ex = {L.fv("eb", 8), L.fv("w", 1), L.fv("w", 6), L.fv("w", 7)};
    const bool frame = force_frame || (n_out % c.run.frame_every == 0);
    Gathered g;
    if (frame) g = gather(L.lmp);
    if (me == 0) {
      out->append_series(row, ex);
      if (frame) {
        std::vector<FrameField> fields = {{"radius", 1, g.r.data()},
                                          {"angular_velocity", 3, g.w.data()}};
        out->write_frame(row.time, L.step(), g.n, g.x.data(), g.v.data(), fields);
      }
      out->update_progress(L.step(), particles, wall_seconds());
    }
    ++n_out;
    return row;
  };

  // A checkpoint: the restart file, then (rank 0) the driver's state, each
  // written to a temporary name and renamed, so a kill leaves the last
  // complete checkpoint.
  auto checkpoint = [&]() {
    const std::string f = out_dir + "/checkpoint.restart";
    L.cmd("write_restart " + f + ".new");
    const EndOfRunState& es = end_rule.state();
    double st[11] = {static_cast<double>(L.step()), static_cast<double>(L.step0), 0, 0,
                     L.fv("eb", 4), L.fv("eb", 5), L.fv("eb", 6), L.fv("eb", 7),
                     es.t_start, es.pe_start, es.t_f};
    MPI_Barrier(MPI_COMM_WORLD);
    if (me == 0) {
      st[2] = static_cast<double>(out->series_rows());
      st[3] = out->frames();
      std::rename((f + ".new").c_str(), f.c_str());
      FILE* o = fopen((out_dir + "/checkpoint.txt.new").c_str(), "w");
      for (double v : st) fprintf(o, "%.17g ", v);
      fprintf(o, "\n# step_rel start_step rows frames friction damping rotres wall_work"
                 " window_start window_pe t_f\n");
      fclose(o);
      std::rename((out_dir + "/checkpoint.txt.new").c_str(), (out_dir + "/checkpoint.txt").c_str());
    }
  };

  L.cmd("run 0");
  if (!resume) {
    const SeriesRow r0 = write_output(true);
    end_rule.update(L.time(), r0.potential_energy, r0.kinetic_energy + r0.rotational_energy, wall_clearance());
  }
  RunStatus status = RunStatus::completed;
  std::string message;
  long done = resume ? static_cast<long>(ck[0]) : 0;
  while (done < max_steps) {
    const long nrun = std::min(per_output, max_steps - done);
    L.cmd("run " + std::to_string(nrun) + " pre no post no");
    done += nrun;
    progress.update(L.time(), L.step());
    const double ke = L.fv("eb", 1) + L.fv("eb", 2);
    if (!std::isfinite(ke)) {
      status = RunStatus::diverged;
      message = "kinetic energy is not finite";
    }
    const bool last = done >= max_steps || status != RunStatus::completed;
    int stop_now = 0;
    // the same on every rank: the energies and the clearance are global
    const bool complete = end_rule.update(L.time(), L.fv("eb", 0), ke, wall_clearance());
    if (complete && c.run.end == EndCondition::settled) stop_now = 1;
    if (interrupt_requested()) stop_now = 2;
    MPI_Allreduce(MPI_IN_PLACE, &stop_now, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
    if (stop_now == 2) {
      status = RunStatus::interrupted;
      message = "SIGINT/SIGTERM";
    }
    write_output(last || stop_now != 0);
    if ((c.run.checkpoint_every > 0 && n_out % c.run.checkpoint_every == 0) || stop_now == 2)
      checkpoint();
    if (last || stop_now) break;
  }
  progress.finish(L.time(), L.step());
  g_stage = LiggghtsStage{};

  Gathered g = gather(L.lmp);
  if (me == 0) {
    // The deposit metrics (h_f, r_f, ...) are defined once, in
    // scripts/collapse/metrics.py; the run records only what it knows.
    (void)g;
    const bool settled = end_rule.settled();
    out->set_attribute("settled", settled ? 1.0 : 0.0);
    out->set_attribute("t_f", settled ? end_rule.t_f() : L.time());
    out->update_progress(L.step(), particles, wall_seconds());
    out->set_status(status, message);
    std::cerr << COLLAPSE_PROGRAM ": " << to_string(status) << (end_rule.settled() ? " (settled)" : "")
              << " at t = " << L.time() << " s; output " << out->path() << "\n";
  }
  return status == RunStatus::completed ? 0 : 1;
}

}  // namespace dem
}  // namespace collapse

// An error LIGGGHTS raises on one rank (Error::one) aborts through MPI
// without exit handlers: this definition (the MPI profiling interface)
// reports it like any other before the abort.
extern "C" int MPI_Abort(MPI_Comm comm, int errorcode) {
  collapse::dem::report_liggghts_exit();
  return PMPI_Abort(comm, errorcode);
}
