// SPDX-License-Identifier: GPL-2.0-or-later
//
// The speed of sound of the SPH continuum: the P-wave speed of linear
// elasticity,
//
//     c = sqrt((K + 4 G / 3) / rho),
//
// K the bulk modulus, G the shear modulus, rho the density: the fastest
// signal the elastic continuum carries (tests/sph/test_elastic_wave.cpp
// measures it). The SPH time step, the artificial viscosity and the
// divergence guard all use it; the case library derives it once
// (derived sph.sound_speed).
#pragma once

#include <cmath>

namespace collapse {

inline double p_wave_speed(double bulk_modulus, double shear_modulus, double density) {
  return std::sqrt((bulk_modulus + 4.0 * shear_modulus / 3.0) / density);
}

}  // namespace collapse
