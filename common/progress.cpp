// SPDX-License-Identifier: GPL-2.0-or-later
#include "common/progress.hpp"

#include <csignal>
#include <cstdio>
#include <unistd.h>

namespace collapse {

namespace {
volatile std::sig_atomic_t g_interrupted = 0;
extern "C" void on_signal(int) { g_interrupted = 1; }
}  // namespace

void install_interrupt_handlers() {
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
}
bool interrupt_requested() { return g_interrupted != 0; }

Progress::Progress(std::string label, double t_end, double min_interval)
    : label_(std::move(label)), t_end_(t_end), min_interval_(min_interval),
      start_(std::chrono::steady_clock::now()), last_(start_), tty_(isatty(fileno(stderr)) != 0) {}

double Progress::elapsed_seconds() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
}

void Progress::maybe_print(double t, long step, bool force) {
  auto now = std::chrono::steady_clock::now();
  double since = std::chrono::duration<double>(now - last_).count();
  if (!force && since < (tty_ ? min_interval_ : 5 * min_interval_)) return;
  double elapsed = std::chrono::duration<double>(now - start_).count();
  double sps = since > 0 ? static_cast<double>(step - last_step_) / since : 0.0;
  double left = (t > 0 && t_end_ > t) ? elapsed * (t_end_ - t) / t : 0.0;
  std::fprintf(stderr, "%s[%s] t = %.4g / %.4g s (%5.1f%%), step %ld, %.0f steps/s, elapsed %.0f s, at most %.0f s left%s",
               tty_ ? "\r" : "", label_.c_str(), t, t_end_, t_end_ > 0 ? 100.0 * t / t_end_ : 0.0, step, sps, elapsed,
               left, tty_ ? "   " : "\n");
  std::fflush(stderr);
  last_ = now;
  last_step_ = step;
}

void Progress::finish(double t, long step) {
  maybe_print(t, step, true);
  if (tty_) std::fputc('\n', stderr);
}

}  // namespace collapse
