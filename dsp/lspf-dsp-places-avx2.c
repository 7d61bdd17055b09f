/* gst-lspf: the likely places' block sums, 32 pixels at a time (AVX2)
 *
 * A global search sums the colour likelihood lik[v] of every pixel of
 * the frame over blocks (lspf_likely_places()).  The reference looks
 * each pixel's value up in the 256-entry table, two loads a pixel.
 * Here the table is read by byte shuffles, 16 entries a shuffle, and
 * only as many shuffles as the table has entries up to its last nonzero
 * one (a colour map of 48 bins: three); each band's columns are summed
 * in 16-bit lanes, then each block's columns.  Integer sums, so the
 * result is the reference's.
 *
 * Built with -mavx2, static inline helpers only besides the entry point
 * (see lspf-dsp-hsv-avx2.c).
 *
 * SPDX-License-Identifier: LGPL-2.1-or-later
 */
#include <immintrin.h>

#include "lspf-dsp-avx2.h"

/* lik[v] of 32 bytes @v, from the @ntab 16-entry tables @tab: each
 * shuffle looks up the low 4 bits, the compare keeps the lanes whose
 * high 4 bits are the table's. */
static inline __attribute__ ((always_inline)) __m256i
lookup32 (__m256i v, const __m256i * tab, const __m256i * key, const int ntab)
{
  const __m256i nibble = _mm256_set1_epi8 (0x0f);
  __m256i lo = _mm256_and_si256 (v, nibble);
  __m256i hi = _mm256_and_si256 (_mm256_srli_epi16 (v, 4), nibble);
  __m256i acc = _mm256_setzero_si256 ();
  int k;

  for (k = 0; k < ntab; k++)
    acc = _mm256_or_si256 (acc, _mm256_and_si256 (_mm256_shuffle_epi8
            (tab[k], lo), _mm256_cmpeq_epi8 (hi, key[k])));
  return acc;
}

/* The band's column sums, @ntab tables (inlined for the common counts,
 * so that the tables stay in registers). */
static inline __attribute__ ((always_inline)) int
band_cols (const uint8_t * map, int stride, int rows, int w,
    const __m256i * tab, const __m256i * key, const int ntab,
    uint16_t * cols)
{
  int x, y;

  for (y = 0; y < rows; y++) {
    const uint8_t *row = map + (size_t) y * stride;
    for (x = 0; x + 32 <= w; x += 32) {
      __m256i l = lookup32 (_mm256_loadu_si256 ((const __m256i *) (row + x)),
          tab, key, ntab);
      __m256i *c = (__m256i *) (cols + x);
      _mm256_storeu_si256 (c, _mm256_add_epi16 (_mm256_loadu_si256 (c),
              _mm256_cvtepu8_epi16 (_mm256_castsi256_si128 (l))));
      _mm256_storeu_si256 (c + 1, _mm256_add_epi16 (_mm256_loadu_si256 (c +
                  1), _mm256_cvtepu8_epi16 (_mm256_extracti128_si256 (l,
                      1))));
    }
  }
  return w & ~31;
}

int
lspf_block_sums_avx2 (const uint8_t * map, int stride, int rows, int s,
    int nb, const uint8_t * lik, uint64_t * out, uint16_t * cols)
{
  __m256i tab[16], key[16];
  int w = nb * s, ntab = 0, x, y, b, k, x0;

  if (rows > LSPF_BLOCK_SUMS_AVX2_ROWS)
    return 0;
  /* values past the last nonzero entry look up 0 in no table */
  for (k = 0; k < 256; k++)
    if (lik[k])
      ntab = k / 16 + 1;
  for (k = 0; k < ntab; k++) {
    tab[k] = _mm256_broadcastsi128_si256 (_mm_loadu_si128 ((const __m128i *)
            (lik + 16 * k)));
    key[k] = _mm256_set1_epi8 ((char) k);
  }

  for (x = 0; x < w; x++)
    cols[x] = 0;
  /* 257 rows of 255 fit 16 bits */
  if (ntab == 0)
    x0 = w;
  else if (ntab == 1)
    x0 = band_cols (map, stride, rows, w, tab, key, 1, cols);
  else if (ntab == 2)
    x0 = band_cols (map, stride, rows, w, tab, key, 2, cols);
  else if (ntab == 3)
    x0 = band_cols (map, stride, rows, w, tab, key, 3, cols);
  else if (ntab == 4)
    x0 = band_cols (map, stride, rows, w, tab, key, 4, cols);
  else
    x0 = band_cols (map, stride, rows, w, tab, key, ntab, cols);
  /* the columns past the last 32 */
  for (y = 0; y < rows && ntab > 0; y++) {
    const uint8_t *row = map + (size_t) y * stride;
    for (x = x0; x < w; x++)
      cols[x] = (uint16_t) (cols[x] + lik[row[x]]);
  }
  for (b = 0; b < nb; b++) {
    const uint16_t *c = cols + (size_t) b * s;
    uint64_t a = 0;
    for (x = 0; x < s; x++)
      a += c[x];
    out[b] = a;
  }
  return 1;
}
