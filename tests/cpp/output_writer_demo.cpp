// SPDX-License-Identifier: GPL-2.0-or-later
// A stand-in solver for the output tests: writes the schema the way a run
// does (series rows, a frame every few rows, progress, final status), with
// a pause between outputs so a test can kill it at any moment.
//   output_writer_demo CASE OUT.h5 ROWS SLEEP_MS PARTICLES [--resume KEEP_ROWS KEEP_FRAMES]
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <iostream>
#include <thread>
#include <vector>

#include "common/case.hpp"
#include "common/output.hpp"
#include "common/progress.hpp"

int main(int argc, char** argv) {
  if (argc < 6) {
    std::cerr << "usage: output_writer_demo CASE OUT.h5 ROWS SLEEP_MS PARTICLES [--resume KEEP_ROWS KEEP_FRAMES]\n";
    return 2;
  }
  collapse::Case c;
  try {
    c = collapse::load_case(argv[1]);
  } catch (const collapse::CaseError& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 2;
  }
  const int rows = std::atoi(argv[3]), sleep_ms = std::atoi(argv[4]);
  const std::size_t n = static_cast<std::size_t>(std::atol(argv[5]));
  collapse::install_interrupt_handlers();
  std::unique_ptr<collapse::OutputWriter> w;
  int first = 0;
  if (argc == 9 && std::strcmp(argv[6], "--resume") == 0) {
    first = std::atoi(argv[7]);
    w = collapse::OutputWriter::reopen(argv[2], static_cast<std::size_t>(first), std::atoi(argv[8]));
  } else {
    w = std::make_unique<collapse::OutputWriter>(argv[2], "sph", c,
                                                 std::vector<std::string>{"rotational_energy", "dissipated_rotational_resistance"},
                                                 std::vector<std::string>{"max_speed"});
  }
  std::vector<double> pos(3 * n), vel(3 * n), rho(n);
  for (int r = first; r < rows; ++r) {
    const double t = r * c.run.output_interval;
    for (std::size_t i = 0; i < n; ++i) {
      pos[3 * i] = std::cos(0.1 * i) * 1e-3;
      pos[3 * i + 1] = std::sin(0.1 * i) * 1e-3;
      pos[3 * i + 2] = 1e-4 * i + t;
      vel[3 * i + 2] = 1.0;
      rho[i] = 1540.0 + r;
    }
    collapse::SeriesRow row;
    row.time = t;
    row.potential_energy = 1.0 - 0.01 * r;
    row.kinetic_energy = 0.001 * r;
    row.wall_radius = c.wall.radius(c.geometry.r_i, t);
    w->append_series(row, {0.5 * r});
    if (r % c.run.frame_every == 0)
      w->write_frame(t, r * 10, n, pos.data(), vel.data(), {{"density", 1, rho.data()}});
    w->update_progress(r * 10L, static_cast<long>(n), 0.001 * r);
    if (collapse::interrupt_requested()) {
      w->set_status(collapse::RunStatus::interrupted, "signal received");
      return 130;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(sleep_ms));
  }
  w->set_attribute("t_f", (rows - 1) * c.run.output_interval);
  w->set_status(collapse::RunStatus::completed);
  return 0;
}
