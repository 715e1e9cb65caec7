// SPDX-License-Identifier: GPL-2.0-or-later
//
// LIGGGHTS' granular neighbour list with contact history, built over a
// compact copy of the engine's bins: the same list, in the same order, with
// the same contact flags and histories, to the bit, in less time.
//
// Why. A granular pair style with contact history (the project's
// `pair_style gran model lsd`, the stock hooke/hertz styles) gets its half
// list from LIGGGHTS' Neighbor::granular_bin_no_newton, which walks, for
// every grain i, the linked list of each of the 27 bins of its stencil,
// reads each candidate j's position through the engine's row pointers and
// takes two branches a candidate ("j > i", "within the cutoff") that no
// predictor learns. On the paper a = 2.0 column (38 923 grains, bins of
// the neighbour cutoff) that build was 0.52 ms a collapse step, 14 % of it
// (docs/results/speed.md, "The neighbour build over compact bins").
//
// What. The atoms are put in the engine's bins (its coord2bin), bin by bin
// in the order of the engine's linked lists (increasing index within a
// bin, as its bin_atoms leaves them), into arrays over the box of bins
// that holds them, by a counting sort over that box only (the engine's
// bin_atoms, which resets every bin of the domain, 4.2 M on the paper
// columns' box, at every build, runs only when a mesh wall's neighbour
// list will read its bins): the atoms' indices, positions and radii one
// after the other. The stencil's
// bins that follow each other along x are then one contiguous range of
// those arrays, so a grain's candidates are 9 ranges, walked in the
// stencil's order and the lists' order (the engine's order), each tested
// without a branch. The contact flags and histories are then taken from the
// contact-history fix for the accepted neighbours, as the engine does.
//
// Which builds. Only the engine's granular_bin_no_newton is replaced, and
// only when no group is included and no pair is excluded; every other list,
// and that one otherwise, is built by the engine.
//
// COLLAPSE_NEIGHBOR_BUILD (environment): `compact` (default), `engine` (the
// engine's own build throughout), or `check` (both at every build, the
// lists, flags and histories compared element by element; a difference
// stops the run naming the grain and the neighbour). Anything else stops the
// run before it starts.
#pragma once

#include <string>
#include <vector>

#include "neighbor.h"

namespace LAMMPS_NS {

class NeighborCompactBins : public Neighbor {
 public:
  enum class Mode { compact, engine, check };
  explicit NeighborCompactBins(LAMMPS* lmp, Mode mode);
  // the mode from COLLAPSE_NEIGHBOR_BUILD (compact when unset); a value
  // that is none of the three returns false with the message in `error`
  static bool mode_from_environment(Mode& mode, std::string& error);
  ~NeighborCompactBins() override;

 protected:
  void choose_build(int index, NeighRequest* rq) override;

 private:
  void granular_bin_no_newton_compact(NeighList* list);
  void build_compact(NeighList* list);
  void check_against_engine(NeighList* list);
  bool engine_bins_read() const;

  Mode mode_;
  bigint builds_compact_ = 0, builds_checked_ = 0;
  // the compact bins: for each bin of the box, where its atoms start in
  // the arrays below (start_[b] .. start_[b + 1])
  std::vector<int> start_;
  // the atoms, bin after bin, in the engine's order within a bin
  std::vector<int> index_;
  std::vector<double> cx_, cy_, cz_, crad_;
  // each atom's compact bin; its engine bin (x, y, z); the next free place
  // of each compact bin while the atoms are placed
  std::vector<int> bin_of_, atom_bin_, next_;
  // one grain's accepted candidates: index, touching (history taken)
  std::vector<int> accepted_, touching_;
};

}  // namespace LAMMPS_NS
