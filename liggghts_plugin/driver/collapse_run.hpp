// SPDX-License-Identifier: GPL-2.0-or-later
//
// The DEM workflow of one case, driven through LIGGGHTS input scripts
// (liggghts_plugin/scripts/*.in) whose parameters are LIGGGHTS variables
// set from the resolved case:
//   1. packing (pack.in): pour the case's number of spheres into the closed
//      cylinder r_i, let them settle under gravity, measure porosity, write
//      a restart file OUT/packing.restart (reused when it exists and its
//      case fingerprint OUT/packing.key matches).
//   2. collapse (collapse.in): read the packing, expand the wall at u_r; the
//      driver advances the run one output interval at a time, writes the
//      HDF5 series/frames (rank 0 gathers), ends when settled (kinetic
//      energy < settle_ke_fraction E_pi, no wall contact, t >= settle_min_time)
//      or at t_max. Every checkpoint_every outputs (and on SIGINT/SIGTERM)
//      a checkpoint: OUT/checkpoint.restart + OUT/checkpoint.txt.
//      With a packing store (-packings DIR) the packing is also taken from,
//      or kept in, DIR (packing.hpp).
//   3. resume (-resume): continues from the last checkpoint, appending to
//      the same OUT/dem.h5 (rows/frames after the checkpoint are dropped).
// An OUT/dem.h5 holding the completed run of another case is refused
// (status 2) unless `overwrite` (-overwrite).
#pragma once

#include <string>
#include <vector>

namespace collapse {
namespace dem {

// How the driver was asked to run a case (its own command-line flags).
struct RunOptions {
  bool resume = false;        // -resume
  bool overwrite = false;     // -overwrite
  std::string packing_store;  // -packings DIR (packing.hpp); empty: none
};

int run_case(const std::string& case_path, std::string out_dir, std::string scripts_dir,
             const std::vector<char*>& liggghts_args, const RunOptions& options = {});

}  // namespace dem
}  // namespace collapse
