// SPDX-License-Identifier: GPL-2.0-or-later
//
// The base z = 0 (Bui et al. 2008): ghost (mirror) particles, their pair
// interaction with the material, the base friction on the first layer and
// the base repulsion. For tests, periodic images in x and y use the same
// mirror machinery.
//
// Every material particle closer to the base than the search radius gets a
// ghost at its mirror image x_g = (x, y, -z) with the same mass and density;
//   no slip:   v_g = -v                        (zero velocity on the base),
//              sigma_g = sigma;
//   free slip: v_g = (vx, vy, -vz),
//              sigma_g = sigma with sigma_xz, sigma_yz negated.
// The ghost's vertical stress carries the lithostatic gradient across the
// base, sigma_zz,g = sigma_zz - 2 rho g z (equilibrium extrapolation):
// with a plain mirror the stress field is even about z = 0 and the first
// layer receives only about half the support it needs, so it sinks and
// over-compresses by about rho g dx.
// A ghost acts on its material neighbours with the pair terms of the
// material (material_interaction_Bui2008.hpp), on the material only.
// Periodic images copy the state of their source, shifted by the box length.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <vector>

#include "sph/coulomb_friction.hpp"
#include "sph/material_interaction_Bui2008.hpp"

namespace sph {

// Repulsive force per unit mass from the base plane (Monaghan 1994,
// Lennard-Jones form), acting only on particles closer to the base than r0:
//   f_z = D ((r0/z)^12 - (r0/z)^4) / z,  z < r0.
// With r0 = dx/4 (base_repulsion_range), half the height of the first
// lattice layer (z = dx/2), a particle resting on the base feels nothing.
// It backs up the ghosts where they cannot push: a particle with (nearly)
// zero stress, at a flow front or after tension cracking, gets no support
// from its ghost and would sink through the base. D = 5 g h_i
// (base_repulsion_strength), the scale of the column's lithostatic head.
inline double base_repulsion(double z, double D, double r0) {
  if (!(z < r0) || D <= 0.0) return 0.0;
  const double zz = std::max(z, 0.05 * r0);
  const double q = r0 / zz;
  const double q2 = q * q, q4 = q2 * q2;
  return D * (q4 * q4 * q4 - q4) / zz;
}
inline double base_repulsion_strength(double gravity, double h_i) { return 5.0 * gravity * h_i; }
inline double base_repulsion_range(double dx) { return 0.25 * dx; }

// Coulomb friction of the rough base on the first layer (z < layer, one
// lattice spacing), with the normal force (per unit mass) its ghosts and the
// repulsion exert on it: what stops particles that carry (almost) no stress,
// which the stress-based no-slip ghosts cannot hold. Subtracts it from the
// horizontal acceleration (ax, ay) of a particle at height z with velocity
// v, and, in the corrector, gives its dissipated power m f vt^2 as the two
// factors power_a = m f vt and power_b = vt (the integrator's sum fuses the
// last multiply with its add, as it would fuse m f vt * vt; left as they are
// when it dissipates nothing).
inline void base_friction(double mu, double layer, double z, double normal, const double* v, double m, double dt,
                          bool predictor, double& ax, double& ay, double& power_a, double& power_b) {
  if (!(mu > 0.0 && z < layer)) return;
  const double vt = std::sqrt(v[0] * v[0] + v[1] * v[1]);
  if (normal > 0.0 && vt > 0.0) {
    const double f = coulomb_rate(mu * normal, vt, dt, predictor);
    ax -= f * v[0];
    ay -= f * v[1];
    if (!predictor) {
      power_a = m * f * vt;
      power_b = vt;
    }
  }
}

// Safety net (counted by the integrator): a particle below the base is put
// back at its mirror height and stops moving down. Returns whether it acted.
inline bool clamp_above_base(double* x, double* v) {
  if (!(x[2] < 0.0)) return false;
  x[2] = -x[2];
  if (v[2] < 0.0) v[2] = 0.0;
  return true;
}

// The mirror pairs of material particle i (nb[0, count), extra indices):
// the pair terms on i only (the ghost is not a free particle). Returns the
// vertical force per unit mass of the mirrors on i (the base friction's
// normal force). Tallies the mirrors' work on the material (pw.mirror), the
// viscous dissipation and the artificial stress work, when Powers (the
// stage whose powers the step's energy budget reads).
template <class Kern, bool AV, bool AS, bool Powers>
[[gnu::always_inline]] inline double mirror_pairs(const Kern kern, const ArtificialViscosityMonaghan1992 av,
                           const ArtificialStressGray2001& as, const StageView s, long i, const ParticleI pi,
                           const int* nb, int count, RatesI& ri, StagePowers& pw) {
  const double m = s.m;
  const double* T = pi.T;
  const double* vi = pi.v;
  double fz_i = 0.0;
  for (int k = 0; k < count; ++k) {
    const int j = nb[k];
    PairGeometry q;
    if (!q.set(kern, pi.x, s.ep + 3 * j, s.supp2)) continue;
    const double* g = q.g;
    const double u[3] = {vi[0] - s.ev[3 * j], vi[1] - s.ev[3 * j + 1], vi[2] - s.ev[3 * j + 2]};
    const double ug = dot3(u, g);
    const double* Tj = s.esr2 + 6 * j;
    double S[6];
    stress_sum(T, Tj, S);
    if (AS && (s.astens[i] | s.eastens[j])) {
      // the mirror carries the mirrored R; the force acts on i only, so its
      // power is on v_i
      const double p_as = as.add_pair(as.factor(kern.W(q.r)), s.asR + 6 * i, s.easR + 6 * j, g, vi, S);
      if constexpr (Powers) pw.as += m * m * p_as;
    }
    double Pi = 0.0;
    if constexpr (AV) {
      Pi = av.Pi(dot3(u, q.d), q.r2, pi.rho, s.erho[j]);
      S[0] -= Pi;
      S[1] -= Pi;
      S[2] -= Pi;
      // Half the pair's viscous dissipation: the mirror pair acts on i
      // only, its partner pair (j with the image of i) takes the other
      // half. Exact for periodic images (the two halves are the pair's
      // dissipation) and for a particle and its own base ghost (the viscous
      // force's power on i).
      if constexpr (Powers) pw.av += 0.5 * m * m * Pi * ug;
    }
    double f[3];
    stress_force(m, S, g, f);
    for (int d = 0; d < 3; ++d) ri.a[d] += f[d];
    // Work of the mirror on the material (boundary work): the pair force's
    // power on i minus what the stress power and the viscous dissipation
    // account for, i.e. the own-stress part at the mirror's velocity
    // v_g = v_i - u, the mirror's stress part at v_i, the viscous part at
    // -(v_i + v_g)/2 (zero for periodic images taken with their partner pair).
    if constexpr (Powers) {
      const double gxx = Tj[0] * g[0] + Tj[3] * g[1] + Tj[4] * g[2];
      const double gyy = Tj[3] * g[0] + Tj[1] * g[1] + Tj[5] * g[2];
      const double gzz = Tj[4] * g[0] + Tj[5] * g[1] + Tj[2] * g[2];
      const double oxx = T[0] * g[0] + T[3] * g[1] + T[4] * g[2];
      const double oyy = T[3] * g[0] + T[1] * g[1] + T[5] * g[2];
      const double ozz = T[4] * g[0] + T[5] * g[1] + T[2] * g[2];
      const double vgx = vi[0] - u[0], vgy = vi[1] - u[1], vgz = vi[2] - u[2];
      pw.mirror += m * m * (gxx * vi[0] + gyy * vi[1] + gzz * vi[2] + oxx * vgx + oyy * vgy + ozz * vgz -
                            0.5 * Pi * (g[0] * (vi[0] + vgx) + g[1] * (vi[1] + vgy) + g[2] * (vi[2] + vgz)));
    }
    if constexpr (Powers) pw.mirror_fz += f[2];
    fz_i += f[2];
    ri.dr += m * ug;
    add_velocity_gradient(ri.l, m * s.einv[j], u, g);
  }
  return fz_i;
}

struct MirrorTransform {
  double offset[3] = {0, 0, 0};
  double psign[3] = {1, 1, 1};
  double vsign[3] = {1, 1, 1};
  double ssign[6] = {1, 1, 1, 1, 1, 1};
};

class GhostBaseBui2008 {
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
  // (the mirrors [b, e), so that threads can share the rows)
  void refresh(long b, long e, const int* src, const uint8_t* xf, const double* pos,
               const double* vel, const double* rho, const double* sig, double* epos,
               double* evel, double* erho, double* esig) const {
    for (long k = b; k < e; ++k) {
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
