// SPDX-License-Identifier: GPL-2.0-or-later
//
// sph_bench CASE.toml [--steps N] [--threads N] [--features [--repeats R]]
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
#include <vector>
#include <algorithm>

#include "common/case.hpp"
#include "sph/run.hpp"

namespace {

// --features: the same case with one feature switched off at a time
// (artificial viscosity, tension treatment, wall), interleaved, best of
// `repeats` timings each: switched-off features should cost nothing.
int bench_features(const collapse::Case& c, long steps, int threads, int repeats) {
  struct Variant {
    const char* name;
    void (*apply)(sph::SolverParams&);
  };
  const Variant variants[] = {
      {"all_on", [](sph::SolverParams&) {}},
      {"av_off", [](sph::SolverParams& p) { p.av_alpha = p.av_beta = 0.0; }},
      {"tension_off", [](sph::SolverParams& p) { p.tension_treatment = false; }},
      {"wall_none", [](sph::SolverParams& p) { p.wall = false; }},
  };
  const int nv = sizeof(variants) / sizeof(variants[0]);
  std::vector<double> best(nv, 0.0);
  std::vector<long> pairs(nv, 0);
  std::vector<double> pos, sig;
  sph::initial_state(c, pos, sig);
  for (int r = 0; r < repeats; ++r)
    for (int v = 0; v < nv; ++v) {
      sph::SolverParams p = sph::solver_params(c, threads);
      variants[v].apply(p);
      sph::Solver s(p);
      s.set_particles(pos, {}, sig);
      for (int k = 0; k < 5; ++k) s.step(s.stable_dt());
      pairs[v] = s.interacting_pairs();
      const auto t0 = std::chrono::steady_clock::now();
      for (long k = 0; k < steps; ++k) s.step(s.stable_dt());
      const double sec = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      best[v] = std::max(best[v], steps / sec);
    }
  for (int v = 0; v < nv; ++v)
    std::printf("case %s variant %s threads %d steps %ld steps_per_second %.4g relative %.3f interacting_pairs %ld\n",
                c.name.c_str(), variants[v].name, threads, steps, best[v], best[v] / best[0], pairs[v]);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (!std::getenv("OMP_WAIT_POLICY")) {
    setenv("OMP_WAIT_POLICY", "PASSIVE", 1);
    execv("/proc/self/exe", argv);
  }
  std::string path;
  long steps = 200;
  int threads = 1;
  bool features = false;
  int repeats = 3;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--steps" && i + 1 < argc) steps = std::stol(argv[++i]);
    else if (a == "--threads" && i + 1 < argc) threads = std::stoi(argv[++i]);
    else if (a == "--features") features = true;
    else if (a == "--repeats" && i + 1 < argc) repeats = std::stoi(argv[++i]);
    else path = a;
  }
  if (path.empty()) {
    std::cerr << "usage: sph_bench CASE.toml [--steps N] [--threads N] [--features [--repeats R]]\n";
    return 2;
  }
  const collapse::Case c = collapse::load_case(path);
  if (features) return bench_features(c, steps, threads, repeats);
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
