/* gst-lspf: the cell features' gradients, 16 pixels at a time (AVX2)
 *
 * The simd path's cell features find each patch pixel's orientation
 * sector and gradient magnitude 8 pixels at a time (Grad8 in
 * lspf-dsp-simd.cpp, where the arithmetic is explained).  Here the same
 * operations run on 16 pixels: the sector from the same exact 16-bit
 * comparisons and 16 x 16 -> 32-bit dot products, the magnitude as the
 * correctly rounded sqrt of the same exact double, so the results are
 * the reference's.  The packs and unpacks work within 128-bit lanes;
 * each is either undone by its pair (the dot products' unpack, then
 * pack) or put back in order by a permute.
 *
 * Built with -mavx2, static inline helpers only besides the entry point
 * (see lspf-dsp-hsv-avx2.c).
 *
 * SPDX-License-Identifier: LGPL-2.1-or-later
 */
#include <immintrin.h>

#include "lspf-dsp-avx2.h"
#include "lspf-dsp.h"

/* 16 int16 lanes, in order, of @p[0..15] - @q[0..15] (int32), saturated:
 * a difference past 16 bits fails the bound after. */
static inline __m256i
diff16 (const int *p, const int *q)
{
  __m256i a = _mm256_sub_epi32 (_mm256_loadu_si256 ((const __m256i *) p),
      _mm256_loadu_si256 ((const __m256i *) q));
  __m256i b = _mm256_sub_epi32 (_mm256_loadu_si256 ((const __m256i *) (p +
              8)), _mm256_loadu_si256 ((const __m256i *) (q + 8)));

  return _mm256_permute4x64_epi64 (_mm256_packs_epi32 (a, b), 0xd8);
}

/* (cos14, -sin14) of a sector edge, as the int16 pairs (ay, ax) are
 * multiplied by */
static inline __m256i
pair (int lo, int hi)
{
  return _mm256_set1_epi32 ((int) ((uint32_t) (uint16_t) hi << 16 |
          (uint16_t) lo));
}

/* 4 + the sign masks of the four dot products of the (ay, ax) pairs @p */
static inline __m256i
sector_count (__m256i p)
{
  __m256i c = _mm256_set1_epi32 (4);

  c = _mm256_add_epi32 (c, _mm256_srai_epi32 (_mm256_madd_epi16 (p,
              pair (15137, -6270)), 31));
  c = _mm256_add_epi32 (c, _mm256_srai_epi32 (_mm256_madd_epi16 (p,
              pair (6270, -15137)), 31));
  c = _mm256_add_epi32 (c, _mm256_srai_epi32 (_mm256_madd_epi16 (p,
              pair (-6270, -15137)), 31));
  return _mm256_add_epi32 (c, _mm256_srai_epi32 (_mm256_madd_epi16 (p,
              pair (-15137, -6270)), 31));
}

/* sqrt (x^2 + y^2) of 4 int32 lanes, in double */
static inline __m256d
magnitude4 (__m128i x, __m128i y)
{
  __m256d xd = _mm256_cvtepi32_pd (x), yd = _mm256_cvtepi32_pd (y);

  return _mm256_sqrt_pd (_mm256_add_pd (_mm256_mul_pd (xd, xd),
          _mm256_mul_pd (yd, yd)));
}

/* Pixels @k .. @k + 15; 0, having written nothing, where a difference is
 * past the bound. */
static inline __attribute__ ((always_inline)) int
grad16 (const int *up, const int *row, const int *down, int k, int sgn,
    int16_t * bins, double *mags)
{
  const __m256i z = _mm256_setzero_si256 (), ones = _mm256_set1_epi16 (-1);
  const __m256i lim = _mm256_set1_epi16 (1 << 14);
  __m256i dx = diff16 (row + k + 1, row + k - 1);
  __m256i dy = diff16 (down + k, up + k);
  __m256i big, flip, ax, ay, n, t;
  int h;

  /* |d| as unsigned, at least 2^14 where max (|d|, 2^14) is |d| */
  big = _mm256_or_si256 (_mm256_abs_epi16 (dx), _mm256_abs_epi16 (dy));
  if (!_mm256_testz_si256 (_mm256_cmpeq_epi16 (_mm256_max_epu16 (big, lim),
              big), ones))
    return 0;
  /* unsigned orientation: the half plane dy > 0, or dy = 0, dx >= 0 */
  flip = _mm256_or_si256 (_mm256_cmpgt_epi16 (z, dy),
      _mm256_and_si256 (_mm256_cmpeq_epi16 (dy, z), _mm256_cmpgt_epi16 (z,
              dx)));
  ax = _mm256_sub_epi16 (_mm256_xor_si256 (dx, flip), flip);
  ay = _mm256_sub_epi16 (_mm256_xor_si256 (dy, flip), flip);
  /* unpack and pack within lanes: back in order */
  n = _mm256_packs_epi32 (sector_count (_mm256_unpacklo_epi16 (ay, ax)),
      sector_count (_mm256_unpackhi_epi16 (ay, ax)));
  /* the three comparisons hold where ay >= ax, ax <= 0, ax + ay <= 0 */
  t = _mm256_add_epi16 (_mm256_xor_si256 (_mm256_cmpgt_epi16 (ax, ay), ones),
      _mm256_xor_si256 (_mm256_cmpgt_epi16 (ax, z), ones));
  t = _mm256_add_epi16 (t, _mm256_xor_si256 (_mm256_cmpgt_epi16
          (_mm256_add_epi16 (ax, ay), z), ones));
  n = _mm256_sub_epi16 (n, t);
  if (sgn)                      /* a gradient turned round: 8 more */
    n = _mm256_add_epi16 (n, _mm256_and_si256 (flip,
            _mm256_set1_epi16 (LSPF_CELL_ORIENT)));
  n = _mm256_blendv_epi8 (n, _mm256_set1_epi16 ((short) (sgn ?
              LSPF_CELL_SIGNED_ORIENT : LSPF_CELL_ORIENT)),
      _mm256_and_si256 (_mm256_cmpeq_epi16 (dx, z), _mm256_cmpeq_epi16 (dy,
              z)));
  _mm256_storeu_si256 ((__m256i *) (bins + k), n);
  for (h = 0; h < 2; h++) {
    __m128i x8 = h ? _mm256_extracti128_si256 (dx, 1)
        : _mm256_castsi256_si128 (dx);
    __m128i y8 = h ? _mm256_extracti128_si256 (dy, 1)
        : _mm256_castsi256_si128 (dy);
    __m256i x = _mm256_cvtepi16_epi32 (x8), y = _mm256_cvtepi16_epi32 (y8);
    _mm256_storeu_pd (mags + k + 8 * h,
        magnitude4 (_mm256_castsi256_si128 (x), _mm256_castsi256_si128 (y)));
    _mm256_storeu_pd (mags + k + 8 * h + 4,
        magnitude4 (_mm256_extracti128_si256 (x, 1),
            _mm256_extracti128_si256 (y, 1)));
  }
  return 1;
}

int
lspf_cell_grads_avx2 (const int *up, const int *row, const int *down,
    int n, int sgn, int16_t * bins, double *mags)
{
  int k;

  for (k = 0; k + 16 <= n; k += 16)
    if (!grad16 (up, row, down, k, sgn, bins, mags))
      break;
  return k;
}

int
lspf_finish_cells_avx2 (const double (*v)[LSPF_CELL_MAX_CHANNELS], int ncell,
    int no, double floor, double *out, int nc)
{
  const __m256d fl = _mm256_set1_pd (floor);
  int c, k;

  for (c = 0; c + 4 <= ncell; c += 4) {
    __m256d x[LSPF_CELL_MAX_CHANNELS], norm = _mm256_setzero_pd ();

    /* the sum in channel order from +0.0, as each cell's own */
    for (k = 0; k < no; k++) {
      x[k] = _mm256_setr_pd (v[c][k], v[c + 1][k], v[c + 2][k],
          v[c + 3][k]);
      norm = _mm256_add_pd (norm, _mm256_mul_pd (x[k], x[k]));
    }
    norm = _mm256_add_pd (_mm256_sqrt_pd (norm), fl);
    for (k = 0; k < no; k++)
      _mm256_storeu_pd (out + (size_t) k * nc + c, _mm256_div_pd (x[k],
              norm));
  }
  return c;
}
