// SPDX-License-Identifier: GPL-2.0-or-later
// GoogleTest on the expanding wall's list of the grains near it
// (liggghts_plugin/contact/wall_expanding_cylinder.hpp, NearWallGrains):
// under the engines' neighbour rule (no grain moves more than half the skin
// between two builds) and a cylinder that only opens, a pass that visits
// the listed grains must give the full pass's forces, torques, springs,
// tallies and sums to the bit, step after step, while grains come into and
// leave contact with both walls. And the test must be able to fail: with a
// margin below half a step's worth of motion the listed pass misses
// contacts.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <random>
#include <vector>

#include "contact/energy_budget.hpp"
#include "contact/wall_expanding_cylinder.hpp"

using namespace collapse::contact;

namespace {

// Grains in a cylinder of radius R0 on a base z = 0, a fifth of them
// touching the cylinder or the base, with velocities and spins.
struct Grains {
  int n;
  std::vector<double> x, v, omega, f, torque, radius, rmass, shear;
  std::vector<int> mask;
  std::vector<double*> xp, vp, op, fp, tp, sp;

  Grains(int n_, double R0, unsigned seed) : n(n_) {
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    x.resize(3 * n); v.resize(3 * n); omega.resize(3 * n);
    f.assign(3 * n, 0.0); torque.assign(3 * n, 0.0);
    radius.resize(n); rmass.resize(n); mask.assign(n, 1); shear.assign(12 * n, 0.0);
    for (int i = 0; i < n; ++i) {
      radius[i] = 0.5e-3 * (0.9 + 0.2 * u(rng));
      rmass[i] = 2500.0 * 4.0 / 3.0 * M_PI * std::pow(radius[i], 3);
      // radial position: many within a skin or two of the wall, the rest inside
      const double gap = u(rng) < 0.5 ? 2e-4 * (u(rng) - 0.3) : (R0 - radius[i]) * u(rng);
      const double rp = R0 - radius[i] - gap, phi = 2 * M_PI * u(rng);
      x[3 * i] = rp * std::cos(phi);
      x[3 * i + 1] = rp * std::sin(phi);
      x[3 * i + 2] = u(rng) < 0.3 ? radius[i] + 2e-4 * (u(rng) - 0.3) : 5e-3 * u(rng);
      for (int c = 0; c < 3; ++c) {
        v[3 * i + c] = 0.02 * (u(rng) - 0.5);
        omega[3 * i + c] = 40.0 * (u(rng) - 0.5);
      }
      if (u(rng) < 0.05) mask[i] = 0;  // not in the fix's group
    }
    bind();
  }
  Grains(const Grains& o) = delete;
  // the state of o, copied (the row pointers of this one's arrays)
  void assign(const Grains& o) {
    x = o.x; v = o.v; omega = o.omega; f = o.f; torque = o.torque;
    radius = o.radius; rmass = o.rmass; shear = o.shear; mask = o.mask;
    bind();
  }
  // the engines' row pointers into the flat arrays
  void bind() {
    xp.resize(n); vp.resize(n); op.resize(n); fp.resize(n); tp.resize(n); sp.resize(n);
    for (int i = 0; i < n; ++i) {
      xp[i] = &x[3 * i]; vp[i] = &v[3 * i]; op[i] = &omega[3 * i];
      fp[i] = &f[3 * i]; tp[i] = &torque[3 * i]; sp[i] = &shear[12 * i];
    }
  }
  ParticleArrays arrays() {
    return ParticleArrays{n, xp.data(), vp.data(), op.data(), fp.data(), tp.data(),
                          radius.data(), rmass.data(), mask.data(), 1, sp.data()};
  }
};

WallOptions options() {
  WallOptions o;
  o.cylinder = true;
  o.base = true;
  o.r0 = 8e-3;
  o.rate = 0.01;
  o.kn = 500; o.kt = 400; o.e = 0.7; o.mu = 0.45;
  o.rolling_friction = 0.3; o.rolling_damping = 0.3;
  return o;
}

bool same_bits(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
}

// Runs `steps` steps of both passes side by side from the same grains. The
// grains move by at most `move` a step, and a neighbour build is declared
// whenever a grain has moved more than skin/2 since the last one (the
// engines' rule). Returns the number of steps on which the two differed.
int differing_steps(double skin, double margin, double move, int steps, int* contacts_seen) {
  const WallOptions o = options();
  const ExpandingCylinderWalls walls(o);
  Grains full(400, o.r0, 7), listed(400, o.r0, 7);
  const double dt = 1e-5;
  EnergyTally tf, tl;
  double work_f = 0, work_l = 0;
  NearWallGrains none, near;
  near.margin = margin;
  std::vector<double> hold = listed.x;
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  int bad = 0, seen = 0;
  bool rebuild = true;
  for (int step = 0; step < steps; ++step) {
    const double R = walls.scheduled_radius(step * dt);
    for (Grains* g : {&full, &listed}) {
      std::fill(g->f.begin(), g->f.end(), 0.0);
      std::fill(g->torque.begin(), g->torque.end(), 0.0);
    }
    WallStepSums sf, sl;
    walls.contacts(full.arrays(), R, o.rate, dt, true, tf, sf, work_f, none, NearWallGrains::Pass::all);
    walls.contacts(listed.arrays(), R, o.rate, dt, true, tl, sl, work_l, near,
                   rebuild ? NearWallGrains::Pass::record : NearWallGrains::Pass::listed);
    if (rebuild) hold = listed.x;
    seen += static_cast<int>(sf.cylinder_contacts + sf.base_contacts);
    const bool same = same_bits(full.f, listed.f) && same_bits(full.torque, listed.torque) &&
                      same_bits(full.shear, listed.shear) &&
                      std::memcmp(&tf, &tl, sizeof tf) == 0 && work_f == work_l &&
                      sf.radial_force == sl.radial_force && sf.base_force == sl.base_force &&
                      sf.cylinder_contacts == sl.cylinder_contacts &&
                      sf.base_contacts == sl.base_contacts;
    if (!same) {
      ++bad;
      listed.assign(full);  // start the next step from equal states again
      tl = tf;
      work_l = work_f;
    }
    // the same random motion for both, outwards more often than inwards,
    // so that grains reach the opening wall and the base
    double max_d2 = 0;
    for (int i = 0; i < full.n; ++i) {
      double d[3] = {move * (0.3 + 0.7 * u(rng)) * full.x[3 * i] / o.r0,
                     move * (0.3 + 0.7 * u(rng)) * full.x[3 * i + 1] / o.r0, move * u(rng)};
      const double len = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
      if (len > move)
        for (double& c : d) c *= move / len;
      double d2 = 0;
      for (int c = 0; c < 3; ++c) {
        full.x[3 * i + c] += d[c];
        listed.x[3 * i + c] += d[c];
        const double h = listed.x[3 * i + c] - hold[3 * i + c];
        d2 += h * h;
      }
      max_d2 = std::max(max_d2, d2);
    }
    rebuild = max_d2 > 0.25 * skin * skin;
  }
  if (contacts_seen) *contacts_seen = seen;
  return bad;
}

}  // namespace

TEST(WallNearGrains, ListedPassEqualsFullPassToTheBit) {
  // skin 0.1 d_p, grains moving up to a tenth of it a step: builds every
  // few steps, contacts made and lost at both walls between them
  int seen = 0;
  EXPECT_EQ(differing_steps(1e-4, 1e-4, 1e-5, 400, &seen), 0);
  EXPECT_GT(seen, 1000);  // the walls were touched
}

TEST(WallNearGrains, ListedPassWithoutTheMarginMissesContacts) {
  // the same with a margin of zero: a grain apart at the build that comes
  // into contact before the next one is missed
  EXPECT_GT(differing_steps(1e-4, 0.0, 1e-5, 400, nullptr), 0);
}
