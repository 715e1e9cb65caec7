// SPDX-License-Identifier: GPL-2.0-or-later
//
// Cell-linked neighbour search. Material particles are sorted by cell (every
// per-particle array of the state permuted alike); boundary ("extra")
// particles are binned by index. The pair lists are half lists for
// material-material pairs (j > i) and full lists of boundary neighbours, kept
// per part of a static partition of the material particles, balanced by
// pair work (the parts of thread_share.hpp: whole parts to a thread), so
// that the pair loops of every stage run without locks and in a fixed order. The solver (solver.cpp) calls it at each rebuild: sort,
// then (after it has placed the boundary particles) bin, balance, build.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "sph/particle_state.hpp"

namespace sph {

struct CellGrid {
  double lo[3] = {0, 0, 0};
  double cell = 1, inv_cell = 1;
  int dims[3] = {1, 1, 1};
  long ncell = 1;

  // Grid covering [lo_in - pad, hi_in + pad] with cells of size `cell_size`.
  void setup(const double* lo_in, const double* hi_in, double cell_size, double pad) {
    cell = cell_size;
    inv_cell = 1.0 / cell_size;
    ncell = 1;
    for (int d = 0; d < 3; ++d) {
      lo[d] = lo_in[d] - pad;
      dims[d] = static_cast<int>(std::floor((hi_in[d] + pad - lo[d]) * inv_cell)) + 1;
      dims[d] = std::max(dims[d], 1);
      ncell *= dims[d];
    }
  }
  // Cell coordinates; false when outside the grid.
  bool coords(const double* p, int* c) const {
    for (int d = 0; d < 3; ++d) {
      const double f = (p[d] - lo[d]) * inv_cell;
      if (!(f >= 0.0)) return false;
      c[d] = static_cast<int>(f);
      if (c[d] >= dims[d]) return false;
    }
    return true;
  }
  long index(const int* c) const {
    return (static_cast<long>(c[2]) * dims[1] + c[1]) * dims[0] + c[0];
  }
};

// Per-part neighbour lists. For material particle i (in part t's range):
//   begin[i] .. begin[i] + n_mat[i]            material j > i
//   ... + n_mirror[i]                          mirror extras (ghosts, images)
//   ... + n_wall[i]                            wall extras
// stored in lists[t].
struct PairLists {
  std::vector<std::vector<int>> lists;  // per part
  std::vector<long> begin;
  std::vector<int> n_mat, n_mirror, n_wall;
  std::vector<long> range;  // part t holds [range[t], range[t+1])
  // The material rows part t's pairs write (its i and their j > i):
  // [range[t], rows_end[t]). Its rate buffers are zeroed and reduced on these
  // rows only, so that a part does not clear or read, every stage, the
  // rows that only the other parts' pairs touch.
  std::vector<long> rows_end;
  // The first row from which part t's rows are written by no earlier part:
  // split[t] = max(rows_end[u], u < t), split[0] = 0. Part t adds the rows
  // from there on straight into part 0's rate buffers (RateRows,
  // material_interaction_Bui2008.hpp), so only the rows two parts write
  // are summed after the pairs.
  std::vector<long> split;
};

// The search's state between two rebuilds: the grid, the cell of every
// particle, the lists.
class CellLinkedSearch {
 public:
  // Arrays for n material particles in `parts` parts.
  void size(std::size_t n, int parts);
  // Capacity for `cap` boundary particles.
  void reserve_extras(std::size_t cap);
  // A grid of cells of size `cutoff` over the material, and the material
  // sorted by cell (a stable counting sort), every array of s permuted alike.
  void sort_material(ParticleState& s, double cutoff);
  // The boundary particles binned in the material's grid.
  void bin_extras(const ExtraParticles& ex);
  // The particle range of each part, by estimated pair work (lists().range).
  void balance_parts(long n, int parts);
  // Each part's pair lists within the squared distance cut2, built on
  // `threads` threads (whole parts each; threads <= parts).
  void build_lists(const ParticleState& s, const ExtraParticles& ex, double cut2, int parts, int threads);
  const PairLists& lists() const { return pl_; }

 private:
  CellGrid grid_;
  std::vector<long> cstart_, ecstart_, cell_work_;  // cell_work_: pair work estimate per cell (thread balance)
  std::vector<int> cell_of_, ecell_of_, order_, eorder_;
  std::vector<double> scratch_;
  std::vector<long> scratch_id_;
  PairLists pl_;
};

}  // namespace sph
