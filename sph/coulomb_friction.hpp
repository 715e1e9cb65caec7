// SPDX-License-Identifier: GPL-2.0-or-later
//
// Coulomb friction of a boundary (the rough base, the sliding cylinder) on
// the material particles it presses, as a deceleration rate f: the
// acceleration is -f v_t for the sliding velocity v_t.
#pragma once

#include <algorithm>

namespace sph {

// The force mu N per unit mass (mu_normal = mu N / m), capped so that it
// stops a sliding speed vt > 0 within the (half) step and never reverses it.
inline double coulomb_rate(double mu_normal, double vt, double dt, bool predictor) {
  return std::min(mu_normal, (predictor ? 2.0 : 1.0) * vt / dt) / vt;
}

}  // namespace sph
