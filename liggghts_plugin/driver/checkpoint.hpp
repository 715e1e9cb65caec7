// SPDX-License-Identifier: GPL-2.0-or-later
//
// The driver's state at a checkpoint of the collapse, next to the engine's
// restart file OUT/checkpoint.restart: OUT/checkpoint.txt, one line of
// numbers (%.17g) in the order of the fields below, then a comment line
// naming them.
#pragma once

#include <cstddef>
#include <string>

#include "common/end_of_run.hpp"
#include "contact/energy_budget.hpp"

namespace collapse {
namespace dem {

struct Checkpoint {
  long step = 0;                     // collapse steps done
  long start_step = 0;               // the engine's step number when the collapse started
  size_t rows = 0;                   // series rows in OUT/dem.h5
  int frames = 0;                    // frames in OUT/dem.h5
  contact::CumulativeBudget budget;  // the cumulative energy terms (the restart does not keep them)
  EndOfRunState end_rule;            // the end-of-run rule's window
};

// Rank 0 reads OUT/checkpoint.txt and checks that OUT/checkpoint.restart and
// OUT/dem.h5 exist; every rank receives the state. False: no usable checkpoint.
bool read_checkpoint(const std::string& out_dir, Checkpoint& ck);

// Rank 0: writes OUT/checkpoint.txt through a temporary name and a rename,
// so that a kill leaves the last complete checkpoint.
void write_checkpoint_state(const std::string& out_dir, const Checkpoint& ck);

}  // namespace dem
}  // namespace collapse
