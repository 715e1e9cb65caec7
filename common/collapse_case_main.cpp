// SPDX-License-Identifier: GPL-2.0-or-later
// collapse-case: validate and resolve case files without running a solver.
//   collapse-case --check CASE.toml    prints the resolved case as JSON
//   collapse-case --schema             prints the case schema (TOML)
#include <cstring>
#include <iostream>

#include "common/case.hpp"

int main(int argc, char** argv) {
  if (argc == 3 && std::strcmp(argv[1], "--check") == 0) return collapse::run_check(argv[2]);
  if (argc == 2 && std::strcmp(argv[1], "--schema") == 0) {
    std::cout << collapse::case_schema_text();
    return 0;
  }
  std::cerr << "usage: collapse-case --check CASE.toml | --schema\n";
  return 2;
}
