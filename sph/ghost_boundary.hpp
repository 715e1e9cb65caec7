// SPDX-License-Identifier: GPL-2.0-or-later
//
// Ghost (mirror) particles for the base z = 0 (Bui et al. 2008), and, for
// tests, periodic images in x and y. Every material particle closer to the
// base than the search radius gets a ghost at its mirror image
// x_g = (x, y, -z) with the same mass and density;
//   no slip:   v_g = -v                        (zero velocity on the base),
//              sigma_g = sigma;
//   free slip: v_g = (vx, vy, -vz),
//              sigma_g = sigma with sigma_xz, sigma_yz negated.
// The ghost's vertical stress carries the lithostatic gradient across the
// base, sigma_zz,g = sigma_zz - 2 rho g z (equilibrium extrapolation):
// with a plain mirror the stress field is even about z = 0 and the first
// layer receives only about half the support it needs, so it sinks and
// over-compresses by about rho g dx.
// Periodic images copy the state of their source, shifted by the box length.
#pragma once

#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <vector>

namespace sph {

// Repulsive force per unit mass from the base plane (Monaghan 1994,
// Lennard-Jones form), acting only on particles closer to the base than
// r0 = dx/2, i.e. closer than the first lattice layer: a particle resting on
// the base feels nothing. Backs up the ghosts where they cannot push: a
// particle with (nearly) zero stress, at a flow front or after tension
// cracking, gets no support from its ghost and would sink through the base.
//   f_z = D ((r0/z)^12 - (r0/z)^4) / z,  z < r0
inline double base_repulsion(double z, double D, double r0) {
  if (!(z < r0) || D <= 0.0) return 0.0;
  const double zz = std::max(z, 0.05 * r0);
  const double q = r0 / zz;
  const double q2 = q * q, q4 = q2 * q2;
  return D * (q4 * q4 * q4 - q4) / zz;
}

struct MirrorTransform {
  double offset[3] = {0, 0, 0};
  double psign[3] = {1, 1, 1};
  double vsign[3] = {1, 1, 1};
  double ssign[6] = {1, 1, 1, 1, 1, 1};
};

class GhostBoundary {
 public:
  enum class Base { none, no_slip, free_slip };

  void setup(Base base, bool periodic_x, double Lx, bool periodic_y, double Ly, double gravity) {
    base_ = base;
    gravity_ = gravity;
    px_ = periodic_x;
    py_ = periodic_y;
    Lx_ = Lx;
    Ly_ = Ly;
    table_.clear();
    // transform index = (sx + 1) + 3 (sy + 1) + 9 mirror, sx, sy in {-1, 0, 1}
    for (int m = 0; m < 2; ++m)
      for (int sy = -1; sy <= 1; ++sy)
        for (int sx = -1; sx <= 1; ++sx) {
          MirrorTransform t;
          t.offset[0] = sx * Lx;
          t.offset[1] = sy * Ly;
          if (m) {
            t.psign[2] = -1;
            if (base == Base::no_slip) {
              t.vsign[0] = t.vsign[1] = t.vsign[2] = -1;
            } else {
              t.vsign[2] = -1;
              t.ssign[4] = t.ssign[5] = -1;
            }
          }
          table_.push_back(t);
        }
  }
  bool active() const { return base_ != Base::none || px_ || py_; }

  // Chooses the mirror extras for the current positions: src[k] (material
  // index) and xf[k] (transform). `reach`: distance within which a material
  // particle needs its images.
  void select(std::size_t n, const double* pos, double reach, std::vector<int>& src,
              std::vector<uint8_t>& xf) const {
    src.clear();
    xf.clear();
    if (!active()) return;
    for (std::size_t i = 0; i < n; ++i) {
      const double* p = pos + 3 * i;
      int xs[2] = {0, 0}, ys[2] = {0, 0};
      int nxs = 1, nys = 1;
      if (px_) {
        if (p[0] < reach) xs[nxs++] = 1;
        else if (p[0] > Lx_ - reach) xs[nxs++] = -1;
      }
      if (py_) {
        if (p[1] < reach) ys[nys++] = 1;
        else if (p[1] > Ly_ - reach) ys[nys++] = -1;
      }
      const bool near_base = base_ != Base::none && p[2] < reach;
      for (int a = 0; a < nys; ++a)
        for (int b = 0; b < nxs; ++b) {
          const int t0 = (xs[b] + 1) + 3 * (ys[a] + 1);
          if (a || b) {
            src.push_back(static_cast<int>(i));
            xf.push_back(static_cast<uint8_t>(t0));
          }
          if (near_base) {
            src.push_back(static_cast<int>(i));
            xf.push_back(static_cast<uint8_t>(t0 + 9));
          }
        }
    }
  }

  // Fills the state of the mirror extras from their sources.
  void refresh(std::size_t ne, const int* src, const uint8_t* xf, const double* pos,
               const double* vel, const double* rho, const double* sig, double* epos,
               double* evel, double* erho, double* esig) const {
    for (std::size_t k = 0; k < ne; ++k) {
      const MirrorTransform& t = table_[xf[k]];
      const int s = src[k];
      for (int d = 0; d < 3; ++d) {
        epos[3 * k + d] = t.psign[d] * pos[3 * s + d] + t.offset[d];
        evel[3 * k + d] = t.vsign[d] * vel[3 * s + d];
      }
      erho[k] = rho[s];
      for (int c = 0; c < 6; ++c) esig[6 * k + c] = t.ssign[c] * sig[6 * s + c];
      if (t.psign[2] < 0) esig[6 * k + 2] -= 2.0 * rho[s] * gravity_ * pos[3 * s + 2];
    }
  }

 private:
  Base base_ = Base::none;
  bool px_ = false, py_ = false;
  double Lx_ = 0, Ly_ = 0, gravity_ = 0;
  std::vector<MirrorTransform> table_;
};

}  // namespace sph
