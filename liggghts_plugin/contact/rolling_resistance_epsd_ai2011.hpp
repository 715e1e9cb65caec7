// SPDX-License-Identifier: GPL-2.0-or-later
//
// Rolling resistance: the elastic-plastic spring-dashpot model of Ai, Chen,
// Rotter and Ooi (2011), their "type C" (docs/references.md). A contact
// sub-model of the linear spring-dashpot law (linear_spring_dashpot.hpp),
// independent of LIGGGHTS/LAMMPS, on sphere-sphere and sphere-wall contacts.
//
// The relative rolling of the two surfaces is the part of omega_i - omega_j
// in the contact's tangent plane (the twist about the normal is not
// resisted: torsion is a separate mechanism). A rolling spring of stiffness
//
//     k_r = 2.25 k_n mu_r^2 R*^2          (Ai et al.'s value for 3-D)
//
// accumulates the rolling, M_k <- M_k - k_r omega_r dt, and is capped at
// the full-mobilisation torque
//
//     M_m = mu_r R* |F_n|                 (R* = r_i r_j / (r_i + r_j); a wall: r_i)
//
// which makes the resistance rate-independent: a contact below the cap
// turns only elastically and comes back when unloaded, one at the cap
// rolls at the constant torque M_m whatever its speed. F_n is the normal
// force of the contact, the same as the Coulomb cap of the tangential
// spring uses. Optional viscous part below the cap,
//
//     M_d = -eta_r C_crit omega_r,   C_crit = 2 sqrt(I_r k_r),
//     I_r = [1/(I_i + m_i r_i^2) + 1/(I_j + m_j r_j^2)]^-1   (a wall: the
//                                                            particle's term),
//
// switched off while the spring is at the cap (Ai et al.'s f = 0). The torque
// M = M_k + M_d acts on i and -M on j.
//
// Energy: the spring stores |M_k|^2 / (2 k_r) (elastic); sliding at the cap
// dissipates M_m times the plastic rotation (the spring length the cap
// removes, (|M_trial| - M_m) / k_r), the rolling plastic work; the dashpot
// dissipates eta_r C_crit |omega_r|^2 dt. The three close the work of the
// torque, M . omega_r dt, as the tangential spring's terms close the work of
// the tangential force.
#pragma once

#include <cmath>

#include "contact/cap_test.hpp"

namespace collapse {
namespace contact {

struct RollingResistanceEPSD {
  bool enabled = false;
  double mu_r = 0;              // rolling-friction coefficient (lever arm of the cap over R*)
  double eta_r = 0;             // viscous part, a fraction of the critical damping (0: none)
  double stiffness_factor = 2.25;  // k_r = stiffness_factor k_n mu_r^2 R*^2

  void set(double mu_r_, double eta_r_) {
    mu_r = mu_r_;
    eta_r = eta_r_;
    enabled = mu_r_ > 0;
  }

  // The rolling stiffness of a contact of normal stiffness kn and rolling radius reff.
  double stiffness(double kn, double reff) const { return stiffness_factor * kn * mu_r * mu_r * reff * reff; }

  // What a contact's rolling needs of its pair of grains, computed once per
  // pair of radii and masses (a monodisperse column: once; the pair and the
  // walls cache it): k_r, 1/k_r, the cap's lever mu_r R*, the dashpot C_r.
  struct Constants {
    double kr = 0, inv_kr = 0, lever = 0, cr = 0;
  };
  Constants constants(double kn, double reff, double inertia_r) const {
    Constants c;
    c.kr = stiffness(kn, reff);
    c.inv_kr = 1.0 / c.kr;
    c.lever = mu_r * reff;
    c.cr = eta_r > 0 ? eta_r * 2.0 * std::sqrt(inertia_r * c.kr) : 0.0;
    return c;
  }

  // Updates the rolling spring `m` (3 values of history: the spring torque
  // M_k, if update) and writes the rolling torque on i into M. en: unit
  // normal (partner -> i); w_rel: omega_i - omega_j; Fn: the normal force.
  template <class Tally>
  void apply(double* m, const double en[3], const double w_rel[3], const Constants& c, double Fn, double dt,
             bool update, double M[3], Tally& tally, double weight) const {
    const double wn = w_rel[0] * en[0] + w_rel[1] * en[1] + w_rel[2] * en[2];
    const double wr[3] = {w_rel[0] - wn * en[0], w_rel[1] - wn * en[1], w_rel[2] - wn * en[2]};
    if (update) {
      // the spring kept in the current tangent plane, then loaded by the step's rolling
      const double mn = m[0] * en[0] + m[1] * en[1] + m[2] * en[2];
      for (int k = 0; k < 3; ++k) m[k] -= mn * en[k] + c.kr * wr[k] * dt;
    }
    const double mag2 = m[0] * m[0] + m[1] * m[1] + m[2] * m[2];
    const double cap = c.lever * std::fabs(Fn);
    // the cap test |M_k| > M_m, with the square root only where it can decide
    double mag = 0;
    bool at_cap = false;
    if (!surely_below_cap(mag2, cap)) {
      mag = std::sqrt(mag2);
      at_cap = mag > cap;
    }
    if (at_cap) {
      // at full mobilisation: the spring rolls plastically at the cap, no dashpot
      const double ratio = mag > 0 ? cap / mag : 0.0;
      for (int k = 0; k < 3; ++k) M[k] = m[k] * ratio;
      if (update) {
        if (Tally::enabled) tally.add_rolling_plastic(weight, cap * (mag - cap) * c.inv_kr);
        for (int k = 0; k < 3; ++k) m[k] = M[k];
      }
    } else {
      for (int k = 0; k < 3; ++k) M[k] = m[k];
      if (c.cr > 0) {
        for (int k = 0; k < 3; ++k) M[k] -= c.cr * wr[k];
        if (Tally::enabled && update)
          tally.add_rolling_damping(weight, c.cr * (wr[0] * wr[0] + wr[1] * wr[1] + wr[2] * wr[2]) * dt);
      }
    }
    if (Tally::enabled) {
      const double s2 = at_cap ? m[0] * m[0] + m[1] * m[1] + m[2] * m[2] : mag2;
      tally.add_elastic(weight, 0.5 * s2 * c.inv_kr);
    }
  }
};

// I_r of the viscous part: the rolling inertia of a pair (solid spheres,
// I = 2/5 m r^2, so I + m r^2 = 7/5 m r^2); a wall contact has only i's term.
inline double rolling_inertia(double mi, double ri, double mj, double rj) {
  const double a = 1.4 * mi * ri * ri, b = 1.4 * mj * rj * rj;
  return a * b / (a + b);
}
inline double rolling_inertia_wall(double mi, double ri) { return 1.4 * mi * ri * ri; }

}  // namespace contact
}  // namespace collapse
