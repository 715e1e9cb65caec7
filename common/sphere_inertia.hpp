// SPDX-License-Identifier: GPL-2.0-or-later
//
// The moment of inertia of a solid sphere of mass m and radius r about a
// diameter, I = 2/5 m r^2: the DEM grains' rotational inertia (the energy
// budget's E_rot, the seed's rotational resistance, PFC's step, the
// rolling resistance's I_r), written once.
#pragma once

namespace collapse {
namespace formulas {

inline double sphere_inertia(double m, double r) { return 0.4 * m * r * r; }

}  // namespace formulas
}  // namespace collapse
