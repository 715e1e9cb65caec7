// SPDX-License-Identifier: GPL-2.0-or-later
// GoogleTest on the pair loop's two traversals of a neighbour list
// (liggghts_plugin/contact/pair_loop.hpp): grain by grain in one pass, and
// split into "which touch" and "their contacts" over the flat list (made
// anew when the list's stamp moves: the list changes halfway). They must do the same operations on
// the same values in the same order, so forces, torques, histories, contact
// flags and tallies are equal to the bit, step after step, while contacts
// open and close; and pair_loop must choose the split only for lists that
// touch in part.
#include <gtest/gtest.h>

#include <cstring>
#include <random>
#include <vector>

#include "contact/pair_loop.hpp"

using namespace collapse::contact;

namespace {

// A cluster of n spheres (diameter 1e-3, radii varied by 10 %) in a box,
// with velocities and spins, and a half neighbour list built by brute
// force with a skin: a list some of whose pairs touch.
struct Cluster {
  int n;
  std::vector<double> x, v, f, omega, torque, radius, rmass;
  std::vector<int> type, mask;
  std::vector<std::vector<int>> neigh, flags;
  std::vector<std::vector<double>> hist;
  std::vector<int> ilist, numneigh;
  std::vector<int*> firstneigh, firstflag;
  std::vector<double*> firsthist;
  long long builds = -1;  // the list's stamp (PairLoopView::list_builds), -1: unknown

  Cluster(int n_, double box, unsigned seed) : n(n_) {
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    x.resize(3 * n); v.resize(3 * n); omega.resize(3 * n);
    f.assign(3 * n, 0.0); torque.assign(3 * n, 0.0);
    radius.resize(n); rmass.resize(n); type.assign(n, 1); mask.assign(n, 1);
    for (int i = 0; i < n; ++i) {
      for (int c = 0; c < 3; ++c) {
        x[3 * i + c] = box * u(rng);
        v[3 * i + c] = 0.05 * (u(rng) - 0.5);
        omega[3 * i + c] = 50.0 * (u(rng) - 0.5);
      }
      radius[i] = 0.5e-3 * (0.9 + 0.2 * u(rng));
      rmass[i] = 2500.0 * 4.0 / 3.0 * M_PI * radius[i] * radius[i] * radius[i];
    }
    const double cut = 1.1e-3 + 0.3e-3;
    neigh.resize(n); flags.resize(n); hist.resize(n);
    for (int i = 0; i < n; ++i) {
      for (int j = i + 1; j < n; ++j) {
        double r2 = 0;
        for (int c = 0; c < 3; ++c) r2 += (x[3 * i + c] - x[3 * j + c]) * (x[3 * i + c] - x[3 * j + c]);
        if (r2 < cut * cut) neigh[i].push_back(j);
      }
      flags[i].assign(neigh[i].size() + 1, 0);
      hist[i].assign(6 * neigh[i].size() + 6, 0.0);
    }
    for (int i = 0; i < n; ++i) {
      ilist.push_back(i);
      numneigh.push_back(static_cast<int>(neigh[i].size()));
      firstneigh.push_back(neigh[i].data());
      firstflag.push_back(flags[i].data());
      firsthist.push_back(hist[i].data());
    }
  }

  PairLoopView view(double dt) {
    PairLoopView d;
    d.x = x.data(); d.v = v.data(); d.f = f.data(); d.omega = omega.data(); d.torque = torque.data();
    d.radius = radius.data(); d.rmass = rmass.data(); d.type = type.data(); d.mask = mask.data();
    d.freeze_bit = 2; d.nlocal = n; d.newton_pair = true;
    d.inum = n; d.ilist = ilist.data(); d.numneigh = numneigh.data(); d.firstneigh = firstneigh.data();
    d.neighmask = ~0;
    d.contact_flag = firstflag.data(); d.history = firsthist.data();
    d.stride = 6; d.offset = 0; d.size = 6;
    d.dt = dt;
    d.list_builds = builds;
    return d;
  }
  // velocity and spin half kick, drift (the forces of the last pass)
  void advance(double dt) {
    for (int i = 0; i < n; ++i)
      for (int c = 0; c < 3; ++c) {
        v[3 * i + c] += dt * f[3 * i + c] / rmass[i];
        omega[3 * i + c] += dt * torque[3 * i + c] / (0.4 * rmass[i] * radius[i] * radius[i]);
        x[3 * i + c] += dt * v[3 * i + c];
      }
    std::fill(f.begin(), f.end(), 0.0);
    std::fill(torque.begin(), torque.end(), 0.0);
  }
};

bool same_bits(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
}

// The list changed as a build would change it: every third grain loses its
// last neighbour (the pair is then not computed), and the stamp moves on
// when the list carries one.
void shorten_list(Cluster& c) {
  for (int i = 0; i < c.n; i += 3)
    if (c.numneigh[i] > 0) --c.numneigh[i];
  if (c.builds >= 0) ++c.builds;
}

// stamped: the list carries a stamp, so the split traversal's flat copy is
// kept from pass to pass and made anew only when the stamp moves (at the
// list change of step 150); else it is made at every pass.
void compare_traversals(bool rolling, bool stamped) {
  LinearSpringDashpot law;
  law.set(2e3, 1.6e3, 0.6, 0.5, 1.0);
  if (rolling) law.rolling.set(0.4, 0.3);
  // 600 spheres of about 1 mm in a box of 8.5 mm: a dense, jammed cluster
  // whose overlaps push it apart, so that contacts open during the run
  Cluster a(600, 8.5e-3, 7), b(600, 8.5e-3, 7);
  if (stamped) a.builds = b.builds = 0;
  const double dt = 2e-6;
  EnergyTally ta, tb;
  auto no_virial = [](int, int, const double*, double, double, double) {};
  long touched_first = -1, touched_last = -1;
  for (int step = 0; step < 300; ++step) {
    if (step == 150) {
      shorten_list(a);
      shorten_list(b);
    }
    const PairLoopView da = a.view(dt), db = b.view(dt);
    ta.reset_elastic();
    tb.reset_elastic();
    const PairLoopStats sa = rolling ? pair_loop_detail::loop<true, false>(da, law, ta, no_virial)
                                     : pair_loop_detail::loop<false, false>(da, law, ta, no_virial);
    const PairLoopStats sb = rolling ? pair_loop_detail::loop<true, true>(db, law, tb, no_virial)
                                     : pair_loop_detail::loop<false, true>(db, law, tb, no_virial);
    ASSERT_EQ(sa.neighbours, sb.neighbours);
    ASSERT_EQ(sa.touching, sb.touching) << "step " << step;
    if (step == 0) touched_first = sa.touching;
    touched_last = sa.touching;
    ASSERT_TRUE(same_bits(a.f, b.f)) << "forces differ at step " << step;
    ASSERT_TRUE(same_bits(a.torque, b.torque)) << "torques differ at step " << step;
    for (int i = 0; i < a.n; ++i) {
      ASSERT_TRUE(same_bits(a.hist[i], b.hist[i])) << "history of " << i << " at step " << step;
      ASSERT_EQ(a.flags[i], b.flags[i]) << "flags of " << i << " at step " << step;
    }
    const double A[] = {ta.friction, ta.damping_normal, ta.damping_tangential, ta.elastic, ta.rolling_plastic,
                        ta.rolling_damping};
    const double B[] = {tb.friction, tb.damping_normal, tb.damping_tangential, tb.elastic, tb.rolling_plastic,
                        tb.rolling_damping};
    ASSERT_EQ(std::memcmp(A, B, sizeof A), 0) << "tallies differ at step " << step;
    a.advance(dt);
    b.advance(dt);
  }
  // the case is what it is meant to be: a list in part touching, with
  // contacts that opened (and so histories forgotten) during the run
  EXPECT_GT(touched_first, 0);
  EXPECT_LT(touched_last, touched_first);
  if (rolling) {
    EXPECT_GT(ta.rolling_plastic + ta.rolling_damping, 0.0);
  }
  EXPECT_GT(ta.friction, 0.0);
}

}  // namespace

TEST(PairTraversals, OnePassAndSplitAreBitIdentical) { compare_traversals(false, true); }
TEST(PairTraversals, OnePassAndSplitAreBitIdenticalWithRolling) { compare_traversals(true, true); }
TEST(PairTraversals, OnePassAndSplitAreBitIdenticalWithAnUnstampedList) { compare_traversals(true, false); }

// The split is chosen for a list that touches in part, not for one that
// touches nowhere or everywhere (or for the first pass, with no record).
TEST(PairTraversals, SplitChosenForListsThatTouchInPart) {
  PairLoopStats s;
  EXPECT_FALSE(split_traversal(s));
  s.neighbours = 1000;
  s.touching = 0;
  EXPECT_FALSE(split_traversal(s));
  s.touching = 650;
  EXPECT_TRUE(split_traversal(s));
  s.touching = 1000;
  EXPECT_FALSE(split_traversal(s));
}
