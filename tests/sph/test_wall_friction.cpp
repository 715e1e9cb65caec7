// SPDX-License-Identifier: GPL-2.0-or-later
// Coulomb friction of the cylinder on the SPH material (wall.friction_angle).
//
// Janssen's silo: in a cylinder of radius R with wall friction mu and
// lateral stress ratio K, the wall carries part of the weight, and the
// vertical stress at the base of a column of height H is at least
//     sigma_J = rho g R / (2 mu K) (1 - exp(-2 mu K H / R)),
// reached when the friction is fully mobilised (the column sliding down
// along the wall everywhere). A column at rest that settles elastically
// mobilises part of it: the base carries between sigma_J and rho g H. A
// frictionless wall (test_column_rest.cpp) gives rho g H.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "case_util.hpp"
#include "sph/run.hpp"

namespace {

struct Rest {
  double base_stress = 0;    // base reaction / lattice footprint, averaged over the second half
  double friction = 0;       // dissipated by the wall's friction, J
  double budget = 0;         // budget drift, J
  double E_p = 0;            // potential energy, J
};

Rest column_at_rest(double friction_angle) {
  const collapse::Case c = sph_test::column_case("rest_friction", 1.0,
                         "kind = \"expanding_cylinder\"\nspeed = 0.0\nfriction_angle = " + std::to_string(friction_angle),
                         "end = \"time\"\nt_max = 0.003\noutput_interval = 0.001",
                         "dx = 9.5e-4");
  sph::Solver s(sph::solver_params(c, 2));
  std::vector<double> pos, sig;
  sph::initial_state(c, pos, sig);
  s.set_particles(pos, {}, sig);
  long n_bottom = 0;
  for (std::size_t i = 0; i < pos.size() / 3; ++i) n_bottom += pos[3 * i + 2] < c.sph.dx;
  const double area = n_bottom * c.sph.dx * c.sph.dx;
  auto total = [&] {
    const sph::Energies e = s.energies();
    return e.potential + e.kinetic + e.elastic + s.dissipated_plastic() + s.dissipated_viscosity() -
           s.artificial_stress_work() - s.wall_work();
  };
  const double E0 = total();
  double f_sum = 0, w_sum = 0;
  const double t_end = c.run.t_max;
  while (s.time() < t_end) {
    const double dt = std::min(s.stable_dt(), t_end - s.time());
    EXPECT_TRUE(s.step(dt)) << s.divergence().message;
    if (s.time() > 0.5 * t_end) {
      f_sum += s.base_force() * dt;
      w_sum += dt;
    }
  }
  Rest r;
  r.base_stress = f_sum / w_sum / area;
  r.friction = s.dissipated_wall_friction();
  r.budget = total() - E0;
  r.E_p = s.energies().potential;
  return r;
}

}  // namespace

TEST(WallFriction, CylinderCarriesPartOfTheWeightWithinJanssensBound) {
  const double rho = 1540.0, g = 9.81, R = 5.68e-3, H = R;
  const double phi = 30.0 * M_PI / 180.0, K = 1.0 - std::sin(phi);  // at rest (Jaky), the initial state
  const double mu = std::tan(24.0 * M_PI / 180.0);
  const double x = 2.0 * mu * K * H / R;
  const double janssen = rho * g * R / (2.0 * mu * K) * (1.0 - std::exp(-x));
  const Rest with = column_at_rest(24.0), without = column_at_rest(0.0);
  std::printf("base stress: frictionless wall %.2f Pa, mu = %.3f %.2f Pa; rho g H %.2f Pa, Janssen (fully "
              "mobilised) %.2f Pa; wall friction dissipated %.3e J\n",
              without.base_stress, mu, with.base_stress, rho * g * H, janssen, with.friction);
  EXPECT_EQ(without.friction, 0.0);
  EXPECT_GT(with.friction, 0.0);
  // the frictional wall carries some of the weight, never more than Janssen
  EXPECT_LT(with.base_stress, without.base_stress * 0.995);
  EXPECT_GT(with.base_stress, janssen * (without.base_stress / (rho * g * H)) * 0.98);
  // the energy budget closes with the friction tallied as dissipation
  EXPECT_LT(std::fabs(with.budget), 1e-3 * with.E_p) << "budget drift";
}
