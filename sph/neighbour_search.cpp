// SPDX-License-Identifier: GPL-2.0-or-later
#include "sph/neighbour_search.hpp"

#include <omp.h>

#include <algorithm>

#include "sph/thread_share.hpp"

namespace sph {

void CellLinkedSearch::size(std::size_t n, int parts) {
  cell_of_.resize(n);
  order_.resize(n);
  scratch_.reserve(std::max<std::size_t>(9 * n, 64));
  scratch_id_.reserve(n);
  pl_.lists.assign(parts, {});
  for (auto& l : pl_.lists) l.reserve(64 * (n / parts + 1));
  pl_.begin.resize(n);
  pl_.n_mat.resize(n);
  pl_.n_mirror.resize(n);
  pl_.n_wall.resize(n);
  pl_.range.resize(parts + 1);
  pl_.rows_end.resize(parts);
  pl_.split.resize(parts);
}

void CellLinkedSearch::reserve_extras(std::size_t cap) {
  ecell_of_.reserve(cap);
  eorder_.reserve(cap);
}

void CellLinkedSearch::sort_material(ParticleState& s, double cutoff) {
  const long n = static_cast<long>(s.n);
  // ---- grid over the material
  double lo[3] = {1e300, 1e300, 1e300}, hi[3] = {-1e300, -1e300, -1e300};
  for (long i = 0; i < n; ++i)
    for (int d = 0; d < 3; ++d) {
      lo[d] = std::min(lo[d], s.pos[3 * i + d]);
      hi[d] = std::max(hi[d], s.pos[3 * i + d]);
    }
  grid_.setup(lo, hi, cutoff, cutoff);
  const long nc = grid_.ncell;
  // ---- sort the material by cell (stable counting sort)
  cstart_.assign(nc + 1, 0);
  for (long i = 0; i < n; ++i) {
    int c[3] = {0, 0, 0};
    grid_.coords(&s.pos[3 * i], c);
    cell_of_[i] = static_cast<int>(grid_.index(c));
    ++cstart_[cell_of_[i] + 1];
  }
  for (long c = 0; c < nc; ++c) cstart_[c + 1] += cstart_[c];
  {
    // order_[new] = old
    std::vector<long>& fill = ecstart_;  // reuse as cursor
    fill.assign(cstart_.begin(), cstart_.end() - 1);
    for (long i = 0; i < n; ++i) order_[fill[cell_of_[i]]++] = static_cast<int>(i);
  }
  auto permute = [&](std::vector<double>& a, int comps) {
    scratch_.resize(a.size());
    for (long k = 0; k < n; ++k)
      for (int c = 0; c < comps; ++c) scratch_[k * comps + c] = a[order_[k] * comps + c];
    std::copy(scratch_.begin(), scratch_.end(), a.begin());
  };
  permute(s.pos, 3);
  permute(s.vel, 3);
  permute(s.rho, 1);
  permute(s.sig, 6);
  permute(s.eps_p, 1);
  scratch_id_.resize(n);
  for (long k = 0; k < n; ++k) scratch_id_[k] = s.id[order_[k]];
  std::copy(scratch_id_.begin(), scratch_id_.end(), s.id.begin());
  for (long i = 0; i < n; ++i) {
    int c[3] = {0, 0, 0};
    grid_.coords(&s.pos[3 * i], c);
    cell_of_[i] = static_cast<int>(grid_.index(c));
  }
}

void CellLinkedSearch::bin_extras(const ExtraParticles& ex) {
  const long nc = grid_.ncell;
  const std::size_t ne = ex.nm + ex.nw;
  ecell_of_.resize(ne);
  ecstart_.assign(nc + 1, 0);
  for (std::size_t k = 0; k < ne; ++k) {
    int c[3] = {0, 0, 0};
    if (grid_.coords(&ex.pos[3 * k], c)) {
      ecell_of_[k] = static_cast<int>(grid_.index(c));
      ++ecstart_[ecell_of_[k] + 1];
    } else {
      ecell_of_[k] = -1;
    }
  }
  for (long c = 0; c < nc; ++c) ecstart_[c + 1] += ecstart_[c];
  eorder_.resize(ecstart_[nc]);
  {
    std::vector<double>& cur = scratch_;
    cur.assign(ecstart_.begin(), ecstart_.end() - 1);
    for (std::size_t k = 0; k < ne; ++k)
      if (ecell_of_[k] >= 0) eorder_[static_cast<long>(cur[ecell_of_[k]]++)] = static_cast<int>(k);
  }
}

void CellLinkedSearch::balance_parts(long n, int parts) {
  // Part t holds the pair lists of particles [range[t], range[t+1]). An
  // even split by particle count would give part 0 the base layer with all
  // its mirror pairs (54 % of the pair work in 2 parts on the paper's a = 2
  // column), and the threads take whole parts, so the split is by estimated pair
  // work instead: a particle's candidates are the material particles of its
  // 27 cells (half of them: half lists) and the extras there. From the cell
  // counts of the current state only, so a resumed run splits the same way.
  const int T = parts;
  pl_.range[0] = 0;
  pl_.range[T] = n;
  if (T == 1) return;
  const long nc = grid_.ncell;
  const int* d = grid_.dims;
  std::vector<long>& wcell = cell_work_;
  wcell.assign(nc, 0);
  for (int z = 0; z < d[2]; ++z)
    for (int y = 0; y < d[1]; ++y)
      for (int x = 0; x < d[0]; ++x) {
        long w = 0;
        for (int z2 = std::max(z - 1, 0); z2 <= std::min(z + 1, d[2] - 1); ++z2)
          for (int y2 = std::max(y - 1, 0); y2 <= std::min(y + 1, d[1] - 1); ++y2)
            for (int x2 = std::max(x - 1, 0); x2 <= std::min(x + 1, d[0] - 1); ++x2) {
              const long c = (static_cast<long>(z2) * d[1] + y2) * d[0] + x2;
              w += (cstart_[c + 1] - cstart_[c]) + 2 * (ecstart_[c + 1] - ecstart_[c]);
            }
        wcell[(static_cast<long>(z) * d[1] + y) * d[0] + x] = w;  // twice the estimate
      }
  long total = 0;
  for (long i = 0; i < n; ++i) total += wcell[cell_of_[i]];
  long acc = 0, i = 0;
  for (int t = 1; t < T; ++t) {
    const long target = total * t / T;
    while (i < n && acc + wcell[cell_of_[i]] <= target) acc += wcell[cell_of_[i++]];
    pl_.range[t] = i;
  }
}

void CellLinkedSearch::build_lists(const ParticleState& s, const ExtraParticles& ex, double cut2, int parts,
                                   int threads) {
#pragma omp parallel num_threads(threads)
  {
    for_each_part_of_thread(parts, threads, omp_get_thread_num(), [&](int t) {
      std::vector<int>& list = pl_.lists[t];
      list.clear();
      thread_local std::vector<int> walls;
      walls.clear();
      long rows_end = pl_.range[t + 1];
      for (long i = pl_.range[t]; i < pl_.range[t + 1]; ++i) {
        int c[3] = {0, 0, 0};
        grid_.coords(&s.pos[3 * i], c);
        const double xi = s.pos[3 * i], yi = s.pos[3 * i + 1], zi = s.pos[3 * i + 2];
        pl_.begin[i] = static_cast<long>(list.size());
        int cm = 0, cg = 0;
        walls.clear();
        for (int pass = 0; pass < 2; ++pass) {
          for (int dz = -1; dz <= 1; ++dz) {
            const int z = c[2] + dz;
            if (z < 0 || z >= grid_.dims[2]) continue;
            for (int dy = -1; dy <= 1; ++dy) {
              const int y = c[1] + dy;
              if (y < 0 || y >= grid_.dims[1]) continue;
              for (int dx = -1; dx <= 1; ++dx) {
                const int x = c[0] + dx;
                if (x < 0 || x >= grid_.dims[0]) continue;
                const long cell = (static_cast<long>(z) * grid_.dims[1] + y) * grid_.dims[0] + x;
                if (pass == 0) {
                  for (long j = std::max<long>(cstart_[cell], i + 1); j < cstart_[cell + 1]; ++j) {
                    const double ax = xi - s.pos[3 * j], ay = yi - s.pos[3 * j + 1], az = zi - s.pos[3 * j + 2];
                    if (ax * ax + ay * ay + az * az < cut2) {
                      list.push_back(static_cast<int>(j));
                      rows_end = std::max(rows_end, j + 1);
                      ++cm;
                    }
                  }
                } else {
                  for (long q = ecstart_[cell]; q < ecstart_[cell + 1]; ++q) {
                    const int k = eorder_[q];
                    const double ax = xi - ex.pos[3 * k], ay = yi - ex.pos[3 * k + 1], az = zi - ex.pos[3 * k + 2];
                    if (ax * ax + ay * ay + az * az < cut2) {
                      if (static_cast<std::size_t>(k) < ex.nm) {
                        list.push_back(k);
                        ++cg;
                      } else {
                        walls.push_back(k);
                      }
                    }
                  }
                }
              }
            }
          }
        }
        pl_.n_mat[i] = cm;
        pl_.n_mirror[i] = cg;
        pl_.n_wall[i] = static_cast<int>(walls.size());
        list.insert(list.end(), walls.begin(), walls.end());
      }
      pl_.rows_end[t] = rows_end;
    });
  }
  for (int t = 0; t < parts; ++t) pl_.split[t] = t == 0 ? 0 : std::max(pl_.split[t - 1], pl_.rows_end[t - 1]);
}

}  // namespace sph
