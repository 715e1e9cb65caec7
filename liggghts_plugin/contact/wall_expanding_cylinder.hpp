// SPDX-License-Identifier: GPL-2.0-or-later
//
// The expanding cylindrical wall and the flat base, independent of
// LIGGGHTS/LAMMPS: the options of the wall fixes, the geometry of a sphere
// touching either wall, and the contact pass over the particles with the
// project's linear spring-dashpot law (linear_spring_dashpot.hpp). The
// LIGGGHTS and LAMMPS fixes are thin adapters around this.
//
// Cylinder: axis along z through (cx, cy), radius R(t), particles confined
// to its inside, wall moving radially outwards at u_w = dR/dt; active for
// zlo <= z <= zhi. Base: the plane z = z0, particles above it, at rest.
// Both use m_eff = m (a wall of infinite mass) and the lever arm
// r - delta from the sphere's centre to the wall (the contact point on the
// wall surface). The wall work is sum F . v_wall dt, the energy the moving
// wall gives the particles.
#pragma once

#include <cmath>
#include <cstdlib>
#include <cstdint>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "common/formulas.hpp"
#include "contact/linear_spring_dashpot.hpp"

namespace collapse {
namespace contact {

struct WallOptions {
  bool cylinder = true, base = false;
  double r0 = 0, rate = 0, cx = 0, cy = 0;
  double zlo = -std::numeric_limits<double>::infinity();
  double zhi = std::numeric_limits<double>::infinity();
  double z0 = 0;
  std::string radius_variable;  // equal-style variable name (without v_), or empty
  bool have_start_step = false;
  long start_step = 0;
  double kn = -1, kt = -1, e = -1, mu = -1, tdamp = 0;
  double rolling_friction = 0, rolling_damping = 0;  // EPSD rolling resistance (0: off)
  bool tallies = true;
};

// Parses the arguments after `fix ID group STYLE` (arg[0] is the first
// keyword). `base_only`: the wall/base_plane style. Throws
// std::invalid_argument with a message naming the style, keyword and value.
inline WallOptions parse_wall_options(const std::string& style, bool base_only, int narg,
                                      char** arg) {
  WallOptions o;
  o.cylinder = !base_only;
  o.base = base_only;
  bool have_radius = false;
  auto fail = [&](const std::string& what) {
    throw std::invalid_argument("fix " + style + ": " + what);
  };
  int i = 0;
  auto need = [&](int n) {
    if (i + n >= narg) fail(std::string("missing value after ") + arg[i]);
  };
  auto num = [&](int k) {
    const char* s = arg[i + k];
    char* end = nullptr;
    const double v = std::strtod(s, &end);
    if (end == s || *end != '\0') fail(std::string("expected a number after ") + arg[i] + ", got " + s);
    return v;
  };
  while (i < narg) {
    const char* a = arg[i];
    if (!base_only && !std::strcmp(a, "radius")) {
      need(1);
      if (!std::strncmp(arg[i + 1], "v_", 2)) o.radius_variable = arg[i + 1] + 2;
      else o.r0 = num(1);
      have_radius = true;
      i += 2;
    } else if (!base_only && !std::strcmp(a, "rate")) { need(1); o.rate = num(1); i += 2; }
    else if (!base_only && !std::strcmp(a, "start_step")) {
      need(1);
      o.start_step = static_cast<long>(num(1));
      o.have_start_step = true;
      i += 2;
    }
    else if (!base_only && !std::strcmp(a, "center")) { need(2); o.cx = num(1); o.cy = num(2); i += 3; }
    else if (!base_only && !std::strcmp(a, "zlo")) { need(1); o.zlo = num(1); i += 2; }
    else if (!base_only && !std::strcmp(a, "zhi")) { need(1); o.zhi = num(1); i += 2; }
    else if (!base_only && !std::strcmp(a, "base")) { need(1); o.base = true; o.z0 = num(1); i += 2; }
    else if (base_only && !std::strcmp(a, "z")) { need(1); o.z0 = num(1); i += 2; }
    else if (!std::strcmp(a, "kn")) { need(1); o.kn = num(1); i += 2; }
    else if (!std::strcmp(a, "kt")) { need(1); o.kt = num(1); i += 2; }
    else if (!std::strcmp(a, "e")) { need(1); o.e = num(1); i += 2; }
    else if (!std::strcmp(a, "mu")) { need(1); o.mu = num(1); i += 2; }
    else if (!std::strcmp(a, "tdamp")) { need(1); o.tdamp = num(1); i += 2; }
    else if (!std::strcmp(a, "rolling_friction")) { need(1); o.rolling_friction = num(1); i += 2; }
    else if (!std::strcmp(a, "rolling_damping")) { need(1); o.rolling_damping = num(1); i += 2; }
    else if (!std::strcmp(a, "tallies")) {
      need(1);
      o.tallies = !(!std::strcmp(arg[i + 1], "off") || !std::strcmp(arg[i + 1], "no"));
      i += 2;
    } else {
      fail(std::string("unknown keyword ") + a);
    }
  }
  if (o.cylinder && !have_radius) fail("radius is required");
  if (o.cylinder && o.radius_variable.empty() && o.r0 <= 0) fail("radius must be > 0");
  if (o.kn <= 0 || o.kt <= 0) fail("kn and kt must be given and > 0");
  check_law_options(o.e, o.mu, o.tdamp, o.rolling_friction, o.rolling_damping, fail);
  return o;
}

// Sums of one contact pass (this process).
// The entries of the wall fix's global vector (index i is f_ID[i+1] in an
// input script).
namespace wall_vector {
enum Entry : int {
  radius = 0,         // cylinder radius r(t)
  radial_force,       // sum of the normal forces on the cylinder (N)
  work,               // cumulative wall work on the particles (J)
  friction,           // cumulative friction dissipated at the walls
  damping,            // cumulative damping dissipated at the walls
  elastic,            // elastic energy stored in the wall contacts
  cylinder_contacts,  // number of cylinder contacts
  base_contacts,      // number of base contacts
  base_force,         // sum of the normal forces on the base (N)
  size
};
}  // namespace wall_vector

struct WallStepSums {
  double radial_force = 0;         // sum of the cylinder's normal forces
  double base_force = 0;           // sum of the base's normal forces
  double cylinder_contacts = 0, base_contacts = 0;
};

// Per-particle arrays of the engine (LIGGGHTS and LAMMPS store them alike).
struct ParticleArrays {
  int n;                      // particles to visit (local)
  double** x;
  double** v;
  double** omega;
  double** f;
  double** torque;
  const double* radius;
  const double* rmass;
  const int* mask;
  int groupbit;
  double** shear;             // history_per_particle(): the cylinder's contact, then the base's
};

// The grains near a wall, listed by a record pass (see
// ExpandingCylinderWalls::contacts) for the steps until the next
// neighbour-list build.
struct NearWallGrains {
  enum class Pass { all, record, listed };
  double margin = 0;        // a grain is listed when its gap to a wall is below this
  std::vector<int> grains;  // local indices, increasing
};

struct ExpandingCylinderWalls {
  WallOptions opt;
  LinearSpringDashpot law;

  explicit ExpandingCylinderWalls(const WallOptions& o = WallOptions()) : opt(o) {
    if (o.kn > 0) law.set(o.kn, o.kt, o.e, o.mu, o.tdamp);
    law.rolling.set(o.rolling_friction, o.rolling_damping);
  }

  // History values each particle carries: one contact's (law.history_size())
  // for the cylinder, then one for the base.
  int history_per_particle() const { return 2 * law.history_size(); }

  // Radius of the linear schedule at time t from its start.
  double scheduled_radius(double t) const { return formulas::wall_radius(opt.r0, opt.rate, t); }

  // One pass over the particles: forces and torques added, shear springs
  // updated (update = false: a setup pass that leaves history and
  // dissipation tallies alone), contacts lost reset their spring. `work`
  // is the cumulative wall work, incremented contact by contact.
  template <class Tally>
  void contacts(const ParticleArrays& p, double R, double uw, double dt, bool update,
                Tally& tally, WallStepSums& s, double& work) const {
    NearWallGrains none;
    contacts(p, R, uw, dt, update, tally, s, work, none, NearWallGrains::Pass::all);
  }

  // The same pass with a list of the grains near a wall, so that the steps
  // between two neighbour builds visit only those:
  // - Pass::record visits every grain, as the pass above, and lists those
  //   that could touch a wall before the engine next rebuilds its neighbour
  //   lists: a grain whose gap to the cylinder or to the base is below
  //   near.margin (the skin; the cylinder's z range is ignored, which only
  //   lists more). Called on the steps the engine has just rebuilt them.
  // - Pass::listed visits the listed grains only, in the same order.
  // Why a listed pass gives the full pass's results to the bit: between two
  // builds, with the engines' rule (neigh_modify every 1 delay 0 check yes)
  // no grain moves more than half the skin; the cylinder only opens (rate
  // >= 0, no radius variable) and the base is at rest. A grain not listed
  // was apart from both walls by more than the skin at the build, so it is
  // apart by more than half the skin at every step until the next one; the
  // record pass left its springs zero, and nothing else writes them. The
  // full pass would give it no force, no tally and no store, and the
  // listed grains are visited in the full pass's order, so every sum is
  // added in the same order. The caller decides when the conditions hold
  // (the engine adapters: fix_wall_expanding_cylinder.cpp).
  template <class Tally>
  void contacts(const ParticleArrays& p, double R, double uw, double dt, bool update,
                Tally& tally, WallStepSums& s, double& work, NearWallGrains& near,
                NearWallGrains::Pass pass) const {
    using P = NearWallGrains::Pass;
    if (law.rolling.enabled) {
      if (pass == P::all) contacts_pass<true, P::all>(p, R, uw, dt, update, tally, s, work, near);
      else if (pass == P::record) contacts_pass<true, P::record>(p, R, uw, dt, update, tally, s, work, near);
      else contacts_pass<true, P::listed>(p, R, uw, dt, update, tally, s, work, near);
    } else {
      if (pass == P::all) contacts_pass<false, P::all>(p, R, uw, dt, update, tally, s, work, near);
      else if (pass == P::record) contacts_pass<false, P::record>(p, R, uw, dt, update, tally, s, work, near);
      else contacts_pass<false, P::listed>(p, R, uw, dt, update, tally, s, work, near);
    }
  }

 private:
  // A grain far inside the cylinder touches neither wall: it is told by
  // one comparison of squares, without the square root, and the rest of
  // the pass is for the grains that touch. The test is conservative by a
  // margin far above round-off (1e-9 of r_i - r_p), so a grain it skips is
  // one the exact test (delta = r + r_p - R > 0) would also find apart:
  // the forces are those of the full test to the bit.
  static bool surely_inside(double r2, double R, double ri) {
    const double inner = R - ri;
    return inner > 1e-3 * R && r2 < inner * inner * (1.0 - 1e-9);
  }
  // A spring out of contact is zero (+0.0 in every value, as the clearing
  // leaves it): written only when it is not, so that the many grains that
  // stay apart cost a read, not a store.
  // (Tested as the bits of all nh values at once: a spring is +0.0 in every
  // value exactly when the OR of their bit patterns is zero.)
  static void clear_history(double* sh, int nh) {
    std::uint64_t any = 0;
    for (int q = 0; q < nh; ++q) {
      std::uint64_t b;
      std::memcpy(&b, &sh[q], sizeof b);
      any |= b;
    }
    if (any != 0)
      for (int q = 0; q < nh; ++q) sh[q] = 0.0;
  }

  // Is the grain at squared axis distance r2 and height z, of radius ri,
  // within `margin` of a wall? (Conservative: the cylinder's z range is
  // not looked at, and the squares' test has the 1e-9 slack of
  // surely_inside.)
  bool near_a_wall(double r2, double z, double R, double ri, double margin) const {
    if (opt.cylinder && !surely_inside(r2, R, ri + margin)) return true;
    return opt.base && opt.z0 + ri - z > -margin;
  }

  template <bool Rolling, NearWallGrains::Pass Mode, class Tally>
  void contacts_pass(const ParticleArrays& p, double R, double uw, double dt, bool update,
                     Tally& tally, WallStepSums& s, double& work, NearWallGrains& near) const {
    using P = NearWallGrains::Pass;
    double cached_m = -1, gamma = 0, cached_m_rolling = -1;
    ContactKinematics k;
    ContactResult res;
    k.omega_j[0] = k.omega_j[1] = k.omega_j[2] = 0;
    k.crj = 0;
    double cached_r = -1;
    const int nh = law.history_size();
    if (Mode == P::record) near.grains.clear();
    const int n = Mode == P::listed ? static_cast<int>(near.grains.size()) : p.n;
    for (int q = 0; q < n; q++) {
      const int i = Mode == P::listed ? near.grains[q] : q;
      if (!(p.mask[i] & p.groupbit)) continue;
      const double ri = p.radius[i];
      double* xi = p.x[i];
      // the grain's offset from the axis, for the cylinder and the list
      const double dx = xi[0] - opt.cx, dy = xi[1] - opt.cy;
      const double r2 = dx * dx + dy * dy;
      if (Mode == P::record && near_a_wall(r2, xi[2], R, ri, near.margin)) near.grains.push_back(i);
      // which walls this grain touches
      double rp = 0, delta_c = 0, delta_b = 0;
      bool on_cylinder = false, on_base = false;
      if (opt.cylinder) {
        const double z = xi[2];
        if (z >= opt.zlo && z <= opt.zhi && !surely_inside(r2, R, ri)) {
          rp = std::sqrt(r2);
          delta_c = rp + ri - R;
          on_cylinder = delta_c > 0 && rp > 0;
        }
        if (!on_cylinder) clear_history(&p.shear[i][0], nh);
      }
      if (opt.base) {
        delta_b = opt.z0 + ri - xi[2];
        on_base = delta_b > 0;
        if (!on_base) clear_history(&p.shear[i][nh], nh);
      }
      if (!on_cylinder && !on_base) continue;

      const double m = p.rmass[i];
      if (m != cached_m) { cached_m = m; gamma = law.damping.gamma(m); }
      if (Rolling && (m != cached_m_rolling || ri != cached_r)) {
        cached_m_rolling = m;
        cached_r = ri;  // a wall: R* = r_i
        k.rolling = law.rolling.constants(law.normal.kn, ri, rolling_inertia_wall(m, ri));
      }
      k.omega_i[0] = p.omega[i][0]; k.omega_i[1] = p.omega[i][1]; k.omega_i[2] = p.omega[i][2];
      double* vi = p.v[i];

      if (on_cylinder) {
        double* sh = &p.shear[i][0];
        const double erx = dx / rp, ery = dy / rp;
        k.en[0] = -erx; k.en[1] = -ery; k.en[2] = 0;
        k.deltan = delta_c;
        const double vwx = uw * erx, vwy = uw * ery;
        k.vrel[0] = vi[0] - vwx;
        k.vrel[1] = vi[1] - vwy;
        k.vrel[2] = vi[2];
        k.cri = ri - delta_c;
        law.template compute<Tally, Rolling>(k, gamma, sh, dt, update, res, tally, 1.0);
        add(p, i, res);
        if (Tally::enabled && update) work += (res.F[0] * vwx + res.F[1] * vwy) * dt;
        s.radial_force += res.Fn;
        s.cylinder_contacts += 1;
      }
      if (on_base) {
        double* sh = &p.shear[i][nh];
        k.en[0] = 0; k.en[1] = 0; k.en[2] = 1;
        k.deltan = delta_b;
        k.vrel[0] = vi[0]; k.vrel[1] = vi[1]; k.vrel[2] = vi[2];
        k.cri = ri - delta_b;
        law.template compute<Tally, Rolling>(k, gamma, sh, dt, update, res, tally, 1.0);
        add(p, i, res);
        s.base_force += res.Fn;
        s.base_contacts += 1;
      }
    }
  }

  static void add(const ParticleArrays& p, int i, const ContactResult& res) {
    p.f[i][0] += res.F[0]; p.f[i][1] += res.F[1]; p.f[i][2] += res.F[2];
    p.torque[i][0] += res.torque_i[0]; p.torque[i][1] += res.torque_i[1]; p.torque[i][2] += res.torque_i[2];
  }
};

// Wall speed of a radius given by a variable: the finite difference of the
// radius over the step (0 before a first step has been seen).
struct RadiusFiniteDifference {
  double prev = 0, speed = 0;
  bool have_prev = false;
  double update(double R, double dt, bool step) {
    if (step) {
      if (have_prev) speed = (R - prev) / dt;
      prev = R;
      have_prev = true;
    } else if (!have_prev) {
      prev = R;
      have_prev = true;
      speed = 0;
    }
    return speed;
  }
};

}  // namespace contact
}  // namespace collapse
