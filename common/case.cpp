// SPDX-License-Identifier: GPL-2.0-or-later
//
// Case reader: schema-driven validation, include chains, defaults, cross-key
// rules and derived quantities. Python reads cases through this code too
// (common/python_module.cpp).
#include "common/case.hpp"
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

#include <nlohmann/json.hpp>
#include <toml++/toml.h>

namespace collapse {

extern const char* const kCaseSchemaText;  // generated from common/case_schema.toml

namespace {

namespace fs = std::filesystem;
constexpr double kPi = 3.14159265358979323846;

// ------------------------------------------------------------------ schema
enum class Type { Float, Int, Bool, String, FloatOrString };  // FloatOrString: a float in range, or one of choices
using Value = std::variant<double, long, bool, std::string>;

struct Range {
  bool present = false;
  double lo = -INFINITY, hi = INFINITY;
  bool lo_incl = false, hi_incl = false;
  std::string text;  // as written in the schema, e.g. "[0, 90)"
  bool contains(double v) const {
    if (!present) return true;
    if (std::isnan(v)) return false;
    bool lo_ok = lo_incl ? v >= lo : v > lo;
    bool hi_ok = hi_incl ? v <= hi : v < hi;
    return lo_ok && hi_ok;
  }
};

struct KeySpec {
  std::string section;  // "" for top level
  std::string key;
  std::string full;     // "section.key" or "key"
  Type type = Type::Float;
  std::optional<Value> def;
  bool required = false;
  Range range;
  std::vector<std::string> choices;
  std::string unit;
};

const char* type_name(Type t) {
  switch (t) {
    case Type::Float: return "a float";
    case Type::Int: return "an integer";
    case Type::Bool: return "a boolean";
    case Type::String: return "a string";
    case Type::FloatOrString: return "a float or a string";
  }
  return "?";
}

Range parse_range(const std::string& s) {
  Range r;
  r.present = true;
  r.text = s;
  auto trim = [](std::string x) {
    x.erase(0, x.find_first_not_of(" \t"));
    x.erase(x.find_last_not_of(" \t") + 1);
    return x;
  };
  auto comma = s.find(',');
  if (s.size() < 5 || comma == std::string::npos) throw std::logic_error("bad schema range " + s);
  r.lo_incl = s.front() == '[';
  r.hi_incl = s.back() == ']';
  std::string lo = trim(s.substr(1, comma - 1)), hi = trim(s.substr(comma + 1, s.size() - comma - 2));
  r.lo = (lo == "-inf") ? -INFINITY : std::stod(lo);
  r.hi = (hi == "inf") ? INFINITY : std::stod(hi);
  return r;
}

std::optional<Value> node_value(const toml::node& n, Type t) {
  switch (t) {
    case Type::Float:
      if (auto v = n.value_exact<double>()) return Value(*v);
      if (auto v = n.value_exact<int64_t>()) return Value(static_cast<double>(*v));
      return std::nullopt;
    case Type::Int:
      if (auto v = n.value_exact<int64_t>()) return Value(static_cast<long>(*v));
      return std::nullopt;
    case Type::Bool:
      if (auto v = n.value_exact<bool>()) return Value(*v);
      return std::nullopt;
    case Type::String:
      if (auto v = n.value_exact<std::string>()) return Value(*v);
      return std::nullopt;
    case Type::FloatOrString:
      if (auto v = n.value_exact<double>()) return Value(*v);
      if (auto v = n.value_exact<int64_t>()) return Value(static_cast<double>(*v));
      if (auto v = n.value_exact<std::string>()) return Value(*v);
      return std::nullopt;
  }
  return std::nullopt;
}

struct Schema {
  std::vector<KeySpec> keys;  // schema order
  std::map<std::string, std::size_t> index;
  std::set<std::string> sections;

  const KeySpec* find(const std::string& full) const {
    auto it = index.find(full);
    return it == index.end() ? nullptr : &keys[it->second];
  }
};

void add_spec(Schema& s, const std::string& section, const std::string& key, const toml::table& t) {
  KeySpec k;
  k.section = section;
  k.key = key;
  k.full = section.empty() ? key : section + "." + key;
  std::string type = t["type"].value_or(std::string("float"));
  if (type == "float") k.type = Type::Float;
  else if (type == "int") k.type = Type::Int;
  else if (type == "bool") k.type = Type::Bool;
  else if (type == "string") k.type = Type::String;
  else if (type == "float_or_string") k.type = Type::FloatOrString;
  else throw std::logic_error("schema: bad type for " + k.full);
  k.required = t["required"].value_or(false);
  if (auto r = t["range"].value<std::string>()) k.range = parse_range(*r);
  if (auto c = t["choices"].as_array())
    for (auto& e : *c) k.choices.push_back(e.value_or(std::string()));
  k.unit = t["unit"].value_or(std::string());
  if (auto d = t.get("default")) {
    k.def = node_value(*d, k.type);
    if (!k.def) throw std::logic_error("schema: default of " + k.full + " has the wrong type");
  }
  s.index[k.full] = s.keys.size();
  s.keys.push_back(std::move(k));
}

const Schema& schema() {
  static const Schema s = [] {
    Schema s;
    toml::table root = toml::parse(kCaseSchemaText);
    for (auto&& [k, v] : root) {
      const toml::table* t = v.as_table();
      if (!t) throw std::logic_error("schema: entry is not a table");
      if (t->contains("type")) {
        add_spec(s, "", std::string(k.str()), *t);
      } else {
        s.sections.insert(std::string(k.str()));
        for (auto&& [kk, vv] : *t) add_spec(s, std::string(k.str()), std::string(kk.str()), *vv.as_table());
      }
    }
    return s;
  }();
  return s;
}

// ------------------------------------------------------------------ messages
std::string format_number(double v) {
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  if (std::isnan(v)) return "nan";
  char buf[64];
  auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

std::string format_value(const Value& v) {
  struct V {
    std::string operator()(double d) const { return format_number(d); }
    std::string operator()(long i) const { return std::to_string(i); }
    std::string operator()(bool b) const { return b ? "true" : "false"; }
    std::string operator()(const std::string& s) const { return "\"" + s + "\""; }
  };
  return std::visit(V{}, v);
}

std::string node_text(const toml::node& n) {
  std::ostringstream os;
  if (n.is_string()) os << '"' << *n.value<std::string>() << '"';
  else if (n.is_table()) os << "(a table)";
  else if (n.is_array()) os << "(an array)";
  else n.visit([&](auto&& x) { os << x; });
  return os.str();
}

std::string allowed_text(const KeySpec& k) {
  std::string s;
  if (k.type == Type::FloatOrString) {
    s = "one of";
    for (std::size_t i = 0; i < k.choices.size(); ++i) s += (i ? ", \"" : " \"") + k.choices[i] + "\"";
    s += ", or a float in " + k.range.text;
  } else if (!k.choices.empty()) {
    s = "one of";
    for (std::size_t i = 0; i < k.choices.size(); ++i) s += (i ? ", \"" : " \"") + k.choices[i] + "\"";
  } else if (k.range.present) {
    s = "allowed range " + k.range.text;
  } else {
    s = std::string("any ") + (k.type == Type::Float ? "float" : k.type == Type::Int ? "integer" : k.type == Type::Bool ? "boolean" : "string");
  }
  if (!k.unit.empty()) s += " (" + k.unit + ")";
  return s;
}

std::string where(const std::string& file, int line) {
  return line > 0 ? file + ":" + std::to_string(line) : file;
}

[[noreturn]] void fail(const std::string& file, int line, const std::string& msg) {
  throw CaseError(where(file, line) + ": " + msg);
}

std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> prev(b.size() + 1), cur(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) prev[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    cur[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j)
      cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, prev[j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1)});
    std::swap(prev, cur);
  }
  return prev[b.size()];
}

// The closest schema name (keys, and section names for a section), if close enough.
std::string did_you_mean(const std::string& full) {
  // keys that moved: the new place, and why
  static const std::map<std::string, std::string> moved = {
      {"dem.wall_friction_angle", "wall.friction_angle' (one wall friction for both solvers)"}};
  if (auto it = moved.find(full); it != moved.end()) return " (moved to '" + it->second + ")";
  const Schema& s = schema();
  std::string best;
  std::size_t bestd = 1000;
  auto consider = [&](const std::string& cand) {
    std::size_t d = edit_distance(full, cand);
    if (d < bestd) { bestd = d; best = cand; }
  };
  for (auto& k : s.keys) consider(k.full);
  for (auto& sec : s.sections) consider(sec);
  std::size_t limit = std::max<std::size_t>(2, full.size() / 3);
  if (bestd <= limit) return " (did you mean '" + best + "'?)";
  return "";
}

// ------------------------------------------------------------------ reading
struct Entry {
  Value value;
  std::string file;
  int line = 0;
};
using Flat = std::map<std::string, Entry>;

int line_of(const toml::node& n) { return static_cast<int>(n.source().begin.line); }

void check_and_store(const KeySpec& k, const toml::node& n, const std::string& file, Flat& out) {
  int line = line_of(n);
  auto v = node_value(n, k.type);
  if (!v)
    fail(file, line, k.full + " = " + node_text(n) + " has the wrong type: expected " + type_name(k.type) +
                         ", " + allowed_text(k));
  if (std::holds_alternative<double>(*v) || std::holds_alternative<long>(*v)) {
    double d = std::holds_alternative<double>(*v) ? std::get<double>(*v) : static_cast<double>(std::get<long>(*v));
    if (!k.range.contains(d))
      fail(file, line, k.full + " = " + format_value(*v) + " is out of range: " + allowed_text(k));
  }
  if (!k.choices.empty() && std::holds_alternative<std::string>(*v)) {
    const auto& s = std::get<std::string>(*v);
    if (std::find(k.choices.begin(), k.choices.end(), s) == k.choices.end())
      fail(file, line, k.full + " = \"" + s + "\" is not allowed: " + allowed_text(k));
  }
  out[k.full] = Entry{*v, file, line};
}

// `text`, when given, is the file's content (a case stored in an output file).
void read_file_into(const fs::path& path, Flat& out, std::vector<std::string>& stack, const std::string& from_file,
                    int from_line, const std::string& as_written = "", const std::string* text = nullptr) {
  const Schema& s = schema();
  std::string file = path.string();
  std::error_code ec;
  if (!text && !fs::is_regular_file(path, ec)) {
    if (stack.empty()) throw CaseError(file + ": cannot open case file (no such file)");
    fail(from_file, from_line, "include = \"" + as_written + "\": file not found (looked for " + file + ")");
  }
  std::string canon = fs::weakly_canonical(path, ec).string();
  if (std::find(stack.begin(), stack.end(), canon) != stack.end())
    fail(from_file, from_line, "include cycle: \"" + file + "\" includes itself");
  stack.push_back(canon);

  toml::table root;
  try {
    root = text ? toml::parse(*text, file) : toml::parse_file(file);
  } catch (const toml::parse_error& e) {
    auto b = e.source().begin;
    throw CaseError(file + ":" + std::to_string(b.line) + ":" + std::to_string(b.column) +
                    ": TOML syntax error: " + std::string(e.description()));
  }

  // The base first, then this file overrides it.
  if (auto inc = root.get("include")) {
    auto p = inc->value_exact<std::string>();
    if (!p) fail(file, line_of(*inc), "include = " + node_text(*inc) + " has the wrong type: expected a string (a path)");
    fs::path ip = path.parent_path() / *p;
    read_file_into(ip, out, stack, file, line_of(*inc), *p);
  }

  for (auto&& [kname, node] : root) {
    std::string key(kname.str());
    if (key == "include") continue;
    if (const KeySpec* k = s.find(key); k && k->section.empty()) {
      check_and_store(*k, node, file, out);
      continue;
    }
    if (s.sections.count(key)) {
      const toml::table* t = node.as_table();
      if (!t) fail(file, line_of(node), "'" + key + "' must be a table ([" + key + "]), got " + node_text(node));
      for (auto&& [sk, sn] : *t) {
        std::string full = key + "." + std::string(sk.str());
        const KeySpec* k = s.find(full);
        if (!k) fail(file, line_of(sn), "unknown key '" + full + "'" + did_you_mean(full));
        check_and_store(*k, sn, file, out);
      }
      continue;
    }
    fail(file, line_of(node), "unknown key '" + key + "'" + did_you_mean(key));
  }
  stack.pop_back();
}

double num(const Flat& f, const std::string& k) {
  const Value& v = f.at(k).value;
  if (auto d = std::get_if<double>(&v)) return *d;
  return static_cast<double>(std::get<long>(v));
}
bool has(const Flat& f, const std::string& k) { return f.count(k) != 0; }

double deg2rad(double d) { return d * kPi / 180.0; }

}  // namespace

// ------------------------------------------------------------------ public helpers
const std::string& case_schema_text() {
  static const std::string s(kCaseSchemaText);
  return s;
}

std::vector<LatticePoint> sph_lattice(double r_i, double h_i, double dx) {
  std::vector<LatticePoint> pts;
  const long n = static_cast<long>(std::ceil(r_i / dx)) + 1;
  const double r2 = r_i * r_i;
  for (long k = 0;; ++k) {
    const double z = (static_cast<double>(k) + 0.5) * dx;
    if (!(z < h_i)) break;
    for (long j = -n; j < n; ++j) {
      const double y = (static_cast<double>(j) + 0.5) * dx;
      for (long i = -n; i < n; ++i) {
        const double x = (static_cast<double>(i) + 0.5) * dx;
        if (x * x + y * y < r2) pts.push_back({x, y, z});
      }
    }
  }
  return pts;
}

long sph_lattice_count(double r_i, double h_i, double dx) {
  // the same arithmetic as sph_lattice(): every layer holds the same points
  const long n = static_cast<long>(std::ceil(r_i / dx)) + 1;
  const double r2 = r_i * r_i;
  long per_layer = 0;
  for (long j = -n; j < n; ++j) {
    const double y = (static_cast<double>(j) + 0.5) * dx;
    for (long i = -n; i < n; ++i) {
      const double x = (static_cast<double>(i) + 0.5) * dx;
      if (x * x + y * y < r2) ++per_layer;
    }
  }
  return per_layer * sph_lattice_layers(h_i, dx);
}

long sph_lattice_layers(double h_i, double dx) {
  // the same test as sph_lattice()'s: layer k is kept while (k+1/2)dx < h_i
  long layers = 0;
  while ((static_cast<double>(layers) + 0.5) * dx < h_i) ++layers;
  return layers;
}

double sph_lattice_top(double h_i, double dx) { return static_cast<double>(sph_lattice_layers(h_i, dx)) * dx; }

double available_memory_bytes() {
  std::ifstream f("/proc/meminfo");
  std::string key, unit;
  double kb = 0;
  while (f >> key >> kb >> unit)
    if (key == "MemAvailable:") return kb * 1024.0;
  return 0.0;
}

double p_wave_speed(double K, double G, double rho) { return std::sqrt((K + 4.0 * G / 3.0) / rho); }

double pfc_auto_timestep(double mass, double radius, double kn, double ks) {
  const double inertia = formulas::sphere_inertia(mass, radius);
  const double t_tran = std::sqrt(mass / (kPfcCoordination * kn));
  const double t_rot = std::sqrt(inertia / (kPfcCoordination * ks * radius * radius));
  return kPfcSafetyFactor * std::min(t_tran, t_rot);
}

void drucker_prager_constants(DpMatching m, double phi_deg, double c, double& alpha_phi, double& k_c) {
  const double phi = deg2rad(phi_deg);
  switch (m) {
    case DpMatching::plane_strain: {
      const double t = std::tan(phi);
      const double d = std::sqrt(9.0 + 12.0 * t * t);
      alpha_phi = t / d;
      k_c = 3.0 * c / d;
      break;
    }
    case DpMatching::compression_cone: {
      const double s = std::sin(phi);
      alpha_phi = 2.0 * s / (std::sqrt(3.0) * (3.0 - s));
      k_c = 6.0 * c * std::cos(phi) / (std::sqrt(3.0) * (3.0 - s));
      break;
    }
    case DpMatching::extension_cone: {
      const double s = std::sin(phi);
      alpha_phi = 2.0 * s / (std::sqrt(3.0) * (3.0 + s));
      k_c = 6.0 * c * std::cos(phi) / (std::sqrt(3.0) * (3.0 + s));
      break;
    }
  }
}

// ------------------------------------------------------------------ resource limits
namespace {

using ErrAt = std::function<CaseError(const std::string& key, const std::string& msg)>;

// Resident memory of a run, measured on the demo and paper columns (peak
// resident set size against the particle count, Debian 12 x86-64): SPH
// 810 B per material particle (1 344 to 50 560 particles, wall and ghost
// particles included) over 18 MB; LIGGGHTS 6.3 to 7.7 kB per grain (1 488 to
// 38 923 grains) over 66 MB. The estimates round these up.
constexpr double kSphBytesPerParticle = 1000.0, kSphBaseBytes = 20e6;
constexpr double kDemBytesPerGrain = 8000.0, kDemBaseBytes = 70e6;
// The smallest sensible columns (docs/case_format.md): 2 grain diameters
// per column radius and height, 2 SPH particle spacings per radius and
// height.
constexpr double kMinGrainsPerLength = 2.0, kMinSphPerLength = 2.0;
// At most this many particle frames per run: each frame rewrites the XDMF
// index of all frames, and one frame of the paper's DEM column is 3 MB.
constexpr long kMaxFrames = 10000;

double dem_grain_estimate(const Case& c) {
  const double vp = kPi * c.dem.d_p * c.dem.d_p * c.dem.d_p / 6.0;
  return (1.0 - c.dem.porosity) * c.volume / vp;
}
double sph_particle_estimate(const Case& c) { return c.volume / (c.sph.dx * c.sph.dx * c.sph.dx); }
double dem_memory_estimate(double n) { return kDemBaseBytes + kDemBytesPerGrain * n; }
double sph_memory_estimate(double n) { return kSphBaseBytes + kSphBytesPerParticle * n; }

std::string approx(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.3g", v);
  return b;
}
std::string gigabytes(double bytes) { return approx(bytes / 1e9) + " GB"; }

// Refuses (throws the CaseError of err_at) a case the machine cannot run or
// whose column, step or output cannot make sense, before anything is
// allocated.
void check_resource_limits(const Case& c, const ErrAt& err_at) {
  const double r_i = c.geometry.r_i, h_i = c.geometry.h_i;
  const std::string column = "(r_i = " + format_number(r_i) + " m, h_i = " + format_number(h_i) + " m)";
  // grains and SPH particles per column radius and height
  const double d_p = c.dem.d_p, dx = c.sph.dx;
  const double lim = 1.0 - 1e-12;  // a ratio of exactly 2 in decimal is allowed
  if (std::min(r_i, h_i) / d_p < kMinGrainsPerLength * lim) {
    const bool radius = r_i <= h_i;
    throw err_at("dem.d_p", "dem.d_p = " + format_number(d_p) + ": the column " + (radius ? "radius r_i = " : "height h_i = ") +
                                format_number(radius ? r_i : h_i) + " m is " + approx((radius ? r_i : h_i) / d_p) +
                                " grain diameters, fewer than the 2 a granular column needs; allowed (0, min(r_i, h_i) / 2 = " +
                                format_number(std::min(r_i, h_i) / kMinGrainsPerLength) + "] (m)");
  }
  if (std::min(r_i, h_i) / dx < kMinSphPerLength * lim) {
    const bool radius = r_i <= h_i;
    throw err_at("sph.dx", "sph.dx = " + format_number(dx) + ": the column " + (radius ? "radius r_i = " : "height h_i = ") +
                               format_number(radius ? r_i : h_i) + " m is " + approx((radius ? r_i : h_i) / dx) +
                               " particle spacings, fewer than the 2 an SPH column needs; allowed (0, min(r_i, h_i) / 2 = " +
                               format_number(std::min(r_i, h_i) / kMinSphPerLength) + "] (m)");
  }
  // memory, from the particle counts estimated without building anything
  const double avail = available_memory_bytes();
  // beyond any machine (and beyond the counters): refused even where the
  // available memory is unknown
  const double no_machine = 1e15;
  const double n_sph = sph_particle_estimate(c), n_dem = dem_grain_estimate(c);
  auto too_big = [&](double bytes) { return bytes >= no_machine || (avail > 0 && bytes > avail); };
  const std::string machine = avail > 0 ? "more than the " + gigabytes(avail) + " this machine has available (MemAvailable)"
                                         : std::string("more than any machine has");
  if (too_big(sph_memory_estimate(n_sph))) {
    const double bytes = sph_memory_estimate(n_sph);
    std::string limit;
    if (avail > kSphBaseBytes)
      limit = "; on this machine allowed sph.dx >= " +
              approx(std::cbrt(c.volume * kSphBytesPerParticle / (avail - kSphBaseBytes))) + " (m)";
    throw err_at("sph.dx", "sph.dx = " + format_number(dx) + ": the SPH column " + column + " would hold about " +
                               approx(n_sph) + " particles (pi r_i^2 h_i / dx^3), needing about " + gigabytes(bytes) +
                               " of memory, " + machine + limit);
  }
  if (too_big(dem_memory_estimate(n_dem))) {
    const double bytes = dem_memory_estimate(n_dem);
    std::string limit;
    if (avail > kDemBaseBytes)
      limit = "; on this machine allowed dem.d_p >= " +
              approx(std::cbrt(6.0 * (1.0 - c.dem.porosity) * c.volume * kDemBytesPerGrain / (kPi * (avail - kDemBaseBytes)))) +
              " (m)";
    throw err_at("dem.d_p", "dem.d_p = " + format_number(d_p) + ": the DEM column " + column + " would hold about " +
                                approx(n_dem) + " grains ((1 - porosity) V / (pi d_p^3 / 6)), needing about " +
                                gigabytes(bytes) + " of memory, " + machine + limit);
  }
  // outputs against steps: at least one step of each solver per output,
  // and a bounded number of frames
  const double interval = c.run.output_interval, step = std::max(c.dem.dt, c.sph.dt);
  if (interval < step)
    throw err_at("run.output_interval",
                 "run.output_interval = " + format_number(interval) +
                     ": shorter than a time step, so every step would be an output (SPH step cfl h / c = " +
                     approx(c.sph.dt) + " s, DEM step dem.dt = " + approx(c.dem.dt) + " s); allowed [" +
                     approx(step) + ", run.t_max = " + format_number(c.run.t_max) + "] (s)");
  const double frames = c.run.t_max / (interval * c.run.frame_every);
  if (frames > kMaxFrames)
    throw err_at("run.output_interval",
                 "run.output_interval = " + format_number(interval) + ": with run.t_max = " + format_number(c.run.t_max) +
                     " s and run.frame_every = " + std::to_string(c.run.frame_every) + " the run would write " +
                     approx(frames) + " particle frames, more than the " + std::to_string(kMaxFrames) +
                     " a run may write; allowed [run.t_max / (" + std::to_string(kMaxFrames) + " run.frame_every) = " +
                     format_number(c.run.t_max / (kMaxFrames * c.run.frame_every)) + ", run.t_max] (s)");
}

}  // namespace

// ------------------------------------------------------------------ resolving
namespace {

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

}  // namespace

// What is printed is rebuilt from the typed case, so that it is exactly what
// the solvers use.
namespace {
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
}  // namespace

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

Case load_case(const std::string& path) {
  Flat flat;
  std::vector<std::string> stack;
  read_file_into(fs::path(path), flat, stack, path, 0);
  return resolve(std::move(flat), path);
}

Case load_case_text(const std::string& text, const std::string& label) {
  Flat flat;
  std::vector<std::string> stack;
  read_file_into(fs::path(label), flat, stack, label, 0, "", &text);
  return resolve(std::move(flat), label);
}

int run_check(const std::string& path) {
  try {
    Case c = load_case(path);
    for (const auto& w : c.warnings) std::cerr << "warning: " << path << ": " << w << "\n";
    std::cout << c.resolved_json() << std::endl;
    return 0;
  } catch (const CaseError& e) {
    std::cerr << "error: " << e.what() << std::endl;
    return 2;
  }
}

}  // namespace collapse
