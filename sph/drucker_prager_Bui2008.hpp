// SPDX-License-Identifier: GPL-2.0-or-later
//
// Elastic-perfectly-plastic Drucker-Prager model with non-associated flow
// (Bui, Fukagawa, Sako and Ohno 2008, Int. J. Numer. Anal. Meth. Geomech. 32).
//
// Compression negative; I1 = tr(sigma), s = sigma - I1/3 I, J2 = s:s/2.
//   yield      f = sqrt(J2) + alpha_phi I1 - k_c
//   potential  g = sqrt(J2) + 3 I1 sin(psi)
//   lambda_dot = (3 alpha_phi K eps_kk + (G/sqrt(J2)) s:eps) / (27 alpha_phi K sin(psi) + G)
//                applied only on the yield surface and when positive
//   sigma_dot  = 2G e + K eps_kk I - lambda_dot (9 K sin(psi) I + (G/sqrt(J2)) s)
//                + (omega sigma - sigma omega)          (Jaumann rate)
// After every update the stress is returned to the admissible region:
// tension cracking (shift I1 to the apex k_c/alpha_phi) when -alpha I1 + k_c < 0,
// then the deviator is scaled by r = (-alpha I1 + k_c)/sqrt(J2) when that is < 1.
//
// Stress components are stored as (xx, yy, zz, xy, xz, yz). The velocity
// gradient L[a*3+b] = d v_a / d x_b.
#pragma once

#include <algorithm>
#include <cmath>

namespace sph {

enum Comp { XX = 0, YY = 1, ZZ = 2, XY = 3, XZ = 4, YZ = 5 };

inline double trace6(const double* s) { return s[XX] + s[YY] + s[ZZ]; }

// J2 = s:s/2 of the deviator of a symmetric tensor stored as 6 components.
inline double J2_of(const double* t) {
  const double p = trace6(t) / 3.0;
  const double a = t[XX] - p, b = t[YY] - p, c = t[ZZ] - p;
  return 0.5 * (a * a + b * b + c * c) + t[XY] * t[XY] + t[XZ] * t[XZ] + t[YZ] * t[YZ];
}

struct DruckerPragerBui2008 {
  double K = 0, G = 0;
  double alpha_phi = 0, k_c = 0;
  double sin_psi = 0;

  // Yield function f (negative inside).
  double yield(const double* sig) const {
    return std::sqrt(J2_of(sig)) + alpha_phi * trace6(sig) - k_c;
  }

  // Elastic strain energy density s:s/(4G) + p^2/(2K).
  double energy_density(const double* sig) const {
    const double p = trace6(sig) / 3.0;
    return J2_of(sig) / (2.0 * G) + p * p / (2.0 * K);
  }

  // The bilinear form of the elastic energy, b(a, c) = s_a:s_c/(2G) + p_a p_c/K
  // = a : C^-1 : c (b(a, a) = 2 w(a)): the work of the stress a on the
  // strain C^-1 : c.
  double energy_product(const double* a, const double* c) const {
    const double pa = trace6(a) / 3.0, pc = trace6(c) / 3.0;
    const double ss = (a[XX] - pa) * (c[XX] - pc) + (a[YY] - pa) * (c[YY] - pc) + (a[ZZ] - pa) * (c[ZZ] - pc) +
                      2.0 * (a[XY] * c[XY] + a[XZ] * c[XZ] + a[YZ] * c[YZ]);
    return ss / (2.0 * G) + pa * pc / K;
  }

  // Stress rate for velocity gradient L. Returns the plastic multiplier rate
  // (0 when elastic). Plastic = false gives the linear hypoelastic rate.
  template <bool Plastic>
  double stress_rate(const double* sig, const double* L, double* rate) const {
    const double exx = L[0], eyy = L[4], ezz = L[8];
    const double exy = 0.5 * (L[1] + L[3]);
    const double exz = 0.5 * (L[2] + L[6]);
    const double eyz = 0.5 * (L[5] + L[7]);
    const double wxy = 0.5 * (L[1] - L[3]);
    const double wxz = 0.5 * (L[2] - L[6]);
    const double wyz = 0.5 * (L[5] - L[7]);
    const double tr = exx + eyy + ezz;
    const double m = tr / 3.0;
    rate[XX] = 2.0 * G * (exx - m) + K * tr;
    rate[YY] = 2.0 * G * (eyy - m) + K * tr;
    rate[ZZ] = 2.0 * G * (ezz - m) + K * tr;
    rate[XY] = 2.0 * G * exy;
    rate[XZ] = 2.0 * G * exz;
    rate[YZ] = 2.0 * G * eyz;
    double lambda_dot = 0.0;
    if constexpr (Plastic) {
      const double I1 = trace6(sig);
      const double J2 = J2_of(sig);
      if (J2 > 0.0) {
        const double sq = std::sqrt(J2);
        const double f = sq + alpha_phi * I1 - k_c;
        const double tol = 1e-6 * (std::fabs(alpha_phi * I1) + k_c) + 1e-300;
        if (f >= -tol) {
          const double p = I1 / 3.0;
          const double sxx = sig[XX] - p, syy = sig[YY] - p, szz = sig[ZZ] - p;
          const double s_e = sxx * exx + syy * eyy + szz * ezz +
                             2.0 * (sig[XY] * exy + sig[XZ] * exz + sig[YZ] * eyz);
          const double ld = (3.0 * alpha_phi * K * tr + (G / sq) * s_e) /
                            (27.0 * alpha_phi * K * sin_psi + G);
          if (ld > 0.0) {
            lambda_dot = ld;
            const double iso = ld * 9.0 * K * sin_psi;
            const double dev = ld * G / sq;
            rate[XX] -= iso + dev * sxx;
            rate[YY] -= iso + dev * syy;
            rate[ZZ] -= iso + dev * szz;
            rate[XY] -= dev * sig[XY];
            rate[XZ] -= dev * sig[XZ];
            rate[YZ] -= dev * sig[YZ];
          }
        }
      }
    }
    // Jaumann terms R = W sigma - sigma W, W = (L - L^T)/2 (antisymmetric:
    // W_xy = wxy, W_yx = -wxy, ...).
    const double sxx = sig[XX], syy = sig[YY], szz = sig[ZZ];
    const double sxy = sig[XY], sxz = sig[XZ], syz = sig[YZ];
    rate[XX] += 2.0 * (wxy * sxy + wxz * sxz);
    rate[YY] += 2.0 * (-wxy * sxy + wyz * syz);
    rate[ZZ] += 2.0 * (-wxz * sxz - wyz * syz);
    rate[XY] += wxy * (syy - sxx) + wxz * syz + wyz * sxz;
    rate[XZ] += wxz * (szz - sxx) + wxy * syz - wyz * sxy;
    rate[YZ] += wyz * (szz - syy) - wxy * sxz - wxz * sxy;
    return lambda_dot;
  }

  // Returns the stress to the admissible region. Tension = tension cracking
  // treatment on. Returns true when the stress was changed.
  template <bool Tension>
  bool return_map(double* sig) const {
    bool changed = false;
    double I1 = trace6(sig);
    if constexpr (Tension) {
      if (alpha_phi > 0.0 && -alpha_phi * I1 + k_c < 0.0) {
        const double shift = (I1 - k_c / alpha_phi) / 3.0;
        sig[XX] -= shift;
        sig[YY] -= shift;
        sig[ZZ] -= shift;
        I1 = trace6(sig);
        changed = true;
      }
    }
    const double J2 = J2_of(sig);
    const double lim = std::max(0.0, -alpha_phi * I1 + k_c);
    if (J2 > 0.0 && lim * lim < J2) {
      const double r = lim / std::sqrt(J2);
      const double p = I1 / 3.0;
      sig[XX] = p + r * (sig[XX] - p);
      sig[YY] = p + r * (sig[YY] - p);
      sig[ZZ] = p + r * (sig[ZZ] - p);
      sig[XY] *= r;
      sig[XZ] *= r;
      sig[YZ] *= r;
      changed = true;
    }
    return changed;
  }
};

}  // namespace sph
