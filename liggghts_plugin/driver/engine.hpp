// SPDX-License-Identifier: GPL-2.0-or-later
//
// What the DEM driver's stages (packing.cpp, collapse_run.cpp) share: an
// engine instance (LIGGGHTS for liggghts-collapse, LAMMPS for
// lammps-collapse: the build names it) with the project's styles and the
// case variables, the particles gathered on rank 0, and the report of an
// engine error in the project's words.
#pragma once

#include <string>
#include <utility>
#include <vector>

namespace LAMMPS_NS {
class LAMMPS;
class Fix;
}  // namespace LAMMPS_NS

#ifndef COLLAPSE_ENGINE
#define COLLAPSE_ENGINE "liggghts"
#endif
#define COLLAPSE_PROGRAM COLLAPSE_ENGINE "-collapse"
#ifndef COLLAPSE_ENGINE_NAME
#define COLLAPSE_ENGINE_NAME "LIGGGHTS"
#endif

namespace collapse {

class OutputWriter;

namespace dem {

int rank();
// %.17g: a double as an input-script variable, exactly.
std::string fmt(double v);
std::string read_text(const std::string& path);
bool file_exists(const std::string& p);
void mkdirs(const std::string& p);
// -var NAME VALUE on the command line: true and VALUE when given.
bool user_var(const std::vector<char*>& args, const char* name, std::string* value = nullptr);

using Vars = std::vector<std::pair<std::string, std::string>>;

// An engine instance with the project's styles and the case variables.
struct Instance {
  LAMMPS_NS::LAMMPS* lmp = nullptr;
  Instance(const std::vector<char*>& user_args, const std::string& log, const Vars& vars);
  ~Instance();
  Instance(const Instance&) = delete;
  Instance& operator=(const Instance&) = delete;
  void cmd(const std::string& c);
  void file(const std::string& path);
  LAMMPS_NS::Fix* fix(const char* id);
  double fv(const char* id, int k);
  // time and step relative to set_origin() (the packing's clock runs on;
  // constant time step: t = step dt)
  long step() const;
  double time() const;
  void set_origin();
  long natoms() const;
  long step0 = 0;
};

// Rank 0 receives all particles sorted by tag: x(3) v(3) omega(3) radius.
struct Gathered {
  std::vector<double> x, v, w, r;
  size_t n = 0;
};
Gathered gather(LAMMPS_NS::LAMMPS* lmp);

// The engine ends the process on an error (Error::all: MPI_Finalize, then
// exit(1)). While the driver runs it, it records the stage and the case keys
// that decide it, so that such an exit is reported in the project's words,
// and an output file already started is marked failed.
void stage_case(int rank, const std::string& case_path);
void enter_stage(const std::string& what, const std::string& keys, const std::string& log);
void stage_output(OutputWriter* out);
void leave_stages();
void report_engine_exit();

}  // namespace dem
}  // namespace collapse
