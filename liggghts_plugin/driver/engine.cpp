// SPDX-License-Identifier: GPL-2.0-or-later
#include "engine.hpp"

#include <mpi.h>
#include <sys/stat.h>

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iostream>
#include <sstream>

#include "atom.h"
#include "common/output.hpp"
#include "fix.h"
#include "input.h"
#include "lammps.h"
#include "modify.h"
#include "register_styles.h"
#include "update.h"

namespace collapse {
namespace dem {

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

bool user_var(const std::vector<char*>& args, const char* name, std::string* value) {
  bool found = false;
  for (size_t i = 1; i + 2 < args.size(); ++i)
    if ((!strcmp(args[i], "-var") || !strcmp(args[i], "-v")) && !strcmp(args[i + 1], name)) {
      found = true;
      if (value) *value = args[i + 2];
    }
  return found;
}

Instance::Instance(const std::vector<char*>& user_args, const std::string& log, const Vars& vars) {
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

Instance::~Instance() { delete lmp; }
void Instance::cmd(const std::string& c) { lmp->input->one(c.c_str()); }
void Instance::file(const std::string& path) { lmp->input->file(path.c_str()); }
LAMMPS_NS::Fix* Instance::fix(const char* id) {
  int i = lmp->modify->find_fix(id);
  return i < 0 ? nullptr : lmp->modify->fix[i];
}
double Instance::fv(const char* id, int k) { return fix(id)->compute_vector(k); }
long Instance::step() const { return static_cast<long>(lmp->update->ntimestep) - step0; }
double Instance::time() const { return step() * lmp->update->dt; }
void Instance::set_origin() { step0 = static_cast<long>(lmp->update->ntimestep); }
long Instance::natoms() const { return static_cast<long>(lmp->atom->natoms); }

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

namespace {

struct EngineStage {
  bool active = false;
  int rank = 0;
  std::string case_path, what, keys, log;
  OutputWriter* out = nullptr;
};
EngineStage g_stage;

// The first "ERROR..." line the engine wrote to its log, without the source location.
std::string engine_error(const std::string& log) {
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

// The case keys an engine error points to, from its text.
std::string keys_behind(const std::string& error, const std::string& stage_keys) {
  auto has = [&](const char* s) { return error.find(s) != std::string::npos; };
  if (has("Lost atoms") || has("Out of range"))
    return "dem.dt (or dem.dt_fraction), dem.kn, dem.kn_wall (a grain left the simulation: the step is too long for the contacts)";
  if (has("Volume expectancy") || has("region")) return "dem.d_p, geometry.r_i, geometry.h_i (the grain size against the column)";
  if (has("eighbor")) return "dem.d_p, dem.porosity (neighbour lists of the packing)";
  return stage_keys;
}

}  // namespace

void stage_case(int rank, const std::string& case_path) {
  g_stage.rank = rank;
  g_stage.case_path = case_path;
}

void enter_stage(const std::string& what, const std::string& keys, const std::string& log) {
  g_stage.active = true;
  g_stage.what = what;
  g_stage.keys = keys;
  g_stage.log = log;
}

void stage_output(OutputWriter* out) { g_stage.out = out; }

void leave_stages() { g_stage = EngineStage{}; }

void report_engine_exit() {
  if (!g_stage.active) return;
  std::fflush(stdout);  // the engine's own ERROR line first
  g_stage.active = false;
  if (g_stage.rank != 0) return;
  const std::string error = engine_error(g_stage.log);
  const std::string msg = COLLAPSE_ENGINE_NAME " stopped the run while " + g_stage.what +
                          (error.empty() ? std::string("") : " (" + error + ")") +
                          "; the case keys behind this stage: " + keys_behind(error, g_stage.keys);
  std::cerr << COLLAPSE_PROGRAM ": error: " << g_stage.case_path << ": " << msg << "\n";
  if (g_stage.out) g_stage.out->set_status(RunStatus::failed, msg);
}

}  // namespace dem
}  // namespace collapse

// An error the engine raises on one rank (Error::one) aborts through MPI
// without exit handlers: this definition (the MPI profiling interface)
// reports it like any other before the abort.
extern "C" int MPI_Abort(MPI_Comm comm, int errorcode) {
  collapse::dem::report_engine_exit();
  return PMPI_Abort(comm, errorcode);
}
