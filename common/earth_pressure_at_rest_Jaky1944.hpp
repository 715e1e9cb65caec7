// SPDX-License-Identifier: GPL-2.0-or-later
//
// Jaky's (1944) coefficient of earth pressure at rest (docs/references.md),
//
//     K0 = 1 - sin(phi),
//
// phi the friction angle: the lateral stress of a granular column at rest,
// sigma_xx = sigma_yy = K0 sigma_zz. The SPH initial stress of the column
// and the lateral stress of the wall particles use it.
#pragma once

#include <cmath>

namespace collapse {
namespace formulas {

// phi in degrees
inline double earth_pressure_at_rest_jaky(double phi_deg) {
  return 1.0 - std::sin(phi_deg * 3.14159265358979323846 / 180.0);
}

}  // namespace formulas
}  // namespace collapse
