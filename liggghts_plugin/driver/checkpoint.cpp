// SPDX-License-Identifier: GPL-2.0-or-later
#include "checkpoint.hpp"

#include <mpi.h>

#include <cstdio>
#include <fstream>

#include "engine.hpp"

namespace collapse {
namespace dem {

namespace {

constexpr int kFields = 11;

void to_array(const Checkpoint& ck, double a[kFields]) {
  const double v[kFields] = {static_cast<double>(ck.step), static_cast<double>(ck.start_step),
                             static_cast<double>(ck.rows), static_cast<double>(ck.frames),
                             ck.budget.friction, ck.budget.damping,
                             ck.budget.rotational_resistance, ck.budget.wall_work,
                             ck.end_rule.t_start, ck.end_rule.pe_start, ck.end_rule.t_f};
  for (int q = 0; q < kFields; ++q) a[q] = v[q];
}

Checkpoint from_array(const double a[kFields]) {
  Checkpoint ck;
  ck.step = static_cast<long>(a[0]);
  ck.start_step = static_cast<long>(a[1]);
  ck.rows = static_cast<size_t>(a[2]);
  ck.frames = static_cast<int>(a[3]);
  ck.budget = contact::CumulativeBudget{a[4], a[5], a[6], a[7]};
  ck.end_rule = EndOfRunState{a[8], a[9], a[10]};
  return ck;
}

}  // namespace

bool read_checkpoint(const std::string& out_dir, Checkpoint& ck) {
  double a[kFields];
  to_array(Checkpoint{}, a);
  int ok = 0;
  if (rank() == 0) {
    std::ifstream f(out_dir + "/checkpoint.txt");
    for (double& v : a) f >> v;
    ok = static_cast<bool>(f) && file_exists(out_dir + "/checkpoint.restart") &&
         file_exists(out_dir + "/dem.h5");
  }
  MPI_Bcast(&ok, 1, MPI_INT, 0, MPI_COMM_WORLD);
  if (!ok) return false;
  MPI_Bcast(a, kFields, MPI_DOUBLE, 0, MPI_COMM_WORLD);
  ck = from_array(a);
  return true;
}

void write_checkpoint_state(const std::string& out_dir, const Checkpoint& ck) {
  double a[kFields];
  to_array(ck, a);
  const std::string f = out_dir + "/checkpoint.txt";
  FILE* o = fopen((f + ".new").c_str(), "w");
  for (double v : a) fprintf(o, "%.17g ", v);
  fprintf(o, "\n# step_rel start_step rows frames friction damping rotres wall_work"
             " window_start window_pe t_f\n");
  fclose(o);
  std::rename((f + ".new").c_str(), f.c_str());
}

}  // namespace dem
}  // namespace collapse
