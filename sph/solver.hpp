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
//   step        predictor-corrector (integrator_predictor_corrector.cpp)
//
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
#include "sph/material_interaction_Bui2008.hpp"
#include "sph/neighbour_search.hpp"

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
  std::size_t size() const { return n_; }
  const SolverParams& params() const { return p_; }

  // Current state (in the solver's internal order; id() maps to the
  // original particle index).
  const std::vector<double>& position() const { return pos_; }
  const std::vector<double>& velocity() const { return vel_; }
  const std::vector<double>& density() const { return rho_; }
  const std::vector<double>& stress() const { return sig_; }
  const std::vector<double>& plastic_strain() const { return eps_p_; }
  const std::vector<long>& id() const { return id_; }
  // Fills out (n x comps) in original particle order.
  void gather(const std::vector<double>& field, int comps, std::vector<double>& out) const;

  Energies energies() const;
  double max_speed() const;
  // Cumulative tallies.
  // dissipated_plastic = flow + return mapping + base and wall friction
  double dissipated_plastic() const { return e_flow_ + e_return_ + e_base_friction_ + e_wall_friction_; }
  double dissipated_wall_friction() const { return e_wall_friction_; }
  double dissipated_flow() const { return e_flow_; }
  double dissipated_return_mapping() const { return e_return_; }
  double dissipated_base_friction() const { return e_base_friction_; }
  double dissipated_viscosity() const { return e_av_; }
  // Work of the artificial stress on the material (0 when it is off): a
  // numerical force, outside the continuum model, tallied so that the
  // budget closes.
  double artificial_stress_work() const { return e_as_; }
  // Work of the boundaries on the material: wall particles plus the base
  // (mirror particles and base repulsion).
  double wall_work() const { return e_wall_ + e_base_work_; }
  double base_work() const { return e_base_work_; }
  double wall_radius() const;
  // Vertical force (N) of the mirror particles on the material at the last
  // stage: the base reaction when the only mirrors are the base ghosts.
  double base_force() const { return mirror_force_z_; }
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
  long corrections() const { return corrections_; }
  double support() const { return support_; }
  // Forces a neighbour rebuild before the next step (after a checkpoint, so
  // that a resumed run follows exactly the same path).
  void request_rebuild() { need_rebuild_ = true; }

  // Exact binary state (checkpoints).
  void save(std::ostream& os) const;
  void load(std::istream& is);

  struct Impl;

 private:
  void rebuild();
  void sort_material_by_cell();  // parts of rebuild()
  void size_extras();
  void bin_extras();
  void balance_thread_ranges();       // sets pl_.range
  void build_pair_lists(double cut2);  // for the thread ranges in pl_.range
  void refresh_extras(double t, bool half);
  bool check_state();

  SolverParams p_;
  DruckerPragerBui2008 dp_;
  ArtificialStressGray2001 as_;
  ArtificialViscosityMonaghan1992 av_;
  GhostBaseBui2008 ghosts_;
  DynamicBoundaryCrespo2007 wall_;
  double support_ = 0, cutoff_ = 0;
  int threads_ = 1;

  std::size_t n_ = 0;
  double t_ = 0;
  long step_ = 0;
  // material state (n), half-step state
  std::vector<double> pos_, vel_, rho_, sig_, eps_p_;
  std::vector<long> id_;
  std::vector<double> pos_h_, vel_h_, rho_h_, sig_h_;
  std::vector<double> ref_pos_;  // positions at the last neighbour build
  double ref_wall_radius_ = 0;
  bool need_rebuild_ = true;
  // rates (reduced) and per-thread accumulators
  std::vector<double> acc_, drho_, L_, lambda_dot_;
  std::vector<std::vector<double>> tacc_, tdrho_, tL_, twdrho_;
  std::vector<double> wdrho_;
  // sigma/rho^2 and 1/rho of the stage; the mirrors' vertical force and
  // the cylinder's inward force on each particle, per unit mass
  std::vector<double> sr2_, inv_rho_, mirror_az_, wall_an_;
  std::vector<double> asR_, easR_;  // artificial stress R of the material and of the mirrors (when on)
  std::vector<uint8_t> astens_, eastens_;  // whether that R is non-zero
  // extras: mirror [0, nm), wall [nm, nm + nw)
  std::vector<int> msrc_;
  std::vector<uint8_t> mxf_;
  std::vector<double> epos_, evel_, erho_, esig_, esr2_, einv_rho_, enorm_;
  std::vector<double> wq_;  // -p/rho^2 of the wall particles
  std::size_t nm_ = 0, nw_ = 0;
  // neighbour search
  CellGrid grid_;
  std::vector<long> cstart_, ecstart_, cell_work_;  // cell_work_: pair work estimate per cell (thread balance)
  std::vector<int> cell_of_, ecell_of_, order_, eorder_;
  std::vector<double> scratch_;
  std::vector<long> scratch_id_;
  PairLists pl_;
  // tallies
  double e_flow_ = 0, e_return_ = 0, e_base_friction_ = 0, e_base_work_ = 0, e_av_ = 0, e_wall_ = 0, e_as_ = 0;
  double e_wall_friction_ = 0;
  double stage_av_power_ = 0, stage_wall_power_ = 0, stage_mirror_power_ = 0, mirror_force_z_ = 0;
  double stage_as_power_ = 0;
  std::vector<StagePowers> tpower_;  // per thread
  Diverged div_;
  long pairs_processed_ = 0, builds_ = 0, corrections_ = 0;

  using RatesFn = void (*)(Solver&, bool);
  RatesFn rates_fn_ = nullptr;
  UpdateFn update_fn_ = nullptr;
  template <class Kern, bool AV, bool AS, bool Wall, bool FreeSlip>
  friend struct RatesKernel;
  template <bool Plastic, bool Tension>
  friend struct PredictorCorrector;
  friend struct Dispatch;
};

}  // namespace sph
