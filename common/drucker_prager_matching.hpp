// SPDX-License-Identifier: GPL-2.0-or-later
//
// The Drucker-Prager cone f = alpha_phi I_1 + sqrt(J_2) - k_c matched to the
// Mohr-Coulomb material of friction angle phi and cohesion c, and back.
//
// plane_strain (Bui et al. 2008, the SPH half's default): the cone that
// gives Mohr-Coulomb's strength in plane strain,
//     alpha_phi = tan(phi) / sqrt(9 + 12 tan^2 phi),   k_c = 3 c / sqrt(9 + 12 tan^2 phi);
// compression_cone / extension_cone: the 3-D cone through the corners of
// the Mohr-Coulomb pyramid on the compression (-) / extension (+) meridian,
//     alpha_phi = 2 sin(phi) / (sqrt 3 (3 -+ sin phi)),
//     k_c = 6 c cos(phi) / (sqrt 3 (3 -+ sin phi)).
//
// The inverse, mohr_coulomb_angles(alpha_phi): the friction angles of the
// Mohr-Coulomb pyramids whose compression (phi_c) and extension (phi_e)
// corners a given cone passes through, from the two meridian formulas
// solved for phi: sin phi = 3 sqrt 3 alpha / (2 +- sqrt 3 alpha). A cone
// matched in plane strain at phi = 30 deg (alpha = 0.160) meets 21.4 deg in
// triaxial compression and 28.9 deg in extension: the 3-D repose angles the
// SPH column can show lie between them (the figures draw both). Python
// reaches both directions through the case module
// (scripts/collapse/case.py, the extension _collapse_common).
#pragma once

#include <cmath>
#include <limits>
#include <utility>

namespace collapse {

enum class DpMatching { plane_strain, compression_cone, extension_cone };

// (alpha_phi, k_c) from the friction angle (degrees) and the cohesion.
inline void drucker_prager_constants(DpMatching m, double phi_deg, double c, double& alpha_phi, double& k_c) {
  const double phi = phi_deg * 3.14159265358979323846 / 180.0;
  switch (m) {
    case DpMatching::plane_strain: {
      const double t = std::tan(phi);
      const double d = std::sqrt(9.0 + 12.0 * t * t);
      alpha_phi = t / d;
      k_c = 3.0 * c / d;
      break;
    }
    case DpMatching::compression_cone: {
      const double s = std::sin(phi);
      alpha_phi = 2.0 * s / (std::sqrt(3.0) * (3.0 - s));
      k_c = 6.0 * c * std::cos(phi) / (std::sqrt(3.0) * (3.0 - s));
      break;
    }
    case DpMatching::extension_cone: {
      const double s = std::sin(phi);
      alpha_phi = 2.0 * s / (std::sqrt(3.0) * (3.0 + s));
      k_c = 6.0 * c * std::cos(phi) / (std::sqrt(3.0) * (3.0 + s));
      break;
    }
  }
}

// (phi_c, phi_e) in degrees: the Mohr-Coulomb angles on the compression and
// extension meridians of the cone alpha_phi (90 where no pyramid has it;
// phi_e infinite past sqrt 3 alpha = 2).
inline std::pair<double, double> mohr_coulomb_angles(double alpha_phi) {
  const double r3a = std::sqrt(3.0) * alpha_phi;
  const double sc = 3.0 * r3a / (2.0 + r3a);
  const double se = r3a < 2.0 ? 3.0 * r3a / (2.0 - r3a) : std::numeric_limits<double>::infinity();
  auto deg = [](double x) { return x <= 1.0 ? std::asin(x) * 180.0 / 3.14159265358979323846 : 90.0; };
  return {deg(sc), deg(se)};
}

}  // namespace collapse
