// SPDX-License-Identifier: GPL-2.0-or-later
//
// liggghts-collapse: LIGGGHTS 3.8 (libliggghts.so) with the project's styles;
// lammps-collapse: the same driver on LAMMPS (liblammps.so, lammps/ adapters).
//
//   liggghts-collapse -case FILE.toml [-out DIR] [-scripts DIR] [-resume] [-overwrite]
//                     [-packings DIR] [stock flags]
//       packing + collapse of the case (see collapse_run.hpp); -resume
//       continues from OUT's last checkpoint; -overwrite replaces a
//       completed run of another case in OUT; -packings takes the packing
//       from, or keeps it in, the packing store DIR (packing.hpp)
//   liggghts-collapse --check FILE.toml
//       prints the resolved case (JSON) and exits
//   liggghts-collapse [stock flags: -in, -var, -echo, -log, -screen, ...]
//       exactly the stock `liggghts` executable, plus the project's styles
#include <mpi.h>

#include <cstring>
#include <string>
#include <vector>

#include "collapse_run.hpp"
#include "common/case.hpp"
#include "common/disk_space.hpp"
#include "input.h"
#include "lammps.h"
#include "register_styles.h"

// Built twice: liggghts-collapse and lammps-collapse (the build names the engine).
#ifndef COLLAPSE_ENGINE
#define COLLAPSE_ENGINE "liggghts"
#endif
#define COLLAPSE_PROGRAM COLLAPSE_ENGINE "-collapse"

int main(int argc, char** argv) {
  collapse::ignore_file_size_signal();   // past `ulimit -f` a write fails and the run says so
  if (argc >= 2 && std::strcmp(argv[1], "--check") == 0) {
    if (argc != 3) {
      fprintf(stderr, "usage: " COLLAPSE_PROGRAM " --check CASE.toml\n");
      return 2;
    }
    return collapse::run_check(argv[2]);
  }

  MPI_Init(&argc, &argv);

  // -case/-out/-scripts are ours; everything else goes to LIGGGHTS.
  std::string case_path, out_dir, scripts_dir;
  collapse::dem::RunOptions options;
  std::vector<char*> pass;
  pass.push_back(argv[0]);
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "-case") == 0 && i + 1 < argc) case_path = argv[++i];
    else if (std::strcmp(argv[i], "-out") == 0 && i + 1 < argc) out_dir = argv[++i];
    else if (std::strcmp(argv[i], "-scripts") == 0 && i + 1 < argc) scripts_dir = argv[++i];
    else if (std::strcmp(argv[i], "-resume") == 0) options.resume = true;
    else if (std::strcmp(argv[i], "-overwrite") == 0) options.overwrite = true;
    else if (std::strcmp(argv[i], "-packings") == 0 && i + 1 < argc) options.packing_store = argv[++i];
    else pass.push_back(argv[i]);
  }
  // `-screen none` leaves LIGGGHTS' screen pointer NULL, and some stock
  // styles (fix insert/pack via Region::reset_random) print to it
  // unconditionally: send the screen to /dev/null instead (same effect).
  static char devnull[] = "/dev/null";
  for (size_t i = 1; i + 1 < pass.size(); ++i)
    if ((!std::strcmp(pass[i], "-screen") || !std::strcmp(pass[i], "-sc")) &&
        !std::strcmp(pass[i + 1], "none"))
      pass[i + 1] = devnull;

  int rc = 0;
  if (!case_path.empty()) {
    rc = collapse::dem::run_case(case_path, out_dir, scripts_dir, pass, options);
  } else {
    int pargc = static_cast<int>(pass.size());
    char** pargv = pass.data();
    LAMMPS_NS::LAMMPS* lmp = new LAMMPS_NS::LAMMPS(pargc, pargv, MPI_COMM_WORLD);
    collapse::register_styles(lmp);
    lmp->input->file();
    delete lmp;
  }
  MPI_Finalize();
  return rc;
}
