// SPDX-License-Identifier: GPL-2.0-or-later
//
// The parameters of the SPH solver, resolved from the case (sph/run.cpp
// solver_params): kernel and smoothing length, the material (mass rho0 dx^3,
// bulk and shear modulus, the Drucker-Prager constants of
// drucker_prager_Bui2008.hpp), the numerical terms (artificial viscosity,
// artificial stress, CFL), the base (ghost_base_Bui2008.hpp) and the cylinder
// (dynamic_boundary_Crespo2007.hpp). Apart from sph/solver.hpp so that the
// pair loop and the integrator, which read them, need not include the solver.
#pragma once

#include "sph/dynamic_boundary_Crespo2007.hpp"
#include "sph/ghost_base_Bui2008.hpp"

namespace sph {

enum class KernelKind { cubic_spline, wendland_c2 };

struct SolverParams {
  KernelKind kernel = KernelKind::cubic_spline;
  double dx = 0, h = 0;
  double rho0 = 0, mass = 0;
  double rho_min_fraction = 0.8;  // density floor (see PredictorCorrector::correct)
  double K = 0, G = 0;
  double alpha_phi = 0, k_c = 0, sin_psi = 0;
  bool plastic = true, tension_treatment = true;
  double av_alpha = 0.1, av_beta = 0.0;
  double artificial_stress = 0.0;  // epsilon of Gray et al. 2001 (0: off, costs nothing)
  double sound_speed = 0;  // c in the time step and the artificial viscosity
  double cfl = 0.2;
  double gravity = 9.81;
  GhostBaseBui2008::Base base = GhostBaseBui2008::Base::no_slip;
  double base_repulsion_D = 0.0;  // m^2/s^2 (0: off), see base_repulsion_strength()
  double base_repulsion_r0 = 0.0; // m, see base_repulsion_range()
  double base_friction = 0.0;     // Coulomb coefficient of the base on the first layer (0: off)
  bool periodic_x = false, periodic_y = false;  // box [0, L) (tests)
  double Lx = 0, Ly = 0;
  bool wall = false;
  DynamicBoundaryCrespo2007::Params wall_params;
  bool wall_free_slip = true;
  double wall_friction = 0.0;     // Coulomb coefficient of the cylinder (free slip only; 0: off)
  double t_max_expected = 0;  // to reserve wall capacity
  int threads = 1;
  double skin_over_h = 0.1;
};

}  // namespace sph
