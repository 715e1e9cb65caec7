// SPDX-License-Identifier: GPL-2.0-or-later
//
// The test of a capped spring, k |s| > F (the tangential spring against
// Coulomb's mu |F_n|, the rolling spring against mu_r R* |F_n|), is made as
// the laws have always made it, fl(k fl(sqrt(s.s))) > F, but the square
// root is taken only where it can decide. Most contacts of a column at rest
// are well inside their cap: for them the squares say so, k^2 s.s below
// F^2 by a margin (1e-12 relative) far above the few rounding errors of
// either form, so the exact test would also have found them inside. The
// others (near or beyond the cap) take the square root and the exact test.
// So the law's forces and history are the same to the bit, and the square
// root is paid by the sliding contacts only.
#pragma once

namespace collapse {
namespace contact {

// k2s2 = k^2 s.s (a torque spring: |M|^2, k = 1); cap = F >= 0.
inline bool surely_below_cap(double k2s2, double cap) { return k2s2 < cap * cap * (1.0 - 1e-12); }

}  // namespace contact
}  // namespace collapse
