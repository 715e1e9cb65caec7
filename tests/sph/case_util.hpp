// SPDX-License-Identifier: GPL-2.0-or-later
// Test cases built from TOML text (self-contained: no include).
#pragma once

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "common/case.hpp"
#include "sph/run.hpp"

namespace sph_test {

// The seed's material (cases/base/material.toml) with the given overrides
// appended (TOML keys later in the text override nothing: give each key once).
inline std::string material_toml() {
  return R"(
[dem]
d_p = 9.5e-4
kn = 145.0
ks = 120.0
kn_wall = 130.0
ks_wall = 110.0
)";
}

// Writes the case to a temporary file and loads it.
inline collapse::Case make_case(const std::string& toml, const std::string& name = "test") {
  const std::string dir = std::filesystem::temp_directory_path() / ("sph_test_" + std::to_string(getpid()));
  std::filesystem::create_directories(dir);
  const std::string path = dir + "/" + name + ".toml";
  {
    std::ofstream os(path);
    os << toml << material_toml();
  }
  return collapse::load_case(path);
}

// A column of the seed's radius, r_i = 5.68 mm, and aspect ratio a, with the
// [wall], [run] and [sph] sections' lines given (gravity 9.81, the default).
inline collapse::Case column_case(const std::string& name, double a, const std::string& wall, const std::string& run,
                                  const std::string& sph) {
  return make_case("name = \"" + name + "\"\n[geometry]\nr_i = 5.68e-3\naspect_ratio = " + std::to_string(a) +
                       "\n[wall]\n" + wall + "\n[run]\n" + run + "\n[sph]\n" + sph + "\n",
                   name);
}

// Options of a run without a progress line.
inline sph::RunOptions quiet_run(const std::string& output, int threads) {
  sph::RunOptions o;
  o.threads = threads;
  o.progress = false;
  o.output = output;
  return o;
}

// A solver holding the case's initial column (lattice and geostatic stress).
inline void set_initial_column(const collapse::Case& c, sph::Solver& s) {
  std::vector<double> pos, sig;
  sph::initial_state(c, pos, sig);
  s.set_particles(pos, {}, sig);
}

inline std::string temp_dir() {
  const std::string dir = std::filesystem::temp_directory_path() / ("sph_test_" + std::to_string(getpid()));
  std::filesystem::create_directories(dir);
  return dir;
}

}  // namespace sph_test
