// SPDX-License-Identifier: GPL-2.0-or-later
#include "neighbor_compact_bins.h"

#include <immintrin.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#include "atom.h"
#include "error.h"
#include "fix.h"
#include "fix_contact_history.h"
#include "modify.h"
#include "my_page.h"
#include "neigh_list.h"

namespace LAMMPS_NS {

NeighborCompactBins::NeighborCompactBins(LAMMPS* lmp, Mode mode) : Neighbor(lmp), mode_(mode) {}

NeighborCompactBins::~NeighborCompactBins() {
  if (mode_ != Mode::check || me != 0) return;
  const char* const fmt_line =
      "COLLAPSE_NEIGHBOR_BUILD=check: %lld neighbour builds compared with the engine's, every list, contact flag "
      "and history identical\n";
  if (screen) fprintf(screen, fmt_line, static_cast<long long>(builds_checked_));
  if (logfile) fprintf(logfile, fmt_line, static_cast<long long>(builds_checked_));
}

bool NeighborCompactBins::mode_from_environment(Mode& mode, std::string& error) {
  mode = Mode::compact;
  const char* v = std::getenv("COLLAPSE_NEIGHBOR_BUILD");
  if (!v || !*v || !std::strcmp(v, "compact")) return true;
  if (!std::strcmp(v, "engine")) mode = Mode::engine;
  else if (!std::strcmp(v, "check")) mode = Mode::check;
  else {
    error = std::string("COLLAPSE_NEIGHBOR_BUILD = '") + v + "': allowed are compact (the default), engine, check";
    return false;
  }
  return true;
}

// Whether a fix reads the engine's bins after a build: LIGGGHTS' mesh
// walls' neighbour lists (fix neighlist/mesh) do, in their pre_force.
bool NeighborCompactBins::engine_bins_read() const {
  for (int f = 0; f < modify->nfix; ++f)
    if (std::strcmp(modify->fix[f]->style, "neighlist/mesh") == 0) return true;
  return false;
}

void NeighborCompactBins::choose_build(int index, NeighRequest* rq) {
  Neighbor::choose_build(index, rq);
  if (mode_ == Mode::engine) return;
  if (pair_build[index] == &NeighborCompactBins::granular_bin_no_newton)
    pair_build[index] = static_cast<PairPtr>(&NeighborCompactBins::granular_bin_no_newton_compact);
}

void NeighborCompactBins::granular_bin_no_newton_compact(NeighList* list) {
  // what the compact build does not cover is left to the engine
  if (includegroup || exclude || !list->fix_history || !list->listgranhistory) {
    granular_bin_no_newton(list);
    return;
  }
  if (mode_ == Mode::check) {
    check_against_engine(list);
    return;
  }
  build_compact(list);
}

// The engine's granular_bin_no_newton, element for element: for each owned
// atom i in index order, for each stencil bin in the stencil's order, for
// each atom j of that bin in the engine's linked-list order, j kept when
// j > i and its distance is within the cutoff (radius sum times the contact
// distance factor, plus the skin); a kept j within the radius sum has its
// flag and history from i's partners when it is one of them, else zeros.
void NeighborCompactBins::build_compact(NeighList* list) {
  // the engine's bins are filled only for a reader of its own (a mesh
  // wall's neighbour list reads them after the build); this build bins the
  // atoms itself, in the same order (step 3)
  if (engine_bins_read()) bin_atoms();

  double** const x = atom->x;
  const double* const radius = atom->radius;
  const int* const tag = atom->tag;
  const int nlocal = atom->nlocal;
  const int nall = nlocal + atom->nghost;

  FixContactHistory* const fix_history = list->fix_history;
  NeighList* const lgh = list->listgranhistory;
  int** const first_contact_flag = lgh->firstneigh;
  double** const first_contact_hist = lgh->firstdouble;
  MyPage<int>* const ipage_contact_flag = lgh->ipage;
  MyPage<double>* const dpage_contact_hist = lgh->dpage;
  const int dnum = lgh->dnum;
  MyPage<int>* const ipage = list->ipage;
  ipage->reset();
  ipage_contact_flag->reset();
  dpage_contact_hist->reset();
  if (nall == 0) {
    list->inum = 0;
    ++builds_compact_;
    return;
  }

  // 1. each atom's bin (the engine's coord2bin, as its bin_atoms takes
  // it) and the box of bins that holds them all, padded by the stencil's
  // extent on each side; an atom outside the engine's bins: its build
  atom_bin_.resize(3 * static_cast<std::size_t>(nall));
  int bxlo = mbinx, bylo = mbiny, bzlo = mbinz, bxhi = -1, byhi = -1, bzhi = -1;
  for (int i = 0; i < nall; ++i) {
    int ex, ey, ez;
    coord2bin(x[i], ex, ey, ez);
    if (ex < 0 || ex >= mbinx || ey < 0 || ey >= mbiny || ez < 0 || ez >= mbinz) {
      granular_bin_no_newton(list);
      return;
    }
    atom_bin_[3 * i] = ex, atom_bin_[3 * i + 1] = ey, atom_bin_[3 * i + 2] = ez;
    bxlo = std::min(bxlo, ex), bylo = std::min(bylo, ey), bzlo = std::min(bzlo, ez);
    bxhi = std::max(bxhi, ex), byhi = std::max(byhi, ey), bzhi = std::max(bzhi, ez);
  }
  const int nx = bxhi - bxlo + 1 + 2 * sx, ny = byhi - bylo + 1 + 2 * sy, nz = bzhi - bzlo + 1 + 2 * sz;
  const long nbins = static_cast<long>(nx) * ny * nz;

  // 2. the stencil as runs of bins that follow each other along x (one
  // contiguous range of the compact arrays each), in the stencil's order
  struct Run {
    long offset;
    int length;
  };
  std::vector<Run> runs;
  {
    const int nstencil = list->nstencil;
    const int* const stencil = list->stencil;
    int last_dx = 0, last_dy = 0, last_dz = 0;
    for (int k = 0; k < nstencil; ++k) {
      int found = 0, fx = 0, fy = 0, fz = 0;
      for (int dz = -sz; dz <= sz; ++dz)
        for (int dy = -sy; dy <= sy; ++dy)
          for (int dx = -sx; dx <= sx; ++dx)
            if (dz * mbiny * mbinx + dy * mbinx + dx == stencil[k]) ++found, fx = dx, fy = dy, fz = dz;
      if (found != 1) {  // a stencil this build cannot read: the engine's
        granular_bin_no_newton(list);
        return;
      }
      const long offset = (static_cast<long>(fz) * ny + fy) * nx + fx;
      if (!runs.empty() && fz == last_dz && fy == last_dy && fx == last_dx + 1) ++runs.back().length;
      else runs.push_back({offset, 1});
      last_dx = fx, last_dy = fy, last_dz = fz;
    }
  }

  // 3. the atoms bin by bin, in increasing index within a bin: the order
  // of the engine's linked lists (its bin_atoms inserts from the last atom
  // to the first at each list's head), by a counting sort over the box
  start_.assign(nbins + 1, 0);
  index_.resize(nall);
  cx_.resize(nall), cy_.resize(nall), cz_.resize(nall), crad_.resize(nall);
  bin_of_.resize(nall);
  for (int i = 0; i < nall; ++i) {
    const long b = (static_cast<long>(atom_bin_[3 * i + 2] - bzlo + sz) * ny + (atom_bin_[3 * i + 1] - bylo + sy)) * nx +
                   (atom_bin_[3 * i] - bxlo + sx);
    bin_of_[i] = static_cast<int>(b);
    ++start_[b + 1];
  }
  for (long b = 0; b < nbins; ++b) start_[b + 1] += start_[b];
  next_.assign(start_.begin(), start_.end() - 1);
  for (int i = 0; i < nall; ++i) {
    const int q = next_[bin_of_[i]]++;
    index_[q] = i;
    cx_[q] = x[i][0];
    cy_[q] = x[i][1];
    cz_[q] = x[i][2];
    crad_[q] = radius[i];
  }

  // 4. each owned atom's neighbours
  const double cdf = contactDistanceFactor;
  const double skin_ = skin;
  int* const ilist = list->ilist;
  int* const numneigh = list->numneigh;
  int** const firstneigh = list->firstneigh;
  const int* const idx = index_.data();
  const double *const px = cx_.data(), *const py = cy_.data(), *const pz = cz_.data(), *const pr = crad_.data();
  const int* const st = start_.data();
  int inum = 0;
  for (int i = 0; i < nlocal; ++i) {
    const double xtmp = x[i][0], ytmp = x[i][1], ztmp = x[i][2];
    const double radi = radius[i];
    const long c = bin_of_[i];
    int n = 0;
    for (const Run& r : runs) {
      const int p0 = st[c + r.offset], p1 = st[c + r.offset + r.length];
      if (n + (p1 - p0) + 16 > static_cast<int>(accepted_.size())) {
        accepted_.resize(2 * (n + (p1 - p0)) + 64);
        touching_.resize(accepted_.size());
      }
      int* const acc = accepted_.data();
      int* const tch = touching_.data();
#ifdef __AVX512F__
      // eight candidates at a time: the same operations on each as below
      // (no contraction into FMAs), the accepted ones packed in their
      // order (a compress in registers, then a whole store: the buffer
      // has room)
      const __m512d vx = _mm512_set1_pd(xtmp), vy = _mm512_set1_pd(ytmp), vz = _mm512_set1_pd(ztmp);
      const __m512d vradi = _mm512_set1_pd(radi), vcdf = _mm512_set1_pd(cdf), vskin = _mm512_set1_pd(skin_);
      const __m256i vi = _mm256_set1_epi32(i), ones = _mm256_set1_epi32(1);
      for (int p = p0; p < p1; p += 8) {
        const __mmask8 live = p1 - p >= 8 ? 0xFF : static_cast<__mmask8>((1u << (p1 - p)) - 1u);
        const __m512d delx = _mm512_sub_pd(vx, _mm512_maskz_loadu_pd(live, px + p));
        const __m512d dely = _mm512_sub_pd(vy, _mm512_maskz_loadu_pd(live, py + p));
        const __m512d delz = _mm512_sub_pd(vz, _mm512_maskz_loadu_pd(live, pz + p));
        const __m512d rsq = _mm512_add_pd(_mm512_add_pd(_mm512_mul_pd(delx, delx), _mm512_mul_pd(dely, dely)),
                                          _mm512_mul_pd(delz, delz));
        const __m512d radsum = _mm512_mul_pd(_mm512_add_pd(vradi, _mm512_maskz_loadu_pd(live, pr + p)), vcdf);
        const __m512d cut = _mm512_add_pd(radsum, vskin);
        const __m512d cutsq = _mm512_mul_pd(cut, cut);
        const __m256i j = _mm256_maskz_loadu_epi32(live, idx + p);
        const __mmask8 keep = live & _mm512_cmp_pd_mask(rsq, cutsq, _CMP_LE_OQ) & _mm256_cmpgt_epi32_mask(j, vi);
        const __mmask8 touch = _mm512_cmp_pd_mask(rsq, _mm512_mul_pd(radsum, radsum), _CMP_LT_OQ);
        _mm256_storeu_si256(reinterpret_cast<__m256i*>(acc + n), _mm256_maskz_compress_epi32(keep, j));
        _mm256_storeu_si256(reinterpret_cast<__m256i*>(tch + n),
                            _mm256_maskz_compress_epi32(keep, _mm256_maskz_mov_epi32(touch, ones)));
        n += __builtin_popcount(keep);
      }
#else
      for (int p = p0; p < p1; ++p) {
        const int j = idx[p];
        const double delx = xtmp - px[p];
        const double dely = ytmp - py[p];
        const double delz = ztmp - pz[p];
        const double rsq = delx * delx + dely * dely + delz * delz;
        const double radsum = (radi + pr[p]) * cdf;
        const double cutsq = (radsum + skin_) * (radsum + skin_);
        acc[n] = j;
        tch[n] = rsq < radsum * radsum;
        n += (j > i) & (rsq <= cutsq);
      }
#endif
    }
    if (n > oneatom) error->one(FLERR, "Neighbor list overflow, boost neigh_modify one");
    int* const neighptr = ipage->vget();
    int* const contact_flag_ptr = ipage_contact_flag->vget();
    double* const contact_hist_ptr = dpage_contact_hist->vget();
    const int np = fix_history->n_partner(i);
    int nn = 0;
    for (int q = 0; q < n; ++q) {
      const int j = accepted_[q];
      neighptr[q] = j;
      int m = np;
      if (touching_[q]) {
        const int tj = tag[j];
        for (m = 0; m < np; ++m)
          if (fix_history->partner(i, m) == tj) break;
      }
      if (m < np) {
        contact_flag_ptr[q] = 1;
        const double* const h = fix_history->contacthistory(i, 0);
        for (int d = 0; d < dnum; ++d) contact_hist_ptr[nn++] = h[m * dnum + d];
      } else {
        contact_flag_ptr[q] = 0;
        for (int d = 0; d < dnum; ++d) contact_hist_ptr[nn++] = 0.0;
      }
    }
    ilist[inum++] = i;
    firstneigh[i] = neighptr;
    numneigh[i] = n;
    ipage->vgot(n);
    if (ipage->status()) error->one(FLERR, "Neighbor list overflow, boost neigh_modify one");
    first_contact_flag[i] = contact_flag_ptr;
    first_contact_hist[i] = contact_hist_ptr;
    ipage_contact_flag->vgot(n);
    dpage_contact_hist->vgot(nn);
  }
  list->inum = inum;
  ++builds_compact_;
}

// Both builds on the same atoms, compared: every owned atom's neighbours,
// flags and histories (the histories by their bits). The compact build's
// list is the one kept.
void NeighborCompactBins::check_against_engine(NeighList* list) {
  NeighList* const lgh = list->listgranhistory;
  const int dnum = lgh->dnum;
  granular_bin_no_newton(list);
  const int inum_e = list->inum;
  std::vector<int> ilist_e(list->ilist, list->ilist + inum_e), start_e(1, 0), neigh_e, flag_e;
  std::vector<double> hist_e;
  for (int ii = 0; ii < inum_e; ++ii) {
    const int i = list->ilist[ii], n = list->numneigh[i];
    neigh_e.insert(neigh_e.end(), list->firstneigh[i], list->firstneigh[i] + n);
    flag_e.insert(flag_e.end(), lgh->firstneigh[i], lgh->firstneigh[i] + n);
    hist_e.insert(hist_e.end(), lgh->firstdouble[i], lgh->firstdouble[i] + static_cast<long>(n) * dnum);
    start_e.push_back(static_cast<int>(neigh_e.size()));
  }
  const bigint before = builds_compact_;
  build_compact(list);
  if (builds_compact_ == before) return;  // it handed the build to the engine
  char msg[256];
  if (list->inum != inum_e) {
    snprintf(msg, sizeof msg, "COLLAPSE_NEIGHBOR_BUILD=check: %d listed atoms, the engine's build %d", list->inum,
             inum_e);
    error->one(FLERR, msg);
  }
  for (int ii = 0; ii < inum_e; ++ii) {
    const int i = list->ilist[ii];
    const int n_e = start_e[ii + 1] - start_e[ii];
    if (i != ilist_e[ii] || list->numneigh[i] != n_e) {
      snprintf(msg, sizeof msg, "COLLAPSE_NEIGHBOR_BUILD=check: atom %d (tag %d) has %d neighbours, %d in the engine's build",
               i, atom->tag[i], list->numneigh[i], n_e);
      error->one(FLERR, msg);
    }
    for (int q = 0; q < n_e; ++q) {
      const int k = start_e[ii] + q;
      bool same = list->firstneigh[i][q] == neigh_e[k] && lgh->firstneigh[i][q] == flag_e[k];
      for (int d = 0; d < dnum; ++d)
        same = same && !std::memcmp(&lgh->firstdouble[i][q * dnum + d], &hist_e[static_cast<long>(k) * dnum + d],
                                    sizeof(double));
      if (!same) {
        snprintf(msg, sizeof msg,
                 "COLLAPSE_NEIGHBOR_BUILD=check: atom %d (tag %d), neighbour %d: %d (flag %d) against the engine's %d "
                 "(flag %d), or their histories differ",
                 i, atom->tag[i], q, list->firstneigh[i][q], lgh->firstneigh[i][q], neigh_e[k], flag_e[k]);
        error->one(FLERR, msg);
      }
    }
  }
  ++builds_checked_;
}

}  // namespace LAMMPS_NS
