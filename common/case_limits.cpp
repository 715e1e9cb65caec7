// SPDX-License-Identifier: GPL-2.0-or-later
//
// What a case may ask of the machine and of its outputs, checked before any
// work starts: the column at least two grains and two SPH spacings across,
// the memory of both solvers' runs against what this machine has, at least
// one step per output and a bounded number of particle frames.
#include "common/case_detail.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

namespace collapse {

// ------------------------------------------------------------------ resource limits
namespace case_detail {


// Resident memory of a run, measured on the demo and paper columns (peak
// resident set size against the particle count, Debian 12 x86-64): SPH
// 810 B per material particle (1 344 to 50 560 particles, wall and ghost
// particles included) over 18 MB; LIGGGHTS 6.3 to 7.7 kB per grain (1 488 to
// 38 923 grains) over 66 MB. The estimates round these up.
constexpr double kSphBytesPerParticle = 1000.0, kSphBaseBytes = 20e6;
constexpr double kDemBytesPerGrain = 8000.0, kDemBaseBytes = 70e6;
// The smallest sensible columns (docs/case_format.md): 2 grain diameters
// per column radius and height, 2 SPH particle spacings per radius and
// height.
constexpr double kMinGrainsPerLength = 2.0, kMinSphPerLength = 2.0;
// At most this many particle frames per run: each frame rewrites the XDMF
// index of all frames, and one frame of the paper's DEM column is 3 MB.
constexpr long kMaxFrames = 10000;

double dem_grain_estimate(const Case& c) {
  const double vp = kPi * c.dem.d_p * c.dem.d_p * c.dem.d_p / 6.0;
  return (1.0 - c.dem.porosity) * c.volume / vp;
}
double sph_particle_estimate(const Case& c) { return c.volume / (c.sph.dx * c.sph.dx * c.sph.dx); }
double dem_memory_estimate(double n) { return kDemBaseBytes + kDemBytesPerGrain * n; }
double sph_memory_estimate(double n) { return kSphBaseBytes + kSphBytesPerParticle * n; }

std::string approx(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.3g", v);
  return b;
}
std::string gigabytes(double bytes) { return approx(bytes / 1e9) + " GB"; }

// Refuses (throws the CaseError of err_at) a case the machine cannot run or
// whose column, step or output cannot make sense, before anything is
// allocated.
void check_resource_limits(const Case& c, const ErrAt& err_at) {
  const double r_i = c.geometry.r_i, h_i = c.geometry.h_i;
  const std::string column = "(r_i = " + format_number(r_i) + " m, h_i = " + format_number(h_i) + " m)";
  // grains and SPH particles per column radius and height: at least
  // min_per_length of `unit` (d_p or dx) across the smaller of the two
  const double lim = 1.0 - 1e-12;  // a ratio of exactly 2 in decimal is allowed
  auto too_few = [&](const char* key, double unit, double min_per_length, const char* what, const char* needs) {
    if (!(std::min(r_i, h_i) / unit < min_per_length * lim)) return;
    const bool radius = r_i <= h_i;
    throw err_at(key, std::string(key) + " = " + format_number(unit) + ": the column " +
                          (radius ? "radius r_i = " : "height h_i = ") + format_number(radius ? r_i : h_i) + " m is " +
                          approx((radius ? r_i : h_i) / unit) + " " + what + ", fewer than the 2 " + needs +
                          "; allowed (0, min(r_i, h_i) / 2 = " + format_number(std::min(r_i, h_i) / min_per_length) +
                          "] (m)");
  };
  too_few("dem.d_p", c.dem.d_p, kMinGrainsPerLength, "grain diameters", "a granular column needs");
  too_few("sph.dx", c.sph.dx, kMinSphPerLength, "particle spacings", "an SPH column needs");
  const double d_p = c.dem.d_p, dx = c.sph.dx;
  // memory, from the particle counts estimated without building anything
  const double avail = available_memory_bytes();
  // beyond any machine (and beyond the counters): refused even where the
  // available memory is unknown
  const double no_machine = 1e15;
  const double n_sph = sph_particle_estimate(c), n_dem = dem_grain_estimate(c);
  auto too_big = [&](double bytes) { return bytes >= no_machine || (avail > 0 && bytes > avail); };
  const std::string machine = avail > 0 ? "more than the " + gigabytes(avail) + " this machine has available (MemAvailable)"
                                         : std::string("more than any machine has");
  if (too_big(sph_memory_estimate(n_sph))) {
    const double bytes = sph_memory_estimate(n_sph);
    std::string limit;
    if (avail > kSphBaseBytes)
      limit = "; on this machine allowed sph.dx >= " +
              approx(std::cbrt(c.volume * kSphBytesPerParticle / (avail - kSphBaseBytes))) + " (m)";
    throw err_at("sph.dx", "sph.dx = " + format_number(dx) + ": the SPH column " + column + " would hold about " +
                               approx(n_sph) + " particles (pi r_i^2 h_i / dx^3), needing about " + gigabytes(bytes) +
                               " of memory, " + machine + limit);
  }
  if (too_big(dem_memory_estimate(n_dem))) {
    const double bytes = dem_memory_estimate(n_dem);
    std::string limit;
    if (avail > kDemBaseBytes)
      limit = "; on this machine allowed dem.d_p >= " +
              approx(std::cbrt(6.0 * (1.0 - c.dem.porosity) * c.volume * kDemBytesPerGrain / (kPi * (avail - kDemBaseBytes)))) +
              " (m)";
    throw err_at("dem.d_p", "dem.d_p = " + format_number(d_p) + ": the DEM column " + column + " would hold about " +
                                approx(n_dem) + " grains ((1 - porosity) V / (pi d_p^3 / 6)), needing about " +
                                gigabytes(bytes) + " of memory, " + machine + limit);
  }
  // outputs against steps: at least one step of each solver per output,
  // and a bounded number of frames
  const double interval = c.run.output_interval, step = std::max(c.dem.dt, c.sph.dt);
  if (interval < step)
    throw err_at("run.output_interval",
                 "run.output_interval = " + format_number(interval) +
                     ": shorter than a time step, so every step would be an output (SPH step cfl h / c = " +
                     approx(c.sph.dt) + " s, DEM step dem.dt = " + approx(c.dem.dt) + " s); allowed [" +
                     approx(step) + ", run.t_max = " + format_number(c.run.t_max) + "] (s)");
  const double frames = c.run.t_max / (interval * c.run.frame_every);
  if (frames > kMaxFrames)
    throw err_at("run.output_interval",
                 "run.output_interval = " + format_number(interval) + ": with run.t_max = " + format_number(c.run.t_max) +
                     " s and run.frame_every = " + std::to_string(c.run.frame_every) + " the run would write " +
                     approx(frames) + " particle frames, more than the " + std::to_string(kMaxFrames) +
                     " a run may write; allowed [run.t_max / (" + std::to_string(kMaxFrames) + " run.frame_every) = " +
                     format_number(c.run.t_max / (kMaxFrames * c.run.frame_every)) + ", run.t_max] (s)");
}

}  // namespace case_detail

}  // namespace collapse
