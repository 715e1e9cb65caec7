// SPDX-License-Identifier: GPL-2.0-or-later
//
// The SPH core: state of the material particles and boundary particles,
// the neighbour search, and the step that composes the methods, each in its
// own file:
//
//   continuity  d rho_i/dt = sum_j m_j (v_i - v_j) . grad_i W_ij          (seed Eq. 1)
//   momentum    d v_i/dt   = sum_j m_j (sigma_i/rho_i^2 + sigma_j/rho_j^2 - Pi_ij I) grad_i W_ij + g
//                                                                          (seed Eq. 2)
//               (both: material_interaction_Bui2008.hpp)
//   stress      Drucker-Prager, Bui et al. 2008 (drucker_prager_Bui2008.hpp) (seed Eq. 3)
//   Pi_ij       artificial_viscosity_Monaghan1992.hpp
//   optional    artificial stress f_ij^n (R_i + R_j) in the pair term against the
//               tensile instability (artificial_stress_Gray2001.hpp)
//   base        ghost particles, base friction and repulsion (ghost_base_Bui2008.hpp)
//   cylinder    dynamic boundary particles (dynamic_boundary_Crespo2007.hpp)
//   pair loop   the stage's rates: the pairs above, composed (pair_loop.cpp)
//   step        predictor-corrector (integrator_predictor_corrector.cpp)
//
// The state those methods are handed (the particles, the rates, the boundary
// particles, the tallies) has its own types (particle_state.hpp); the solver
// owns it, builds the pair lists and hands both to the pair loop and the
// integrator, which do not include this header.
// Features that are off cost nothing in the pair loops: the pair loop and
// the particle update are templates on the kernel, artificial viscosity,
// wall, wall slip, artificial stress, plasticity and tension treatment, and
// the instance is chosen once, when the solver is set up.
#pragma once

#include <cstdint>
#include <iosfwd>
#include <string>
#include <vector>

#include "sph/artificial_stress_Gray2001.hpp"
#include "sph/artificial_viscosity_Monaghan1992.hpp"
#include "sph/drucker_prager_Bui2008.hpp"
#include "sph/dynamic_boundary_Crespo2007.hpp"
#include "sph/ghost_base_Bui2008.hpp"
#include "sph/integrator_predictor_corrector.hpp"
#include "sph/neighbour_search.hpp"
#include "sph/pair_loop.hpp"
#include "sph/particle_state.hpp"
#include "sph/solver_params.hpp"

namespace sph {

struct Energies {
  double kinetic = 0, potential = 0, elastic = 0;
};

struct Diverged {
  bool diverged = false;
  std::string message;
};

class Solver {
 public:
  explicit Solver(const SolverParams& p);
  ~Solver();

  // Sets the material particles (positions n x 3; velocities may be empty
  // = at rest; stresses n x 6). Densities start at rho0.
  void set_particles(const std::vector<double>& pos, const std::vector<double>& vel,
                     const std::vector<double>& sig);

  // The stable step for the current state: cfl h / (c + |v|max).
  double stable_dt() const;
  // Advances one step of length dt. Returns false when the state diverged
  // (see divergence()).
  bool step(double dt);

  double time() const { return t_; }
  long steps() const { return step_; }
  std::size_t size() const { return state_.n; }
  const SolverParams& params() const { return p_; }

  // Current state (in the solver's internal order; id() maps to the
  // original particle index).
  const std::vector<double>& position() const { return state_.pos; }
  const std::vector<double>& velocity() const { return state_.vel; }
  const std::vector<double>& density() const { return state_.rho; }
  const std::vector<double>& stress() const { return state_.sig; }
  const std::vector<double>& plastic_strain() const { return state_.eps_p; }
  const std::vector<long>& id() const { return state_.id; }
  // Fills out (n x comps) in original particle order.
  void gather(const std::vector<double>& field, int comps, std::vector<double>& out) const;

  Energies energies() const;
  double max_speed() const;
  // Cumulative tallies.
  // dissipated_plastic = flow + return mapping + base and wall friction
  double dissipated_plastic() const {
    return tallies_.flow + tallies_.return_map + tallies_.base_friction + tallies_.wall_friction;
  }
  double dissipated_wall_friction() const { return tallies_.wall_friction; }
  double dissipated_flow() const { return tallies_.flow; }
  double dissipated_return_mapping() const { return tallies_.return_map; }
  double dissipated_base_friction() const { return tallies_.base_friction; }
  double dissipated_viscosity() const { return tallies_.viscosity; }
  // Work of the artificial stress on the material (0 when it is off): a
  // numerical force, outside the continuum model, tallied so that the
  // budget closes.
  double artificial_stress_work() const { return tallies_.artificial_stress; }
  // Work of the boundaries on the material: wall particles plus the base
  // (mirror particles and base repulsion).
  double wall_work() const { return tallies_.wall + tallies_.base_work; }
  double base_work() const { return tallies_.base_work; }
  double wall_radius() const;
  // Vertical force (N) of the mirror particles on the material at the last
  // stage: the base reaction when the only mirrors are the base ghosts.
  double base_force() const { return rates_.sum.mirror_fz; }
  // How far the cylinder's surface r(t) is beyond the material's edge,
  // max (r_i + dx/2) over the particles (the end-of-run rule,
  // common/end_of_run.hpp). +inf without wall.
  double wall_clearance() const;
  const Diverged& divergence() const { return div_; }
  long pairs_processed() const { return pairs_processed_; }
  // Entries of the current pair lists (candidates within the search radius)
  // and, of those, pairs within the kernel support (interacting).
  long listed_pairs() const;
  long interacting_pairs() const;
  long neighbour_builds() const { return builds_; }
  // Positions put back above the base or inside the wall (safety net).
  long corrections() const { return tallies_.corrections; }
  double support() const { return support_; }
  // Forces a neighbour rebuild before the next step (after a checkpoint, so
  // that a resumed run follows exactly the same path).
  void request_rebuild() { need_rebuild_ = true; }
  // The threads of the steps from the next on, clamped to 1 .. sum_parts():
  // the run is the same to the bit on any of them (thread_share.hpp), so
  // a run may be given a core that has come free, or give one back.
  // Returns the count taken.
  int set_threads(int threads);
  int threads() const { return threads_; }
  int sum_parts() const { return parts_; }

  // Exact binary state (checkpoints).
  void save(std::ostream& os) const;
  void load(std::istream& is);

 private:
  void rebuild();
  void size_extras();  // part of rebuild()
  // The boundary particles' rows for time t and the stage (half): all of
  // them after a rebuild (all), else only what moves (the wall's x, y).
  void refresh_extras(double t, bool half, bool all = false);
  void size_buffers();    // parts of set_particles()
  void reserve_extras();
  bool check_state();
  PairContext pair_context() const { return {av_, as_, p_.h, p_.mass, threads_, parts_}; }
  UpdateContext update_context() { return {p_, dp_, wall_, t_, cutoff_ - support_, threads_, parts_}; }

  SolverParams p_;
  DruckerPragerBui2008 dp_;
  ArtificialStressGray2001 as_;
  ArtificialViscosityMonaghan1992 av_;
  GhostBaseBui2008 ghosts_;
  DynamicBoundaryCrespo2007 wall_;
  double support_ = 0, cutoff_ = 0;
  int threads_ = 1;  // the threads of the next step, 1 .. parts_
  int parts_ = 2;    // the parts the sums are taken in (thread_share.hpp), fixed for the run

  double t_ = 0;
  long step_ = 0;
  ParticleState state_;
  double ref_wall_radius_ = 0;  // wall radius at the last neighbour build
  bool need_rebuild_ = true;
  StageRates rates_;
  ExtraParticles extras_;
  CellLinkedSearch search_;  // neighbour_search.hpp
  Tallies tallies_;
  Diverged div_;
  long pairs_processed_ = 0, builds_ = 0;

  RatesFn rates_fn_ = nullptr;
  UpdateFn update_fn_ = nullptr;
};

}  // namespace sph
