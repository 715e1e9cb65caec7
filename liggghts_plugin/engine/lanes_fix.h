// SPDX-License-Identifier: GPL-2.0-or-later
//
// What the "lanes" fixes (nve/sphere/lanes, weight/lanes: an engine fix's
// arithmetic, the same bits, in vector lanes) share: they have no respa
// levels and no 2-d form, and say so at init, naming the engine's fix
// (`stock`) to use instead.
#pragma once

#include <cstring>
#include <string>

#include "domain.h"
#include "error.h"
#include "lammps.h"
#include "update.h"

namespace collapse {
namespace engine {

inline void require_verlet_3d(LAMMPS_NS::LAMMPS* lmp, const char* style, const char* stock) {
  // (under run_style respa a fix without respa levels would do nothing)
  if (std::strstr(lmp->update->integrate_style, "respa"))
    lmp->error->all(FLERR, (std::string("fix ") + style + ": run_style respa is not supported (use fix " + stock +
                            ")").c_str());
  if (lmp->domain->dimension != 3)
    lmp->error->all(FLERR, (std::string("fix ") + style + ": 3-d only (dimension is 2: use fix " + stock + ")").c_str());
}

}  // namespace engine
}  // namespace collapse
