// SPDX-License-Identifier: GPL-2.0-or-later
// The divergence guard: a run with a time step far above the stable one
// stops with a message naming the step, the particle and the quantity.
#include <gtest/gtest.h>

#include <string>

#include "case_util.hpp"
#include "sph/run.hpp"

TEST(Divergence, UnstableStepIsCaught) {
  const collapse::Case c = sph_test::column_case("diverge", 1.0,
                         "kind = \"removed\"",
                         "end = \"time\"\nt_max = 0.01\noutput_interval = 0.001",
                         "dx = 1.136e-3");
  sph::Solver s(sph::solver_params(c, 2));
  sph_test::set_initial_column(c, s);
  bool ok = true;
  long k = 0;
  for (; k < 2000 && ok; ++k) ok = s.step(20.0 * s.stable_dt());
  ASSERT_FALSE(ok) << "20 x the stable step should diverge";
  const std::string& m = s.divergence().message;
  std::printf("after %ld steps: %s\n", k, m.c_str());
  EXPECT_NE(m.find("step"), std::string::npos);
  EXPECT_NE(m.find("particle"), std::string::npos);
  EXPECT_TRUE(m.find("velocity") != std::string::npos || m.find("stress") != std::string::npos ||
              m.find("density") != std::string::npos || m.find("position") != std::string::npos);
  EXPECT_FALSE(s.step(s.stable_dt())) << "a diverged solver refuses to go on";
}
