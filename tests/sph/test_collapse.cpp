// SPDX-License-Identifier: GPL-2.0-or-later
// A small quasi-static-like collapse (a = 2, r_i/dx = 5, wall at ten times
// the quasi-static limit): mass conserved, no particle below the base or
// outside the confining wall, no safety-net correction needed, and the final
// deposit's flank slope within 10 degrees of the friction angle.
#include <gtest/gtest.h>

#include <hdf5.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "case_util.hpp"
#include "sph/run.hpp"

namespace {

struct H5 {
  hid_t f;
  explicit H5(const std::string& p) : f(H5Fopen(p.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT)) {}
  ~H5() { H5Fclose(f); }
  std::vector<double> read(const std::string& path) const {
    hid_t d = H5Dopen2(f, path.c_str(), H5P_DEFAULT);
    if (d < 0) return {};
    hid_t s = H5Dget_space(d);
    std::vector<double> v(static_cast<std::size_t>(H5Sget_simple_extent_npoints(s)));
    H5Dread(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data());
    H5Sclose(s);
    H5Dclose(d);
    return v;
  }
  double attr(const std::string& obj, const std::string& name) const {
    hid_t a = H5Aopen_by_name(f, obj.c_str(), name.c_str(), H5P_DEFAULT, H5P_DEFAULT);
    double v = NAN;
    H5Aread(a, H5T_NATIVE_DOUBLE, &v);
    H5Aclose(a);
    return v;
  }
};

std::string frame_name(int k) {
  char b[32];
  std::snprintf(b, sizeof b, "/frames/%06d", k);
  return b;
}

// Largest |B(t) - B(0)| / E_p(0) of the energy budget
//   B = E_p + E_k + E_el + dissipated_friction + dissipated_damping - wall_work
// (wall_work includes the work of the base's mirror particles and repulsion).
double budget_drift(const H5& f) {
  const auto ep = f.read("/series/potential_energy"), ek = f.read("/series/kinetic_energy"),
             el = f.read("/series/elastic_energy"), df = f.read("/series/dissipated_friction"),
             dd = f.read("/series/dissipated_damping"), ww = f.read("/series/wall_work");
  double worst = 0;
  const double b0 = ep[0] + ek[0] + el[0] + df[0] + dd[0] - ww[0];
  for (std::size_t k = 0; k < ep.size(); ++k)
    worst = std::max(worst, std::fabs(ep[k] + ek[k] + el[k] + df[k] + dd[k] - ww[k] - b0));
  return worst / ep[0];
}

}  // namespace

// The deposit's flank angle (degrees): the top of each radial bin of width
// dx, the least-squares line through the flank bins between 20 % and 80 %
// of the peak height H. Also gives H, the outermost radius and the bin count.
struct Flank {
  double angle = 0, H = 0, rmax = 0;
  int bins = 0;
};
Flank deposit_flank(const std::vector<double>& last, long n, double dx) {
  Flank out;
  double rmax = 0;
  for (long i = 0; i < n; ++i) rmax = std::max(rmax, std::hypot(last[3 * i], last[3 * i + 1]));
  const int nb = static_cast<int>(rmax / dx) + 2;
  std::vector<double> top(nb, 0.0);
  for (long i = 0; i < n; ++i) {
    const int b = static_cast<int>(std::hypot(last[3 * i], last[3 * i + 1]) / dx);
    top[b] = std::max(top[b], last[3 * i + 2] + 0.5 * dx);
  }
  int peak = 0;
  for (int b = 0; b < nb; ++b)
    if (top[b] > top[peak]) peak = b;
  const double H = top[peak];
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  int m = 0;
  for (int b = peak + 1; b < nb; ++b) {
    if (top[b] > 0.8 * H || top[b] < 0.2 * H) continue;
    const double x = (b + 0.5) * dx, y = top[b];
    sx += x; sy += y; sxx += x * x; sxy += x * y; ++m;
  }
  out.H = H;
  out.rmax = rmax;
  out.bins = m;
  if (m >= 2) out.angle = std::atan(-(m * sxy - sx * sy) / (m * sxx - sx * sx)) * 180 / M_PI;
  return out;
}

TEST(Collapse, SmallColumn) {
  const collapse::Case c = sph_test::column_case("collapse", 2.0,
                         "kind = \"expanding_cylinder\"\nquasi_static_number = 1e-2",
                         "end = \"settled\"\nt_max = 1.0\noutput_interval = 0.01\nframe_every = 2\ncheckpoint_every = 0",
                         "dx = 1.136e-3\nbulk_modulus = 5.0e5\ncfl = 0.3\nfriction_angle = 30.0");
  const std::string dir = sph_test::temp_dir();
  sph::RunOptions o = sph_test::quiet_run(dir + "/collapse.h5", 2);
  const sph::RunResult r = sph::run_case(c, o);
  ASSERT_EQ(r.status, "completed") << r.message;
  EXPECT_TRUE(r.settled) << "settled before t_max";
  const long n = c.sph.n_particles;
  H5 f(o.output);
  const auto corrections = f.read("/series/constraint_corrections");
  ASSERT_FALSE(corrections.empty());
  EXPECT_EQ(corrections.back(), 0.0) << "the safety net had to put particles back";
  const auto wall_r = f.read("/series/wall_radius");
  const auto times = f.read("/series/time");
  int frames = 0;
  double worst_out = -1e9, worst_below = 1e9;
  std::vector<double> last;
  for (int k = 0;; ++k) {
    const auto p = f.read(frame_name(k) + "/position");
    if (p.empty()) break;
    ++frames;
    ASSERT_EQ(static_cast<long>(p.size()), 3 * n) << "particle count (mass) in frame " << k;
    const double t = f.attr(frame_name(k), "time");
    const double rw = c.wall.radius(c.geometry.r_i, t);
    for (long i = 0; i < n; ++i) {
      ASSERT_TRUE(std::isfinite(p[3 * i]) && std::isfinite(p[3 * i + 1]) && std::isfinite(p[3 * i + 2]));
      worst_below = std::min(worst_below, p[3 * i + 2]);
      if (p[3 * i + 2] < c.wall.height) worst_out = std::max(worst_out, std::hypot(p[3 * i], p[3 * i + 1]) - rw);
    }
    last = p;
  }
  ASSERT_GT(frames, 2);
  EXPECT_GE(worst_below, 0.0) << "particle below the base";
  EXPECT_LE(worst_out, 0.0) << "particle outside the wall";
  // mass: constant particle masses, all particles present
  EXPECT_NEAR(n * c.sph.particle_mass, c.sph.density * std::pow(c.sph.dx, 3) * n, 0.0);
  const Flank fl = deposit_flank(last, n, c.sph.dx);
  ASSERT_GE(fl.bins, 2);
  const double angle = fl.angle, H = fl.H, rmax = fl.rmax;
  const int m = fl.bins;
  const double pe0 = f.read("/series/potential_energy").front(), pe1 = f.read("/series/potential_energy").back();
  std::printf("t_f %.3f s, r_f/r_i %.3f, h_f/r_i %.3f, dE/E_pi %.3f, deposit flank slope %.1f deg "
              "(phi %.1f), %d flank bins\n",
              r.t_f, rmax / c.geometry.r_i, H / c.geometry.r_i, 1 - pe1 / pe0, angle, c.sph.friction_angle, m);
  EXPECT_NEAR(angle, c.sph.friction_angle, 10.0);
  // Energy budget (measured 0.47 % of E_pi; before the return-mapping tally
  // was fixed the dissipation exceeded the potential energy lost by 15-26 %).
  const double drift = budget_drift(f);
  std::printf("energy budget: max |B - B0| = %.4f E_pi\n", drift);
  EXPECT_LT(drift, 0.01) << "energy budget does not close";
  (void)wall_r;
  (void)times;
  std::filesystem::remove_all(dir);
}

// Energy budget of a dynamic collapse (wall removed at once, a = 1, 400
// particles, 0.03 s): the most sensitive case for the return-mapping tally
// (material at the stress-free apex every step). Measured 0.05 % of E_pi at
// CFL 0.2 and 0.1; with the old tally 29 % and 15 % (it grew like 1/steps).
TEST(Collapse, EnergyBudgetDynamic) {
  for (const double cfl : {0.2, 0.4}) {
    const collapse::Case c = sph_test::make_case(R"(
name = "budget"
[geometry]
r_i = 5.68e-3
aspect_ratio = 1.0
[wall]
kind = "removed"
[run]
end = "time"
t_max = 0.03
output_interval = 0.003
frame_every = 10
checkpoint_every = 0
[sph]
dx = 1.136e-3
cfl = )" + std::to_string(cfl) + "\n", "budget");
    const std::string dir = sph_test::temp_dir();
    sph::RunOptions o = sph_test::quiet_run(dir + "/budget.h5", 1);
    const sph::RunResult r = sph::run_case(c, o);
    ASSERT_EQ(r.status, "completed") << r.message;
    H5 f(o.output);
    const auto ep = f.read("/series/potential_energy");
    ASSERT_GT(1.0 - ep.back() / ep.front(), 0.02) << "the column did not collapse";
    const double drift = budget_drift(f);
    std::printf("cfl %.2f: energy budget max |B - B0| = %.5f E_pi, potential energy lost %.4f E_pi\n", cfl,
                drift, 1.0 - ep.back() / ep.front());
    EXPECT_LT(drift, 0.005) << "energy budget does not close at CFL " << cfl;
    std::filesystem::remove_all(dir);
  }
}
