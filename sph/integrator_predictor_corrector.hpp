// SPDX-License-Identifier: GPL-2.0-or-later
//
// The time integrator: a second-order predictor-corrector (midpoint) step.
// With the rates f(y) of the pair loop (solver.cpp),
//   predictor   y_{1/2} = y_n + dt/2 f(y_n)
//   corrector   y_{n+1} = y_n + dt f(y_{1/2})
// for positions, velocities, densities and stresses; after each the return
// mapping of drucker_prager_Bui2008.hpp puts the stress back on the yield
// surface. The accelerations add to the pair forces gravity, the base
// repulsion and the Coulomb friction of the base (ghost_base_Bui2008.hpp) and
// of the cylinder (dynamic_boundary_Crespo2007.hpp).
#pragma once

namespace sph {

class Solver;
struct SolverParams;

// The update function of the solver for the features of p (plasticity,
// tension treatment): update(solver, dt, predictor).
using UpdateFn = void (*)(Solver&, double, bool);
UpdateFn predictor_corrector(const SolverParams& p);

}  // namespace sph
