// SPDX-License-Identifier: GPL-2.0-or-later
//
// sph CASE.toml [-o OUT.h5] [--steps N] [--threads N] [--resume] [--overwrite]
// sph --check CASE.toml
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <unistd.h>
#include <iostream>
#include <memory>
#include <string>

#include "common/case.hpp"
#include "common/disk_space.hpp"
#include "common/output.hpp"
#include "common/output_lock.hpp"
#include "sph/run.hpp"

namespace {
void usage(std::ostream& os) {
  os << "usage: sph CASE.toml [-o OUT.h5] [--steps N] [--threads N] [--resume] [--overwrite] [--quiet]\n"
        "       sph --check CASE.toml      print the resolved case (JSON) and exit\n"
        "       --threads N (default: OMP_NUM_THREADS when set, else 2; the same run on 1 or 2;\n"
        "                    SIGUSR1 / SIGUSR2 during the run: one thread more / fewer)\n"
        "       --overwrite replaces an OUT.h5 that holds the completed run of another case\n";
}

// The command line. Returns -1 to go on, else the exit status.
struct Args {
  std::string case_path, output;
  bool check = false, overwrite = false;
  sph::RunOptions opt;
};

// A thread count, from --threads or OMP_NUM_THREADS: the whole string a
// whole number >= 1. Returns false otherwise.
bool parse_thread_count(const std::string& s, int& threads) {
  std::size_t used = 0;
  int n = 0;
  try {
    n = std::stoi(s, &used);
  } catch (const std::exception&) {
    return false;
  }
  if (used != s.size() || n < 1) return false;
  threads = n;
  return true;
}

// The thread count when --threads is not given: OMP_NUM_THREADS when set
// (as scripts/compare sets it, cores / jobs, so that two runs on two cores
// do not start three threads), else 2. Returns false, saying why, for a
// value that is not a whole number >= 1 (of a list "N,M", the first).
bool threads_from_environment(int& threads) {
  const char* env = std::getenv("OMP_NUM_THREADS");
  if (!env || !*env) return true;
  const std::string v(env);
  if (parse_thread_count(v.substr(0, v.find(',')), threads)) return true;
  std::cerr << "sph: OMP_NUM_THREADS = '" << v
            << "': the thread count must be a whole number >= 1 (unset it, or give --threads N)\n";
  return false;
}

int parse_args(int argc, char** argv, Args& r) {
  if (!threads_from_environment(r.opt.threads)) return 2;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&](const char* name) -> std::string {
      if (i + 1 >= argc) {
        std::cerr << "sph: " << name << " needs a value\n";
        std::exit(2);
      }
      return argv[++i];
    };
    try {
      if (a == "-h" || a == "--help") {
        usage(std::cout);
        return 0;
      } else if (a == "--check") {
        r.check = true;
      } else if (a == "-o" || a == "--output") {
        r.output = value("-o");
      } else if (a == "--steps") {
        r.opt.max_steps = std::stol(value("--steps"));
      } else if (a == "--threads") {
        if (!parse_thread_count(value("--threads"), r.opt.threads)) throw std::invalid_argument("threads");
      } else if (a == "--resume") {
        r.opt.resume = true;
      } else if (a == "--overwrite") {
        r.overwrite = true;
      } else if (a == "--quiet") {
        r.opt.progress = false;
      } else if (!a.empty() && a[0] == '-') {
        std::cerr << "sph: unknown option " << a << "\n";
        usage(std::cerr);
        return 2;
      } else if (r.case_path.empty()) {
        r.case_path = a;
      } else {
        std::cerr << "sph: more than one case file given\n";
        return 2;
      }
    } catch (const std::exception&) {
      std::cerr << "sph: bad value for " << a << "\n";
      return 2;
    }
  }
  if (r.case_path.empty()) {
    usage(std::cerr);
    return 2;
  }
  return -1;
}

// One writer per output (common/output_lock.hpp): held until the run ends.
// Returns -1 with the lock taken, else the exit status.
int take_lock(const std::string& output, std::unique_ptr<collapse::OutputLock>& lock) {
  try {
    lock = std::make_unique<collapse::OutputLock>(output);
    if (!lock->taken_over().empty())
      std::cerr << "sph: took over the lock of " << output << " left by a process that no longer holds it ("
                << lock->taken_over() << ")\n";
    return -1;
  } catch (const collapse::OutputLocked& e) {
    std::cerr << "sph: error: " << e.what() << "\n";
    return 75;
  } catch (const std::exception& e) {
    std::cerr << "sph: error: " << e.what() << "\n";
    return 2;
  }
}

// The run, its one-line report and its exit status.
int run(const collapse::Case& c, const sph::RunOptions& opt) {
  const std::string& output = opt.output;
  try {
    const sph::RunResult r = sph::run_case(c, opt);
    std::cerr << "sph: " << r.status << " at t = " << r.t_end << " s after " << r.steps << " steps ("
              << r.particles << " particles, " << r.wall_seconds << " s";
    if (r.wall_seconds > 0) std::cerr << ", " << r.pairs / r.wall_seconds << " pairs/s";
    std::cerr << ")";
    if (r.status == "completed") std::cerr << ", t_f = " << r.t_f << " s, settled = " << r.settled;
    std::cerr << "\n";
    if (r.status == "failed") {
      std::cerr << "sph: error: " << r.message << "; "
                << collapse::no_space_advice(output, std::filesystem::exists(sph::checkpoint_path(output)), "--resume")
                << "\n";
      return 74;
    }
    if (r.status == "diverged") return 3;
    if (r.status == "interrupted") return 130;
  } catch (const std::exception& e) {
    std::cerr << "sph: " << e.what() << "\n";
    return 1;
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  collapse::ignore_file_size_signal();   // past `ulimit -f` a write fails and the run says so
  // The machine is often shared (2 cores, several jobs): OpenMP threads that
  // spin at barriers then cost ten times their work. Unless the user chose a
  // policy, run with passive waiting (libgomp reads it at start-up, so the
  // program re-executes itself once with it set).
  if (!std::getenv("OMP_WAIT_POLICY")) {
    setenv("OMP_WAIT_POLICY", "PASSIVE", 1);
    execv("/proc/self/exe", argv);  // returns only on failure: carry on
  }
  Args args;
  if (const int rc = parse_args(argc, argv, args); rc >= 0) return rc;
  collapse::Case c;
  try {
    c = collapse::load_case(args.case_path);
  } catch (const std::exception& e) {
    std::cerr << "sph: " << e.what() << "\n";
    return 2;
  }
  if (args.check) {
    std::cout << c.resolved_json() << std::endl;
    return 0;
  }
  for (const auto& w : c.warnings) std::cerr << "sph: warning: " << w << "\n";
  args.opt.output = args.output.empty() ? c.name + ".sph.h5" : args.output;
  std::unique_ptr<collapse::OutputLock> lock;
  if (const int rc = take_lock(args.opt.output, lock); rc >= 0) return rc;
  if (!args.opt.resume && !args.overwrite) {
    const std::string why = collapse::overwrite_refusal(args.opt.output, c);
    if (!why.empty()) {
      std::cerr << "sph: error: " << why << "\n";
      return 2;
    }
  }
  return run(c, args.opt);
}
