// SPDX-License-Identifier: GPL-2.0-or-later
//
// The case library's inside, shared by its parts (not for other code; the
// public interface is common/case.hpp):
//   case_schema.cpp     the schema (common/case_schema.toml), the messages,
//                       reading a file and its includes into flat keys;
//   case_resolve.cpp    the resolution: defaults, cross-key rules, derived
//                       quantities, the typed Case;
//   case_limits.cpp     what the machine and the outputs allow (memory,
//                       column size, frames), checked before any work;
//   case_serialise.cpp  the resolved case as JSON and as a loadable TOML;
//   case.cpp            the public entry points and the lattice helpers.
#pragma once

#include <cmath>
#include <filesystem>
#include <functional>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <utility>
#include <variant>
#include <vector>

#include "common/case.hpp"

namespace collapse {
namespace case_detail {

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

struct Schema {
  std::vector<KeySpec> keys;  // schema order
  std::map<std::string, std::size_t> index;
  std::set<std::string> sections;

  const KeySpec* find(const std::string& full) const {
    auto it = index.find(full);
    return it == index.end() ? nullptr : &keys[it->second];
  }
};

const Schema& schema();
const char* type_name(Type t);

// ------------------------------------------------------------------ messages
std::string format_number(double v);
std::string format_value(const Value& v);
std::string allowed_text(const KeySpec& k);
std::string where(const std::string& file, int line);
[[noreturn]] void fail(const std::string& file, int line, const std::string& msg);

// ------------------------------------------------------------------ reading
// Every key read, with the file and line it came from.
struct Entry {
  Value value;
  std::string file;
  int line = 0;
};
using Flat = std::map<std::string, Entry>;

double num(const Flat& f, const std::string& k);
bool has(const Flat& f, const std::string& k);
double deg2rad(double d);
// Reads `path` (and, first, what it includes) into `out`; `text`, when
// given, is the file's content (a case stored in an output file).
void read_file_into(const std::filesystem::path& path, Flat& out, std::vector<std::string>& stack,
                    const std::string& from_file, int from_line, const std::string& as_written = "",
                    const std::string* text = nullptr);

// ------------------------------------------------------------------ limits
// The error of a key, at the file and line that set it.
using ErrAt = std::function<CaseError(const std::string& key, const std::string& msg)>;
double dem_grain_estimate(const Case& c);
double dem_memory_estimate(double n);
double sph_memory_estimate(double n);
void check_resource_limits(const Case& c, const ErrAt& err_at);

// ------------------------------------------------------------------ resolution
Case resolve(Flat f, const std::string& top_file);

// ------------------------------------------------------------------ serialisation
// Every schema key (but include) with its resolved value, from the typed case.
std::vector<std::pair<std::string, Value>> resolved_keys(const Case& c);

}  // namespace case_detail
}  // namespace collapse
