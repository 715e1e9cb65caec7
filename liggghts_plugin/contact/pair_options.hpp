// SPDX-License-Identifier: GPL-2.0-or-later
//
// The arguments of the project's linear spring-dashpot pair, shared by the
// LIGGGHTS style (`pair_style gran model lsd ...`) and the LAMMPS style
// (`pair_style gran/lsd ...`):
//   kn KN kt KT e E mu MU [tdamp R] [rolling_friction MU_R [rolling_damping ETA_R]]
//   [tallies on|off]
//   [rolling_history on|off]
//   (rolling_friction > 0: the EPSD rolling resistance, rolling_resistance_epsd_ai2011.hpp;
//   rolling_history on: the contacts carry the rolling spring's history even
//   with rolling_friction 0, so that a restart written by this pair, a
//   packing, continues with a rolling model: both engines restore the
//   contact history only with the same number of values)
//   LIGGGHTS only: model lsd, keep_history on|off
//   LAMMPS only:   lever_arm contact|radius
// Independent of LIGGGHTS/LAMMPS; errors are std::invalid_argument naming
// the style, the keyword, the value and the allowed range.
#pragma once

#include <cstdlib>
#include <cstring>
#include <stdexcept>
#include <string>

#include "contact/linear_spring_dashpot.hpp"

namespace collapse {
namespace contact {

struct PairOptions {
  double kn = -1, kt = -1, e = -1, mu = -1, tdamp = 0;
  double rolling_friction = 0, rolling_damping = 0;  // EPSD rolling resistance (0: off)
  bool rolling_history = false;  // carry the rolling spring's history values even when off
  bool tallies = true;
  bool keep_history = false;   // LIGGGHTS: keep the spring of separated pairs until re-neighbouring
  bool lever_contact = true;   // LAMMPS: lever arm r - delta/2 (contact point) or r (LAMMPS' own)
};

enum class PairDialect { liggghts, lammps };

// History values a contact of the pair carries: the tangential spring (3),
// then the rolling spring (3) when the rolling resistance is on or its
// history is asked for.
inline int pair_history_size(const PairOptions& o) {
  return (o.rolling_friction > 0 || o.rolling_history) ? 6 : 3;
}

inline bool on_off(const std::string& style, const char* key, const char* v) {
  if (!std::strcmp(v, "on") || !std::strcmp(v, "yes")) return true;
  if (!std::strcmp(v, "off") || !std::strcmp(v, "no")) return false;
  throw std::invalid_argument("pair_style " + style + ": " + key + " " + v + ": allowed on|off");
}

inline PairOptions parse_pair_options(const std::string& style, PairDialect dialect, int narg,
                                      char** arg) {
  PairOptions o;
  auto fail = [&](const std::string& what) {
    throw std::invalid_argument("pair_style " + style + ": " + what);
  };
  int i = 0;
  auto need = [&]() {
    if (i + 1 >= narg) fail(std::string("missing value after ") + arg[i]);
  };
  auto num = [&]() {
    const char* s = arg[i + 1];
    char* end = nullptr;
    const double v = std::strtod(s, &end);
    if (end == s || *end != '\0') fail(std::string("expected a number after ") + arg[i] + ", got " + s);
    return v;
  };
  const bool lig = dialect == PairDialect::liggghts;
  while (i < narg) {
    const char* a = arg[i];
    need();
    if (lig && !std::strcmp(a, "model")) {
      if (std::strcmp(arg[i + 1], "lsd") != 0) fail(std::string("model ") + arg[i + 1] + ": allowed lsd");
    } else if (!std::strcmp(a, "kn")) o.kn = num();
    else if (!std::strcmp(a, "kt")) o.kt = num();
    else if (!std::strcmp(a, "e")) o.e = num();
    else if (!std::strcmp(a, "mu")) o.mu = num();
    else if (!std::strcmp(a, "tdamp")) o.tdamp = num();
    else if (!std::strcmp(a, "rolling_friction")) o.rolling_friction = num();
    else if (!std::strcmp(a, "rolling_damping")) o.rolling_damping = num();
    else if (!std::strcmp(a, "tallies")) o.tallies = on_off(style, a, arg[i + 1]);
    else if (!std::strcmp(a, "rolling_history")) o.rolling_history = on_off(style, a, arg[i + 1]);
    else if (lig && !std::strcmp(a, "keep_history")) o.keep_history = on_off(style, a, arg[i + 1]);
    else if (!lig && !std::strcmp(a, "lever_arm")) {
      if (!std::strcmp(arg[i + 1], "contact")) o.lever_contact = true;
      else if (!std::strcmp(arg[i + 1], "radius")) o.lever_contact = false;
      else fail(std::string("lever_arm ") + arg[i + 1] + ": allowed contact|radius");
    } else {
      fail(std::string("unknown keyword ") + a);
    }
    i += 2;
  }
  if (o.kn <= 0) fail("kn must be given and > 0");
  if (o.kt <= 0) fail("kt must be given and > 0");
  check_law_options(o.e, o.mu, o.tdamp, o.rolling_friction, o.rolling_damping, fail);
  return o;
}

}  // namespace contact
}  // namespace collapse
