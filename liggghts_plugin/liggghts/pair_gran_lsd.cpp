// SPDX-License-Identifier: GPL-2.0-or-later
#include "pair_gran_lsd.h"

#include <cmath>
#include <cstring>
#include <map>
#include <stdexcept>
#include <string>

#include "atom.h"
#include "comm.h"
#include "error.h"
#include "force.h"
#include "input.h"
#include "lammps.h"
#include "neigh_list.h"
#include "neighbor.h"
#include "update.h"
#include "engine/pair_view.h"

namespace LAMMPS_NS {

template <class Tally>
PairGranLSD<Tally>::PairGranLSD(LAMMPS* lmp) : PairGranLSDBase(lmp) {}

template <class Tally>
void PairGranLSD<Tally>::settings(int narg, char** arg) {
  collapse::contact::PairOptions o;
  try {
    o = collapse::contact::parse_pair_options("gran model lsd",
                                              collapse::contact::PairDialect::liggghts, narg, arg);
  } catch (const std::invalid_argument& ex) {
    error->all(FLERR, ex.what());
  }
  keep_history_ = o.keep_history;
  e_ = o.e;
  law_.set(o.kn, o.kt, o.e, o.mu, o.tdamp);
  law_.rolling.set(o.rolling_friction, o.rolling_damping);
  if (history_arg.empty()) {
    history_offset_ = add_history_value("shearx", "1");
    add_history_value("sheary", "1");
    add_history_value("shearz", "1");
    if (collapse::contact::pair_history_size(o) == 6) {  // the rolling spring, right after the tangential one
      add_history_value("r_torquex", "1");
      add_history_value("r_torquey", "1");
      add_history_value("r_torquez", "1");
    }
  } else if (collapse::contact::pair_history_size(o) != history_size_) {
    error->all(FLERR, "pair gran model lsd: the rolling history (rolling_friction, rolling_history) cannot be "
                      "switched on or off on an existing pair; issue pair_style none first");
  }
  history_size_ = collapse::contact::pair_history_size(o);
}

template <class Tally>
void PairGranLSD<Tally>::init_granular() {
  if (force->newton_pair) error->all(FLERR, "pair gran model lsd requires newton_pair off");
}

// The stock hooke/stiffness + tangential history hash: a restart written with
// this pair reads back as a stock pair (re-issue pair_style after read_restart).
static const int64_t kStockHookeHistoryHash = 1 | (2 << 6);

template <class Tally>
void PairGranLSD<Tally>::write_restart_settings(FILE* fp) {
  int64_t h = kStockHookeHistoryHash;
  fwrite(&h, sizeof(int64_t), 1, fp);
}

template <class Tally>
void PairGranLSD<Tally>::read_restart_settings(FILE* fp, const int, const int) {
  int64_t h = 0;
  if (comm->me == 0) {
    size_t n = fread(&h, sizeof(int64_t), 1, fp);
    (void)n;
  }
}

template <class Tally>
int64_t PairGranLSD<Tally>::hashcode() {
  // distinct from every stock variant (those use the low 30 bits)
  return (int64_t(0x4C5344) << 32) | (Tally::enabled ? 1 : 0);
}

template <class Tally>
collapse::contact::StyleTallies PairGranLSD<Tally>::local_tallies() const {
  return collapse::contact::style_tallies(tally_);
}

template <class Tally>
void PairGranLSD<Tally>::compute_force(int eflag, int vflag, int addflag) {
  (void)addflag;
  if (eflag || vflag) ev_setup(eflag, vflag);
  else evflag = vflag_fdotr = 0;

  // the loop is contact/pair_loop.hpp's; here LIGGGHTS' arrays and conventions
  collapse::contact::PairLoopView d = collapse::engine::pair_view(lmp, list, NEIGHMASK, list_owner_);
  d.mass = atom->mass;   // when the atoms have no per-atom mass
  d.type = atom->type;
  d.mass_override = fr_pair() ? mr_pair() : nullptr;   // fix rigid's masses
  d.freeze_bit = freeze_group_bit();
  d.contact_flag = listgranhistory ? listgranhistory->firstneigh : nullptr;
  d.history = listgranhistory ? listgranhistory->firstdouble : nullptr;
  d.stride = dnum();
  d.offset = history_offset_;
  d.size = history_size_;
  d.keep_history = keep_history_;
  d.lever_contact = true;
  d.apply = computeflag();
  d.update_history = d.apply && shearupdate();
  d.virial = evflag;

  if (Tally::enabled) tally_.reset_elastic();
  const int nlocal = d.nlocal, newton_pair = d.newton_pair;
  collapse::contact::pair_loop(d, law_, tally_, [&](int i, int j, const double* F, double dx, double dy, double dz) {
    ev_tally_xyz(i, j, nlocal, newton_pair, 0.0, 0.0, F[0], F[1], F[2], dx, dy, dz);
  }, loop_stats_);
}

template class PairGranLSD<collapse::contact::EnergyTally>;
template class PairGranLSD<collapse::contact::NoTally>;

// ---------------------------------------------------------------- dispatch

namespace {
Force::PairCreator g_stock_gran = nullptr;

bool args_select_lsd(LAMMPS* lmp, bool& tallies) {
  tallies = true;
  Input* in = lmp->input;
  if (!in || !in->arg || in->narg < 1) return false;
  // Called from Input::pair_style(): arg[0] is the style, the rest its args.
  if (strcmp(in->arg[0], "gran") != 0) return false;
  bool lsd = false;
  for (int i = 1; i + 1 < in->narg; ++i) {
    if (strcmp(in->arg[i], "model") == 0 && strcmp(in->arg[i + 1], "lsd") == 0) lsd = true;
    if (strcmp(in->arg[i], "tallies") == 0)
      tallies = !(strcmp(in->arg[i + 1], "off") == 0 || strcmp(in->arg[i + 1], "no") == 0);
  }
  return lsd;
}

Pair* create_gran(LAMMPS* lmp) {
  bool tallies = true;
  if (args_select_lsd(lmp, tallies)) {
    if (tallies) return new PairGranLSD<collapse::contact::EnergyTally>(lmp);
    return new PairGranLSD<collapse::contact::NoTally>(lmp);
  }
  if (!g_stock_gran) lmp->error->all(FLERR, "stock pair style gran not available");
  return g_stock_gran(lmp);
}
}  // namespace

void install_pair_gran_dispatch(LAMMPS* lmp) {
  auto& m = *lmp->force->pair_map;
  auto it = m.find("gran");
  if (it != m.end() && it->second != &create_gran) g_stock_gran = it->second;
  m["gran"] = &create_gran;
}

}  // namespace LAMMPS_NS
