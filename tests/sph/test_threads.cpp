// SPDX-License-Identifier: GPL-2.0-or-later
// The run is the same to the bit on 1 and 2 threads, and when its thread
// count changes between steps (sph/thread_share.hpp: every sum over the
// particles is taken in a fixed number of parts, kSumParts = 2, and the
// threads take whole parts). A column in its expanding cylinder on the
// base (material, mirror and wall pairs, friction, plasticity), 150 steps.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "case_util.hpp"
#include "sph/run.hpp"
#include "sph/solver.hpp"
#include "sph/thread_share.hpp"

namespace {

const collapse::Case& column() {
  static const collapse::Case c = sph_test::column_case(
      "threads", 1.0, "kind = \"expanding_cylinder\"\nspeed = 0.05",
      "end = \"time\"\nt_max = 0.05\noutput_interval = 0.01", "dx = 1.136e-3\nbulk_modulus = 5.0e5\ncfl = 0.3");
  return c;
}

struct Snapshot {
  std::vector<double> values;  // the state and the tallies, in one row
  int parts = 0;
};

// 150 steps, the thread count set to threads[k] before step 50 k.
Snapshot run(std::vector<int> threads) {
  sph::Solver s(sph::solver_params(column(), threads.front()));
  sph_test::set_initial_column(column(), s);
  for (int k = 0; k < 150; ++k) {
    if (k % 50 == 0) {
      EXPECT_EQ(s.set_threads(threads[k / 50]), threads[k / 50]);
    }
    EXPECT_TRUE(s.step(s.stable_dt())) << s.divergence().message;
  }
  Snapshot out;
  out.parts = s.sum_parts();
  for (const auto* v : {&s.position(), &s.velocity(), &s.density(), &s.stress(), &s.plastic_strain()})
    out.values.insert(out.values.end(), v->begin(), v->end());
  const sph::Energies e = s.energies();
  out.values.insert(out.values.end(), {e.kinetic, e.potential, e.elastic, s.dissipated_plastic(),
                                       s.dissipated_viscosity(), s.wall_work(), s.base_force(),
                                       s.dissipated_wall_friction(), s.dissipated_base_friction()});
  return out;
}

// Equal to the bit (a NaN would differ from itself: none is expected).
int differing(const Snapshot& a, const Snapshot& b) {
  EXPECT_EQ(a.values.size(), b.values.size());
  int n = 0;
  for (std::size_t k = 0; k < a.values.size() && k < b.values.size(); ++k) n += a.values[k] != b.values[k];
  return n;
}

}  // namespace

TEST(Threads, OneAndTwoThreadsAreTheSameRun) {
  const Snapshot one = run({1, 1, 1}), two = run({2, 2, 2});
  EXPECT_EQ(one.parts, sph::kSumParts);
  EXPECT_EQ(two.parts, sph::kSumParts);
  EXPECT_EQ(differing(one, two), 0);
}

TEST(Threads, ChangingTheThreadCountDuringTheRunChangesNothing) {
  const Snapshot one = run({1, 1, 1});
  EXPECT_EQ(differing(one, run({1, 2, 1})), 0);
  EXPECT_EQ(differing(one, run({2, 1, 2})), 0);
}

// Three threads take three parts: another order of the sums, so another
// realisation of the same run (which shows the comparison above sees a
// change of one rounding); and a count beyond the parts is clamped to them.
TEST(Threads, MoreThreadsThanPartsAreAnotherRealisation) {
  const Snapshot one = run({1, 1, 1}), three = run({3, 3, 3});
  EXPECT_EQ(three.parts, 3);
  EXPECT_GT(differing(one, three), 0);
  sph::Solver s(sph::solver_params(column(), 1));
  EXPECT_EQ(s.set_threads(5), sph::kSumParts);
  EXPECT_EQ(s.set_threads(0), 1);
}
