// SPDX-License-Identifier: GPL-2.0-or-later
//
// Dynamic boundary particles (Crespo, Gomez-Gesteira and Dalrymple 2007) for
// the expanding cylinder. The wall is `layers` rings of particles at radii
// R_l(t) = r(t) + (l + 1/2) dx, r(t) = r_i + u_r t, spaced at most dx apart
// around the circumference and dx apart in z, from below the base (so that
// the corner is covered) to the wall height. Their motion is prescribed
// (radial velocity u_r); their density follows the continuity equation
// through their material neighbours, and they push with the isotropic
// pressure p = max(0, K (rho/rho0 - 1)). They start with the density that
// carries the geostatic lateral stress K0 rho g (h_i - z), so that a column
// in a fixed cylinder starts close to equilibrium. (Giving them the
// anisotropic at-rest state -diag(p, p, p/K0) was tried: the outermost
// material particles, closest to the wall, then climb along it.)
//
// As the cylinder grows, each ring is refilled (ceil(2 pi R_l / dx)
// particles), so that no gap wider than dx opens; the new particles take the
// density of the nearest old particle of the same ring and level.
#pragma once

#include <algorithm>
#include <cmath>
#include <vector>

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
    n_theta_.assign(p.layers, 0);
    // capacity for the largest radius the run can reach
    long cap = 0;
    for (int l = 0; l < p.layers; ++l) cap += ring_count(r_max_expected, l);
    cap *= nz_;
    rho_.reserve(cap);
    rho_half_.reserve(cap);
    scratch_.reserve(cap);
    cs_.reserve(2 * cap / std::max(1, nz_) + 16);
    update_rings(0.0, true);
  }

  double radius(double t) const { return p_.r_i + p_.speed * t; }
  std::size_t size() const { return rho_.size(); }
  int levels() const { return nz_; }
  double z_level(int k) const { return p_.z_min + (k + 0.5) * p_.dx; }

  // Initial density for a level: carries the geostatic lateral stress.
  double initial_density(double z) const {
    const double p = z < p_.h_i ? p_.K0 * p_.rho0 * p_.gravity * (p_.h_i - z) : 0.0;
    return p_.rho0 * (1.0 + p / p_.K);
  }

  // Refills the rings for the radius at time t. Returns true when the
  // particle set changed.
  bool update_rings(double t, bool initial = false) {
    const double r = radius(t);
    bool changed = initial;
    for (int l = 0; l < p_.layers; ++l)
      if (ring_count(r, l) != n_theta_[l]) changed = true;
    if (!changed) return false;
    old_n_ = n_theta_;  // (layers entries)
    const std::vector<int>& old_n = old_n_;
    scratch_ = rho_;
    long total = 0;
    for (int l = 0; l < p_.layers; ++l) {
      n_theta_[l] = ring_count(r, l);
      total += n_theta_[l];
    }
    rho_.resize(total * nz_);
    long idx = 0, old_base = 0;
    for (int l = 0; l < p_.layers; ++l) {
      for (int k = 0; k < n_theta_[l]; ++k) {
        for (int iz = 0; iz < nz_; ++iz, ++idx) {
          if (initial || old_n[l] == 0) {
            rho_[idx] = initial_density(z_level(iz));
          } else {
            long ko = std::lround(static_cast<double>(k) * old_n[l] / n_theta_[l]) % old_n[l];
            rho_[idx] = scratch_[(old_base + ko) * nz_ + iz];
          }
        }
      }
      old_base += old_n[l];
    }
    rho_half_ = rho_;
    // directions of the particles of each ring (layers staggered by half a spacing)
    cs_.resize(2 * total);
    long ring = 0;
    for (int l = 0; l < p_.layers; ++l) {
      const double shift = (l % 2) ? 0.5 : 0.0;
      for (int k = 0; k < n_theta_[l]; ++k, ++ring) {
        const double th = 2.0 * M_PI * (k + shift) / n_theta_[l];
        cs_[2 * ring] = std::cos(th);
        cs_[2 * ring + 1] = std::sin(th);
      }
    }
    return true;
  }

  // Positions, velocities and outward normals at time t.
  void kinematics(double t, double* pos, double* vel, double* normal) const {
    const double r = radius(t);
    long idx = 0, ring = 0;
    for (int l = 0; l < p_.layers; ++l) {
      const double R = r + (l + 0.5) * p_.dx;
      const int n = n_theta_[l];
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

  // Lateral pressure of a wall particle of density rho, and its vertical stress.
  double pressure(double rho) const { return std::max(0.0, p_.K * (rho / p_.rho0 - 1.0)); }
  double vertical_over_lateral() const { return 1.0; }

  std::vector<double>& density() { return rho_; }
  std::vector<double>& density_half() { return rho_half_; }
  const std::vector<double>& density() const { return rho_; }
  const std::vector<int>& ring_counts() const { return n_theta_; }
  void set_state(const std::vector<int>& n_theta, const std::vector<double>& rho) {
    // rebuild the rings for these counts, then take the densities
    n_theta_ = n_theta;
    long total = 0;
    for (int n : n_theta_) total += n;
    cs_.resize(2 * total);
    long ring = 0;
    for (int l = 0; l < p_.layers; ++l) {
      const double shift = (l % 2) ? 0.5 : 0.0;
      for (int k = 0; k < n_theta_[l]; ++k, ++ring) {
        const double th = 2.0 * M_PI * (k + shift) / n_theta_[l];
        cs_[2 * ring] = std::cos(th);
        cs_[2 * ring + 1] = std::sin(th);
      }
    }
    rho_ = rho;
    rho_half_ = rho;
  }
  // Inner surface radius of the wall particles' kernel reach.
  double inner_radius(double t) const { return radius(t) + 0.5 * p_.dx; }

 private:
  int ring_count(double r, int l) const {
    const double R = r + (l + 0.5) * p_.dx;
    return std::max(3, static_cast<int>(std::ceil(2.0 * M_PI * R / p_.dx - 1e-9)));
  }
  Params p_;
  int nz_ = 0;
  std::vector<int> n_theta_, old_n_;
  std::vector<double> cs_;
  std::vector<double> rho_, rho_half_, scratch_;
};

}  // namespace sph
