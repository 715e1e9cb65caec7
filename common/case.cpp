// SPDX-License-Identifier: GPL-2.0-or-later
//
// Case reader: schema-driven validation, include chains, defaults, cross-key
// rules and derived quantities. Python reads cases through this code too
// (common/python_module.cpp). The parts are in case_schema.cpp,
// case_resolve.cpp, case_limits.cpp and case_serialise.cpp
// (case_detail.hpp); here the public entry points and the SPH lattice.
#include "common/case.hpp"
#include "common/case_detail.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

namespace collapse {

namespace fs = std::filesystem;

std::vector<LatticePoint> sph_lattice(double r_i, double h_i, double dx) {
  std::vector<LatticePoint> pts;
  const long n = static_cast<long>(std::ceil(r_i / dx)) + 1;
  const double r2 = r_i * r_i;
  for (long k = 0;; ++k) {
    const double z = (static_cast<double>(k) + 0.5) * dx;
    if (!(z < h_i)) break;
    for (long j = -n; j < n; ++j) {
      const double y = (static_cast<double>(j) + 0.5) * dx;
      for (long i = -n; i < n; ++i) {
        const double x = (static_cast<double>(i) + 0.5) * dx;
        if (x * x + y * y < r2) pts.push_back({x, y, z});
      }
    }
  }
  return pts;
}

long sph_lattice_count(double r_i, double h_i, double dx) {
  // the same arithmetic as sph_lattice(): every layer holds the same points
  const long n = static_cast<long>(std::ceil(r_i / dx)) + 1;
  const double r2 = r_i * r_i;
  long per_layer = 0;
  for (long j = -n; j < n; ++j) {
    const double y = (static_cast<double>(j) + 0.5) * dx;
    for (long i = -n; i < n; ++i) {
      const double x = (static_cast<double>(i) + 0.5) * dx;
      if (x * x + y * y < r2) ++per_layer;
    }
  }
  return per_layer * sph_lattice_layers(h_i, dx);
}

long sph_lattice_layers(double h_i, double dx) {
  // the same test as sph_lattice()'s: layer k is kept while (k+1/2)dx < h_i
  long layers = 0;
  while ((static_cast<double>(layers) + 0.5) * dx < h_i) ++layers;
  return layers;
}

double sph_lattice_top(double h_i, double dx) { return static_cast<double>(sph_lattice_layers(h_i, dx)) * dx; }

double available_memory_bytes() {
  std::ifstream f("/proc/meminfo");
  std::string key, unit;
  double kb = 0;
  while (f >> key >> kb >> unit)
    if (key == "MemAvailable:") return kb * 1024.0;
  return 0.0;
}

Case load_case(const std::string& path) {
  case_detail::Flat flat;
  std::vector<std::string> stack;
  case_detail::read_file_into(fs::path(path), flat, stack, path, 0);
  return case_detail::resolve(std::move(flat), path);
}

Case load_case_text(const std::string& text, const std::string& label) {
  case_detail::Flat flat;
  std::vector<std::string> stack;
  case_detail::read_file_into(fs::path(label), flat, stack, label, 0, "", &text);
  return case_detail::resolve(std::move(flat), label);
}

int run_check(const std::string& path) {
  try {
    Case c = load_case(path);
    for (const auto& w : c.warnings) std::cerr << "warning: " << path << ": " << w << "\n";
    std::cout << c.resolved_json() << std::endl;
    return 0;
  } catch (const CaseError& e) {
    std::cerr << "error: " << e.what() << std::endl;
    return 2;
  }
}

}  // namespace collapse

