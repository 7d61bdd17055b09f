/* gst-lspf: packed RGB to colour bins, 32 pixels at a time (AVX2)
 *
 * The simd path's bin map converts RGB to HSV and bins it.  Here both
 * stay in registers, 32 pixels at a time, and OpenCV's two division
 * tables are computed by float divisions (exact, see div_round) rather
 * than read: cvtColor and the binning pass after it take more than
 * twice the time (docs/benchmarks.md, "The bin map's HSV and the places'
 * block sums in AVX2").  The arithmetic is lspf_rgb_to_hsv()'s and
 * lspf_hsv_to_bin()'s, so the bins are the same.
 *
 * The lspf-dsp-*-avx2.c files alone are compiled with -mavx2;
 * each holds only static inline helpers besides its entry point, so that
 * no AVX2 code can stand in for a function of another file; they are
 * called only where the CPU has AVX2.
 *
 * SPDX-License-Identifier: LGPL-2.1-or-later
 */
#include <immintrin.h>
#include <string.h>

#include "lspf-dsp-avx2.h"
#include "lspf-dsp-pixel.h"

/* The shuffles that gather channel c of 16 pixels of 3 (4) bytes each
 * from 3 (4) 16-byte registers k: pixel i's byte scn i + c lies in
 * register (scn i + c) / 16 at (scn i + c) % 16, so MASKS[c][k][i] is
 * scn i + c - 16 k where that is 0-15, and Z (0x80: a zero lane) where
 * the byte is in another register.  Tables, not made a row at a time:
 * a tracked frame's rows are short. */
#define Z -128
static const int8_t MASKS3[3][3][16] __attribute__ ((aligned (16))) = {
  {
    {0, 3, 6, 9, 12, 15, Z, Z, Z, Z, Z, Z, Z, Z, Z, Z},
    {Z, Z, Z, Z, Z, Z, 2, 5, 8, 11, 14, Z, Z, Z, Z, Z},
    {Z, Z, Z, Z, Z, Z, Z, Z, Z, Z, Z, 1, 4, 7, 10, 13},
  },
  {
    {1, 4, 7, 10, 13, Z, Z, Z, Z, Z, Z, Z, Z, Z, Z, Z},
    {Z, Z, Z, Z, Z, 0, 3, 6, 9, 12, 15, Z, Z, Z, Z, Z},
    {Z, Z, Z, Z, Z, Z, Z, Z, Z, Z, Z, 2, 5, 8, 11, 14},
  },
  {
    {2, 5, 8, 11, 14, Z, Z, Z, Z, Z, Z, Z, Z, Z, Z, Z},
    {Z, Z, Z, Z, Z, 1, 4, 7, 10, 13, Z, Z, Z, Z, Z, Z},
    {Z, Z, Z, Z, Z, Z, Z, Z, Z, Z, 0, 3, 6, 9, 12, 15},
  },
};

static const int8_t MASKS4[3][4][16] __attribute__ ((aligned (16))) = {
  {
    {0, 4, 8, 12, Z, Z, Z, Z, Z, Z, Z, Z, Z, Z, Z, Z},
    {Z, Z, Z, Z, 0, 4, 8, 12, Z, Z, Z, Z, Z, Z, Z, Z},
    {Z, Z, Z, Z, Z, Z, Z, Z, 0, 4, 8, 12, Z, Z, Z, Z},
    {Z, Z, Z, Z, Z, Z, Z, Z, Z, Z, Z, Z, 0, 4, 8, 12},
  },
  {
    {1, 5, 9, 13, Z, Z, Z, Z, Z, Z, Z, Z, Z, Z, Z, Z},
    {Z, Z, Z, Z, 1, 5, 9, 13, Z, Z, Z, Z, Z, Z, Z, Z},
    {Z, Z, Z, Z, Z, Z, Z, Z, 1, 5, 9, 13, Z, Z, Z, Z},
    {Z, Z, Z, Z, Z, Z, Z, Z, Z, Z, Z, Z, 1, 5, 9, 13},
  },
  {
    {2, 6, 10, 14, Z, Z, Z, Z, Z, Z, Z, Z, Z, Z, Z, Z},
    {Z, Z, Z, Z, 2, 6, 10, 14, Z, Z, Z, Z, Z, Z, Z, Z},
    {Z, Z, Z, Z, Z, Z, Z, Z, 2, 6, 10, 14, Z, Z, Z, Z},
    {Z, Z, Z, Z, Z, Z, Z, Z, Z, Z, Z, Z, 2, 6, 10, 14},
  },
};
#undef Z

static inline __attribute__ ((always_inline)) __m128i
channel16 (const __m128i * in, const int scn, const int8_t (*mask)[16])
{
  __m128i acc = _mm_shuffle_epi8 (in[0],
      _mm_load_si128 ((const __m128i *) mask[0]));
  int k;

  for (k = 1; k < scn; k++)
    acc = _mm_or_si128 (acc, _mm_shuffle_epi8 (in[k],
            _mm_load_si128 ((const __m128i *) mask[k])));
  return acc;
}

/* Channels 0, 1, 2 of 16 pixels at @px. */
static inline __attribute__ ((always_inline)) void
load16 (const uint8_t * px, const int scn, __m128i * c0, __m128i * c1,
    __m128i * c2)
{
  __m128i in[4];
  int k;

  for (k = 0; k < scn; k++)
    in[k] = _mm_loadu_si128 ((const __m128i *) (px + 16 * k));
  if (scn == 3) {
    *c0 = channel16 (in, 3, MASKS3[0]);
    *c1 = channel16 (in, 3, MASKS3[1]);
    *c2 = channel16 (in, 3, MASKS3[2]);
  } else {
    *c0 = channel16 (in, 4, MASKS4[0]);
    *c1 = channel16 (in, 4, MASKS4[1]);
    *c2 = channel16 (in, 4, MASKS4[2]);
  }
}

/* 16 int16 lanes of two registers of 8 int32 (in order), and 32 bytes of
 * two registers of 16 int16: the packs work per 128-bit lane, the
 * permutes put the halves back in order. */
static inline __m256i
pack32to16 (__m256i a, __m256i b)
{
  return _mm256_permute4x64_epi64 (_mm256_packs_epi32 (a, b), 0xd8);
}

static inline __m256i
pack16to8 (__m256i a, __m256i b)
{
  return _mm256_permute4x64_epi64 (_mm256_packus_epi16 (a, b), 0xd8);
}

/* round (@num / x) of 8 int32 lanes x in 1..255, exactly, for @num =
 * (180 << 12) / 6 and 255 << 12 (OpenCV's tables, lspf_hdiv_table180
 * and lspf_sdiv_table): each exact quotient lies at least 1 / (2 x)
 * from a half, and the float one, within a unit in its last place
 * whatever the rounding mode (@num < 2^20), at most 2^-3 / x from it,
 * so both round alike (the dsp tests compare all 2^24 colours).
 * Divisions cost less here than gathers from the tables. */
static inline __m256i
div_round (float num, __m256i x)
{
  __m256 q = _mm256_div_ps (_mm256_set1_ps (num), _mm256_cvtepi32_ps (x));

  return _mm256_cvttps_epi32 (_mm256_round_ps (q, _MM_FROUND_TO_NEAREST_INT
          | _MM_FROUND_NO_EXC));
}

/* 8 pixels' H and S, as int32, from their h' numerator, d and v (int32
 * lanes): floor ((h' hdiv[d] + 2048) / 4096), + 180 if negative (the
 * arithmetic shift floors); (d sdiv[v] + 2048) >> 12.  Where d or v is
 * 0, h' and d are 0 and the divisor is taken as 1 (no division by 0). */
static inline void
hs8 (__m256i hn, __m256i d, __m256i v, __m256i * h, __m256i * s)
{
  const __m256i half = _mm256_set1_epi32 (1 << (HSV_SHIFT - 1));
  const __m256i one = _mm256_set1_epi32 (1);
  __m256i hd = div_round ((float) ((180 << HSV_SHIFT) / 6),
      _mm256_max_epi32 (d, one));
  __m256i sd = div_round ((float) (255 << HSV_SHIFT),
      _mm256_max_epi32 (v, one));
  __m256i hh = _mm256_srai_epi32 (_mm256_add_epi32 (_mm256_mullo_epi32 (hn,
              hd), half), HSV_SHIFT);

  *h = _mm256_add_epi32 (hh, _mm256_and_si256 (_mm256_set1_epi32 (180),
          _mm256_cmpgt_epi32 (_mm256_setzero_si256 (), hh)));
  *s = _mm256_srai_epi32 (_mm256_add_epi32 (_mm256_mullo_epi32 (d, sd),
          half), HSV_SHIFT);
}

/* The bins of 16 pixels (int16 lanes h, s, v): as Binner::bins16. */
static inline __m256i
bins16 (const LspfHsvBins * b, __m256i h, __m256i s, __m256i v)
{
  const __m256i hb = _mm256_set1_epi16 ((short) b->h_bins);
  const __m256i sb = _mm256_set1_epi16 ((short) b->s_bins);
  const __m256i vb = _mm256_set1_epi16 ((short) b->v_bins);
  /* h h_bins / 180 = ((h h_bins) >> 2) / 45, y / 45 = (y 1457) >> 16
   * for y <= 1432 */
  __m256i hq = _mm256_mulhi_epu16 (_mm256_srli_epi16 (_mm256_mullo_epi16 (h,
              hb), 2), _mm256_set1_epi16 (1457));
  __m256i chroma = _mm256_add_epi16 (_mm256_mullo_epi16 (hq, sb),
      _mm256_srli_epi16 (_mm256_mullo_epi16 (s, sb), 8));
  __m256i grey = _mm256_add_epi16 (_mm256_set1_epi16 ((short) b->grey_base),
      _mm256_srli_epi16 (_mm256_mullo_epi16 (v, vb), 8));
  /* 16-bit lanes of 0..255 compare as signed */
  __m256i is_grey = _mm256_or_si256 (_mm256_cmpgt_epi16 (_mm256_set1_epi16
          ((short) b->s_min), s), _mm256_cmpgt_epi16 (_mm256_set1_epi16
          ((short) b->v_min), v));

  return _mm256_blendv_epi8 (chroma, grey, is_grey);
}

/* The bins of 16 pixels, as int16 lanes, from their R, G, B bytes. */
static inline __attribute__ ((always_inline)) __m256i
bins_of16 (const LspfHsvBins * b, __m128i r, __m128i g, __m128i bl)
{
  __m128i v = _mm_max_epu8 (r, _mm_max_epu8 (g, bl));
  __m128i d = _mm_sub_epi8 (v, _mm_min_epu8 (r, _mm_min_epu8 (g, bl)));
  /* OpenCV's branches: R wins ties, then G */
  __m256i is_r = _mm256_cvtepi8_epi16 (_mm_cmpeq_epi8 (v, r));
  __m256i is_g = _mm256_cvtepi8_epi16 (_mm_cmpeq_epi8 (v, g));
  __m256i r16 = _mm256_cvtepu8_epi16 (r), g16 = _mm256_cvtepu8_epi16 (g);
  __m256i b16 = _mm256_cvtepu8_epi16 (bl), d16 = _mm256_cvtepu8_epi16 (d);
  __m256i hg = _mm256_add_epi16 (_mm256_sub_epi16 (b16, r16),
      _mm256_add_epi16 (d16, d16));
  __m256i hb = _mm256_add_epi16 (_mm256_sub_epi16 (r16, g16),
      _mm256_slli_epi16 (d16, 2));
  __m256i hn = _mm256_blendv_epi8 (_mm256_blendv_epi8 (hb, hg, is_g),
      _mm256_sub_epi16 (g16, b16), is_r);
  __m256i h0, h1, s0, s1;

  hs8 (_mm256_cvtepi16_epi32 (_mm256_castsi256_si128 (hn)),
      _mm256_cvtepu8_epi32 (d), _mm256_cvtepu8_epi32 (v), &h0, &s0);
  hs8 (_mm256_cvtepi16_epi32 (_mm256_extracti128_si256 (hn, 1)),
      _mm256_cvtepu8_epi32 (_mm_srli_si128 (d, 8)),
      _mm256_cvtepu8_epi32 (_mm_srli_si128 (v, 8)), &h1, &s1);
  return bins16 (b, pack32to16 (h0, h1), pack32to16 (s0, s1),
      _mm256_cvtepu8_epi16 (v));
}

/* The loop, inlined for each @scn and @bgr so that its shuffles unroll. */
static inline __attribute__ ((always_inline)) int
bins_of (const LspfHsvBins * b, const uint8_t * px, const int scn,
    const int bgr, uint8_t * out, int w)
{
  int i;

  for (i = 0; i + 32 <= w; i += 32) {
    __m256i lo, hi;
    __m128i c0, c1, c2;

    load16 (px + (size_t) scn * i, scn, &c0, &c1, &c2);
    lo = bgr ? bins_of16 (b, c2, c1, c0) : bins_of16 (b, c0, c1, c2);
    load16 (px + (size_t) scn * (i + 16), scn, &c0, &c1, &c2);
    hi = bgr ? bins_of16 (b, c2, c1, c0) : bins_of16 (b, c0, c1, c2);
    _mm256_storeu_si256 ((__m256i *) (out + i), pack16to8 (lo, hi));
  }
  return i;
}

/* ---------------------------------------------------------------------- */
/* YUV rows: the conversion to RGB in registers too                         */

#define Z -128
/* the even and the odd bytes of a register, in its low 8 */
static const int8_t EVEN[16] __attribute__ ((aligned (16))) = {
  0, 2, 4, 6, 8, 10, 12, 14, Z, Z, Z, Z, Z, Z, Z, Z
};
static const int8_t ODD[16] __attribute__ ((aligned (16))) = {
  1, 3, 5, 7, 9, 11, 13, 15, Z, Z, Z, Z, Z, Z, Z, Z
};
/* bytes c, c + 4, c + 8, c + 12 of a register into lanes 0-3 (@lo) or
 * 4-7 (@hi): a 4:2:2 macropixel's chroma byte c of 4 macropixels */
static const int8_t QUAD[4][2][16] __attribute__ ((aligned (16))) = {
  {{0, 4, 8, 12, Z, Z, Z, Z, Z, Z, Z, Z, Z, Z, Z, Z},
      {Z, Z, Z, Z, 0, 4, 8, 12, Z, Z, Z, Z, Z, Z, Z, Z}},
  {{1, 5, 9, 13, Z, Z, Z, Z, Z, Z, Z, Z, Z, Z, Z, Z},
      {Z, Z, Z, Z, 1, 5, 9, 13, Z, Z, Z, Z, Z, Z, Z, Z}},
  {{2, 6, 10, 14, Z, Z, Z, Z, Z, Z, Z, Z, Z, Z, Z, Z},
      {Z, Z, Z, Z, 2, 6, 10, 14, Z, Z, Z, Z, Z, Z, Z, Z}},
  {{3, 7, 11, 15, Z, Z, Z, Z, Z, Z, Z, Z, Z, Z, Z, Z},
      {Z, Z, Z, Z, 3, 7, 11, 15, Z, Z, Z, Z, Z, Z, Z, Z}},
};
#undef Z

static inline __m128i
shuf (__m128i a, const int8_t * mask)
{
  return _mm_shuffle_epi8 (a, _mm_load_si128 ((const __m128i *) mask));
}

/* Y, U, V of 16 pixels from an even pixel: 16 lumas, and the 8 chroma
 * samples of their pairs in the low halves of @u, @v.  @kind's layouts
 * (lspf_yuv_bins_avx2()); reads the bytes of those pixels only. */
static inline __attribute__ ((always_inline)) void
load_yuv16 (const int kind, const uint8_t * p, const uint8_t * u,
    const uint8_t * v, __m128i * y, __m128i * cu, __m128i * cv)
{
  __m128i a, b;

  switch (kind) {
    case LSPF_YUV_ROW_PLANAR:
      *y = _mm_loadu_si128 ((const __m128i *) p);
      *cu = _mm_loadl_epi64 ((const __m128i *) u);
      *cv = _mm_loadl_epi64 ((const __m128i *) v);
      break;
    case LSPF_YUV_ROW_NV12:
    case LSPF_YUV_ROW_NV21:
      *y = _mm_loadu_si128 ((const __m128i *) p);
      a = _mm_loadu_si128 ((const __m128i *) u);
      *cu = shuf (a, kind == LSPF_YUV_ROW_NV12 ? EVEN : ODD);
      *cv = shuf (a, kind == LSPF_YUV_ROW_NV12 ? ODD : EVEN);
      break;
    default:{
      /* 4:2:2: YUYV or UYVY macropixels, 8 of them */
      const int yuy2 = kind == LSPF_YUV_ROW_YUY2;
      const int uo = yuy2 ? 1 : 0, vo = yuy2 ? 3 : 2;
      a = _mm_loadu_si128 ((const __m128i *) p);
      b = _mm_loadu_si128 ((const __m128i *) (p + 16));
      *y = _mm_unpacklo_epi64 (shuf (a, yuy2 ? EVEN : ODD),
          shuf (b, yuy2 ? EVEN : ODD));
      *cu = _mm_or_si128 (shuf (a, QUAD[uo][0]), shuf (b, QUAD[uo][1]));
      *cv = _mm_or_si128 (shuf (a, QUAD[vo][0]), shuf (b, QUAD[vo][1]));
      break;
    }
  }
}

/* One of R, G, B of 16 pixels, as bytes: (Y' + @t) >> 20 saturated to
 * 0..255 (yuv_descale: a negative sum gives 0, as the shift floors and
 * the packs saturate; every sum fits 32 bits, |Y'| + |t| < 2^30), from
 * Y' of pixels 0-7 (@y0) and 8-15 (@y1) and the 8 pairs' chroma term
 * @t, each taken by both pixels of its pair. */
static inline __m128i
rgb_channel16 (__m256i y0, __m256i y1, __m256i t)
{
  const __m256i lo = _mm256_setr_epi32 (0, 0, 1, 1, 2, 2, 3, 3);
  const __m256i hi = _mm256_setr_epi32 (4, 4, 5, 5, 6, 6, 7, 7);
  __m256i a = _mm256_srai_epi32 (_mm256_add_epi32 (y0,
          _mm256_permutevar8x32_epi32 (t, lo)), YUV_SHIFT);
  __m256i b = _mm256_srai_epi32 (_mm256_add_epi32 (y1,
          _mm256_permutevar8x32_epi32 (t, hi)), YUV_SHIFT);
  __m256i w = pack32to16 (a, b);

  return _mm_packus_epi16 (_mm256_castsi256_si128 (w),
      _mm256_extracti128_si256 (w, 1));
}

/* The bins of 16 pixels, as int16 lanes, from their Y, U, V: yuv_to_rgb_inl
 * (with @c), then bins_of16. */
static inline __attribute__ ((always_inline)) __m256i
yuv_bins_of16 (const LspfHsvBins * b, const LspfYuvCoeffs * c, __m128i y,
    __m128i cu, __m128i cv)
{
  const __m256i k128 = _mm256_set1_epi32 (128);
  const __m256i half = _mm256_set1_epi32 (YUV_HALF);
  __m128i yz = _mm_subs_epu8 (y, _mm_set1_epi8 ((char) c->y_offset));
  __m256i cy = _mm256_set1_epi32 (c->cy);
  __m256i y0 = _mm256_mullo_epi32 (_mm256_cvtepu8_epi32 (yz), cy);
  __m256i y1 = _mm256_mullo_epi32 (_mm256_cvtepu8_epi32 (_mm_srli_si128 (yz,
              8)), cy);
  __m256i u = _mm256_sub_epi32 (_mm256_cvtepu8_epi32 (cu), k128);
  __m256i v = _mm256_sub_epi32 (_mm256_cvtepu8_epi32 (cv), k128);
  __m256i ru = _mm256_add_epi32 (_mm256_mullo_epi32 (v,
          _mm256_set1_epi32 (c->cvr)), half);
  __m256i gu = _mm256_add_epi32 (_mm256_add_epi32 (_mm256_mullo_epi32 (v,
              _mm256_set1_epi32 (c->cvg)), _mm256_mullo_epi32 (u,
              _mm256_set1_epi32 (c->cug))), half);
  __m256i bu = _mm256_add_epi32 (_mm256_mullo_epi32 (u,
          _mm256_set1_epi32 (c->cub)), half);

  return bins_of16 (b, rgb_channel16 (y0, y1, ru), rgb_channel16 (y0, y1,
          gu), rgb_channel16 (y0, y1, bu));
}

static inline __m128i
pack_bins16 (__m256i bins)
{
  return _mm_packus_epi16 (_mm256_castsi256_si128 (bins),
      _mm256_extracti128_si256 (bins, 1));
}

/* Bytes of luma / chroma row a group of @n pixels from an even one
 * takes, by @kind. */
static inline int
luma_bytes (int kind, int n)
{
  return kind >= LSPF_YUV_ROW_YUY2 ? 4 * ((n + 1) / 2) : n;
}

static inline int
chroma_bytes (int kind, int n)
{
  return kind == LSPF_YUV_ROW_PLANAR ? (n + 1) / 2 : 2 * ((n + 1) / 2);
}

/* The loop, inlined for each @kind. */
static inline __attribute__ ((always_inline)) void
yuv_bins_of (const LspfHsvBins * b, const LspfYuvCoeffs * c, const int kind,
    const uint8_t * p, const uint8_t * u, const uint8_t * v, uint8_t * out,
    int w)
{
  const int lstep = kind >= LSPF_YUV_ROW_YUY2 ? 2 : 1;
  const int cstep = kind == LSPF_YUV_ROW_PLANAR ? 1 : 2;
  __m128i y, cu, cv;
  int i;

  for (i = 0; i + 32 <= w; i += 32) {
    __m256i lo, hi;

    load_yuv16 (kind, p + lstep * i, u + cstep * i / 2, v + i / 2, &y, &cu,
        &cv);
    lo = yuv_bins_of16 (b, c, y, cu, cv);
    load_yuv16 (kind, p + lstep * (i + 16), u + cstep * (i + 16) / 2,
        v + (i + 16) / 2, &y, &cu, &cv);
    hi = yuv_bins_of16 (b, c, y, cu, cv);
    _mm256_storeu_si256 ((__m256i *) (out + i), pack16to8 (lo, hi));
  }
  for (; i + 16 <= w; i += 16) {
    load_yuv16 (kind, p + lstep * i, u + cstep * i / 2, v + i / 2, &y, &cu,
        &cv);
    _mm_storeu_si128 ((__m128i *) (out + i), pack_bins16 (yuv_bins_of16 (b,
                c, y, cu, cv)));
  }
  if (i < w) {
    /* the last pixels from copies padded to 16, so that nothing past the
     * row's own bytes is read */
    uint8_t pp[32] = { 0 }, up[16] = { 0 }, vp[8] = { 0 }, bins[16];
    int n = w - i;

    memcpy (pp, p + lstep * i, luma_bytes (kind, n));
    if (kind < LSPF_YUV_ROW_YUY2)
      memcpy (up, u + cstep * i / 2, chroma_bytes (kind, n));
    if (kind == LSPF_YUV_ROW_PLANAR)
      memcpy (vp, v + i / 2, chroma_bytes (kind, n));
    load_yuv16 (kind, pp, up, vp, &y, &cu, &cv);
    _mm_storeu_si128 ((__m128i *) bins, pack_bins16 (yuv_bins_of16 (b, c, y,
                cu, cv)));
    memcpy (out + i, bins, n);
  }
}

void
lspf_yuv_bins_avx2 (const LspfHsvBins * b, const LspfYuvCoeffs * c,
    LspfYuvRow kind, const uint8_t * p, const uint8_t * u, const uint8_t * v,
    uint8_t * out, int w)
{
  switch (kind) {
    case LSPF_YUV_ROW_PLANAR:
      yuv_bins_of (b, c, LSPF_YUV_ROW_PLANAR, p, u, v, out, w);
      break;
    case LSPF_YUV_ROW_NV12:
      yuv_bins_of (b, c, LSPF_YUV_ROW_NV12, p, u, v, out, w);
      break;
    case LSPF_YUV_ROW_NV21:
      yuv_bins_of (b, c, LSPF_YUV_ROW_NV21, p, u, v, out, w);
      break;
    case LSPF_YUV_ROW_YUY2:
      yuv_bins_of (b, c, LSPF_YUV_ROW_YUY2, p, u, v, out, w);
      break;
    case LSPF_YUV_ROW_UYVY:
      yuv_bins_of (b, c, LSPF_YUV_ROW_UYVY, p, u, v, out, w);
      break;
  }
}

int
lspf_hsv_bins_avx2 (const LspfHsvBins * b, const uint8_t * px, int scn,
    int bgr, uint8_t * out, int w)
{
  if (scn == 3)
    return bgr ? bins_of (b, px, 3, 1, out, w) : bins_of (b, px, 3, 0, out,
        w);
  if (scn == 4)
    return bgr ? bins_of (b, px, 4, 1, out, w) : bins_of (b, px, 4, 0, out,
        w);
  return 0;
}
