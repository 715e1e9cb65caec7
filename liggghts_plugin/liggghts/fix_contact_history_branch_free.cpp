// SPDX-License-Identifier: GPL-2.0-or-later
#include "fix_contact_history_branch_free.h"

#include <algorithm>
#include <vector>

#include "atom.h"
#include "comm.h"
#include "error.h"
#include "neigh_list.h"
#include "neighbor.h"
#include "pair.h"

namespace LAMMPS_NS {

// The engine's FixContactHistory::pre_exchange (LIGGGHTS 3.8.0), element for
// element: the partners of owned atom i are its touching neighbours j in
// list order (history h), then, for every earlier atom of the list that
// touches i and was owned at the build (j < nlocal_neigh), that atom (its
// history with the antisymmetric values negated), in the order the walk
// meets them.
void FixContactHistoryBranchFree::pre_exchange() {
  *computeflag_ = 0;
  const int nmax = atom->nmax;
  std::fill_n(npartner_, nmax, 0);
  ipage_->reset();
  dpage_->reset();

  const int* const tag = atom->tag;
  NeighList* const list = pair_gran_->list;
  const int inum = list->inum;
  const int* const ilist = list->ilist;
  const int* const numneigh = list->numneigh;
  int** const firstneigh = list->firstneigh;
  int** const first_contact_flag = list->listgranhistory->firstneigh;
  double** const firsthist = list->listgranhistory->firstdouble;
  const int nlocal_neigh = inum ? ilist[inum - 1] + 1 : 0;
  const int dnum = dnum_;

  // 1. the partner counts (a flag adds 0 or 1)
  for (int ii = 0; ii < inum; ++ii) {
    const int i = ilist[ii];
    const int* const jlist = firstneigh[i];
    const int* const flag = first_contact_flag[i];
    const int jnum = numneigh[i];
    int ci = 0;
    for (int jj = 0; jj < jnum; ++jj) {
      const int c = flag[jj] != 0;
      const int j = jlist[jj] & NEIGHMASK;
      ci += c;
      if (j < nlocal_neigh) npartner_[j] += c;
    }
    npartner_[i] += ci;
  }

  // 2. the pages, in the engine's order
  for (int ii = 0; ii < inum; ++ii) {
    const int i = ilist[ii];
    const int n = npartner_[i];
    partner_[i] = ipage_->get(n);
    contacthistory_[i] = dpage_->get(dnum * n);
    if (partner_[i] == NULL || contacthistory_[i] == NULL)
      error->one(FLERR, "Contact history overflow, boost neigh_modify one");
  }

  // 3. the partners and their histories
  std::fill_n(npartner_, nmax, 0);
  for (int ii = 0; ii < inum; ++ii) {
    const int i = ilist[ii];
    const int* const jlist = firstneigh[i];
    const int* const flag = first_contact_flag[i];
    const double* const allhist = firsthist[i];
    const int jnum = numneigh[i];
    if (static_cast<int>(touching_.size()) < jnum) touching_.resize(jnum);
    int* const t = touching_.data();
    int nt = 0;
    for (int jj = 0; jj < jnum; ++jj) {
      t[nt] = jj;
      nt += flag[jj] != 0;
    }
    for (int q = 0; q < nt; ++q) {
      const int jj = t[q];
      const double* const hist = &allhist[dnum * jj];
      const int j = jlist[jj] & NEIGHMASK;
      int m = npartner_[i];
      partner_[i][m] = tag[j];
      for (int d = 0; d < dnum; ++d) contacthistory_[i][m * dnum + d] = hist[d];
      npartner_[i]++;
      if (j < nlocal_neigh) {
        m = npartner_[j];
        partner_[j][m] = tag[i];
        for (int d = 0; d < dnum; ++d)
          contacthistory_[j][m * dnum + d] = newtonflag_[d] ? -hist[d] : hist[d];
        npartner_[j]++;
      }
    }
  }

  maxtouch_ = 0;
  const int nlocal = atom->nlocal;
  if (nlocal > 0) maxtouch_ = *std::max_element(npartner_, npartner_ + nlocal);
  comm->maxexchange_fix = std::max(comm->maxexchange_fix, (dnum + 1) * maxtouch_ + 1);
}

}  // namespace LAMMPS_NS
