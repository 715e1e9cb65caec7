// SPDX-License-Identifier: GPL-2.0-or-later
// A column in a fixed frictionless cylinder stays at rest: the base carries
// rho g h_i (within 3 %) and nothing drifts. (With wall friction the wall
// carries part of the weight: test_wall_friction.cpp.)
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "case_util.hpp"
#include "sph/run.hpp"

TEST(ColumnAtRest, BaseStressAndNoDrift) {
  const collapse::Case c = sph_test::column_case("rest", 1.0,
                         "kind = \"expanding_cylinder\"\nspeed = 0.0\nfriction_angle = 0.0",
                         "end = \"time\"\nt_max = 0.004\noutput_interval = 0.001",
                         "dx = 7.1e-4");
  sph::Solver s(sph::solver_params(c, 2));
  std::vector<double> pos, sig;
  sph::initial_state(c, pos, sig);
  ASSERT_EQ(static_cast<long>(pos.size() / 3), c.sph.n_particles);
  s.set_particles(pos, {}, sig);
  const std::vector<double> pos0 = pos;  // original order (id)
  const double t_end = c.run.t_max, t_avg = 0.5 * t_end;
  double f_sum = 0, w_sum = 0;
  while (s.time() < t_end) {
    const double dt = std::min(s.stable_dt(), t_end - s.time());
    ASSERT_TRUE(s.step(dt)) << s.divergence().message;
    if (s.time() > t_avg) {
      f_sum += s.base_force() * dt;
      w_sum += dt;
    }
  }
  const double rho = c.sph.density, g = c.gravity, h_i = c.geometry.h_i, r_i = c.geometry.r_i;
  // footprint of the lattice: particles of the bottom layer x dx^2 (the lattice
  // of collapse::sph_lattice covers about 3 % more than pi r_i^2 at r_i = 8 dx)
  long n_bottom = 0;
  for (std::size_t i = 0; i < pos0.size() / 3; ++i) n_bottom += pos0[3 * i + 2] < c.sph.dx;
  const double area = n_bottom * c.sph.dx * c.sph.dx;
  const double base_stress = f_sum / w_sum / area;
  const double expected = rho * g * h_i;
  // bottom layer
  const auto& p = s.position();
  const auto& sg = s.stress();
  double szz = 0;
  int nb = 0;
  double max_disp = 0, mean_dz = 0;
  for (std::size_t i = 0; i < s.size(); ++i) {
    const long id = s.id()[i];
    if (pos0[3 * id + 2] < c.sph.dx) {
      szz += sg[6 * i + 2];
      ++nb;
    }
    double d2 = 0;
    for (int d = 0; d < 3; ++d) d2 += std::pow(p[3 * i + d] - pos0[3 * id + d], 2);
    max_disp = std::max(max_disp, std::sqrt(d2));
    mean_dz += p[3 * i + 2] - pos0[3 * id + 2];
  }
  szz /= nb;
  mean_dz /= s.size();
  const double weight_stress = s.size() * c.sph.particle_mass * g / area;
  std::printf("base stress (ghost reaction / lattice footprint) %.2f Pa, rho g h_i %.2f Pa, error %.2f %%"
              " (per pi r_i^2: %.2f Pa)\n",
              base_stress, expected, 100 * (base_stress / expected - 1), f_sum / w_sum / (M_PI * r_i * r_i));
  std::printf("weight of the lattice / footprint %.2f Pa; bottom layer sigma_zz %.2f Pa "
              "(geostatic there %.2f)\n",
              weight_stress, -szz, rho * g * (h_i - 0.5 * c.sph.dx));
  std::printf("max speed %.2e m/s, max displacement %.2e m (%.4f dx), mean dz %.2e m\n", s.max_speed(),
              max_disp, max_disp / c.sph.dx, mean_dz);
  EXPECT_NEAR(base_stress / expected, 1.0, 0.03);
  // the first layer carries about rho g h_i rather than rho g (h_i - dx/2)
  EXPECT_NEAR(-szz / (rho * g * (h_i - 0.5 * c.sph.dx)), 1.0, 0.1) << "bottom layer stress";
  EXPECT_LT(max_disp, 0.01 * c.sph.dx) << "drift";
  EXPECT_LT(std::fabs(mean_dz), 1e-3 * c.sph.dx);
  EXPECT_LT(s.max_speed(), 1e-2 * std::sqrt(g * h_i));
  EXPECT_EQ(s.corrections(), 0);
}

// The initial stress is that of the column the lattice makes: at r_i/dx = 8,
// a = 0.55 (h_i/dx = 4.4) the lattice has 4 layers (its top 4 dx = 0.909 h_i),
// and the top layer carries half a layer's weight, -rho g dx/2, not
// rho g (h_i - z).
namespace {
// the a = 0.55 column of the paper at lattice spacing dx
collapse::Case short_column(const std::string& dx) {
  return sph_test::make_case("name = \"top\"\ngravity = 9.81\n[geometry]\nr_i = 5.68e-3\naspect_ratio = 0.55\n"
                             "[wall]\nspeed = 0.0\n[run]\nt_max = 0.01\noutput_interval = 0.001\n[sph]\ndx = " + dx + "\n");
}
}  // namespace

TEST(ColumnAtRest, InitialStressOfTheLatticesColumn) {
  const collapse::Case c = short_column("7.1e-4");
  const double dx = c.sph.dx, rho = c.sph.density, g = c.gravity;
  ASSERT_NEAR(c.geometry.h_i / dx, 4.4, 1e-12);
  EXPECT_EQ(collapse::sph_lattice_layers(c.geometry.h_i, dx), 4);
  EXPECT_NEAR(c.sph.column_top, 4 * dx, 1e-15);
  std::vector<double> pos, sig;
  sph::initial_state(c, pos, sig);
  double z_top = 0;
  for (std::size_t i = 0; i < pos.size() / 3; ++i) z_top = std::max(z_top, pos[3 * i + 2]);
  EXPECT_NEAR(z_top, 3.5 * dx, 1e-15);
  for (std::size_t i = 0; i < pos.size() / 3; ++i) {
    const double expect = -rho * g * (4 * dx - pos[3 * i + 2]);
    ASSERT_NEAR(sig[6 * i + 2], expect, 1e-9 * rho * g * dx) << "particle " << i;
  }
  // a whole number of layers (h_i/dx = 6): the lattice's column is the nominal one
  const collapse::Case d = short_column("5.206666666666667e-4");
  EXPECT_NEAR(d.sph.column_top / d.geometry.h_i, 1.0, 1e-12);
}
