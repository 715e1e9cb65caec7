// SPDX-License-Identifier: GPL-2.0-or-later
//
// Running a case: initial state from the resolved case, the time loop with
// outputs, end condition, divergence guard, interrupts, checkpoints.
#pragma once

#include <string>

#include "common/case.hpp"
#include "sph/solver.hpp"

namespace sph {

struct RunOptions {
  std::string output;       // HDF5 output path
  long max_steps = -1;      // stop (resumable) after this many steps in total
  int threads = 2;
  bool resume = false;
  bool progress = true;     // progress line on stderr
};

struct RunResult {
  std::string status;       // completed, diverged, interrupted
  std::string message;
  double t_end = 0, t_f = 0;
  bool settled = false;
  long steps = 0;
  long particles = 0;
  double wall_seconds = 0;
  long pairs = 0;
};

// Solver parameters for a resolved case.
SolverParams solver_params(const collapse::Case& c, int threads);
// The initial (geostatic) material state on collapse::sph_lattice.
void initial_state(const collapse::Case& c, std::vector<double>& pos, std::vector<double>& sig);

RunResult run_case(const collapse::Case& c, const RunOptions& opt);

std::string checkpoint_path(const std::string& output);

}  // namespace sph
