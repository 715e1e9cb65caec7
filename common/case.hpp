// SPDX-License-Identifier: GPL-2.0-or-later
//
// Reading, validating and resolving a case file.
//
// A case file (TOML, see docs/case_format.md) describes one scene for both
// solvers. Its keys, types, defaults and allowed ranges are defined once, in
// common/case_schema.toml. This library is the one implementation: the
// solvers link it, and the Python post-processing calls it through the
// extension built from common/python_module.cpp (scripts/collapse/case.py).
//
// load_case() reads a file (following `include` chains), checks every key
// against the schema, fills defaults, applies the cross-key rules and computes
// the derived quantities (h_i, volume, particle counts, time steps, ...).
// Any problem raises CaseError with one message naming the file, the line
// where known, the key, the value and the allowed range.
#pragma once

#include <stdexcept>
#include <string>
#include <vector>

#include "common/formulas.hpp"

#include "common/drucker_prager_matching.hpp"
#include "common/p_wave_speed.hpp"
#include "common/pfc_automatic_timestep.hpp"

namespace collapse {

class CaseError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

enum class WallKind { expanding_cylinder, none, removed };
enum class EndCondition { settled, time };
// What dem.rotational_resistance_dt_ref names: PFC3D's automatic step, the
// run's own step, or a value in seconds.
enum class RotationalResistanceReference { pfc_auto, step, given };
// What dem.rolling_resistance names: the seed's viscous torque on the spin,
// the EPSD rolling contact model (Ai et al. 2011, type C), or neither.
enum class RollingResistanceModel { seed_viscous, epsd, none };

struct Geometry {
  double r_i = 0;           // m
  double h_i = 0;           // m   (resolved from aspect_ratio or h_i)
  double aspect_ratio = 0;  // h_i / r_i
};

struct Wall {
  WallKind kind = WallKind::expanding_cylinder;
  double speed = 0;                // u_r, m/s (resolved)
  double quasi_static_number = 0;  // u_r d_p / (r_i sqrt(g h_i)) (resolved)
  double height_over_hi = 1.2;
  double friction_angle = 24;  // deg, cylinder and base against the material (both solvers)
  double mu = 0;               // tan(friction_angle)
  double height = 0;  // derived: height_over_hi * h_i, m
  // Radius of the cylinder at time t (only meaningful for expanding_cylinder).
  double radius(double r_i, double t) const { return formulas::wall_radius(r_i, speed, t); }
};

struct RunControl {
  EndCondition end = EndCondition::settled;
  double t_max = 0;
  double output_interval = 0;
  int frame_every = 10;
  double settle_ke_fraction = 1e-4;
  double settle_pe_fraction = 1e-4;
  double settle_window = 0;  // s (resolved: default sqrt(2 h_i / g), >= 3 output intervals)
  double release_gap = 0;    // m (resolved: default the SPH kernel support 2 h)
  double settle_min_time = 0;
  int checkpoint_every = 10;
};

// What dem.kn, ks, kn_wall, ks_wall mean: contact springs (contact) or
// PFC3D ball and wall stiffnesses combined in series at a contact (pfc_ball).
enum class StiffnessConvention { contact, pfc_ball };

struct DemParams {
  double d_p = 0, density = 2650, density_scale = 1, poisson = 0.3;
  double friction_angle = 24;  // deg (the walls' angle is wall.friction_angle)
  double restitution = 0.75, wall_restitution = 0.75;
  double kn = 0, ks = 0, kn_wall = 0, ks_wall = 0;
  StiffnessConvention stiffness_convention = StiffnessConvention::contact;
  double stiffness_scale = 1;  // the contact springs run the stiffnesses times this (a lever for speed)
  double youngs_modulus = 9.45e10, wall_youngs_modulus = 9.45e10;  // Pa (Hertz-Mindlin calibration only)
  double rotational_resistance = 0.95, porosity = 0.42;
  double packing_friction_guess = 0.0;  // first try of the porosity search
  RotationalResistanceReference rotational_resistance_reference = RotationalResistanceReference::pfc_auto;
  RollingResistanceModel rolling_resistance = RollingResistanceModel::seed_viscous;
  double rolling_friction = 0, rolling_damping = 0;  // mu_r, eta_r of the epsd model
  double dt_fraction = 0.02;
  long seed = 12345;
  bool tallies = true;

  // ---- derived (see docs/case_format.md for the formulas)
  double radius = 0;         // d_p / 2
  double mass = 0;           // density * density_scale * pi d^3 / 6
  double inertia = 0;        // 2/5 m r^2
  double mu = 0;             // tan(friction_angle) (the walls': wall.mu)
  // the stiffnesses of the contact springs both engines run (N/m): the given
  // values (contact), or ball and wall stiffnesses in series (pfc_ball),
  // times stiffness_scale
  double kn_contact = 0, ks_contact = 0, kn_wall_contact = 0, ks_wall_contact = 0;
  double gamma_n = 0;        // normal damping coefficient (N s/m), pair, m_eff = m/2
  double gamma_n_wall = 0;   // same against a wall, m_eff = m
  double contact_time = 0;   // t_c particle-particle
  double contact_time_wall = 0;
  double dt_stable = 0;      // 0.1 * min(t_c)
  double dt = 0;             // the step used
  double pfc_auto_dt = 0;    // PFC3D's automatic step for this grain and material (pfc_auto_timestep)
  double rotational_resistance_dt_ref = 0;     // s: pfc_auto_dt, the given value, or dt (step)
  double rotational_resistance_step_factor = 0;  // FACTOR^(dt / dt_ref): applied to omega every step
  long n_particles = 0;      // round((1 - porosity) V / (pi d^3 / 6))
  double memory_estimate = 0;  // bytes a DEM run of n_particles needs (measured per grain)
  double potential_energy = 0;  // E_pi = (1-n) rho_s g V h_i / 2
};

enum class Kernel { cubic_spline, wendland_c2 };
enum class SlipCondition { no_slip, free_slip };

struct SphParams {
  double dx = 0, bulk_modulus = 5e6, poisson = 0.3, density = 1540;
  double friction_angle = 30, dilatancy_angle = 0, cohesion = 0;  // deg, deg, Pa
  DpMatching dp_matching = DpMatching::plane_strain;
  Kernel kernel = Kernel::cubic_spline;
  double h_over_dx = 1.2;
  double av_alpha = 0.1, av_beta = 0.0, artificial_stress = 0.0;
  bool tension_treatment = true;
  double cfl = 0.2;
  SlipCondition base = SlipCondition::no_slip;
  int wall_layers = 3;
  SlipCondition wall_slip = SlipCondition::free_slip;

  // ---- derived
  double h = 0;              // h_over_dx * dx
  double shear_modulus = 0;  // 3K(1-2nu)/(2(1+nu))
  double youngs_modulus = 0; // 3K(1-2nu)
  double sound_speed = 0;    // P-wave speed sqrt((K + 4G/3) / rho) (p_wave_speed)
  double dt = 0;             // cfl * h / sound_speed (initial; recomputed in the run)
  double alpha_phi = 0, k_c = 0;  // Drucker-Prager constants for dp_matching
  double particle_mass = 0;  // rho dx^3
  long n_particles = 0;      // lattice points (i+1/2)dx inside r < r_i, z < h_i
  double column_top = 0;     // the lattice's top, layers x dx (sph_lattice_top): h_i when h_i/dx is an integer
  double memory_estimate = 0;  // bytes an SPH run of n_particles needs (measured per particle)
  double potential_energy = 0;  // E_pi = rho g V h_i / 2
};

struct Case {
  std::string name;
  std::string description;
  std::string source_path;   // the file given to load_case
  double gravity = 9.81;
  Geometry geometry;
  Wall wall;
  RunControl run;
  DemParams dem;
  SphParams sph;
  double volume = 0;  // pi r_i^2 h_i
  std::vector<std::string> warnings;  // e.g. quasi-static number above 1e-3

  // The fully resolved case (every key with its value, plus `derived`),
  // as JSON text. This is what `--check` prints and what the output file
  // stores in its `case_toml` attribute (as TOML, see resolved_toml()).
  std::string resolved_json(int indent = 2) const;
  // The resolved case keys (without derived values) as TOML text.
  std::string resolved_toml() const;
};

// Read, validate and resolve a case file. Throws CaseError.
Case load_case(const std::string& path);
// The same for a case given as text (e.g. the case_toml a run stored);
// `label` stands for the file name in messages (a resolved case has no include).
Case load_case_text(const std::string& text, const std::string& label);

// What `--check CASE` does in every executable of the project: resolve the
// case, print its JSON on stdout and any warnings on stderr, return 0; on a
// CaseError print "error: <message>" on stderr and return 2.
int run_check(const std::string& path);

// The embedded schema text (common/case_schema.toml).
const std::string& case_schema_text();

// The SPH lattice: positions of the material particles of the initial column
// ((i+1/2)dx, (j+1/2)dx, (k+1/2)dx) with x^2+y^2 < r_i^2 and z < h_i, in the
// order i (x) fastest... exactly the points counted in SphParams::n_particles.
struct LatticePoint { double x, y, z; };
std::vector<LatticePoint> sph_lattice(double r_i, double h_i, double dx);
// The number of those points, counted without storing them.
long sph_lattice_count(double r_i, double h_i, double dx);
// The number of the lattice's layers, (k+1/2)dx < h_i, and its top, layers x dx:
// the height of the column the particles make. The initial stress and the
// wall's lateral stress are those of this column, not of the nominal h_i
// (at h_i/dx = 5.5 the lattice is 5 layers high, h_0 = 0.91 h_i).
long sph_lattice_layers(double h_i, double dx);
double sph_lattice_top(double h_i, double dx);

// The memory this machine has available for a new run (MemAvailable of
// /proc/meminfo, bytes; 0 where unknown).
double available_memory_bytes();

// The equations the case library derives with, each in its own header
// (included here for the callers of this interface): p_wave_speed.hpp,
// pfc_automatic_timestep.hpp, drucker_prager_matching.hpp.

}  // namespace collapse
