// SPDX-License-Identifier: GPL-2.0-or-later
//
// sph_bench CASE.toml [--steps N] [--threads N]
// Times N steps of the case's initial state (no output): particle-steps per
// second and interacting neighbour pairs per second (pairs within the
// kernel support, each counted once per stage, two stages per step).
#include <omp.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <string>

#include "common/case.hpp"
#include "sph/run.hpp"

int main(int argc, char** argv) {
  if (!std::getenv("OMP_WAIT_POLICY")) {
    setenv("OMP_WAIT_POLICY", "PASSIVE", 1);
    execv("/proc/self/exe", argv);
  }
  std::string path;
  long steps = 200;
  int threads = 1;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--steps" && i + 1 < argc) steps = std::stol(argv[++i]);
    else if (a == "--threads" && i + 1 < argc) threads = std::stoi(argv[++i]);
    else path = a;
  }
  if (path.empty()) {
    std::cerr << "usage: sph_bench CASE.toml [--steps N] [--threads N]\n";
    return 2;
  }
  const collapse::Case c = collapse::load_case(path);
  sph::Solver s(sph::solver_params(c, threads));
  std::vector<double> pos, sig;
  sph::initial_state(c, pos, sig);
  s.set_particles(pos, {}, sig);
  // warm-up (first neighbour build, page faults)
  for (int k = 0; k < 5; ++k) s.step(s.stable_dt());
  const long pairs = s.interacting_pairs();
  const long listed = s.listed_pairs();
  const auto t0 = std::chrono::steady_clock::now();
  for (long k = 0; k < steps; ++k) s.step(s.stable_dt());
  const double sec = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const double ps = static_cast<double>(s.size()) * steps / sec;
  const double pp = 2.0 * pairs * steps / sec;
  std::printf("case %s particles %zu threads %d steps %ld seconds %.3f particle_steps_per_second %.4g "
              "interacting_pairs %ld listed_pairs %ld pairs_per_second %.4g neighbour_builds %ld\n",
              c.name.c_str(), s.size(), threads, steps, sec, ps, pairs, listed, pp,
              s.neighbour_builds());
  return 0;
}
