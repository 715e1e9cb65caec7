// SPDX-License-Identifier: GPL-2.0-or-later
//
// Linear spring-dashpot contact with Coulomb friction and Cundall-Strack
// tangential history, plus energy tallies. Independent of LIGGGHTS/LAMMPS:
// plain doubles in, forces and tally increments out, so that the same code
// serves the LIGGGHTS pair, the LIGGGHTS walls and a later LAMMPS port.
//
// Sign conventions (as in LIGGGHTS/LAMMPS granular styles):
//   en      unit normal pointing from the partner (j or wall) to particle i
//   deltan  overlap, > 0 in contact
//   vn      (v_i - v_j) . en   (> 0: separating)
//   vtr     relative tangential velocity of the contact points (i minus j)
//   shear   accumulated tangential spring displacement (history, 3 values)
// The force returned acts on i; j receives its negative.
//
// One small class per sub-model: NormalSpring, NormalDashpot, TangentialHistory.
// The tally is a compile-time policy (EnergyTally or NoTally); NoTally's
// members are empty inline functions, so a pair built with it does the same
// arithmetic as a plain Hooke + tangential history contact.
#pragma once

#include <cmath>
#include <string>

#include "common/formulas.hpp"
#include "contact/cap_test.hpp"
#include "contact/rolling_resistance_epsd_ai2011.hpp"

namespace collapse {
namespace contact {

// The contact formulas (damping from restitution, contact time) are the
// project's one definition in common/formulas.hpp.
using formulas::damping_coefficient;
using formulas::damping_prefactor;
using formulas::contact_time;

// Normal elastic spring: F = kn deltan, stored energy kn deltan^2 / 2.
struct NormalSpring {
  double kn = 0;
  double force(double deltan) const { return kn * deltan; }
  double energy(double deltan) const { return 0.5 * kn * deltan * deltan; }
};

// Normal viscous dashpot: F = -gamma_n vn, dissipated power gamma_n vn^2.
struct NormalDashpot {
  double prefactor = 0;  // gamma_n = prefactor * sqrt(m_eff)
  double gamma(double meff) const { return prefactor * std::sqrt(meff); }
  static double force(double gamma_n, double vn) { return -gamma_n * vn; }
  static double power(double gamma_n, double vn) { return gamma_n * vn * vn; }
};

// Energy tallies. Cumulative dissipations, and the elastic energy currently
// stored (reset by the caller at the start of each force pass).
struct EnergyTally {
  static constexpr bool enabled = true;
  double friction = 0, damping_normal = 0, damping_tangential = 0, elastic = 0;
  double rolling_plastic = 0, rolling_damping = 0;  // the rolling resistance's (EPSD)
  void add_friction(double w, double e) { friction += w * e; }
  void add_damping_normal(double w, double e) { damping_normal += w * e; }
  void add_damping_tangential(double w, double e) { damping_tangential += w * e; }
  void add_elastic(double w, double e) { elastic += w * e; }
  void add_rolling_plastic(double w, double e) { rolling_plastic += w * e; }
  void add_rolling_damping(double w, double e) { rolling_damping += w * e; }
  void reset_elastic() { elastic = 0; }
  double damping() const { return damping_normal + damping_tangential; }
};
struct NoTally {
  static constexpr bool enabled = false;
  double friction = 0, damping_normal = 0, damping_tangential = 0, elastic = 0;
  double rolling_plastic = 0, rolling_damping = 0;
  void add_friction(double, double) {}
  void add_damping_normal(double, double) {}
  void add_damping_tangential(double, double) {}
  void add_elastic(double, double) {}
  void add_rolling_plastic(double, double) {}
  void add_rolling_damping(double, double) {}
  void reset_elastic() {}
  double damping() const { return 0; }
};

// Cundall-Strack tangential spring with Coulomb cap and tangential dashpot
// (dashpot active only while sticking, as in LIGGGHTS tangential history).
struct TangentialHistory {
  double kt = 0;
  double mu = 0;
  double gamma_ratio = 0;  // gamma_t = gamma_ratio * gamma_n

  // Updates `shear` (if update) and writes the tangential force on i into Ft.
  // `weight` scales the tallies (1/2 for pairs counted on two processes).
  template <class Tally>
  void apply(double* shear, const double en[3], const double vtr[3], double Fn,
             double gamma_n, double dt, bool update, double Ft[3], Tally& tally,
             double weight) const {
    if (update) {
      shear[0] += vtr[0] * dt;
      shear[1] += vtr[1] * dt;
      shear[2] += vtr[2] * dt;
      const double rsht = shear[0] * en[0] + shear[1] * en[1] + shear[2] * en[2];
      shear[0] -= rsht * en[0];
      shear[1] -= rsht * en[1];
      shear[2] -= rsht * en[2];
    }
    const double s2 = shear[0] * shear[0] + shear[1] * shear[1] + shear[2] * shear[2];
    Ft[0] = -(kt * shear[0]);
    Ft[1] = -(kt * shear[1]);
    Ft[2] = -(kt * shear[2]);
    const double Ft_friction = mu * std::fabs(Fn);
    // the Coulomb test kt |s| > mu |Fn|, with |s|'s square root only where it can decide
    double shrmag = 0, Ft_shear = 0;
    bool sliding = false;
    if (!surely_below_cap(kt * kt * s2, Ft_friction)) {
      shrmag = std::sqrt(s2);
      Ft_shear = kt * shrmag;
      sliding = Ft_shear > Ft_friction;
    }
    if (sliding) {
      if (shrmag != 0.0) {
        const double ratio = Ft_friction / Ft_shear;
        Ft[0] *= ratio;
        Ft[1] *= ratio;
        Ft[2] *= ratio;
        if (update) {
          shear[0] = -Ft[0] / kt;
          shear[1] = -Ft[1] / kt;
          shear[2] = -Ft[2] / kt;
          // slip increment = spring length removed by the cap
          if (Tally::enabled) tally.add_friction(weight, Ft_friction * (Ft_shear - Ft_friction) / kt);
        }
      } else {
        Ft[0] = Ft[1] = Ft[2] = 0.0;
      }
    } else {
      const double gammat = gamma_ratio * gamma_n;
      Ft[0] -= gammat * vtr[0];
      Ft[1] -= gammat * vtr[1];
      Ft[2] -= gammat * vtr[2];
      if (Tally::enabled && update)
        tally.add_damping_tangential(
            weight, gammat * (vtr[0] * vtr[0] + vtr[1] * vtr[1] + vtr[2] * vtr[2]) * dt);
    }
    if (Tally::enabled) {
      const double s2_now = sliding ? shear[0] * shear[0] + shear[1] * shear[1] + shear[2] * shear[2] : s2;
      tally.add_elastic(weight, 0.5 * kt * s2_now);
    }
  }
};

// The ranges of the law's options, checked alike by the pair's and the
// walls' argument parsers (contact/pair_options.hpp,
// wall_expanding_cylinder.hpp); fail(message) reports one.
template <class Fail>
void check_law_options(double e, double mu, double tdamp, double mu_r, double eta_r, Fail&& fail) {
  if (!(e > 0 && e <= 1)) fail("e must be given, 0 < e <= 1");
  if (mu < 0) fail("mu must be given, >= 0");
  if (tdamp < 0) fail("tdamp must be >= 0");
  if (!(mu_r >= 0 && mu_r <= 1)) fail("rolling_friction " + std::to_string(mu_r) + ": allowed 0 <= mu_r <= 1");
  if (!(eta_r >= 0 && eta_r <= 1)) fail("rolling_damping " + std::to_string(eta_r) + ": allowed 0 <= eta_r <= 1");
  if (eta_r > 0 && mu_r == 0) fail("rolling_damping needs rolling_friction > 0");
}

// Input of one contact (sphere-sphere or sphere-wall).
struct ContactKinematics {
  double en[3];      // unit normal, partner -> i
  double deltan;     // overlap
  double vrel[3];    // v_i - v_partner (translational, at the centres / wall point)
  double omega_i[3];
  double omega_j[3]; // zero for walls
  double cri, crj;   // lever arms from the centres to the contact point (crj = 0: wall)
  // (m_eff is not here: the law takes gamma_n, which callers cache per m_eff)
  // read by the rolling resistance only (RollingResistanceEPSD, when
  // enabled): its constants of this pair of grains, from R* = r_i r_j /
  // (r_i + r_j) (a wall: r_i) and I_r (rolling_inertia, rolling_inertia_wall)
  RollingResistanceEPSD::Constants rolling;
};

struct ContactResult {
  double F[3];       // total force on i
  double torque_i[3];
  double torque_j[3];
  double Fn;         // normal force (scalar, along en)
};

// The full linear spring-dashpot contact, with the optional rolling
// resistance (off unless rolling.set() enables it).
struct LinearSpringDashpot {
  NormalSpring normal;
  NormalDashpot damping;
  TangentialHistory tangential;
  RollingResistanceEPSD rolling;

  // History values per contact: the tangential spring (3), then the rolling spring (3) if enabled.
  int history_size() const { return rolling.enabled ? 6 : 3; }

  void set(double kn, double kt, double e, double mu, double gamma_t_ratio) {
    normal.kn = kn;
    damping.prefactor = damping_prefactor(kn, e);
    tangential.kt = kt;
    tangential.mu = mu;
    tangential.gamma_ratio = gamma_t_ratio;
  }

  // Relative tangential velocity of the contact points (LIGGGHTS convention:
  // vtr = vt + en x (cri omega_i + crj omega_j)).
  static void tangential_velocity(const ContactKinematics& k, double vn, double vtr[3]) {
    const double vt0 = k.vrel[0] - vn * k.en[0];
    const double vt1 = k.vrel[1] - vn * k.en[1];
    const double vt2 = k.vrel[2] - vn * k.en[2];
    const double wr0 = k.cri * k.omega_i[0] + k.crj * k.omega_j[0];
    const double wr1 = k.cri * k.omega_i[1] + k.crj * k.omega_j[1];
    const double wr2 = k.cri * k.omega_i[2] + k.crj * k.omega_j[2];
    vtr[0] = vt0 - (k.en[2] * wr1 - k.en[1] * wr2);
    vtr[1] = vt1 - (k.en[0] * wr2 - k.en[2] * wr0);
    vtr[2] = vt2 - (k.en[1] * wr0 - k.en[0] * wr1);
  }

  // gamma_n given (callers may cache it per m_eff). `shear`: the contact's
  // history_size() values (the tangential spring, then the rolling spring).
  // Rolling = false compiles the rolling resistance out (a caller that knows
  // it is off: the loops of the pair and the walls pay nothing for it).
  // (Always inlined: in the pair loop it is most of the work, and a call
  // would keep the contact's kinematics and result in memory.)
  template <class Tally, bool Rolling = true>
  [[gnu::always_inline]] inline void compute(const ContactKinematics& k, double gamma_n, double* shear, double dt,
               bool update, ContactResult& out, Tally& tally, double weight = 1.0) const {
    const double vn = k.vrel[0] * k.en[0] + k.vrel[1] * k.en[1] + k.vrel[2] * k.en[2];
    double vtr[3];
    tangential_velocity(k, vn, vtr);
    const double Fn_damping = NormalDashpot::force(gamma_n, vn);
    const double Fn_contact = normal.force(k.deltan);
    const double Fn = Fn_damping + Fn_contact;
    out.Fn = Fn;
    if (Tally::enabled) {
      if (update) tally.add_damping_normal(weight, NormalDashpot::power(gamma_n, vn) * dt);
      tally.add_elastic(weight, normal.energy(k.deltan));
    }
    double Ft[3];
    tangential.apply(shear, k.en, vtr, Fn, gamma_n, dt, update, Ft, tally, weight);
    out.F[0] = Fn * k.en[0] + Ft[0];
    out.F[1] = Fn * k.en[1] + Ft[1];
    out.F[2] = Fn * k.en[2] + Ft[2];
    const double tor0 = k.en[1] * Ft[2] - k.en[2] * Ft[1];
    const double tor1 = k.en[2] * Ft[0] - k.en[0] * Ft[2];
    const double tor2 = k.en[0] * Ft[1] - k.en[1] * Ft[0];
    out.torque_i[0] = -k.cri * tor0;
    out.torque_i[1] = -k.cri * tor1;
    out.torque_i[2] = -k.cri * tor2;
    out.torque_j[0] = -k.crj * tor0;
    out.torque_j[1] = -k.crj * tor1;
    out.torque_j[2] = -k.crj * tor2;
    if (Rolling && rolling.enabled) {
      const double w_rel[3] = {k.omega_i[0] - k.omega_j[0], k.omega_i[1] - k.omega_j[1],
                               k.omega_i[2] - k.omega_j[2]};
      double M[3];
      rolling.apply(shear + 3, k.en, w_rel, k.rolling, Fn, dt, update, M, tally, weight);
      for (int c = 0; c < 3; ++c) {
        out.torque_i[c] += M[c];
        out.torque_j[c] -= M[c];
      }
    }
  }
};

}  // namespace contact
}  // namespace collapse
