// SPDX-License-Identifier: GPL-2.0-or-later
//
// Dynamic boundary particles (Crespo, Gomez-Gesteira and Dalrymple 2007) for
// the expanding cylinder. The wall is `layers` rings of particles at radii
// R_l(t) = r(t) + (l + 1/2) dx, r(t) = r_i + u_r t, dx apart in z, from below
// the base (so that the corner is covered) to the wall height. Their motion
// is prescribed (radial velocity u_r); their density follows the continuity
// equation through their material neighbours, and they push with the
// isotropic pressure p = max(0, K (rho/rho0 - 1)). They start with the
// density that carries the geostatic lateral stress K0 rho g (h_i - z), so
// that a column in a fixed cylinder starts close to equilibrium.
//
// Refill. A ring starts with ceil(2 pi R_l / dx) particles at equal angles
// (odd layers staggered by half a spacing). As the cylinder grows, the arc
// between two neighbours grows with R_l; when the widest arc of a ring
// exceeds dx, a new particle column is put at its middle, with the mean
// density of its two neighbours at each level. No existing particle moves
// sideways (a re-spacing of the whole ring would jump particles near the
// middle of a ring by up to dx/2, an impulse on the material that nothing
// tallies); arcs stay between dx/2 and dx.
//
// Pair interaction (wall_pairs): the material particle i sees a wall
// particle w with the material's pair terms (material_interaction_Bui2008.hpp),
// its own stress sigma_i/rho_i^2 plus the wall's isotropic -p_w/rho_w^2 and
// the artificial viscosity; the relative velocity enters continuity and the
// velocity gradient, and with a free-slip wall only its normal part does.
// The wall's density follows the same continuity sum (integrate_density),
// never below rho0. The cylinder's normal force on the material is the
// normal force of its Coulomb friction (wall_friction).
#pragma once

#include <algorithm>
#include <cmath>
#include <vector>

#include "sph/coulomb_friction.hpp"
#include "sph/material_interaction_Bui2008.hpp"
#include "sph/thread_share.hpp"

namespace sph {

class DynamicBoundaryCrespo2007 {
 public:
  struct Params {
    double r_i = 0, speed = 0, dx = 0;
    int layers = 3;
    double z_min = 0, z_max = 0;  // levels z = z_min + (k + 1/2) dx < z_max
    double rho0 = 0, K = 0;
    double K0 = 0.5, gravity = 9.81, h_i = 0;
  };

  void setup(const Params& p, double r_max_expected) {
    p_ = p;
    nz_ = std::max(1, static_cast<int>(std::floor((p.z_max - p.z_min) / p.dx)));
    // capacity for the largest radius the run can reach (arcs >= dx/2)
    long cap = 0;
    for (int l = 0; l < p.layers; ++l) cap += 2 * initial_count(r_max_expected, l);
    cap *= nz_;
    rho_.reserve(cap);
    rho_half_.reserve(cap);
    cs_.reserve(2 * cap / std::max(1, nz_) + 16);
    theta_.assign(p.layers, {});
    for (int l = 0; l < p.layers; ++l) {
      const int n = initial_count(p.r_i, l);
      const double shift = (l % 2) ? 0.5 : 0.0;
      for (int k = 0; k < n; ++k) theta_[l].push_back(2.0 * M_PI * (k + shift) / n);
    }
    long total = 0;
    for (const auto& t : theta_) total += static_cast<long>(t.size());
    rho_.resize(total * nz_);
    for (long k = 0, idx = 0; k < total; ++k)
      for (int iz = 0; iz < nz_; ++iz, ++idx) rho_[idx] = initial_density(z_level(iz));
    rho_half_ = rho_;
    directions();
  }

  double radius(double t) const { return p_.r_i + p_.speed * t; }
  std::size_t size() const { return rho_.size(); }
  double z_level(int k) const { return p_.z_min + (k + 0.5) * p_.dx; }

  // Initial density for a level: carries the geostatic lateral stress.
  double initial_density(double z) const {
    const double p = z < p_.h_i ? p_.K0 * p_.rho0 * p_.gravity * (p_.h_i - z) : 0.0;
    return p_.rho0 * (1.0 + p / p_.K);
  }

  // Refills the rings for the radius at time t (see the header). Returns
  // true when the particle set changed.
  bool update_rings(double t) {
    const double r = radius(t);
    bool changed = false;
    for (int l = 0; l < p_.layers; ++l) {
      const double R = r + (l + 0.5) * p_.dx;
      std::vector<double>& th = theta_[l];
      while (true) {
        // widest arc: between th[k] and th[k + 1] (the last one wraps)
        const int n = static_cast<int>(th.size());
        int kmax = 0;
        double gmax = -1.0;
        for (int k = 0; k < n; ++k) {
          const double g = (k + 1 < n ? th[k + 1] : th[0] + 2.0 * M_PI) - th[k];
          if (g > gmax) { gmax = g; kmax = k; }
        }
        if (gmax * R <= p_.dx * (1.0 + 1e-12)) break;
        insert_column(l, kmax, th[kmax] + 0.5 * gmax);
        changed = true;
      }
    }
    if (changed) directions();
    return changed;
  }

  // Positions, velocities and outward normals at time t.
  // Thread u of T writes its even share of the nc ring columns (each of nz_
  // levels, ring-major: layer by layer, then by angle). Only
  // x and y change with time (the rings widen at a constant speed); the
  // rest is written when all (after the rings or the arrays changed): the
  // stores of the nine values were 2.5 % of a step on two threads.
  void kinematics(double t, int T, int u, bool all, double* pos, double* vel, double* normal) const {
    const double r = radius(t);
    long ring = 0;
    const long nc = static_cast<long>(cs_.size() / 2);
    const ThreadShare cs = even_share(nc, T, u);
    const long cb = cs.b, ce = cs.e;
    for (int l = 0; l < p_.layers; ++l) {
      const double R = r + (l + 0.5) * p_.dx;
      const long n = static_cast<long>(theta_[l].size());
      const long kb = std::max(cb, ring), ke = std::min(ce, ring + n);
      for (long k = kb; k < ke; ++k) {
        const double c = cs_[2 * k], s = cs_[2 * k + 1];
        const double x = R * c, y = R * s;
        if (!all) {
          for (long idx = k * nz_; idx < (k + 1) * nz_; ++idx) {
            pos[3 * idx] = x;
            pos[3 * idx + 1] = y;
          }
          continue;
        }
        for (long iz = 0, idx = k * nz_; iz < nz_; ++iz, ++idx) {
          pos[3 * idx] = x;
          pos[3 * idx + 1] = y;
          pos[3 * idx + 2] = z_level(static_cast<int>(iz));
          vel[3 * idx] = p_.speed * c;
          vel[3 * idx + 1] = p_.speed * s;
          vel[3 * idx + 2] = 0.0;
          normal[3 * idx] = c;
          normal[3 * idx + 1] = s;
          normal[3 * idx + 2] = 0.0;
        }
      }
      ring += n;
    }
  }

  // Pressure of a wall particle of density rho (isotropic).
  double pressure(double rho) const { return std::max(0.0, p_.K * (rho / p_.rho0 - 1.0)); }

  // The wall particles' part of a stage's extras: density rho, 1/rho and
  // q = -p/rho^2 (the isotropic stress term of the pair), of the full-step
  // or the half-step densities.
  // (thread u of T: its even share of the wall particles)
  void pair_state(bool half, int T, int u, double* rho, double* inv_rho, double* q) const {
    const std::vector<double>& wr = half ? rho_half_ : rho_;
    const ThreadShare ws = even_share(static_cast<long>(wr.size()), T, u);
    for (long w = ws.b; w < ws.e; ++w) {
      const double r = wr[w];
      rho[w] = r;
      inv_rho[w] = 1.0 / r;
      q[w] = -pressure(r) / (r * r);
    }
  }

  // Advances the densities by continuity with the rates drho: the half step
  // (predictor) or the full step from the start-of-step density. Wall
  // particles never go below the reference density (as in DualSPHysics):
  // material moving away would otherwise drain it and blow up m/rho in the
  // velocity gradient of their neighbours.
  void integrate_density(const double* drho, double dt, bool predictor) {
    const double r0 = p_.rho0;
    const long nw = static_cast<long>(rho_.size());
    if (predictor)
      for (long w = 0; w < nw; ++w) rho_half_[w] = std::max(r0, rho_[w] + 0.5 * dt * drho[w]);
    else
      for (long w = 0; w < nw; ++w) rho_[w] = std::max(r0, rho_[w] + dt * drho[w]);
  }

  // Safety net (counted by the integrator): a particle below the wall's top
  // that went through the cylinder of radius r is put back on it, and its
  // outward radial velocity limited to the wall's. Returns whether it acted.
  bool clamp(double r, double* x, double* v) const { return clamp_inside(p_.z_max, p_.speed, r, x, v); }
  // The same with the wall's top z_max and speed given (the integrator's
  // vector lanes take them as values).
  static bool clamp_inside(double z_max, double speed, double r, double* x, double* v) {
    if (!(x[2] < z_max)) return false;
    const double ri = std::sqrt(x[0] * x[0] + x[1] * x[1]);
    if (!(ri > r)) return false;
    const double nx = x[0] / ri, ny = x[1] / ri;
    x[0] = r * nx;
    x[1] = r * ny;
    const double vr = v[0] * nx + v[1] * ny;
    if (vr > speed) {
      v[0] -= (vr - speed) * nx;
      v[1] -= (vr - speed) * ny;
    }
    return true;
  }
  double top() const { return p_.z_max; }
  double speed() const { return p_.speed; }

  const std::vector<double>& density() const { return rho_; }
  // The angles of each ring's particles (increasing), for checkpoints.
  const std::vector<std::vector<double>>& angles() const { return theta_; }
  void set_state(const std::vector<std::vector<double>>& angles, const std::vector<double>& rho) {
    theta_ = angles;
    rho_ = rho;
    rho_half_ = rho;
    directions();
  }

 private:
  int initial_count(double r, int l) const {
    const double R = r + (l + 0.5) * p_.dx;
    return std::max(3, static_cast<int>(std::ceil(2.0 * M_PI * R / p_.dx - 1e-9)));
  }
  // first particle index of ring l in the ring-major arrays
  long ring_start(int l) const {
    long k = 0;
    for (int q = 0; q < l; ++q) k += static_cast<long>(theta_[q].size());
    return k;
  }
  // a new particle column after position k of ring l, at angle th (it may
  // exceed 2 pi after the last particle: the ring stays increasing)
  void insert_column(int l, int k, double th) {
    std::vector<double>& ring = theta_[l];
    const int n = static_cast<int>(ring.size());
    const long base = ring_start(l);
    const long a = base + k, b = base + (k + 1) % n;
    std::vector<double> col(nz_);
    for (int iz = 0; iz < nz_; ++iz) col[iz] = 0.5 * (rho_[a * nz_ + iz] + rho_[b * nz_ + iz]);
    rho_.insert(rho_.begin() + (a + 1) * nz_, col.begin(), col.end());
    ring.insert(ring.begin() + k + 1, th);
    rho_half_ = rho_;
  }
  void directions() {
    long total = 0;
    for (const auto& t : theta_) total += static_cast<long>(t.size());
    cs_.resize(2 * total);
    long q = 0;
    for (const auto& ring : theta_)
      for (double th : ring) {
        cs_[2 * q] = std::cos(th);
        cs_[2 * q + 1] = std::sin(th);
        ++q;
      }
  }

  Params p_;
  int nz_ = 0;
  std::vector<std::vector<double>> theta_;  // per ring: particle angles, increasing
  std::vector<double> cs_;                  // cos, sin of every ring particle
  std::vector<double> rho_, rho_half_;      // ring-major, nz_ levels per particle
};

// The wall pairs of material particle i (nb[0, count), extra indices
// s.nm + w): the pair terms on i, the continuity sum of each wall particle
// into wdrho, the wall's work on the material and its viscous dissipation.
// Returns the cylinder's horizontal force per unit mass on i in (wax, way).
// Vectorised across the wall particles as material_pairs is (within_support,
// then the pair terms in SIMD lanes, then the scatter into wdrho): 3.5 %
// fewer seconds a step on the paper a = 2.0 column (one thread). i's
// velocity-gradient sums are taken in lanes of their own (pass 2b, as the
// material pairs'): 3.8 % fewer seconds a step again; unlike the
// material's, not the same bits as the sums in pass 2 (why, not found), a
// round-off change inside the realisation noise that
// tests/python/test_sph_resolution.py measures (docs/results/speed.md).
template <class Kern, bool AV, bool FreeSlip, bool Powers>
[[gnu::always_inline]] inline void wall_pairs(const Kern kern, const ArtificialViscosityMonaghan1992 av, const StageView s,
                       const ParticleI pi, const int* nb, int count, RatesI& ri, double* wdrho, StagePowers& pw,
                       double& wax, double& way) {
  const double m = s.m;
  // array bases as locals (the vectoriser does not take them through the
  // by-value view)
  const double* const ep = s.ep;
  const double* const ev = s.ev;
  const double* const erho = s.erho;
  const double* const einv = s.einv;
  const double* const wq = s.wq;
  const double* const wn = s.wn;
  const int nm = static_cast<int>(s.nm);
  const double supp2 = s.supp2;
  int jj[kPairBlock + kPairLanes];
  double bdr[kPairBlock + kPairLanes], bc[kPairBlock + kPairLanes];
  double bu[3][kPairBlock + kPairLanes], bg[3][kPairBlock + kPairLanes];
  for (int k0 = 0; k0 < count; k0 += kPairBlock) {
    const int kn = std::min(kPairBlock, count - k0);
    // 1. within the support, padded to whole vectors with copies of the
    // last, whose lanes get F = 0 in pass 2: their terms are exact zeros
    const int n = within_support(ep, pi.x[0], pi.x[1], pi.x[2], supp2, nb + k0, kn, jj);
    const int n_padded = n == 0 ? 0 : (n + kPairLanes - 1) / kPairLanes * kPairLanes;
    for (int k = n; k < n_padded; ++k) jj[k] = jj[n - 1];
    // 2. the pair terms in SIMD lanes (those of the scalar loop this
    // replaced, in its order; i's sums as lane sums: round-off)
    double a0 = 0, a1 = 0, a2 = 0, dr = 0, pav = 0, pwall = 0;
#pragma omp simd simdlen(kPairLanes) reduction(+ : a0, a1, a2, dr, pav, pwall)
    for (int k = 0; k < n_padded; ++k) {
      const int j = jj[k];
      const int w = j - nm;
      const double d0 = pi.x[0] - ep[3 * j], d1 = pi.x[1] - ep[3 * j + 1], d2 = pi.x[2] - ep[3 * j + 2];
      const double r2 = d0 * d0 + d1 * d1 + d2 * d2;
      const double F = k < n ? kern.F(std::sqrt(r2)) : 0.0;
      const double g0 = F * d0, g1 = F * d1, g2 = F * d2;
      double u0 = pi.v[0] - ev[3 * j], u1 = pi.v[1] - ev[3 * j + 1], u2 = pi.v[2] - ev[3 * j + 2];
      if constexpr (FreeSlip) {
        const double n0 = wn[3 * w], n1 = wn[3 * w + 1], n2 = wn[3 * w + 2];
        const double un = u0 * n0 + u1 * n1 + u2 * n2;
        u0 = un * n0;
        u1 = un * n1;
        u2 = un * n2;
      }
      const double ug = u0 * g0 + u1 * g1 + u2 * g2;
      const double pw_q = wq[w];
      double Pi = 0.0;
      if constexpr (AV) {
        Pi = av.Pi(u0 * d0 + u1 * d1 + u2 * d2, r2, pi.rho, erho[j]);
        if constexpr (Powers) pav += m * m * Pi * ug;
      }
      // force on i: own stress part, wall pressure part, viscosity
      const double fix = m * ((pi.T[0] - Pi) * g0 + pi.T[3] * g1 + pi.T[4] * g2);
      const double fiy = m * (pi.T[3] * g0 + (pi.T[1] - Pi) * g1 + pi.T[5] * g2);
      const double fiz = m * (pi.T[4] * g0 + pi.T[5] * g1 + (pi.T[2] - Pi) * g2);
      const double fwx = m * pw_q * g0, fwy = m * pw_q * g1, fwz = m * pw_q * g2;
      a0 += fix + fwx;
      a1 += fiy + fwy;
      a2 += fiz + fwz;
      // Work of the wall on the material, consistent with the energy budget:
      // the own-stress and viscous parts of the force do work at the wall's
      // (effective) velocity v_i - u (the rest is stress power and viscous
      // dissipation), the wall's pressure part at v_i. Summed at both
      // stages (the y_n stage's is not read): left out, fix, fiy and fiz
      // would each have one use, and GCC (-ffp-contract=fast) would fuse
      // their multiplies into the adds above, another rounding of the force.
      pwall += m * ((fix * (pi.v[0] - u0) + fiy * (pi.v[1] - u1) + fiz * (pi.v[2] - u2)) + (fwx * pi.v[0] + fwy * pi.v[1] + fwz * pi.v[2]));
      dr += m * ug;
      bdr[k] = m * ug;
      bc[k] = m * einv[j];
      bu[0][k] = u0; bu[1][k] = u1; bu[2][k] = u2;
      bg[0][k] = g0; bg[1][k] = g1; bg[2][k] = g2;
    }
    // 2b. i's velocity gradient in lanes of its own: material_pairs' pass
    // 2b, written out again here (as one shared function, 2.5 % slower)
    double l0 = 0, l1 = 0, l2 = 0, l3 = 0, l4 = 0, l5 = 0, l6 = 0, l7 = 0, l8 = 0;
#pragma omp simd simdlen(kPairLanes) reduction(+ : l0, l1, l2, l3, l4, l5, l6, l7, l8)
    for (int k = 0; k < n_padded; ++k) {
      const double c = bc[k];
      const double u0 = bu[0][k], u1 = bu[1][k], u2 = bu[2][k];
      const double g0 = bg[0][k], g1 = bg[1][k], g2 = bg[2][k];
      l0 -= c * u0 * g0; l1 -= c * u0 * g1; l2 -= c * u0 * g2;
      l3 -= c * u1 * g0; l4 -= c * u1 * g1; l5 -= c * u1 * g2;
      l6 -= c * u2 * g0; l7 -= c * u2 * g1; l8 -= c * u2 * g2;
    }
    ri.a[0] += a0; ri.a[1] += a1; ri.a[2] += a2;
    wax += a0;  // the cylinder's horizontal force on i: all of i's wall-pair force
    way += a1;
    ri.dr += dr;
    ri.l[0] += l0; ri.l[1] += l1; ri.l[2] += l2;
    ri.l[3] += l3; ri.l[4] += l4; ri.l[5] += l5;
    ri.l[6] += l6; ri.l[7] += l7; ri.l[8] += l8;
    pw.av += pav;
    pw.wall += pwall;  // (also at y_n: see above)
    // 3. the wall particles' continuity sums
    for (int k = 0; k < n; ++k) wdrho[jj[k] - nm] += bdr[k];
  }
}

// How hard the cylinder presses particle i (at x, y) inwards, per unit mass,
// from its horizontal force (wax, way) on i: 0 without wall pairs.
inline double wall_normal_force(int count, double x, double y, double wax, double way) {
  const double r = std::sqrt(x * x + y * y);
  return (count > 0 && r > 0.0) ? std::max(0.0, -(wax * x + way * y) / r) : 0.0;
}

// Coulomb friction of the cylinder on a particle at x with velocity v that
// it presses with the normal force an (per unit mass): against the velocity
// relative to the wall, tangential to it, at most mu an, and never more than
// stops the sliding within the step. The wall's velocity is radial, so the
// sliding velocity is the particle's velocity less its radial part; the
// force is tangential and the wall moves along the normal, so the wall does
// no work through it: all of its power m f vt^2 is dissipated (given in the
// corrector as the factors power_a = m f vt and power_b = vt, as
// base_friction does).
inline void wall_friction(double mu, double an, const double* x, const double* v, double m, double dt,
                          bool predictor, double& ax, double& ay, double& az, double& power_a, double& power_b) {
  if (!(mu > 0.0 && an > 0.0)) return;
  const double r = std::sqrt(x[0] * x[0] + x[1] * x[1]);
  if (!(r > 0.0)) return;
  const double nx = x[0] / r, ny = x[1] / r;
  const double vr = v[0] * nx + v[1] * ny;
  const double tx = v[0] - vr * nx, ty = v[1] - vr * ny, tz = v[2];
  const double vt = std::sqrt(tx * tx + ty * ty + tz * tz);
  if (vt > 0.0) {
    const double f = coulomb_rate(mu * an, vt, dt, predictor);
    ax -= f * tx;
    ay -= f * ty;
    az -= f * tz;
    if (!predictor) {
      power_a = m * f * vt;
      power_b = vt;
    }
  }
}

}  // namespace sph
