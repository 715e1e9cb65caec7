// SPDX-License-Identifier: GPL-2.0-or-later
//
// A neighbour's data as the vectorised material pair loop reads it
// (material_interaction_Bui2008.hpp, pass 1b): one record of kRecord doubles
// per material particle, 64-byte aligned (two cache lines), written once per
// stage (pair_loop.cpp, prepare), so that a block of neighbours is loaded as
// whole records and transposed into columns, one per quantity with a lane
// per neighbour (gather_columns), instead of element by element from five
// arrays (14 scalar loads and as many inserts a lane). The values are
// copied, not computed: the pair terms are the same to the bit.
// Measured on the paper a = 2.0 column (sph_bench, 300 steps, alternating,
// 2026-12-24): one thread 1.979 - 1.987 s -> 1.733 - 1.748 s (-12 %), two
// threads 1.164 - 1.174 s -> 1.046 - 1.051 s (-10 %); 1 500 steps of the
// column equal to the bit (26 datasets). The wall pairs read the same way
// (a 12-value record of the wall particles) were not faster (1.744 s), nor
// was pass 1 reading the positions from the records (1.745 s): both left
// as they are.
#pragma once

#include <cstddef>
#include <cstdlib>
#include <new>
#include <vector>

#if defined(__AVX512F__)
#include <immintrin.h>
#endif

namespace sph {

constexpr int kRecord = 16;

// The material record: position, density, velocity, 1/rho, sigma/rho^2
// (Voigt order), two unused doubles.
struct MaterialRecord {
  enum : int { x = 0, rho = 3, v = 4, inv_rho = 7, sr2 = 8, used = 14 };
  static void write(double* rec, const double* x3, double rho_, const double* v3, double inv_rho_,
                    const double* sr2_6) {
    for (int d = 0; d < 3; ++d) {
      rec[x + d] = x3[d];
      rec[v + d] = v3[d];
    }
    rec[rho] = rho_;
    rec[inv_rho] = inv_rho_;
    for (int c = 0; c < 6; ++c) rec[sr2 + c] = sr2_6[c];
  }
};

// 64-byte aligned storage for the records.
template <class T>
struct Aligned64 {
  using value_type = T;
  Aligned64() = default;
  template <class U>
  Aligned64(const Aligned64<U>&) {}
  T* allocate(std::size_t n) {
    void* p = std::aligned_alloc(64, (n * sizeof(T) + 63) / 64 * 64);
    if (!p) throw std::bad_alloc();
    return static_cast<T*>(p);
  }
  void deallocate(T* p, std::size_t) { std::free(p); }
  template <class U>
  bool operator==(const Aligned64<U>&) const { return true; }
  template <class U>
  bool operator!=(const Aligned64<U>&) const { return false; }
};
using RecordVector = std::vector<double, Aligned64<double>>;

// out[c * stride + k] = rec[kRecord * (jj[k] - base) + c] for c < C and k < n (n a
// multiple of 8; out 64-byte aligned, stride a multiple of 8). With
// AVX-512, eight records at a time, as two 8 x 8 transposes in registers
// (24 shuffles each); otherwise element by element. The same values on
// either path (tests/sph/test_methods.cpp).
template <int C>
[[gnu::always_inline]] inline void gather_columns(const double* rec, const int* jj, int base, int n, double* out,
                                                  int stride) {
  static_assert(C > 0 && C <= kRecord, "columns of one record");
#if defined(__AVX512F__)
// (GCC 12 warns that the intrinsics' own undefined pass-through operand may
// be used uninitialized: a false positive of -Wmaybe-uninitialized)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
  for (int k0 = 0; k0 < n; k0 += 8) {
    for (int half = 0; half < (C > 8 ? 2 : 1); ++half) {
      __m512d r[8];
      for (int q = 0; q < 8; ++q) r[q] = _mm512_load_pd(rec + kRecord * (jj[k0 + q] - base) + 8 * half);
      // 8 x 8 transpose: pairs within 128-bit lanes, then 2 x 2 blocks,
      // then the 256-bit halves
      __m512d t[8], u[8];
      for (int q = 0; q < 4; ++q) {
        t[2 * q] = _mm512_unpacklo_pd(r[2 * q], r[2 * q + 1]);
        t[2 * q + 1] = _mm512_unpackhi_pd(r[2 * q], r[2 * q + 1]);
      }
      const __m512i lo = _mm512_set_epi64(13, 12, 5, 4, 9, 8, 1, 0);
      const __m512i hi = _mm512_set_epi64(15, 14, 7, 6, 11, 10, 3, 2);
      // u[0]: elements 0 | 4 of rows 0-3; u[1]: 2 | 6; u[2]: 1 | 5; u[3]: 3 | 7
      // (rows 4-7 in u[4..7])
      for (int g = 0; g < 2; ++g) {
        u[4 * g + 0] = _mm512_permutex2var_pd(t[4 * g + 0], lo, t[4 * g + 2]);
        u[4 * g + 1] = _mm512_permutex2var_pd(t[4 * g + 0], hi, t[4 * g + 2]);
        u[4 * g + 2] = _mm512_permutex2var_pd(t[4 * g + 1], lo, t[4 * g + 3]);
        u[4 * g + 3] = _mm512_permutex2var_pd(t[4 * g + 1], hi, t[4 * g + 3]);
      }
      const int e_of[4][2] = {{0, 4}, {2, 6}, {1, 5}, {3, 7}};
      for (int q = 0; q < 4; ++q) {
        const int e0 = 8 * half + e_of[q][0], e1 = 8 * half + e_of[q][1];
        if (e0 < C) _mm512_store_pd(out + e0 * stride + k0, _mm512_shuffle_f64x2(u[q], u[q + 4], 0x44));
        if (e1 < C) _mm512_store_pd(out + e1 * stride + k0, _mm512_shuffle_f64x2(u[q], u[q + 4], 0xEE));
      }
    }
  }
#pragma GCC diagnostic pop
#else
  for (int k = 0; k < n; ++k)
    for (int c = 0; c < C; ++c) out[c * stride + k] = rec[kRecord * (jj[k] - base) + c];
#endif
}

}  // namespace sph
