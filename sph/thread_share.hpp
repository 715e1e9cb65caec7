// SPDX-License-Identifier: GPL-2.0-or-later
//
// The even split of n items over T threads: thread t takes [b, e) with
// b = n t / T, e = n (t + 1) / T (contiguous, in order, sizes differing by
// at most one). Every per-item loop that the threads share without pair
// work to balance uses it (the stage's per-particle terms, the boundary
// rows' refresh), so that the split is written once.
//
// The sums over particles (each material particle's rate rows, the wall
// particles' density rates, the stage's powers, the integrator's tallies)
// are taken in a fixed number of parts, not one per thread: each part sums
// in its own order into its own buffer, and the parts are then added in
// part order. The threads take whole parts (even_share(parts, T, t)), so
// the sums, and the run, are the same to the bit on any thread count from
// 1 to the number of parts, and the thread count may change during a run
// (Solver::set_threads). The parts are max(kSumParts, the run's starting
// thread count): a run started on more than kSumParts threads has as many
// parts (another order of the sums, so other bits, as before).
#pragma once

#include <algorithm>

namespace sph {

struct ThreadShare {
  long b, e;
};

inline ThreadShare even_share(long n, int T, int t) { return {n * t / T, n * (t + 1) / T}; }

constexpr int kSumParts = 2;
inline int sum_parts(int threads) { return std::max(kSumParts, threads); }

// f(u) for each part u that thread t of T takes, in part order.
template <class F>
inline void for_each_part_of_thread(int parts, int T, int t, F&& f) {
  const ThreadShare mine = even_share(parts, T, t);
  for (long u = mine.b; u < mine.e; ++u) f(static_cast<int>(u));
}

}  // namespace sph
