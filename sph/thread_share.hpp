// SPDX-License-Identifier: GPL-2.0-or-later
//
// The even split of n items over T threads: thread t takes [b, e) with
// b = n t / T, e = n (t + 1) / T (contiguous, in order, sizes differing by
// at most one). Every per-item loop that the threads share without pair
// work to balance uses it (the stage's per-particle terms and reduction of
// the wall rows, the integrator, the boundary rows' refresh), so that the
// split is written once.
#pragma once

namespace sph {

struct ThreadShare {
  long b, e;
};

inline ThreadShare even_share(long n, int T, int t) { return {n * t / T, n * (t + 1) / T}; }

}  // namespace sph
