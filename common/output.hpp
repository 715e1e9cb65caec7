// SPDX-License-Identifier: GPL-2.0-or-later
//
// The output schema shared by both solvers (docs/output_schema.md).
//
// One HDF5 file per run:
//   /            attributes solver, case_name, case_toml, code_version, status,
//                wall_clock_seconds, steps, particles
//   /series/     one 1-D dataset per quantity, one value per output time
//                (time, potential_energy, kinetic_energy, rotational_energy,
//                 elastic_energy, dissipated_friction, dissipated_damping,
//                 dissipated_rotational_resistance, wall_work, wall_radius,
//                 plus solver-specific extras); attribute `unavailable`
//                lists the standard quantities the solver does not have
//                (stored as zeros).
//   /frames/NNNNNN/  position (N x 3), velocity (N x 3) and per-particle
//                fields; attributes time, step.
// and an XDMF companion (<file>.xdmf) that ParaView opens as a time series.
//
// The file is flushed after every append, so a run killed at any moment
// leaves a readable file holding every output written before.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace collapse {

struct Case;

// failed: stopped by an error of the simulation engine (status_message says which)
enum class RunStatus { running, completed, diverged, interrupted, failed };
const char* to_string(RunStatus s);

// The standard series, in schema order.
struct SeriesRow {
  double time = 0;
  double potential_energy = 0;   // sum m g z (z above the base)
  double kinetic_energy = 0;     // translational, sum m v^2 / 2
  double rotational_energy = 0;  // sum I omega^2 / 2
  double elastic_energy = 0;     // stored in contact springs / elastic strain
  double dissipated_friction = 0;               // cumulative
  double dissipated_damping = 0;                // cumulative (viscous, artificial viscosity)
  double dissipated_rotational_resistance = 0;  // cumulative
  double wall_work = 0;   // cumulative work done by all walls on the material
  double wall_radius = 0;
};

// The standard series names, in the order of SeriesRow's members.
const std::vector<std::string>& standard_series_names();

// A per-particle field of a frame: n x components values, row-major.
struct FrameField {
  std::string name;
  int components = 1;            // 1 (scalar), 3 (vector), 6 (symmetric tensor xx,yy,zz,xy,xz,yz)
  const double* data = nullptr;  // n * components values
};

class OutputWriter {
 public:
  // Creates the file as `path`.part, writes the root attributes with
  // status `running`; the first frame written moves it onto `path`, so a
  // file already at `path` is replaced only once the new run has its
  // initial state. `unavailable` names standard series the solver does not
  // compute; `extra_series` names additional per-output series.
  OutputWriter(const std::string& path, const std::string& solver, const Case& c,
               const std::vector<std::string>& unavailable = {},
               const std::vector<std::string>& extra_series = {});
  ~OutputWriter();  // closes; a status still `running` is left as is
  OutputWriter(const OutputWriter&) = delete;
  struct Impl;
  explicit OutputWriter(std::unique_ptr<Impl> impl);
  OutputWriter& operator=(const OutputWriter&) = delete;

  // Appends one row to /series/ (extras in the order given to the
  // constructor) and flushes.
  void append_series(const SeriesRow& row, const std::vector<double>& extras = {});

  // Writes /frames/NNNNNN/ with position, velocity (n x 3) and fields,
  // updates the XDMF companion, flushes. Returns the frame index.
  int write_frame(double time, long step, std::size_t n, const double* position,
                  const double* velocity, const std::vector<FrameField>& fields = {});

  // Updates steps, particles, wall_clock_seconds (and flushes).
  void update_progress(long steps, long particles, double wall_clock_seconds);

  // Throws NoSpace (common/disk_space.hpp) unless a write of `bytes` more
  // fits with the reserve kept for the status. append_series and
  // write_frame ask for their own bytes before writing anything, and on a
  // refusal set status `failed` with the reason ("no space: ...") before
  // they throw, so the file keeps its last complete row and frame.
  void require_room(std::uint64_t bytes);
  // The bytes write_frame needs for n particles with `doubles` values each.
  static std::uint64_t frame_bytes(std::size_t n, int doubles);

  // Sets status (and any message, stored as attribute `status_message`), flushes.
  void set_status(RunStatus s, const std::string& message = "");

  // Sets a root attribute (numbers or strings), e.g. t_f, settled.
  void set_attribute(const std::string& name, double value);
  void set_attribute(const std::string& name, const std::string& value);

  // Reopens an existing output to continue a run from a checkpoint: keeps
  // the first `keep_rows` series rows and the first `keep_frames` frames,
  // drops anything written after them, sets status `running`.
  static std::unique_ptr<OutputWriter> reopen(const std::string& path, std::size_t keep_rows,
                                              int keep_frames);

  const std::string& path() const;
  std::size_t series_rows() const;
  int frames() const;

 private:
  std::unique_ptr<Impl> impl_;
};

// Why a new run of case `c` must not write `path`, as one line ("" when it
// may): the path holds the completed run of another case (resolved values
// differ), or a file that is not a run output. An absent file, an
// unfinished run and a completed run of the same case may be replaced.
std::string overwrite_refusal(const std::string& path, const Case& c);

// The git revision the binaries were built from ("unknown" outside git).
const char* code_version();

}  // namespace collapse
