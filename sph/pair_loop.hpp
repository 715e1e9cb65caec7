// SPDX-License-Identifier: GPL-2.0-or-later
//
// The pair loop: one stage's rates of every material particle,
//   dv_i/dt, d rho_i/dt, L_i = sums over its pairs with the material
//   (material_interaction_Bui2008.hpp), with the base's mirrors
//   (ghost_base_Bui2008.hpp) and with the cylinder's wall particles
//   (dynamic_boundary_Crespo2007.hpp),
// composed at compile time for the features that are on (kernel, artificial
// viscosity, artificial stress, wall, wall slip): a feature that is off costs
// nothing. It reads the state of the stage and the pair lists and writes
// only the rates.
#pragma once

#include "sph/artificial_stress_Gray2001.hpp"
#include "sph/artificial_viscosity_Monaghan1992.hpp"
#include "sph/neighbour_search.hpp"
#include "sph/particle_state.hpp"
#include "sph/solver_params.hpp"

namespace sph {

// What the pair loop reads besides the state: the numerical terms, the
// smoothing length h, the particle mass, the thread count and the number of
// parts the sums are taken in (thread_share.hpp: the pair lists and the
// rate buffers are per part, built for that many; threads <= parts).
struct PairContext {
  const ArtificialViscosityMonaghan1992& av;
  const ArtificialStressGray2001& as;
  double h, mass;
  int threads, parts;
};

// The rates of the stage at y_n (half = false) or at y_{1/2}, the extras
// refreshed for that stage: rates(context, state, extras, lists, half, out).
// out's buffers are sized for the state (StageRates), its totals in part
// 0's buffers and out.sum. The powers (out.power, out.sum) are those of the
// stage at y_{1/2} (half = true), which the step integrates; at y_n they are
// left out (zero), except the wall's work (wall_pairs says why).
using RatesFn = void (*)(const PairContext&, const ParticleState&, const ExtraParticles&, const PairLists&, bool,
                         StageRates&);
// The instance for the features of p, chosen once per run.
RatesFn pair_loop(const SolverParams& p);

}  // namespace sph
