// SPDX-License-Identifier: GPL-2.0-or-later
//
// LAMMPS adapter of the project's linear spring-dashpot pair (physics in
// contact/linear_spring_dashpot.hpp, arguments in contact/pair_options.hpp),
// built on LAMMPS' granular history machinery: it derives from stock
// PairGranHookeHistory (neighbour list with the `size` flag, the per-pair
// shear history kept by fix NEIGH_HISTORY, frozen and poured particles,
// cutoffs) and replaces only the arguments and the force loop.
//
//   pair_style gran/lsd kn KN kt KT e E mu MU [tdamp R] [tallies on|off]
//              [lever_arm contact|radius] [rolling_friction MU_R [rolling_damping ETA_R]]
//              [rolling_history on|off]   (contact/pair_options.hpp)
//   pair_coeff * *
//
// lever_arm: the distance from a centre to the contact point, used in the
// relative tangential velocity and the torque: `contact` (default) r - delta/2,
// as the LIGGGHTS pair (the two engines then do the same arithmetic);
// `radius` r, LAMMPS' own granular convention. tallies selects the template
// instantiation at creation (the creator reads the pair_style arguments);
// the pair writes no restart information: re-issue pair_style after
// read_restart. newton_pair on or off.
#pragma once

#include "contact/energy_budget.hpp"
#include "contact/linear_spring_dashpot.hpp"
#include "contact/pair_loop.hpp"
#include "contact/pair_options.hpp"
#include "engine/pair_view.h"
#include "pair_gran_hooke_history.h"

namespace LAMMPS_NS {

class PairGranLSDBase : public PairGranHookeHistory {
 public:
  explicit PairGranLSDBase(LAMMPS* lmp);
  void settings(int narg, char** arg) override;
  void init_style() override;
  virtual bool tallies_enabled() const = 0;
  // local (this process) tallies: friction, damping normal, damping tangential, elastic
  virtual collapse::contact::StyleTallies local_tallies() const = 0;
  const collapse::contact::LinearSpringDashpot& law() const { return law_; }

 protected:
  collapse::contact::LinearSpringDashpot law_;
  collapse::contact::PairOptions opt_;
};

template <class Tally>
class PairGranLSD : public PairGranLSDBase {
 public:
  explicit PairGranLSD(LAMMPS* lmp) : PairGranLSDBase(lmp) {}
  void compute(int eflag, int vflag) override;
  bool tallies_enabled() const override { return Tally::enabled; }
  collapse::contact::StyleTallies local_tallies() const override;

 private:
  Tally tally_;
  collapse::contact::PairLoopStats loop_stats_;  // the last pass's (contact/pair_loop.hpp)
  const long long list_owner_ = collapse::engine::next_list_owner();  // (PairLoopView::list_owner)
};

// Creator for Force::pair_map["gran/lsd"] (and the plugin): picks the
// instantiation from the `tallies` argument of the pair_style command.
Pair* create_pair_gran_lsd(LAMMPS* lmp);

}  // namespace LAMMPS_NS
