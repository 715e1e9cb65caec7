// SPDX-License-Identifier: GPL-2.0-or-later
//
// Inserts the project's styles into a LAMMPS/LIGGGHTS instance:
//   pair  gran (dispatch: `model lsd` -> PairGranLSD, else stock PairGranProxy)
//   fix   rotational/resistance, wall/expanding_cylinder, wall/base_plane,
//         energy/budget
#pragma once

namespace LAMMPS_NS { class LAMMPS; }

namespace collapse {
void register_liggghts_styles(LAMMPS_NS::LAMMPS* lmp);
// The engine-neutral entry the shared driver (driver_main.cpp,
// engine.cpp) calls: defined by each engine's adapters, here
// (register_styles.cpp, LIGGGHTS) and in ../lammps/register_styles.cpp.
void register_styles(LAMMPS_NS::LAMMPS* lmp);
}
