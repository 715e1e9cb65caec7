// SPDX-License-Identifier: GPL-2.0-or-later
//
// The state the SPH methods are handed, apart from the solver that owns it:
//
//   ParticleState   the material particles y = (x, v, rho, sigma) and their
//                   half-step copies y_{1/2} (integrator_predictor_corrector.cpp)
//   StageRates      what one stage's pair loop sums: dv/dt, d rho/dt, the
//                   velocity gradient L, per thread and reduced (pair_loop.cpp)
//   ExtraParticles  the boundary particles the pairs see besides the
//                   material: the base's mirrors (ghost_base_Bui2008.hpp) and
//                   the cylinder's wall particles (dynamic_boundary_Crespo2007.hpp)
//   Tallies         the energy budget's cumulative terms and the safety-net count
//
// All arrays are flat, particle-major: a vector field of n particles is
// n x 3 (x, y, z), a stress n x 6 (xx, yy, zz, xy, xz, yz; tension
// positive), a velocity gradient n x 9 (row-major L_ab = dv_a/dx_b).
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "sph/pair_record.hpp"

#include "sph/material_interaction_Bui2008.hpp"

namespace sph {

// The material particles in the solver's internal order (sorted by cell at
// every neighbour build; id[i] is particle i's index in the original order).
// pos (m), vel (m/s), rho (kg/m^3), sig (Pa), eps_p the accumulated
// equivalent plastic strain. pos_h, vel_h, rho_h, sig_h: the predictor's
// half-step state y_{1/2} = y_n + dt/2 f(y_n), at which the corrector's
// rates are evaluated. ref_pos: the positions at the last neighbour build
// (a rebuild is due once something moved half the skin from them).
struct ParticleState {
  std::size_t n = 0;
  std::vector<double> pos, vel, rho, sig, eps_p;
  std::vector<long> id;
  std::vector<double> pos_h, vel_h, rho_h, sig_h;
  std::vector<double> ref_pos;

  // The state a stage reads: y_n (half = false) or y_{1/2}.
  const std::vector<double>& x(bool half) const { return half ? pos_h : pos; }
  const std::vector<double>& v(bool half) const { return half ? vel_h : vel; }
  const std::vector<double>& density(bool half) const { return half ? rho_h : rho; }
  const std::vector<double>& stress(bool half) const { return half ? sig_h : sig; }
};

// One stage's rates. The pair loop sums each thread's pairs into that
// thread's buffers acc[t] (dv/dt of the pair forces, n x 3), drho[t]
// (d rho/dt, n), L[t] (velocity gradient, n x 9) and wdrho[t] (d rho/dt of
// the wall particles, nw), then adds them in thread order into thread 0's:
// acc[0], drho[0], L[0], wdrho[0] are the totals the integrator reads (the
// same for a given thread count, whatever the timing).
// Per particle the stage's terms the pairs share: its pair record (rec:
// position, velocity, density, 1/rho and sigma/rho^2, pair_record.hpp),
// the artificial stress R and whether it is non-zero (asR, astens,
// only when the artificial stress is on); and two normal forces per unit mass
// for the Coulomb friction of the integrator: the mirrors' vertical force
// mirror_az (the base) and the cylinder's inward force wall_an.
// power: each thread's powers (W) of the stage (viscous dissipation, work of
// the wall and the mirrors, of the artificial stress) and the mirrors'
// vertical force; sum: their total over the threads.
struct StageRates {
  std::vector<std::vector<double>> acc, drho, L, wdrho;
  std::vector<double> mirror_az, wall_an;
  RecordVector rec;  // the material's pair records (pair_record.hpp)
  std::vector<double> asR;
  std::vector<uint8_t> astens;
  std::vector<StagePowers> power;
  StagePowers sum;
};

// The boundary ("extra") particles: the mirrors [0, nm), then the wall
// particles [nm, nm + nw). Mirror k is the image of material particle
// msrc[k] under the transform mxf[k] of GhostBaseBui2008 (the base's ghost,
// a periodic image); its state follows its source at every stage. Every
// extra has a position pos, velocity vel, density rho and 1/rho inv_rho;
// the mirrors a stress sig, sigma/rho^2 sr2 and (artificial stress on) R
// and its flag (asR, astens); the wall particles an outward normal norm
// (nw x 3) and wq = -p/rho^2 (their isotropic pressure's share of the pair
// stress sum).
struct ExtraParticles {
  std::size_t nm = 0, nw = 0;
  std::vector<int> msrc;
  std::vector<uint8_t> mxf;
  std::vector<double> pos, vel, rho, sig, sr2, inv_rho, norm, wq;
  std::vector<double> asR;
  std::vector<uint8_t> astens;
};

// The energy budget's cumulative terms (J): plastic work of the flow rule
// and of the return mapping, work of the base's and the cylinder's Coulomb
// friction, the base's work on the material (mirrors and repulsion),
// viscous dissipation, the wall particles' work, the artificial stress's
// work; and the safety-net corrections (positions put back above the base
// or inside the wall). Written to checkpoints.
struct Tallies {
  double flow = 0, return_map = 0, base_friction = 0, wall_friction = 0;
  double base_work = 0, viscosity = 0, wall = 0, artificial_stress = 0;
  long corrections = 0;
};

}  // namespace sph
