// SPDX-License-Identifier: GPL-2.0-or-later
//
// The resolved case written out: as JSON (what --check prints, with the
// derived quantities and warnings) and as a TOML file that reads back to
// the same case. Both are rebuilt from the typed Case, so that they say
// exactly what the solvers use.
#include "common/case_detail.hpp"

#include <map>
#include <sstream>
#include <string>
#include <variant>

#include <nlohmann/json.hpp>
#include <toml++/toml.h>

namespace collapse {

// What is printed is rebuilt from the typed case, so that it is exactly what
// the solvers use.
namespace case_detail {
nlohmann::ordered_json value_json(const Value& v) {
  struct V {
    nlohmann::ordered_json operator()(double d) const { return d; }
    nlohmann::ordered_json operator()(long i) const { return i; }
    nlohmann::ordered_json operator()(bool b) const { return b; }
    nlohmann::ordered_json operator()(const std::string& s) const { return s; }
  };
  return std::visit(V{}, v);
}

const char* kind_name(WallKind k) {
  return k == WallKind::none ? "none" : k == WallKind::removed ? "removed" : "expanding_cylinder";
}

// Every schema key (but include) with its resolved value, from the typed case.
// The DEM keys of a resolved case, by name.
void bind_dem_keys(const DemParams& d, std::map<std::string, Value>& m) {
  m.insert({
      {"dem.d_p", d.d_p},
      {"dem.density", d.density},
      {"dem.density_scale", d.density_scale},
      {"dem.poisson", d.poisson},
      {"dem.friction_angle", d.friction_angle},
      {"dem.restitution", d.restitution},
      {"dem.wall_restitution", d.wall_restitution},
      {"dem.kn", d.kn},
      {"dem.ks", d.ks},
      {"dem.kn_wall", d.kn_wall},
      {"dem.ks_wall", d.ks_wall},
      {"dem.stiffness_convention",
       std::string(d.stiffness_convention == StiffnessConvention::pfc_ball ? "pfc_ball" : "contact")},
      {"dem.stiffness_scale", d.stiffness_scale},
      {"dem.youngs_modulus", d.youngs_modulus},
      {"dem.wall_youngs_modulus", d.wall_youngs_modulus},
      {"dem.rotational_resistance", d.rotational_resistance},
      {"dem.rotational_resistance_dt_ref",
       d.rotational_resistance_reference == RotationalResistanceReference::given ? Value(d.rotational_resistance_dt_ref)
       : d.rotational_resistance_reference == RotationalResistanceReference::step ? Value(std::string("step"))
                                                                                   : Value(std::string("pfc_auto"))},
      {"dem.rolling_resistance",
       std::string(d.rolling_resistance == RollingResistanceModel::epsd   ? "epsd"
                   : d.rolling_resistance == RollingResistanceModel::none ? "none"
                                                                           : "seed_viscous")},
      {"dem.rolling_friction", d.rolling_friction},
      {"dem.rolling_damping", d.rolling_damping},
      {"dem.porosity", d.porosity},
      {"dem.packing_friction_guess", d.packing_friction_guess},
      {"dem.dt_fraction", d.dt_fraction},
      {"dem.dt", d.dt},
      {"dem.seed", d.seed},
      {"dem.tallies", d.tallies},
  });
}

// The SPH keys of a resolved case, by name.
void bind_sph_keys(const SphParams& p, std::map<std::string, Value>& m) {
  auto slip = [](SlipCondition s) { return std::string(s == SlipCondition::no_slip ? "no_slip" : "free_slip"); };
  m.insert({
      {"sph.dx", p.dx},
      {"sph.bulk_modulus", p.bulk_modulus},
      {"sph.poisson", p.poisson},
      {"sph.density", p.density},
      {"sph.friction_angle", p.friction_angle},
      {"sph.dilatancy_angle", p.dilatancy_angle},
      {"sph.cohesion", p.cohesion},
      {"sph.dp_matching", std::string(p.dp_matching == DpMatching::plane_strain       ? "plane_strain"
                                      : p.dp_matching == DpMatching::compression_cone ? "compression_cone"
                                                                                      : "extension_cone")},
      {"sph.kernel", std::string(p.kernel == Kernel::wendland_c2 ? "wendland_c2" : "cubic_spline")},
      {"sph.h_over_dx", p.h_over_dx},
      {"sph.av_alpha", p.av_alpha},
      {"sph.av_beta", p.av_beta},
      {"sph.artificial_stress", p.artificial_stress},
      {"sph.tension_treatment", p.tension_treatment},
      {"sph.cfl", p.cfl},
      {"sph.base", slip(p.base)},
      {"sph.wall_layers", static_cast<long>(p.wall_layers)},
      {"sph.wall_slip", slip(p.wall_slip)},
  });
}

std::vector<std::pair<std::string, Value>> resolved_keys(const Case& c) {
  std::map<std::string, Value> m = {
      {"name", c.name},
      {"description", c.description},
      {"gravity", c.gravity},
      {"geometry.r_i", c.geometry.r_i},
      {"geometry.aspect_ratio", c.geometry.aspect_ratio},
      {"geometry.h_i", c.geometry.h_i},
      {"wall.kind", std::string(kind_name(c.wall.kind))},
      {"wall.speed", c.wall.speed},
      {"wall.quasi_static_number", c.wall.quasi_static_number},
      {"wall.friction_angle", c.wall.friction_angle},
      {"wall.height_over_hi", c.wall.height_over_hi},
      {"run.end", std::string(c.run.end == EndCondition::time ? "time" : "settled")},
      {"run.t_max", c.run.t_max},
      {"run.output_interval", c.run.output_interval},
      {"run.frame_every", static_cast<long>(c.run.frame_every)},
      {"run.settle_ke_fraction", c.run.settle_ke_fraction},
      {"run.settle_pe_fraction", c.run.settle_pe_fraction},
      {"run.settle_window", c.run.settle_window},
      {"run.release_gap", c.run.release_gap},
      {"run.settle_min_time", c.run.settle_min_time},
      {"run.checkpoint_every", static_cast<long>(c.run.checkpoint_every)},
  };
  bind_dem_keys(c.dem, m);
  bind_sph_keys(c.sph, m);
  std::vector<std::pair<std::string, Value>> out;
  for (const auto& k : schema().keys) {
    if (k.full == "include") continue;
    auto it = m.find(k.full);
    if (it == m.end()) throw std::logic_error("case.cpp: schema key " + k.full + " is not bound to the Case struct");
    out.emplace_back(k.full, it->second);
  }
  if (out.size() != m.size()) throw std::logic_error("case.cpp: Case struct binds a key the schema does not have");
  return out;
}
}  // namespace case_detail

using namespace case_detail;

std::string Case::resolved_json(int indent) const {
  nlohmann::ordered_json j;
  for (const auto& [full, v] : resolved_keys(*this)) {
    auto dot = full.find('.');
    if (dot == std::string::npos) j[full] = value_json(v);
    else j[full.substr(0, dot)][full.substr(dot + 1)] = value_json(v);
  }
  nlohmann::ordered_json dv;
  dv["volume"] = volume;
  dv["wall"]["height"] = wall.height;
  dv["wall"]["mu"] = wall.mu;
  dv["dem"] = {{"radius", dem.radius},
               {"mass", dem.mass},
               {"inertia", dem.inertia},
               {"mu", dem.mu},
               {"kn_contact", dem.kn_contact},
               {"ks_contact", dem.ks_contact},
               {"kn_wall_contact", dem.kn_wall_contact},
               {"ks_wall_contact", dem.ks_wall_contact},
               {"gamma_n", dem.gamma_n},
               {"gamma_n_wall", dem.gamma_n_wall},
               {"contact_time", dem.contact_time},
               {"contact_time_wall", dem.contact_time_wall},
               {"dt_stable", dem.dt_stable},
               {"dt", dem.dt},
               {"pfc_auto_dt", dem.pfc_auto_dt},
               {"rotational_resistance_dt_ref", dem.rotational_resistance_dt_ref},
               {"rotational_resistance_step_factor", dem.rotational_resistance_step_factor},
               {"n_particles", dem.n_particles},
               {"memory_estimate", dem.memory_estimate},
               {"potential_energy", dem.potential_energy},
               {"steps_to_t_max", static_cast<double>(run.t_max / dem.dt)}};
  dv["sph"] = {{"h", sph.h},
               {"shear_modulus", sph.shear_modulus},
               {"youngs_modulus", sph.youngs_modulus},
               {"sound_speed", sph.sound_speed},
               {"dt", sph.dt},
               {"alpha_phi", sph.alpha_phi},
               {"k_c", sph.k_c},
               {"particle_mass", sph.particle_mass},
               {"n_particles", sph.n_particles},
               {"column_top", sph.column_top},
               {"memory_estimate", sph.memory_estimate},
               {"potential_energy", sph.potential_energy},
               {"steps_to_t_max", static_cast<double>(run.t_max / sph.dt)}};
  j["derived"] = dv;
  j["warnings"] = warnings;
  return j.dump(indent);
}

std::string Case::resolved_toml() const {
  // A loadable case: of each pair of alternatives only the one that
  // determines the other (aspect_ratio, speed) is written, so that the
  // text reads back to the same case (tested).
  toml::table root;
  for (const auto& [full, v] : resolved_keys(*this)) {
    if (full == "geometry.h_i" || full == "wall.quasi_static_number") continue;
    if (full == "wall.speed" && wall.kind != WallKind::expanding_cylinder) continue;
    auto dot = full.find('.');
    toml::table* t = &root;
    std::string key = full;
    if (dot != std::string::npos) {
      std::string sec = full.substr(0, dot);
      key = full.substr(dot + 1);
      if (!root.contains(sec)) root.insert(sec, toml::table{});
      t = root[sec].as_table();
    }
    std::visit([&](const auto& x) {
      using T = std::decay_t<decltype(x)>;
      if constexpr (std::is_same_v<T, long>) t->insert(key, static_cast<int64_t>(x));
      else t->insert(key, x);
    }, v);
  }
  std::ostringstream os;
  os << root;
  return os.str();
}

}  // namespace collapse
