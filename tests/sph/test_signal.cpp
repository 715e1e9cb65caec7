// SPDX-License-Identifier: GPL-2.0-or-later
// The executable: SIGTERM stops a run with status `interrupted` and its
// outputs kept; --resume then completes it; --check prints the resolved case.
#include <gtest/gtest.h>

#include <hdf5.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <thread>

#include "case_util.hpp"

namespace {

std::string read_status(const std::string& file, long* rows) {
  hid_t f = H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (f < 0) return "";
  hid_t a = H5Aopen(f, "status", H5P_DEFAULT);
  hid_t type = H5Aget_type(a);
  std::string out;
  if (H5Tis_variable_str(type) > 0) {
    char* s = nullptr;
    H5Aread(a, type, &s);
    out = s ? s : "";
    H5free_memory(s);
  } else {
    std::string buf(H5Tget_size(type), '\0');
    H5Aread(a, type, buf.data());
    out = buf.c_str();
  }
  H5Tclose(type);
  H5Aclose(a);
  hid_t d = H5Dopen2(f, "/series/time", H5P_DEFAULT);
  hid_t sp = H5Dget_space(d);
  *rows = static_cast<long>(H5Sget_simple_extent_npoints(sp));
  H5Sclose(sp);
  H5Dclose(d);
  H5Fclose(f);
  return out;
}

int run(const std::vector<std::string>& args, double kill_after = -1) {
  pid_t pid = fork();
  if (pid == 0) {
    std::vector<char*> argv;
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    execv(argv[0], argv.data());
    _exit(127);
  }
  if (kill_after >= 0) {
    std::this_thread::sleep_for(std::chrono::duration<double>(kill_after));
    kill(pid, SIGTERM);
  }
  int st = 0;
  waitpid(pid, &st, 0);
  return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

}  // namespace

TEST(Executable, SigtermThenResume) {
  const std::string dir = sph_test::temp_dir();
  const collapse::Case c = sph_test::column_case("signal", 1.0,
                         "kind = \"removed\"",
                         "end = \"time\"\nt_max = 0.1\noutput_interval = 0.002\ncheckpoint_every = 5",
                         "dx = 1.136e-3\nbulk_modulus = 5.0e5\ncfl = 0.3");
  const std::string case_path = dir + "/signal.toml";
  const std::string out = dir + "/signal.h5";
  EXPECT_EQ(run({SPH_EXE, "--check", case_path}), 0);
  const int rc = run({SPH_EXE, case_path, "-o", out, "--quiet"}, 1.0);
  long rows = 0;
  const std::string st = read_status(out, &rows);
  if (rc == 0) {
    GTEST_SKIP() << "the run finished before the signal (machine too fast)";
  }
  EXPECT_EQ(rc, 130);
  EXPECT_EQ(st, "interrupted");
  EXPECT_GT(rows, 1) << "outputs written before the signal are kept";
  EXPECT_TRUE(std::filesystem::exists(out + ".ckpt"));
  EXPECT_EQ(run({SPH_EXE, case_path, "-o", out, "--quiet", "--resume"}), 0);
  long rows2 = 0;
  EXPECT_EQ(read_status(out, &rows2), "completed");
  EXPECT_EQ(rows2, 51);
  std::filesystem::remove_all(dir);
}
