// SPDX-License-Identifier: GPL-2.0-or-later
//
// Run-time helpers shared by both solvers: a progress line for long runs
// (simulated time, steps per second, estimated time left) and a graceful
// SIGINT/SIGTERM (the run stops at the next step, writes its outputs and
// marks the file `interrupted`).
#pragma once

#include <chrono>
#include <string>

namespace collapse {

// Installs handlers for SIGINT and SIGTERM that only set a flag.
void install_interrupt_handlers();
// True once SIGINT or SIGTERM arrived.
bool interrupt_requested();

class Progress {
 public:
  // label: e.g. "sph a2.0"; t_end: the simulated time at which the run ends
  // at the latest (the estimate of time left uses it).
  Progress(std::string label, double t_end, double min_interval_seconds = 2.0);
  // Call every step (cheap: it looks at the clock only every 64 calls).
  void update(double t, long step) {
    if ((++calls_ & 63) == 0) maybe_print(t, step, false);
  }
  // Prints the final line.
  void finish(double t, long step);
  double elapsed_seconds() const;

 private:
  void maybe_print(double t, long step, bool force);
  std::string label_;
  double t_end_, min_interval_;
  unsigned long calls_ = 0;
  std::chrono::steady_clock::time_point start_, last_;
  long last_step_ = 0;
  bool tty_ = false;
};

}  // namespace collapse
