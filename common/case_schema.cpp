// SPDX-License-Identifier: GPL-2.0-or-later
//
// The case schema (common/case_schema.toml, embedded at build time), the
// messages that name a key, its value and what is allowed, and the reading
// of a case file with its include chain into flat keys (case_detail.hpp).
#include "common/case_detail.hpp"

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

#include <toml++/toml.h>

namespace collapse {

extern const char* const kCaseSchemaText;  // generated from common/case_schema.toml

const std::string& case_schema_text() {
  static const std::string s(kCaseSchemaText);
  return s;
}

namespace case_detail {

namespace fs = std::filesystem;

// ------------------------------------------------------------------ schema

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
                    int from_line, const std::string& as_written, const std::string* text) {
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

}  // namespace case_detail

}  // namespace collapse
