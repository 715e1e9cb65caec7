// SPDX-License-Identifier: GPL-2.0-or-later
//
// The time integrator: a second-order predictor-corrector (midpoint) step.
// With the rates f(y) of the pair loop (pair_loop.cpp),
//   predictor   y_{1/2} = y_n + dt/2 f(y_n)
//   corrector   y_{n+1} = y_n + dt f(y_{1/2})
// for positions, velocities, densities and stresses; after each the return
// mapping of drucker_prager_Bui2008.hpp puts the stress back on the yield
// surface. The accelerations add to the pair forces gravity, the base
// repulsion and the Coulomb friction of the base (ghost_base_Bui2008.hpp) and
// of the cylinder (dynamic_boundary_Crespo2007.hpp).
#pragma once

#include "sph/drucker_prager_Bui2008.hpp"
#include "sph/dynamic_boundary_Crespo2007.hpp"
#include "sph/particle_state.hpp"
#include "sph/solver_params.hpp"

namespace sph {

// What the update reads besides the state: the parameters, the material
// model, the cylinder (clamp and density, only when p.wall), the time t at
// the start of the step, the neighbour skin (search radius less kernel
// support), the thread count and the number of parts its tallies are
// summed in (thread_share.hpp; threads <= parts).
struct UpdateContext {
  const SolverParams& p;
  const DruckerPragerBui2008& dp;
  DynamicBoundaryCrespo2007& wall;
  double t, skin;
  int threads, parts;
};

// What the corrector found: something moved more than half the skin since
// the neighbour build (rebuild before the next step); the state is not
// finite or faster than the sound speed (diverged). The predictor finds
// neither.
struct UpdateFlags {
  bool rebuild = false, diverged = false;
};

// One half of the step for the features of p (plasticity, tension
// treatment): update(context, state, rates, tallies, dt, predictor). The
// predictor fills the half-step state from y_n and the rates at y_n; the
// corrector advances y_n with the rates at y_{1/2} and adds its energies
// and corrections to the tallies. Both integrate the wall particles'
// density with rates.wdrho[0].
using UpdateFn = UpdateFlags (*)(const UpdateContext&, ParticleState&, const StageRates&, Tallies&, double,
                                 bool);
UpdateFn predictor_corrector(const SolverParams& p);

}  // namespace sph
