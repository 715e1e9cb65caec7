// SPDX-License-Identifier: GPL-2.0-or-later
//
// LIGGGHTS glue for the project's linear spring-dashpot pair
// (physics in liggghts_plugin/contact/linear_spring_dashpot.hpp).
//
//   pair_style gran model lsd kn KN kt KT e E mu MU [tdamp R] [tallies on|off]
//              [keep_history on|off] [rolling_friction MU_R [rolling_damping ETA_R]]
//              [rolling_history on|off]   (contact/pair_options.hpp)
//   pair_coeff * *
//
// The style must be called `gran` (LIGGGHTS' contact-history fix looks the
// pair up by that exact name); the driver's creator for `gran` builds this
// class when the arguments say `model lsd` and the stock PairGranProxy
// otherwise. tdamp = gamma_t / gamma_n (default 0: no tangential dashpot).
// tallies selects the template instantiation at creation (no per-pair flag).
// keep_history on reproduces stock LIGGGHTS 3.8, which keeps the shear
// displacement of a pair that separated until the next neighbour-list build;
// default off: the spring is reset when the spheres separate (Cundall-Strack).
#pragma once

#include "contact/energy_budget.hpp"
#include "pair_gran.h"
#include "contact/linear_spring_dashpot.hpp"
#include "contact/pair_loop.hpp"
#include "contact/pair_options.hpp"
#include "engine/pair_view.h"

namespace LAMMPS_NS {

// Non-template base so fixes can read the tallies without knowing the policy.
class PairGranLSDBase : public PairGran {
 public:
  explicit PairGranLSDBase(LAMMPS* lmp) : PairGran(lmp) {}
  virtual bool tallies_enabled() const = 0;
  // local (this process) tallies: friction, damping normal, damping tangential, elastic
  virtual collapse::contact::StyleTallies local_tallies() const = 0;
  const collapse::contact::LinearSpringDashpot& law() const { return law_; }
  double restitution() const { return e_; }

 protected:
  collapse::contact::LinearSpringDashpot law_;
  double e_ = 1.0;
  bool keep_history_ = false;
  int history_offset_ = 0;
  int history_size_ = 3;  // values per contact (pair_history_size)
};

template <class Tally>
class PairGranLSD : public PairGranLSDBase {
 public:
  explicit PairGranLSD(LAMMPS* lmp);
  void settings(int narg, char** arg) override;
  void init_granular() override;
  void write_restart_settings(FILE* fp) override;
  void read_restart_settings(FILE* fp, const int major, const int minor) override;
  bool contact_match(const std::string, const std::string) override { return false; }
  int64_t hashcode() override;
  double stressStrainExponent() override { return 1.0; }
  bool tallies_enabled() const override { return Tally::enabled; }
  collapse::contact::StyleTallies local_tallies() const override;

 protected:
  void compute_force(int eflag, int vflag, int addflag) override;
  Tally tally_;
  collapse::contact::PairLoopStats loop_stats_;  // the last pass's (contact/pair_loop.hpp)
  const long long list_owner_ = collapse::engine::next_list_owner();  // (PairLoopView::list_owner)
};

// Creator for the `gran` entry of Force::pair_map: our class for `model lsd`,
// the stock creator otherwise. Install with install_pair_gran_dispatch().
void install_pair_gran_dispatch(LAMMPS* lmp);

}  // namespace LAMMPS_NS
