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
  void kinematics(double t, double* pos, double* vel, double* normal) const {
    const double r = radius(t);
    long idx = 0, ring = 0;
    for (int l = 0; l < p_.layers; ++l) {
      const double R = r + (l + 0.5) * p_.dx;
      const int n = static_cast<int>(theta_[l].size());
      for (int k = 0; k < n; ++k, ++ring) {
        const double c = cs_[2 * ring], s = cs_[2 * ring + 1];
        for (int iz = 0; iz < nz_; ++iz, ++idx) {
          pos[3 * idx] = R * c;
          pos[3 * idx + 1] = R * s;
          pos[3 * idx + 2] = z_level(iz);
          vel[3 * idx] = p_.speed * c;
          vel[3 * idx + 1] = p_.speed * s;
          vel[3 * idx + 2] = 0.0;
          normal[3 * idx] = c;
          normal[3 * idx + 1] = s;
          normal[3 * idx + 2] = 0.0;
        }
      }
    }
  }

  // Pressure of a wall particle of density rho (isotropic).
  double pressure(double rho) const { return std::max(0.0, p_.K * (rho / p_.rho0 - 1.0)); }

  // The wall particles' part of a stage's extras: density rho, 1/rho and
  // q = -p/rho^2 (the isotropic stress term of the pair), of the full-step
  // or the half-step densities.
  void pair_state(bool half, double* rho, double* inv_rho, double* q) const {
    const std::vector<double>& wr = half ? rho_half_ : rho_;
    for (std::size_t w = 0; w < wr.size(); ++w) {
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
  bool clamp(double r, double* x, double* v) const {
    if (!(x[2] < p_.z_max)) return false;
    const double ri = std::sqrt(x[0] * x[0] + x[1] * x[1]);
    if (!(ri > r)) return false;
    const double nx = x[0] / ri, ny = x[1] / ri;
    x[0] = r * nx;
    x[1] = r * ny;
    const double vr = v[0] * nx + v[1] * ny;
    if (vr > p_.speed) {
      v[0] -= (vr - p_.speed) * nx;
      v[1] -= (vr - p_.speed) * ny;
    }
    return true;
  }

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
template <class Kern, bool AV, bool FreeSlip>
[[gnu::always_inline]] inline void wall_pairs(const Kern kern, const ArtificialViscosityMonaghan1992 av, const StageView s,
                       const ParticleI pi, const int* nb, int count, RatesI& ri, double* wdrho, StagePowers& pw,
                       double& wax, double& way) {
  const double m = s.m;
  const double* T = pi.T;
  const double* vi = pi.v;
  for (int k = 0; k < count; ++k) {
    const int j = nb[k];
    const long w = j - s.nm;
    PairGeometry q;
    if (!q.set(kern, pi.x, s.ep + 3 * j, s.supp2)) continue;
    const double* g = q.g;
    double u[3] = {vi[0] - s.ev[3 * j], vi[1] - s.ev[3 * j + 1], vi[2] - s.ev[3 * j + 2]};
    if constexpr (FreeSlip) {
      const double* n = s.wn + 3 * w;
      const double un = dot3(u, n);
      u[0] = un * n[0];
      u[1] = un * n[1];
      u[2] = un * n[2];
    }
    const double ug = dot3(u, g);
    const double pw_q = s.wq[w];
    double Pi = 0.0;
    if constexpr (AV) {
      Pi = av.Pi(dot3(u, q.d), q.r2, pi.rho, s.erho[j]);
      pw.av += m * m * Pi * ug;
    }
    // force on i: own stress part, wall pressure part, viscosity
    const double fix = m * ((T[0] - Pi) * g[0] + T[3] * g[1] + T[4] * g[2]);
    const double fiy = m * (T[3] * g[0] + (T[1] - Pi) * g[1] + T[5] * g[2]);
    const double fiz = m * (T[4] * g[0] + T[5] * g[1] + (T[2] - Pi) * g[2]);
    const double fwx = m * pw_q * g[0], fwy = m * pw_q * g[1], fwz = m * pw_q * g[2];
    ri.a[0] += fix + fwx;
    ri.a[1] += fiy + fwy;
    ri.a[2] += fiz + fwz;
    wax += fix + fwx;
    way += fiy + fwy;
    // Work of the wall on the material, consistent with the energy budget:
    // the own-stress and viscous parts of the force do work at the wall's
    // (effective) velocity v_i - u (the rest is stress power and viscous
    // dissipation), the wall's pressure part at v_i.
    pw.wall += m * ((fix * (vi[0] - u[0]) + fiy * (vi[1] - u[1]) + fiz * (vi[2] - u[2])) +
                    (fwx * vi[0] + fwy * vi[1] + fwz * vi[2]));
    ri.dr += m * ug;
    wdrho[w] += m * ug;
    add_velocity_gradient(ri.l, m * s.einv[j], u, g);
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
// no work through it: all of its power is dissipated (added to `power` in the
// corrector).
inline void wall_friction(double mu, double an, const double* x, const double* v, double m, double dt,
                          bool predictor, double& ax, double& ay, double& az, double& power) {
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
    if (!predictor) power += m * f * vt * vt;
  }
}

}  // namespace sph
