// SPDX-License-Identifier: GPL-2.0-or-later
//
// PFC3D's automatic time step (its stiffness constraint) for one grain of
// mass m and radius r with linear contacts of normal and shear stiffness
// kn, ks:
//
//     dt = safety * min( sqrt(m / k_tran), sqrt(I / k_rot) ),
//     k_tran = Z kn,  k_rot = Z ks r^2,  I = 2/5 m r^2,
//
// with Z = kPfcCoordination contacts and safety = kPfcSafetyFactor. The
// seed's viscous rotational resistance is defined per PFC step, so the
// case library derives this step (derived dem.pfc_auto_dt) as the
// reference of that model; docs/case_format.md gives the source and what
// is assumed, docs/results/rolling_resistance.md every reading of it.
#pragma once

#include <algorithm>
#include <cmath>

#include "common/sphere_inertia.hpp"

namespace collapse {

constexpr double kPfcCoordination = 9.0;
constexpr double kPfcSafetyFactor = 0.8;

inline double pfc_auto_timestep(double mass, double radius, double kn, double ks) {
  const double inertia = formulas::sphere_inertia(mass, radius);
  const double t_tran = std::sqrt(mass / (kPfcCoordination * kn));
  const double t_rot = std::sqrt(inertia / (kPfcCoordination * ks * radius * radius));
  return kPfcSafetyFactor * std::min(t_tran, t_rot);
}

}  // namespace collapse
