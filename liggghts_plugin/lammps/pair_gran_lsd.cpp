// SPDX-License-Identifier: GPL-2.0-or-later
#include "pair_gran_lsd.h"

#include <cmath>
#include <cstring>
#include <stdexcept>
#include <string>

#include "atom.h"
#include "comm.h"
#include "error.h"
#include "fix_neigh_history.h"
#include "force.h"
#include "input.h"
#include "modify.h"
#include "neigh_list.h"
#include "update.h"
#include "engine/pair_view.h"

namespace LAMMPS_NS {

PairGranLSDBase::PairGranLSDBase(LAMMPS* lmp) : PairGranHookeHistory(lmp) {
  restartinfo = 0;  // the law's parameters come from the pair_style command
  single_enable = 0;  // the stock single() would evaluate the stock law, not this one
}

void PairGranLSDBase::settings(int narg, char** arg) {
  try {
    opt_ = collapse::contact::parse_pair_options("gran/lsd", collapse::contact::PairDialect::lammps,
                                                 narg, arg);
  } catch (const std::invalid_argument& ex) {
    error->all(FLERR, std::string(ex.what()));
  }
  if (opt_.tallies != tallies_enabled())
    error->all(FLERR, std::string("pair_style gran/lsd: tallies cannot change on an existing pair; "
                                  "issue pair_style none first"));
  law_.set(opt_.kn, opt_.kt, opt_.e, opt_.mu, opt_.tdamp);
  law_.rolling.set(opt_.rolling_friction, opt_.rolling_damping);
  if (fix_history && collapse::contact::pair_history_size(opt_) != size_history)
    error->all(FLERR, std::string("pair_style gran/lsd: the rolling history (rolling_friction, rolling_history) "
                                  "cannot be switched on or off on an existing pair; issue pair_style none first"));
  size_history = collapse::contact::pair_history_size(opt_);  // the tangential spring, then the rolling spring
  // the stock members, for what the base class still reads (cutoffs, single())
  kn = opt_.kn;
  kt = opt_.kt;
  xmu = opt_.mu;
  gamman = gammat = 0.0;
  dampflag = 0;
  limit_damping = 0;
}

void PairGranLSDBase::init_style() {
  PairGranHookeHistory::init_style();
  if (fix_rigid) error->all(FLERR, std::string("pair_style gran/lsd does not support rigid bodies"));
}

template <class Tally>
collapse::contact::StyleTallies PairGranLSD<Tally>::local_tallies() const {
  return collapse::contact::style_tallies(tally_);
}

template <class Tally>
void PairGranLSD<Tally>::compute(int eflag, int vflag) {
  ev_init(eflag, vflag);

  // the loop is contact/pair_loop.hpp's; here LAMMPS' arrays and conventions
  collapse::contact::PairLoopView d = collapse::engine::pair_view(lmp, list, NEIGHMASK, list_owner_);
  d.freeze_bit = freeze_group_bit;
  d.contact_flag = fix_history->firstflag;   // fix NEIGH_HISTORY's touch flags and values
  d.history = fix_history->firstvalue;
  d.stride = size_history;
  d.offset = 0;
  d.size = size_history;
  // (a pair apart forgets only if its touch flag is set, PairLoopView: fix
  // NEIGH_HISTORY gives every pair it does not carry over a flag of 0 and
  // zero values, so a flag of 0 means a zero history, the same state as
  // LAMMPS' own pairs reach by zeroing every apart pair's values each step;
  // +5.9 % steps/s on the paper a = 2.0 column)
  d.keep_history = false;
  d.lever_contact = opt_.lever_contact;
  d.apply = true;
  d.update_history = !update->setupflag;
  d.virial = evflag;

  if (Tally::enabled) tally_.reset_elastic();
  const int nlocal = d.nlocal, newton_pair = d.newton_pair;
  collapse::contact::pair_loop(d, law_, tally_, [&](int i, int j, const double* F, double dx, double dy, double dz) {
    ev_tally_xyz(i, j, nlocal, newton_pair, 0.0, 0.0, F[0], F[1], F[2], dx, dy, dz);
  }, loop_stats_);
  if (vflag_fdotr) virial_fdotr_compute();
}

template class PairGranLSD<collapse::contact::EnergyTally>;
template class PairGranLSD<collapse::contact::NoTally>;

Pair* create_pair_gran_lsd(LAMMPS* lmp) {
  // Called from Input::pair_style() (arg[0] the style, then its arguments)
  // or from read_restart (no arguments: tallies on, the default).
  bool tallies = true;
  Input* in = lmp->input;
  if (in && in->arg && in->narg >= 1 && !std::strcmp(in->arg[0], "gran/lsd"))
    for (int i = 1; i + 1 < in->narg; ++i)
      if (!std::strcmp(in->arg[i], "tallies"))
        tallies = !(!std::strcmp(in->arg[i + 1], "off") || !std::strcmp(in->arg[i + 1], "no"));
  if (tallies) return new PairGranLSD<collapse::contact::EnergyTally>(lmp);
  return new PairGranLSD<collapse::contact::NoTally>(lmp);
}

}  // namespace LAMMPS_NS
