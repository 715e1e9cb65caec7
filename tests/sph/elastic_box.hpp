// SPDX-License-Identifier: GPL-2.0-or-later
// Solver parameters of an elastic (no plasticity) block, periodic in x and
// y with side nxy dx, on a free-slip base, without gravity or wall: the
// setting of the wave and tensile-instability tests.
#pragma once

#include <cmath>

#include "common/case.hpp"
#include "sph/solver.hpp"

namespace sph_test {

inline sph::SolverParams elastic_box(sph::KernelKind kernel, double dx, double h_over_dx, double rho0,
                                     double K, double poisson, int nxy) {
  sph::SolverParams p;
  p.kernel = kernel;
  p.dx = dx;
  p.h = h_over_dx * dx;
  p.rho0 = rho0;
  p.mass = rho0 * dx * dx * dx;
  p.K = K;
  p.G = 3 * K * (1 - 2 * poisson) / (2 * (1 + poisson));
  p.plastic = false;
  p.av_alpha = 0;
  p.av_beta = 0;
  p.sound_speed = collapse::p_wave_speed(p.K, p.G, p.rho0);  // the solver's c, as a case gives it
  p.cfl = 0.2;
  p.gravity = 0;
  p.base = sph::GhostBaseBui2008::Base::free_slip;
  p.periodic_x = p.periodic_y = true;
  p.Lx = p.Ly = nxy * dx;
  p.wall = false;
  return p;
}

}  // namespace sph_test
