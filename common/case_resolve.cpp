// SPDX-License-Identifier: GPL-2.0-or-later
//
// The resolution of a case: defaults, the cross-key rules (one of each pair
// of alternatives), the derived quantities of both solvers (contact
// stiffnesses and damping, the DEM step, the rotational resistance's
// reference step, the SPH spacing, sound speed and Drucker-Prager
// constants), then the limits (case_limits.cpp) and the particle counts.
#include "common/case_detail.hpp"
#include "common/formulas.hpp"

#include <algorithm>
#include <charconv>
#include <cstdio>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <map>
#include <optional>
#include <set>
#include <sstream>
#include <variant>

namespace collapse {
namespace case_detail {
namespace fs = std::filesystem;
}  // namespace case_detail

// ------------------------------------------------------------------ resolving
namespace case_detail {

// geometry: exactly one of aspect_ratio and h_i
void resolve_geometry(Flat& f, Case& c, const ErrAt& err_at) {
  c.geometry.r_i = num(f, "geometry.r_i");
  bool ha = has(f, "geometry.aspect_ratio"), hh = has(f, "geometry.h_i");
  if (ha == hh)
    throw err_at(ha ? "geometry.h_i" : "geometry.r_i",
                 ha ? "give exactly one of geometry.aspect_ratio and geometry.h_i, not both"
                    : "missing required key: give exactly one of geometry.aspect_ratio (h_i/r_i, allowed range (0, inf)) and geometry.h_i (m, allowed range (0, inf))");
  if (ha) {
    c.geometry.aspect_ratio = num(f, "geometry.aspect_ratio");
    c.geometry.h_i = c.geometry.aspect_ratio * c.geometry.r_i;
  } else {
    c.geometry.h_i = num(f, "geometry.h_i");
    c.geometry.aspect_ratio = c.geometry.h_i / c.geometry.r_i;
  }
  f["geometry.aspect_ratio"] = Entry{c.geometry.aspect_ratio, "(derived)", 0};
  f["geometry.h_i"] = Entry{c.geometry.h_i, "(derived)", 0};
  c.volume = kPi * c.geometry.r_i * c.geometry.r_i * c.geometry.h_i;
}

void resolve_run(Flat& f, Case& c, const ErrAt& err_at) {
  const std::string end = std::get<std::string>(f.at("run.end").value);
  c.run.end = end == "time" ? EndCondition::time : EndCondition::settled;
  c.run.t_max = num(f, "run.t_max");
  c.run.output_interval = num(f, "run.output_interval");
  if (c.run.output_interval > c.run.t_max)
    throw err_at("run.output_interval", "run.output_interval = " + format_number(c.run.output_interval) +
                                            " is out of range: allowed (0, run.t_max = " + format_number(c.run.t_max) + "] (s)");
  c.run.frame_every = static_cast<int>(std::get<long>(f.at("run.frame_every").value));
  c.run.settle_ke_fraction = num(f, "run.settle_ke_fraction");
  c.run.settle_pe_fraction = num(f, "run.settle_pe_fraction");
  c.run.settle_min_time = num(f, "run.settle_min_time");
  // the settling window: the free-fall time of the column, and at least
  // three outputs, so that "still" is seen more than once
  c.run.settle_window = has(f, "run.settle_window")
                            ? num(f, "run.settle_window")
                            : std::max(std::sqrt(2.0 * c.geometry.h_i / c.gravity), 3.0 * c.run.output_interval);
  c.run.checkpoint_every = static_cast<int>(std::get<long>(f.at("run.checkpoint_every").value));
}

// The grains, their contacts and the step (the walls' friction too: both
// solvers' walls use wall.mu).
// The contact springs from the given stiffnesses (dem.stiffness_convention, dem.stiffness_scale).
void dem_contact_springs(Flat& f, DemParams& d) {
  // The contact springs: PFC3D's linear model puts a ball's stiffness and
  // the other body's in series at each contact (two equal balls: k/2).
  // dem.stiffness_scale then softens every spring alike (a lever for speed:
  // t_c and the step grow as 1/sqrt(scale)); kn ... ks_wall stay the
  // material's, and pfc_auto below is taken of them.
  d.stiffness_scale = num(f, "dem.stiffness_scale");
  const double s = d.stiffness_scale;
  if (d.stiffness_convention == StiffnessConvention::pfc_ball) {
    const auto series = [](double a, double b) { return a * b / (a + b); };
    d.kn_contact = s * series(d.kn, d.kn);
    d.ks_contact = s * series(d.ks, d.ks);
    d.kn_wall_contact = s * series(d.kn, d.kn_wall);
    d.ks_wall_contact = s * series(d.ks, d.ks_wall);
  } else {
    d.kn_contact = s * d.kn;
    d.ks_contact = s * d.ks;
    d.kn_wall_contact = s * d.kn_wall;
    d.ks_wall_contact = s * d.ks_wall;
  }
}

// The rotational resistance (the seed's viscous torque) and the rolling-resistance model.
void dem_rotation_models(Flat& f, Case& c, const ErrAt& err_at) {
  DemParams& d = c.dem;
  d.rotational_resistance = num(f, "dem.rotational_resistance");
  {  // rolling resistance
    const std::string model = std::get<std::string>(f.at("dem.rolling_resistance").value);
    d.rolling_resistance = model == "epsd"   ? RollingResistanceModel::epsd
                           : model == "none" ? RollingResistanceModel::none
                                             : RollingResistanceModel::seed_viscous;
    d.rolling_friction = num(f, "dem.rolling_friction");
    d.rolling_damping = num(f, "dem.rolling_damping");
    if (d.rolling_resistance == RollingResistanceModel::epsd && !(d.rolling_friction > 0))
      throw err_at("dem.rolling_friction", "dem.rolling_friction = " + format_number(d.rolling_friction) +
                                               ": dem.rolling_resistance = \"epsd\" needs a rolling-friction "
                                               "coefficient mu_r in (0, 1]");
    // a case that switches an EPSD set back to another model (one key:
    // cases/paper_seed_model/) keeps mu_r and eta_r of what it includes
    if (d.rolling_resistance != RollingResistanceModel::epsd && (d.rolling_friction > 0 || d.rolling_damping > 0)) {
      c.warnings.push_back("dem.rolling_resistance = \"" + model + "\": dem.rolling_friction = " +
                           format_number(d.rolling_friction) + " and dem.rolling_damping = " +
                           format_number(d.rolling_damping) + " are not used (only the epsd model reads them)");
      d.rolling_friction = d.rolling_damping = 0;
    }
  }
}

// The dashpots, contact durations and the step (given, or dt_fraction t_c).
void dem_step(Flat& f, DemParams& d, const ErrAt& err_at) {
  d.gamma_n = formulas::damping_coefficient(0.5 * d.mass, d.kn_contact, d.restitution);
  d.gamma_n_wall = formulas::damping_coefficient(d.mass, d.kn_wall_contact, d.wall_restitution);
  d.contact_time = formulas::contact_time(0.5 * d.mass, d.kn_contact, d.gamma_n);
  d.contact_time_wall = formulas::contact_time(d.mass, d.kn_wall_contact, d.gamma_n_wall);
  const double tc = std::min(d.contact_time, d.contact_time_wall);
  d.dt_stable = 0.1 * tc;
  if (has(f, "dem.dt")) {
    d.dt = num(f, "dem.dt");
    if (d.dt > d.dt_stable)
      throw err_at("dem.dt", "dem.dt = " + format_number(d.dt) + " is above the stable limit: allowed (0, " +
                                 format_number(d.dt_stable) + "] (s) = 0.1 t_c, with the shortest contact duration t_c = " +
                                 format_number(tc) + " s (contact kn = " + format_number(d.kn_contact) + ", kn_wall = " +
                                 format_number(d.kn_wall_contact) + " N/m, grain mass " + format_number(d.mass) + " kg)");
  } else {
    d.dt = d.dt_fraction * tc;
  }
  f["dem.dt"] = Entry{d.dt, "(derived)", 0};
}

// The reference step of the rotational resistance and its factor per step.
void dem_rotational_resistance_reference(Flat& f, DemParams& d, double vp) {
  // the rotational resistance's reference step (stiffest of pair and wall
  // contacts), of the material's stiffnesses and grain mass: neither
  // stiffness_scale nor density_scale changes it, so that the two speed
  // levers change the contacts and the inertia only, not the damping rate
  d.pfc_auto_dt = pfc_auto_timestep(d.density * vp, d.radius, std::max(d.kn, d.kn_wall), std::max(d.ks, d.ks_wall));
  {
    const Value& ref = f.at("dem.rotational_resistance_dt_ref").value;
    if (auto given = std::get_if<double>(&ref)) {
      d.rotational_resistance_reference = RotationalResistanceReference::given;
      d.rotational_resistance_dt_ref = *given;
    } else if (std::get<std::string>(ref) == "step") {
      d.rotational_resistance_reference = RotationalResistanceReference::step;
      d.rotational_resistance_dt_ref = d.dt;
    } else {
      d.rotational_resistance_reference = RotationalResistanceReference::pfc_auto;
      d.rotational_resistance_dt_ref = d.pfc_auto_dt;
    }
    d.rotational_resistance_step_factor =
        d.rotational_resistance_reference == RotationalResistanceReference::step
            ? d.rotational_resistance
            : std::pow(d.rotational_resistance, d.dt / d.rotational_resistance_dt_ref);
  }
}

void resolve_dem(Flat& f, Case& c, const ErrAt& err_at) {
  DemParams& d = c.dem;
  d.d_p = num(f, "dem.d_p");
  d.density = num(f, "dem.density");
  d.density_scale = num(f, "dem.density_scale");
  d.poisson = num(f, "dem.poisson");
  d.friction_angle = num(f, "dem.friction_angle");
  d.restitution = num(f, "dem.restitution");
  d.wall_restitution = num(f, "dem.wall_restitution");
  d.kn = num(f, "dem.kn");
  d.ks = num(f, "dem.ks");
  d.kn_wall = num(f, "dem.kn_wall");
  d.ks_wall = num(f, "dem.ks_wall");
  d.stiffness_convention = std::get<std::string>(f.at("dem.stiffness_convention").value) == "pfc_ball"
                               ? StiffnessConvention::pfc_ball
                               : StiffnessConvention::contact;
  d.youngs_modulus = num(f, "dem.youngs_modulus");
  d.wall_youngs_modulus = has(f, "dem.wall_youngs_modulus") ? num(f, "dem.wall_youngs_modulus") : d.youngs_modulus;
  f["dem.wall_youngs_modulus"] = Entry{d.wall_youngs_modulus, "(derived)", 0};
  dem_contact_springs(f, d);
  dem_rotation_models(f, c, err_at);
  d.porosity = num(f, "dem.porosity");
  d.packing_friction_guess = num(f, "dem.packing_friction_guess");
  d.dt_fraction = num(f, "dem.dt_fraction");
  d.seed = std::get<long>(f.at("dem.seed").value);
  d.tallies = std::get<bool>(f.at("dem.tallies").value);
  d.radius = 0.5 * d.d_p;
  const double vp = kPi * d.d_p * d.d_p * d.d_p / 6.0;
  d.mass = d.density * d.density_scale * vp;
  d.inertia = formulas::sphere_inertia(d.mass, d.radius);
  d.mu = std::tan(deg2rad(d.friction_angle));
  dem_step(f, d, err_at);
  dem_rotational_resistance_reference(f, d, vp);
  d.potential_energy = (1.0 - d.porosity) * d.density * d.density_scale * c.gravity * c.volume * c.geometry.h_i / 2.0;
}

// The wall's kind, height and speed (needs dem.d_p: the quasi-static number).
void resolve_wall(Flat& f, Case& c, const ErrAt& err_at, const std::string& top_file) {
  const std::string kind = std::get<std::string>(f.at("wall.kind").value);
  c.wall.kind = kind == "none" ? WallKind::none : kind == "removed" ? WallKind::removed : WallKind::expanding_cylinder;
  c.wall.height_over_hi = num(f, "wall.height_over_hi");
  c.wall.height = c.wall.height_over_hi * c.geometry.h_i;
  // one wall friction for both solvers' walls (and the SPH base)
  c.wall.friction_angle = num(f, "wall.friction_angle");
  c.wall.mu = std::tan(deg2rad(c.wall.friction_angle));
  const double qs_scale = c.geometry.r_i * std::sqrt(c.gravity * c.geometry.h_i) / c.dem.d_p;  // u_r per unit qs number
  bool hs = has(f, "wall.speed"), hq = has(f, "wall.quasi_static_number");
  if (c.wall.kind == WallKind::expanding_cylinder) {
    if (hs == hq)
      throw err_at(hs ? "wall.quasi_static_number" : "wall.kind",
                   hs ? "give exactly one of wall.speed and wall.quasi_static_number, not both"
                      : "missing required key: wall.kind = \"expanding_cylinder\" needs exactly one of wall.speed (m/s, allowed range [0, inf)) and wall.quasi_static_number (allowed range [0, inf))");
    if (hs) {
      c.wall.speed = num(f, "wall.speed");
      c.wall.quasi_static_number = c.wall.speed / qs_scale;
    } else {
      c.wall.quasi_static_number = num(f, "wall.quasi_static_number");
      c.wall.speed = c.wall.quasi_static_number * qs_scale;
    }
    if (c.wall.quasi_static_number > 1e-3) {
      c.warnings.push_back("wall speed u_r = " + format_number(c.wall.speed) +
                           " m/s gives the quasi-static number u_r d_p/(r_i sqrt(g h_i)) = " +
                           format_number(c.wall.quasi_static_number) +
                           ", above the quasi-static limit 1e-3: the collapse will not be quasi-static");
    }
  } else {
    // Only a speed given in the case file itself is worth a warning (a base
    // file's speed is overridden on purpose by kind = none/removed).
    auto own = [&](const char* k) { return has(f, k) && f.at(k).file == top_file; };
    if (own("wall.speed") || own("wall.quasi_static_number"))
      c.warnings.push_back("wall.kind = \"" + kind + "\": the wall speed given is ignored");
    c.wall.speed = 0;
    c.wall.quasi_static_number = 0;
  }
  f["wall.speed"] = Entry{c.wall.speed, "(derived)", 0};
  f["wall.quasi_static_number"] = Entry{c.wall.quasi_static_number, "(derived)", 0};
}

void resolve_sph(Flat& f, Case& c, const ErrAt& err_at) {
  SphParams& p = c.sph;
  p.dx = num(f, "sph.dx");
  p.bulk_modulus = num(f, "sph.bulk_modulus");
  p.poisson = num(f, "sph.poisson");
  p.density = num(f, "sph.density");
  p.friction_angle = num(f, "sph.friction_angle");
  p.dilatancy_angle = num(f, "sph.dilatancy_angle");
  p.cohesion = num(f, "sph.cohesion");
  if (p.dilatancy_angle > p.friction_angle)
    throw err_at("sph.dilatancy_angle", "sph.dilatancy_angle = " + format_number(p.dilatancy_angle) +
                                            " is out of range: allowed [0, sph.friction_angle = " +
                                            format_number(p.friction_angle) + "] (deg)");
  const std::string dpm = std::get<std::string>(f.at("sph.dp_matching").value);
  p.dp_matching = dpm == "compression_cone" ? DpMatching::compression_cone
                  : dpm == "extension_cone" ? DpMatching::extension_cone
                                            : DpMatching::plane_strain;
  p.kernel = std::get<std::string>(f.at("sph.kernel").value) == "wendland_c2" ? Kernel::wendland_c2 : Kernel::cubic_spline;
  p.h_over_dx = num(f, "sph.h_over_dx");
  p.av_alpha = num(f, "sph.av_alpha");
  p.av_beta = num(f, "sph.av_beta");
  p.artificial_stress = num(f, "sph.artificial_stress");
  p.tension_treatment = std::get<bool>(f.at("sph.tension_treatment").value);
  p.cfl = num(f, "sph.cfl");
  p.base = std::get<std::string>(f.at("sph.base").value) == "free_slip" ? SlipCondition::free_slip : SlipCondition::no_slip;
  p.wall_layers = static_cast<int>(std::get<long>(f.at("sph.wall_layers").value));
  p.wall_slip = std::get<std::string>(f.at("sph.wall_slip").value) == "no_slip" ? SlipCondition::no_slip : SlipCondition::free_slip;
  p.h = p.h_over_dx * p.dx;
  // the reach of the SPH wall particles beyond the material's surface
  c.run.release_gap = has(f, "run.release_gap") ? num(f, "run.release_gap") : 2.0 * p.h - p.dx;
  p.shear_modulus = 3.0 * p.bulk_modulus * (1.0 - 2.0 * p.poisson) / (2.0 * (1.0 + p.poisson));
  p.youngs_modulus = 3.0 * p.bulk_modulus * (1.0 - 2.0 * p.poisson);
  p.sound_speed = p_wave_speed(p.bulk_modulus, p.shear_modulus, p.density);
  p.dt = p.cfl * p.h / p.sound_speed;
  drucker_prager_constants(p.dp_matching, p.friction_angle, p.cohesion, p.alpha_phi, p.k_c);
  p.particle_mass = p.density * p.dx * p.dx * p.dx;
  p.potential_energy = p.density * c.gravity * c.volume * c.geometry.h_i / 2.0;
}

Case resolve(Flat f, const std::string& top_file) {
  const Schema& s = schema();
  // Required keys and defaults.
  for (const auto& k : s.keys) {
    if (k.full == "include") continue;
    if (has(f, k.full)) continue;
    if (k.required)
      throw CaseError(top_file + ": missing required key '" + k.full + "' (" + std::string(type_name(k.type)) +
                      ", " + allowed_text(k) + ")");
    if (k.def) f[k.full] = Entry{*k.def, "(default)", 0};
  }
  ErrAt err_at = [&](const std::string& key, const std::string& msg) -> CaseError {
    auto it = f.find(key);
    if (it != f.end() && it->second.line > 0) return CaseError(where(it->second.file, it->second.line) + ": " + msg);
    return CaseError(top_file + ": " + msg);
  };

  Case c;
  c.source_path = top_file;
  c.name = has(f, "name") ? std::get<std::string>(f["name"].value) : fs::path(top_file).stem().string();
  f["name"] = Entry{c.name, "(derived)", 0};
  c.description = std::get<std::string>(f.at("description").value);
  c.gravity = num(f, "gravity");

  resolve_geometry(f, c, err_at);
  resolve_run(f, c, err_at);
  resolve_dem(f, c, err_at);
  resolve_wall(f, c, err_at, top_file);
  resolve_sph(f, c, err_at);

  // Counts and memory only once the case is known to fit the machine.
  check_resource_limits(c, err_at);
  c.dem.n_particles = std::llround(dem_grain_estimate(c));
  c.sph.n_particles = sph_lattice_count(c.geometry.r_i, c.geometry.h_i, c.sph.dx);
  c.sph.column_top = sph_lattice_top(c.geometry.h_i, c.sph.dx);
  c.dem.memory_estimate = dem_memory_estimate(static_cast<double>(c.dem.n_particles));
  c.sph.memory_estimate = sph_memory_estimate(static_cast<double>(c.sph.n_particles));

  return c;
}

}  // namespace case_detail

}  // namespace collapse
