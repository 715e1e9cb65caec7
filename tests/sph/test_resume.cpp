// SPDX-License-Identifier: GPL-2.0-or-later
// Checkpoint / resume: a run stopped after some steps (as if killed) and
// resumed from its last checkpoint ends exactly where the uninterrupted run
// ends (same thread count).
#include <gtest/gtest.h>

#include <hdf5.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <vector>

#include "case_util.hpp"
#include "sph/run.hpp"

namespace {

std::vector<double> read_dataset(const std::string& file, const std::string& path) {
  hid_t f = H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  EXPECT_GE(f, 0) << file;
  hid_t d = H5Dopen2(f, path.c_str(), H5P_DEFAULT);
  EXPECT_GE(d, 0) << path;
  hid_t s = H5Dget_space(d);
  const hssize_t n = H5Sget_simple_extent_npoints(s);
  std::vector<double> v(static_cast<std::size_t>(n));
  H5Dread(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data());
  H5Sclose(s);
  H5Dclose(d);
  H5Fclose(f);
  return v;
}

}  // namespace

TEST(Resume, KilledRunResumesToTheSameResult) {
  const collapse::Case c = sph_test::column_case("resume", 1.0,
                         "kind = \"expanding_cylinder\"\nspeed = 0.02",
                         "end = \"time\"\nt_max = 0.018\noutput_interval = 0.003\nframe_every = 2\ncheckpoint_every = 2",
                         "dx = 1.136e-3\nbulk_modulus = 5.0e5\ncfl = 0.3");
  const std::string dir = sph_test::temp_dir();
  sph::RunOptions o = sph_test::quiet_run(dir + "/full.h5", 2);
  const sph::RunResult full = sph::run_case(c, o);
  ASSERT_EQ(full.status, "completed");
  // killed after ~70 % of the steps (past the second checkpoint)
  o.output = dir + "/killed.h5";
  o.max_steps = full.steps * 7 / 10;
  const sph::RunResult part = sph::run_case(c, o);
  ASSERT_EQ(part.status, "interrupted");
  o.max_steps = -1;
  o.resume = true;
  const sph::RunResult res = sph::run_case(c, o);
  ASSERT_EQ(res.status, "completed");
  EXPECT_EQ(res.steps, full.steps);
  for (const char* name : {"time", "potential_energy", "kinetic_energy", "dissipated_friction", "wall_work"}) {
    const auto a = read_dataset(dir + "/full.h5", std::string("/series/") + name);
    const auto b = read_dataset(dir + "/killed.h5", std::string("/series/") + name);
    ASSERT_EQ(a.size(), b.size()) << name;
    for (std::size_t i = 0; i < a.size(); ++i) EXPECT_EQ(a[i], b[i]) << name << " row " << i;
  }
  const auto pa = read_dataset(dir + "/full.h5", "/frames/000003/position");
  const auto pb = read_dataset(dir + "/killed.h5", "/frames/000003/position");
  ASSERT_EQ(pa.size(), pb.size());
  double maxdiff = 0;
  for (std::size_t i = 0; i < pa.size(); ++i) maxdiff = std::max(maxdiff, std::fabs(pa[i] - pb[i]));
  std::printf("steps %ld, final frame max |position difference| = %g m\n", full.steps, maxdiff);
  EXPECT_EQ(maxdiff, 0.0);
  std::filesystem::remove_all(dir);
}
