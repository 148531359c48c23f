/* -*- c++ -*- ----------------------------------------------------------
   PERI-SHPB: peridynamic SHPB simulation of brittle ceramics (LAMMPS plugin)

   A minimal vector of doubles for the bond loop, with three back ends chosen when the
   plugin is compiled: AVX-512 (8 lanes), AVX2 + FMA (4 lanes), and plain C++ (1 lane, any
   machine: the portable build). The bond kernels (peri_bond_kernel.h) are written once against this interface.
   Only what they need is here: loads and stores under a lane mask, gathers and scatters by
   32-bit index, arithmetic (the division is IEEE's), comparisons and an accurate reciprocal
   square root.

   rsqrt() is accurate to a few units in the last place (hardware estimate refined by
   Newton steps), not correctly rounded: results equal those of 1/sqrt(x) to round-off.
------------------------------------------------------------------------- */

#ifndef PERI_SHPB_PERI_SIMD_H
#define PERI_SHPB_PERI_SIMD_H

#include <cmath>
#include <cstdint>

#if defined(__AVX512F__) && !defined(PERI_SHPB_SIMD_SCALAR) && !defined(PERI_SHPB_SIMD_AVX2)
#define PERI_SHPB_SIMD_AVX512 1
#include <immintrin.h>
#elif defined(__AVX2__) && defined(__FMA__) && !defined(PERI_SHPB_SIMD_SCALAR)
#undef PERI_SHPB_SIMD_AVX2
#define PERI_SHPB_SIMD_AVX2 1
#include <immintrin.h>
#else
#undef PERI_SHPB_SIMD_SCALAR
#define PERI_SHPB_SIMD_SCALAR 1
#endif

namespace PeriShpb {
namespace simd {

#if defined(PERI_SHPB_SIMD_AVX512)

  constexpr int WIDTH = 8;
  inline const char *name()
  {
    return "AVX-512 (8 doubles)";
  }

  struct Mask {
    __mmask8 m;
    static Mask from_bits(unsigned bits) { return {(__mmask8) bits}; }
    unsigned bits() const { return (unsigned) m; }
  };
  inline Mask operator&(Mask a, Mask b)
  {
    return {(__mmask8) (a.m & b.m)};
  }
  inline Mask operator|(Mask a, Mask b)
  {
    return {(__mmask8) (a.m | b.m)};
  }
  inline Mask andnot(Mask a, Mask b)
  {
    return {(__mmask8) (a.m & ~b.m)};
  }    // a and not b
  // the lanes of m whose index is below n
  inline Mask index_below(Mask m, const int *index, int n)
  {
    const __m256i idx = _mm256_maskz_loadu_epi32(m.m, index);
    return {_mm256_mask_cmplt_epi32_mask(m.m, idx, _mm256_set1_epi32(n))};
  }
  inline bool any(Mask a)
  {
    return a.m != 0;
  }

  struct Vec {
    __m512d v;
    static Vec zero() { return {_mm512_setzero_pd()}; }
    static Vec set1(double a) { return {_mm512_set1_pd(a)}; }
    static Vec load(const double *p) { return {_mm512_loadu_pd(p)}; }
    // lanes outside the mask read as 0 (and are not touched in memory)
    static Vec load(Mask m, const double *p) { return {_mm512_maskz_loadu_pd(m.m, p)}; }
    static Vec load(Mask m, const float *p)
    {
      return {_mm512_cvtps_pd(_mm256_maskz_loadu_ps(m.m, p))};
    }
    static Vec gather(Mask m, const double *base, const int *index)
    {
      const __m256i idx = _mm256_maskz_loadu_epi32(m.m, index);
      return {_mm512_mask_i32gather_pd(_mm512_setzero_pd(), m.m, idx, base, 8)};
    }
    void store(Mask m, double *p) const { _mm512_mask_storeu_pd(p, m.m, v); }
    // index must hold distinct values in the lanes of m
    void scatter(Mask m, double *base, const int *index) const
    {
      const __m256i idx = _mm256_maskz_loadu_epi32(m.m, index);
      _mm512_mask_i32scatter_pd(base, m.m, idx, v, 8);
    }
    double lane(int l) const
    {
      alignas(64) double t[WIDTH];
      _mm512_store_pd(t, v);
      return t[l];
    }
  };
  inline Vec operator+(Vec a, Vec b)
  {
    return {_mm512_add_pd(a.v, b.v)};
  }
  inline Vec operator-(Vec a, Vec b)
  {
    return {_mm512_sub_pd(a.v, b.v)};
  }
  inline Vec operator*(Vec a, Vec b)
  {
    return {_mm512_mul_pd(a.v, b.v)};
  }
  inline Vec operator/(Vec a, Vec b)
  {
    return {_mm512_div_pd(a.v, b.v)};
  }
  inline Vec fma(Vec a, Vec b, Vec c)
  {
    return {_mm512_fmadd_pd(a.v, b.v, c.v)};
  }    // a b + c
  inline Vec fnma(Vec a, Vec b, Vec c)
  {
    return {_mm512_fnmadd_pd(a.v, b.v, c.v)};
  }    // c - a b
  inline Vec max(Vec a, Vec b)
  {
    return {_mm512_max_pd(a.v, b.v)};
  }
  inline Vec min(Vec a, Vec b)
  {
    return {_mm512_min_pd(a.v, b.v)};
  }
  inline Vec abs(Vec a)
  {
    return {_mm512_abs_pd(a.v)};
  }
  inline Mask operator>(Vec a, Vec b)
  {
    return {_mm512_cmp_pd_mask(a.v, b.v, _CMP_GT_OQ)};
  }
  inline Mask operator<(Vec a, Vec b)
  {
    return {_mm512_cmp_pd_mask(a.v, b.v, _CMP_LT_OQ)};
  }
  // m ? a : b
  inline Vec select(Mask m, Vec a, Vec b)
  {
    return {_mm512_mask_blend_pd(m.m, b.v, a.v)};
  }
  // 14-bit estimate y, then one step of 4th order: with e = 1 - x y^2,
  // 1/sqrt(x) = y (1 - e)^(-1/2) = y (1 + e/2 + 3e^2/8 + 5e^3/16 + O(e^4)), |e| <= 2^-13
  inline Vec rsqrt(Vec x)
  {
    const __m512d y = _mm512_rsqrt14_pd(x.v);
    const __m512d e = _mm512_fnmadd_pd(x.v, _mm512_mul_pd(y, y), _mm512_set1_pd(1.0));
    __m512d p = _mm512_fmadd_pd(e, _mm512_set1_pd(5.0 / 16.0), _mm512_set1_pd(3.0 / 8.0));
    p = _mm512_fmadd_pd(e, p, _mm512_set1_pd(0.5));
    return {_mm512_fmadd_pd(_mm512_mul_pd(y, e), p, y)};
  }

#elif defined(PERI_SHPB_SIMD_AVX2)

  constexpr int WIDTH = 4;
  inline const char *name()
  {
    return "AVX2 (4 doubles)";
  }

  struct Mask {
    __m256d m;    // all-ones lanes
    static Mask from_bits(unsigned bits)
    {
      const __m256i bit = _mm256_set_epi64x(8, 4, 2, 1);
      const __m256i sel = _mm256_and_si256(_mm256_set1_epi64x((long long) bits), bit);
      return {_mm256_castsi256_pd(_mm256_cmpeq_epi64(sel, bit))};
    }
    unsigned bits() const { return (unsigned) _mm256_movemask_pd(m); }
  };
  inline Mask operator&(Mask a, Mask b)
  {
    return {_mm256_and_pd(a.m, b.m)};
  }
  inline Mask operator|(Mask a, Mask b)
  {
    return {_mm256_or_pd(a.m, b.m)};
  }
  inline Mask andnot(Mask a, Mask b)
  {
    return {_mm256_andnot_pd(b.m, a.m)};
  }
  inline Mask index_below(Mask m, const int *index, int n)
  {
    const __m128i idx = _mm_loadu_si128((const __m128i *) index);
    const __m256i below = _mm256_cvtepi32_epi64(_mm_cmplt_epi32(idx, _mm_set1_epi32(n)));
    return {_mm256_and_pd(m.m, _mm256_castsi256_pd(below))};
  }
  inline bool any(Mask a)
  {
    return _mm256_movemask_pd(a.m) != 0;
  }

  struct Vec {
    __m256d v;
    static Vec zero() { return {_mm256_setzero_pd()}; }
    static Vec set1(double a) { return {_mm256_set1_pd(a)}; }
    static Vec load(const double *p) { return {_mm256_loadu_pd(p)}; }
    static Vec load(Mask m, const double *p)
    {
      return {_mm256_maskload_pd(p, _mm256_castpd_si256(m.m))};
    }
    static Vec load(Mask m, const float *p)
    {
      const __m128i m32 = _mm256_castsi256_si128(_mm256_permutevar8x32_epi32(
          _mm256_castpd_si256(m.m), _mm256_set_epi32(7, 5, 3, 1, 6, 4, 2, 0)));
      return {_mm256_cvtps_pd(_mm_maskload_ps(p, m32))};
    }
    static Vec gather(Mask m, const double *base, const int *index)
    {
      const __m128i m32 = _mm256_castsi256_si128(_mm256_permutevar8x32_epi32(
          _mm256_castpd_si256(m.m), _mm256_set_epi32(7, 5, 3, 1, 6, 4, 2, 0)));
      const __m128i idx = _mm_maskload_epi32(index, m32);
      return {_mm256_mask_i32gather_pd(_mm256_setzero_pd(), base, idx, m.m, 8)};
    }
    void store(Mask m, double *p) const { _mm256_maskstore_pd(p, _mm256_castpd_si256(m.m), v); }
    void scatter(Mask m, double *base, const int *index) const
    {
      alignas(32) double t[WIDTH];
      _mm256_store_pd(t, v);
      const unsigned bits = m.bits();
      for (int l = 0; l < WIDTH; l++)
        if (bits & (1u << l)) base[index[l]] = t[l];
    }
    double lane(int l) const
    {
      alignas(32) double t[WIDTH];
      _mm256_store_pd(t, v);
      return t[l];
    }
  };
  inline Vec operator+(Vec a, Vec b)
  {
    return {_mm256_add_pd(a.v, b.v)};
  }
  inline Vec operator-(Vec a, Vec b)
  {
    return {_mm256_sub_pd(a.v, b.v)};
  }
  inline Vec operator*(Vec a, Vec b)
  {
    return {_mm256_mul_pd(a.v, b.v)};
  }
  inline Vec operator/(Vec a, Vec b)
  {
    return {_mm256_div_pd(a.v, b.v)};
  }
  inline Vec fma(Vec a, Vec b, Vec c)
  {
    return {_mm256_fmadd_pd(a.v, b.v, c.v)};
  }
  inline Vec fnma(Vec a, Vec b, Vec c)
  {
    return {_mm256_fnmadd_pd(a.v, b.v, c.v)};
  }
  inline Vec max(Vec a, Vec b)
  {
    return {_mm256_max_pd(a.v, b.v)};
  }
  inline Vec min(Vec a, Vec b)
  {
    return {_mm256_min_pd(a.v, b.v)};
  }
  inline Vec abs(Vec a)
  {
    return {_mm256_andnot_pd(_mm256_set1_pd(-0.0), a.v)};
  }
  inline Mask operator>(Vec a, Vec b)
  {
    return {_mm256_cmp_pd(a.v, b.v, _CMP_GT_OQ)};
  }
  inline Mask operator<(Vec a, Vec b)
  {
    return {_mm256_cmp_pd(a.v, b.v, _CMP_LT_OQ)};
  }
  inline Vec select(Mask m, Vec a, Vec b)
  {
    return {_mm256_blendv_pd(b.v, a.v, m.m)};
  }
  // single-precision estimate (12 bits, exponent range of a float), three Newton steps
  inline Vec rsqrt(Vec x)
  {
    const __m256d three_halves = _mm256_set1_pd(1.5);
    const __m256d half_x = _mm256_mul_pd(_mm256_set1_pd(0.5), x.v);
    __m256d y = _mm256_cvtps_pd(_mm_rsqrt_ps(_mm256_cvtpd_ps(x.v)));
    for (int k = 0; k < 3; k++)
      y = _mm256_mul_pd(y, _mm256_fnmadd_pd(_mm256_mul_pd(half_x, y), y, three_halves));
    return {y};
  }

#else

  // plain C++, one lane: any machine (the portable build)
  constexpr int WIDTH = 1;
  inline const char *name()
  {
    return "portable C++ (1 double)";
  }

  struct Mask {
    bool m;
    static Mask from_bits(unsigned bits) { return {(bits & 1u) != 0}; }
    unsigned bits() const { return m ? 1u : 0u; }
  };
  inline Mask operator&(Mask a, Mask b)
  {
    return {a.m && b.m};
  }
  inline Mask operator|(Mask a, Mask b)
  {
    return {a.m || b.m};
  }
  inline Mask andnot(Mask a, Mask b)
  {
    return {a.m && !b.m};
  }
  inline Mask index_below(Mask m, const int *index, int n)
  {
    return {m.m && *index < n};
  }
  inline bool any(Mask a)
  {
    return a.m;
  }

  struct Vec {
    double v;
    static Vec zero() { return {0.0}; }
    static Vec set1(double a) { return {a}; }
    static Vec load(const double *p) { return {*p}; }
    static Vec load(Mask m, const double *p) { return {m.m ? *p : 0.0}; }
    static Vec load(Mask m, const float *p) { return {m.m ? (double) *p : 0.0}; }
    static Vec gather(Mask m, const double *base, const int *index)
    {
      return {m.m ? base[*index] : 0.0};
    }
    void store(Mask m, double *p) const
    {
      if (m.m) *p = v;
    }
    void scatter(Mask m, double *base, const int *index) const
    {
      if (m.m) base[*index] = v;
    }
    double lane(int) const { return v; }
  };
  inline Vec operator+(Vec a, Vec b)
  {
    return {a.v + b.v};
  }
  inline Vec operator-(Vec a, Vec b)
  {
    return {a.v - b.v};
  }
  inline Vec operator*(Vec a, Vec b)
  {
    return {a.v * b.v};
  }
  inline Vec operator/(Vec a, Vec b)
  {
    return {a.v / b.v};
  }
  inline Vec fma(Vec a, Vec b, Vec c)
  {
    return {a.v * b.v + c.v};
  }
  inline Vec fnma(Vec a, Vec b, Vec c)
  {
    return {c.v - a.v * b.v};
  }
  inline Vec max(Vec a, Vec b)
  {
    return {a.v > b.v ? a.v : b.v};
  }
  inline Vec min(Vec a, Vec b)
  {
    return {a.v < b.v ? a.v : b.v};
  }
  inline Vec abs(Vec a)
  {
    return {std::fabs(a.v)};
  }
  inline Mask operator>(Vec a, Vec b)
  {
    return {a.v > b.v};
  }
  inline Mask operator<(Vec a, Vec b)
  {
    return {a.v < b.v};
  }
  inline Vec select(Mask m, Vec a, Vec b)
  {
    return {m.m ? a.v : b.v};
  }
  inline Vec rsqrt(Vec x)
  {
    return {1.0 / std::sqrt(x.v)};
  }

#endif

  // found by argument-dependent lookup from the templates of peri_pmb_kernels.h
  inline Vec mul_add(Vec a, Vec b, Vec c)
  {
    return fma(a, b, c);
  }

  // the mask of the first n lanes
  inline Mask first_lanes(int n)
  {
    return Mask::from_bits(n >= WIDTH ? (1u << WIDTH) - 1u : (1u << n) - 1u);
  }

}    // namespace simd
}    // namespace PeriShpb

#endif
