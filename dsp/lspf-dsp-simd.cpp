/* gst-lspf: the "simd" kernels: OpenCV inside, the C table outside
 *
 * Same results as the reference kernels (lspf-dsp-ref.c), byte for byte
 * and bit for bit, faster by:
 *  - bin map: cv::cvtColor (vectorised, bit exact with the reference by
 *    design, checked by test-kernels-opencv) to RGB and HSV in strips of
 *    rows that stay in the L1/L2 cache, then binning with OpenCV universal
 *    intrinsics (SSE2/NEON) in exact 16-bit arithmetic; on 32-bit ARM the
 *    HSV conversion and the binning in one pass of our own;
 *  - histograms of many boxes: boxes sorted by rows; a histogram per map
 *    column over the rows of the current box ("column strips") is moved
 *    row by row from box to box, and a box's histogram is the vector sum
 *    of its columns' strips, slid column by column along a row of boxes
 *    of equal size;
 *  - histograms of one box (local search): derived from the nearest box
 *    counted before on the same map by adding and removing the strips
 *    that differ (one search step is a thin L-shaped difference);
 *  - scores: the reference's double arithmetic in the same order per box,
 *    with sqrt of integer counts from a table (sqrt is correctly rounded,
 *    so the table holds the very same doubles).
 * All state is per table; no allocation once buffers have grown.
 *
 * SPDX-License-Identifier: LGPL-2.1-or-later
 */
#include "lspf-dsp-simd.h"
#include "lspf-dsp-pixel.h"
#include "lspf-dsp-avx2.h"

#if defined(__aarch64__) || defined(__ARM_NEON)
#include <arm_neon.h>
#endif

#include <algorithm>
#include <cstdlib>
#include <cmath>
#include <cstring>
#include <new>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/core/hal/intrin.hpp>
#include <opencv2/imgproc.hpp>

namespace lspf_simd
{

/* ------------------------------------------------------------------ */
/* Bin map                                                              */

/* Bins of one row of HSV pixels, exact: bin as lspf_hsv_to_bin. */
struct Binner
{
  int h_bins, s_bins, v_bins, s_min, v_min, grey_base;
  uint8_t hs[180];              /* (h * h_bins / 180) * s_bins */
  uint8_t sb[256], vb[256];

  explicit Binner (const LspfBinning * b)
  {
    h_bins = b->h_bins;
    s_bins = b->s_bins;
    v_bins = b->v_bins;
    s_min = b->s_min;
    v_min = b->v_min;
    grey_base = h_bins * s_bins;
    for (int i = 0; i < 180; i++)
      hs[i] = (uint8_t) ((i * h_bins / 180) * s_bins);
    for (int i = 0; i < 256; i++) {
      sb[i] = (uint8_t) (i * s_bins / 256);
      vb[i] = (uint8_t) (grey_base + i * v_bins / 256);
    }
  }

#if CV_SIMD128
  /* The binning's constants as vectors, made once a row (held in the
   * caller's frame: the stores of bins could alias the members). */
  struct Vecs
  {
    cv::v_uint16x8 hb, sb, vb, m45, base;
    cv::v_uint8x16 smin, vmin;
  };

  Vecs vecs () const
  {
    Vecs c;
    c.hb = cv::v_setall_u16 ((uint16_t) h_bins);
    c.sb = cv::v_setall_u16 ((uint16_t) s_bins);
    c.vb = cv::v_setall_u16 ((uint16_t) v_bins);
    c.m45 = cv::v_setall_u16 (1457);
    c.base = cv::v_setall_u16 ((uint16_t) grey_base);
    c.smin = cv::v_setall_u8 ((uint8_t) s_min);
    c.vmin = cv::v_setall_u8 ((uint8_t) v_min);
    return c;
  }

  /* The bins of 16 HSV pixels: h * h_bins / 180 = ((h * h_bins) >> 2) /
   * 45 (180 = 4 * 45), and y / 45 = (y * 1457) >> 16 for y <= 1432 (h <
   * 180, h_bins <= 32): the error y * 29 / (45 * 2^16) < 1/45.  The rest
   * is exact 16-bit arithmetic: s * s_bins and v * v_bins are below
   * 2^12. */
  static CV_ALWAYS_INLINE cv::v_uint8x16 bins16 (const Vecs & c,
      const cv::v_uint8x16 & h, const cv::v_uint8x16 & s,
      const cv::v_uint8x16 & v)
  {
    cv::v_uint16x8 h0, h1, s0, s1, v0, v1;

    cv::v_expand (h, h0, h1);
    cv::v_expand (s, s0, s1);
    cv::v_expand (v, v0, v1);
    /* the _wrap forms: the plain operators saturate (slower), and
     * nothing here overflows */
    h0 = cv::v_mul_hi (cv::v_mul_wrap (h0, c.hb) >> 2, c.m45);
    h1 = cv::v_mul_hi (cv::v_mul_wrap (h1, c.hb) >> 2, c.m45);
    cv::v_uint16x8 c0 = cv::v_add_wrap (cv::v_mul_wrap (h0, c.sb),
        cv::v_mul_wrap (s0, c.sb) >> 8);
    cv::v_uint16x8 c1 = cv::v_add_wrap (cv::v_mul_wrap (h1, c.sb),
        cv::v_mul_wrap (s1, c.sb) >> 8);
    cv::v_uint16x8 g0 = cv::v_add_wrap (c.base, cv::v_mul_wrap (v0, c.vb) >> 8);
    cv::v_uint16x8 g1 = cv::v_add_wrap (c.base, cv::v_mul_wrap (v1, c.vb) >> 8);
    cv::v_uint8x16 chroma = cv::v_pack (c0, c1);
    cv::v_uint8x16 grey = cv::v_pack (g0, g1);
    /* s_min and v_min may be 0 (every pixel chromatic): >= is exact */
    cv::v_uint8x16 ok = (s >= c.smin) & (v >= c.vmin);
    return cv::v_select (ok, chroma, grey);
  }
#endif

  uint8_t bin_of (int h, int s, int v) const
  {
    return (s < s_min || v < v_min) ? vb[v] : (uint8_t) (hs[h] + sb[s]);
  }

  void run (const uint8_t * hsv, uint8_t * out, int w) const
  {
    int i = 0;
#if CV_SIMD128
    const Vecs c = vecs ();
    for (; i + 16 <= w; i += 16) {
      cv::v_uint8x16 h, s, v;
      cv::v_load_deinterleave (hsv + 3 * i, h, s, v);
      cv::v_store (out + i, bins16 (c, h, s, v));
    }
#endif
    for (; i < w; i++) {
      const uint8_t *p = hsv + 3 * i;
      out[i] = bin_of (p[0], p[1], p[2]);
    }
  }

#if CV_SIMD128
  /* round (@num / x) of 4 int32 lanes x in 1..255 (0 taken as 1), for
   * @num = (180 << 12) / 6 and 255 << 12: OpenCV's division tables
   * (lspf_hdiv_table180, lspf_sdiv_table), as lspf-dsp-hsv-avx2.c's
   * div_round finds them.  Each exact quotient lies at least 1 / (2 x)
   * from a half; the float one, within 4 units in its last place (at most
   * 2^-21 of it, as @num < 2^20) of it, rounds alike.  On arm64, the
   * reciprocal's estimate and two Newton steps, as OpenCV divides on
   * 32-bit ARM: pipelined multiplies, where LLVM's AArch64 scheduling
   * models give a vector division 7 to 24 cycles (Neoverse N2 to
   * TSV110); elsewhere a division (the dsp tests compare
   * all 2^24 colours on each machine).  Where x or the numerator's other
   * factor is 0 the product is 0 either way.  (32-bit ARM reads the
   * tables: fewer instructions there, "The colour map in NEON on ARM".) */
#if !defined(__arm__)
  static cv::v_int32x4 div_round (float num, cv::v_int32x4 x)
  {
    cv::v_float32x4 d = cv::v_cvt_f32 (cv::v_max (x, cv::v_setall_s32 (1)));
#if defined(__aarch64__)
    float32x4_t r = vrecpeq_f32 (d.val);
    r = vmulq_f32 (vrecpsq_f32 (d.val, r), r);
    r = vmulq_f32 (vrecpsq_f32 (d.val, r), r);
    cv::v_float32x4 q (vmulq_f32 (vdupq_n_f32 (num), r));
#else
    cv::v_float32x4 q = cv::v_setall_f32 (num) / d;
#endif
    return cv::v_round (q);
  }
#endif

  /* The bins of 16 pixels from their R, G, B bytes: OpenCV's integer HSV
   * (lspf_rgb_to_hsv), its two division tables' entries computed (read
   * lane by lane on 32-bit ARM). */
  cv::v_uint8x16 bins_rgb16 (const Vecs & c, cv::v_uint8x16 r,
      cv::v_uint8x16 g, cv::v_uint8x16 b) const
  {
    const cv::v_int32x4 half = cv::v_setall_s32 (1 << (HSV_SHIFT - 1));
    const cv::v_int32x4 z32 = cv::v_setzero_s32 ();
    const cv::v_int32x4 v180 = cv::v_setall_s32 (180);
    cv::v_uint8x16 v = cv::v_max (r, cv::v_max (g, b));
    cv::v_uint8x16 d = v - cv::v_min (r, cv::v_min (g, b));
#if defined(__arm__)
    alignas (16) uint8_t dq[16], vb[16];
    alignas (16) int32_t hdt[16], sdt[16];
    cv::v_store_aligned (dq, d);
    cv::v_store_aligned (vb, v);
    for (int k = 0; k < 16; k++) {
      hdt[k] = lspf_hdiv_table180[dq[k]];
      sdt[k] = lspf_sdiv_table[vb[k]];
    }
#endif
    cv::v_uint16x8 r16[2], g16[2], b16[2], v16[2], d16[2];
    cv::v_expand (r, r16[0], r16[1]);
    cv::v_expand (g, g16[0], g16[1]);
    cv::v_expand (b, b16[0], b16[1]);
    cv::v_expand (v, v16[0], v16[1]);
    cv::v_expand (d, d16[0], d16[1]);
    cv::v_int32x4 hq[4], sq[4];
    for (int e = 0; e < 2; e++) {
      cv::v_int16x8 rs = cv::v_reinterpret_as_s16 (r16[e]);
      cv::v_int16x8 gs = cv::v_reinterpret_as_s16 (g16[e]);
      cv::v_int16x8 bs = cv::v_reinterpret_as_s16 (b16[e]);
      cv::v_int16x8 ds = cv::v_reinterpret_as_s16 (d16[e]);
      cv::v_int16x8 vs = cv::v_reinterpret_as_s16 (v16[e]);
      /* OpenCV's branches: R wins ties, then G */
      cv::v_int16x8 is_r = vs == rs, is_g = vs == gs;
      cv::v_int16x8 hg = bs - rs + ds + ds;
      cv::v_int16x8 hb = rs - gs + ((ds + ds) + (ds + ds));
      cv::v_int16x8 h = cv::v_select (is_r, gs - bs,
          cv::v_select (is_g, hg, hb));
      cv::v_expand (h, hq[2 * e], hq[2 * e + 1]);
      cv::v_expand (ds, sq[2 * e], sq[2 * e + 1]);
    }
#if !defined(__arm__)
    cv::v_int32x4 vq[4];
    for (int e = 0; e < 2; e++)
      cv::v_expand (cv::v_reinterpret_as_s16 (v16[e]), vq[2 * e],
          vq[2 * e + 1]);
#endif
    for (int q = 0; q < 4; q++) {
      /* floor (h * hdiv / 2^12 + 1/2), + 180 if negative (the
       * arithmetic shift is the floor); d is in sq */
#if defined(__arm__)
      cv::v_int32x4 hdiv = cv::v_load_aligned (hdt + 4 * q);
      cv::v_int32x4 sdiv = cv::v_load_aligned (sdt + 4 * q);
#else
      cv::v_int32x4 hdiv = div_round ((float) ((180 << HSV_SHIFT) / 6),
          sq[q]);
      cv::v_int32x4 sdiv = div_round ((float) (255 << HSV_SHIFT), vq[q]);
#endif
      cv::v_int32x4 h = (hq[q] * hdiv + half) >> HSV_SHIFT;
      hq[q] = h + (v180 & (h < z32));
      sq[q] = (sq[q] * sdiv + half) >> HSV_SHIFT;
    }
    /* h in 0..179 and s in 0..255: the packs do not saturate */
    cv::v_uint8x16 hv = cv::v_pack_u (cv::v_pack (hq[0], hq[1]),
        cv::v_pack (hq[2], hq[3]));
    cv::v_uint8x16 sv = cv::v_pack_u (cv::v_pack (sq[0], sq[1]),
        cv::v_pack (sq[2], sq[3]));
    return bins16 (c, hv, sv, v);
  }
#endif

  /* The binning as the AVX2 kernels take it. */
  LspfHsvBins avx2_bins () const
  {
    return { h_bins, s_bins, v_bins, s_min, v_min, grey_base };
  }

  /* The bins of @w pixels of @scn (3 or 4) bytes each, R, G, B first or,
   * with @bgr, B, G, R: OpenCV's integer HSV (lspf_rgb_to_hsv) and the
   * bins in one pass, with no HSV row in between (FUSED_HSV); with
   * @avx2, 32 at a time by lspf_hsv_bins_avx2 first. */
  void run_rgb (const uint8_t * px, int scn, bool bgr, uint8_t * out,
      int w, bool avx2) const
  {
    int i = 0;
#if LSPF_HAVE_AVX2
    if (avx2) {
      const LspfHsvBins b = avx2_bins ();
      i = lspf_hsv_bins_avx2 (&b, px, scn, bgr, out, w);
    }
#else
    (void) avx2;
#endif
#if CV_SIMD128
    const Vecs c = vecs ();

    for (; i + 16 <= w; i += 16) {
      cv::v_uint8x16 r, g, b, a;
      if (scn == 3)
        cv::v_load_deinterleave (px + 3 * i, r, g, b);
      else
        cv::v_load_deinterleave (px + 4 * i, r, g, b, a);
      if (bgr)
        std::swap (r, b);
      cv::v_store (out + i, bins_rgb16 (c, r, g, b));
    }
#endif
    for (; i < w; i++) {
      const uint8_t *p = px + (size_t) scn * i;
      uint8_t h, s, v;
      lspf_rgb_to_hsv (p[bgr ? 2 : 0], p[1], p[bgr ? 0 : 2], &h, &s, &v);
      out[i] = bin_of (h, s, v);
    }
  }

#if CV_SIMD128
  /* R, G, B of 16 pixels from their lumas @y and the 8 chroma samples of
   * their pairs (the low halves of @u8, @v8): yuv_to_rgb_inl by @cf in
   * 32-bit lanes, each pair's terms found once (a negative sum gives 0:
   * the shift floors and the packs saturate). */
  static void yuv_rgb16 (const LspfYuvCoeffs * cf, cv::v_uint8x16 y,
      cv::v_uint8x16 u8, cv::v_uint8x16 v8, cv::v_uint8x16 & r,
      cv::v_uint8x16 & g, cv::v_uint8x16 & b)
  {
    const cv::v_int32x4 k128 = cv::v_setall_s32 (128);
    const cv::v_int32x4 half = cv::v_setall_s32 (YUV_HALF);
    const cv::v_int32x4 cy = cv::v_setall_s32 (cf->cy);
    /* the u8 subtraction saturates: max (0, Y - y_offset) */
    cv::v_uint8x16 yz = y - cv::v_setall_u8 ((uint8_t) cf->y_offset);
    cv::v_uint16x8 y16[2], u16, v16, hi16;
    cv::v_int32x4 yy[4], rr[4], gg[4], bb[4];

    cv::v_expand (yz, y16[0], y16[1]);
    for (int e = 0; e < 2; e++) {
      cv::v_uint32x4 a, c;
      cv::v_expand (y16[e], a, c);
      yy[2 * e] = cv::v_reinterpret_as_s32 (a) * cy;
      yy[2 * e + 1] = cv::v_reinterpret_as_s32 (c) * cy;
    }
    cv::v_expand (u8, u16, hi16);
    cv::v_expand (v8, v16, hi16);
    for (int q = 0; q < 2; q++) {
      /* chroma samples 4q .. 4q+3, for pixels 8q .. 8q+7 */
      cv::v_uint32x4 ua, ub, va, vb;
      cv::v_expand (u16, ua, ub);
      cv::v_expand (v16, va, vb);
      cv::v_int32x4 u = cv::v_reinterpret_as_s32 (q ? ub : ua) - k128;
      cv::v_int32x4 v = cv::v_reinterpret_as_s32 (q ? vb : va) - k128;
      cv::v_int32x4 t[3] = {
        v * cv::v_setall_s32 (cf->cvr) + half,
        v * cv::v_setall_s32 (cf->cvg) + u * cv::v_setall_s32 (cf->cug) +
            half,
        u * cv::v_setall_s32 (cf->cub) + half
      };
      cv::v_int32x4 *o[3] = { rr, gg, bb };
      for (int k = 0; k < 3; k++) {
        cv::v_int32x4 lo, hi;
        cv::v_zip (t[k], t[k], lo, hi);
        o[k][2 * q] = (yy[2 * q] + lo) >> YUV_SHIFT;
        o[k][2 * q + 1] = (yy[2 * q + 1] + hi) >> YUV_SHIFT;
      }
    }
    r = cv::v_pack_u (cv::v_pack (rr[0], rr[1]), cv::v_pack (rr[2], rr[3]));
    g = cv::v_pack_u (cv::v_pack (gg[0], gg[1]), cv::v_pack (gg[2], gg[3]));
    b = cv::v_pack_u (cv::v_pack (bb[0], bb[1]), cv::v_pack (bb[2], bb[3]));
  }

  /* The U and V of 8 chroma pairs (U first, or with @swap V first), into
   * the low halves. */
  static void split_pairs (cv::v_uint8x16 pairs, bool swap,
      cv::v_uint8x16 & u, cv::v_uint8x16 & v)
  {
    cv::v_uint16x8 w = cv::v_reinterpret_as_u16 (pairs);
    cv::v_uint16x8 lo = w & cv::v_setall_u16 (0xff), hi = w >> 8;
    u = cv::v_pack (swap ? hi : lo, swap ? hi : lo);
    v = cv::v_pack (swap ? lo : hi, swap ? lo : hi);
  }

  /* Y, U, V of 16 pixels from an even one, in @kind's layout (as
   * lspf_yuv_bins_avx2 reads them). */
  static void load_yuv16 (LspfYuvRow kind, const uint8_t * p,
      const uint8_t * u, const uint8_t * v, cv::v_uint8x16 & y,
      cv::v_uint8x16 & us, cv::v_uint8x16 & vs)
  {
    cv::v_uint8x16 a, b;

    switch (kind) {
      case LSPF_YUV_ROW_PLANAR:
        y = cv::v_load (p);
        us = cv::v_load_low (u);
        vs = cv::v_load_low (v);
        break;
      case LSPF_YUV_ROW_NV12:
      case LSPF_YUV_ROW_NV21:
        y = cv::v_load (p);
        split_pairs (cv::v_load (u), kind == LSPF_YUV_ROW_NV21, us, vs);
        break;
      case LSPF_YUV_ROW_YUY2:
        cv::v_load_deinterleave (p, a, b);
        y = a;
        split_pairs (b, false, us, vs);
        break;
      default:
        cv::v_load_deinterleave (p, a, b);
        y = b;
        split_pairs (a, false, us, vs);
        break;
    }
  }
#endif

  /* The bins of @w pixels from an even pixel of a row of layout @kind
   * (@p, @u, @v as lspf_yuv_bins_avx2 takes them, none NULL):
   * yuv_to_rgb_inl by @cf, then as run_rgb; with @avx2 by
   * lspf_yuv_bins_avx2, else by run_yuv128. */
  void run_yuv (const LspfYuvCoeffs * cf, LspfYuvRow kind,
      const uint8_t * p, const uint8_t * u, const uint8_t * v,
      uint8_t * out, int w, bool avx2) const
  {
#if LSPF_HAVE_AVX2
    if (avx2) {
      const LspfHsvBins b = avx2_bins ();
      lspf_yuv_bins_avx2 (&b, cf, kind, p, u, v, out, w);
      return;
    }
#else
    (void) avx2;
#endif
    run_yuv128 (cf, kind, p, u, v, out, w);
  }

  /* run_yuv's 128-bit form: 16 pixels at a time, the last pixels from
   * copies padded to 16, so that nothing past the row's bytes is read. */
  void run_yuv128 (const LspfYuvCoeffs * cf, LspfYuvRow kind,
      const uint8_t * p, const uint8_t * u, const uint8_t * v,
      uint8_t * out, int w) const
  {
    const bool packed = kind == LSPF_YUV_ROW_YUY2 || kind ==
        LSPF_YUV_ROW_UYVY;
    const int lstep = packed ? 2 : 1;
    const int cstep = kind == LSPF_YUV_ROW_PLANAR ? 1 : 2;
    int i = 0;
#if CV_SIMD128
    const Vecs c = vecs ();
    cv::v_uint8x16 y, us, vs, r, g, b;

    for (; i + 16 <= w; i += 16) {
      load_yuv16 (kind, p + lstep * i, u + cstep * i / 2, v + i / 2, y, us,
          vs);
      yuv_rgb16 (cf, y, us, vs, r, g, b);
      cv::v_store (out + i, bins_rgb16 (c, r, g, b));
    }
    if (i < w) {
      alignas (16) uint8_t pp[32] = { 0 }, up[16] = { 0 }, vp[16] = { 0 };
      alignas (16) uint8_t bins[16];
      int n = w - i, pairs = (n + 1) / 2;

      std::memcpy (pp, p + lstep * i, packed ? 4 * pairs : n);
      if (!packed)
        std::memcpy (up, u + cstep * i / 2, cstep * pairs);
      if (kind == LSPF_YUV_ROW_PLANAR)
        std::memcpy (vp, v + i / 2, pairs);
      load_yuv16 (kind, pp, up, vp, y, us, vs);
      yuv_rgb16 (cf, y, us, vs, r, g, b);
      cv::v_store (bins, bins_rgb16 (c, r, g, b));
      std::memcpy (out + i, bins, n);
    }
#else
    for (; i < w; i++) {
      int yv, uv, vv, rr, gg, bb, h, s, vx;
      if (packed) {
        const uint8_t *m = p + 4 * (i / 2);
        bool yuy2 = kind == LSPF_YUV_ROW_YUY2;
        yv = m[(yuy2 ? 0 : 1) + 2 * (i & 1)];
        uv = m[yuy2 ? 1 : 0];
        vv = m[yuy2 ? 3 : 2];
      } else {
        yv = p[i];
        uv = kind == LSPF_YUV_ROW_PLANAR ? u[i / 2] : u[2 * (i / 2) +
            (kind == LSPF_YUV_ROW_NV21)];
        vv = kind == LSPF_YUV_ROW_PLANAR ? v[i / 2] : u[2 * (i / 2) +
            (kind == LSPF_YUV_ROW_NV12)];
      }
      yuv_to_rgb_inl (cf, yv, uv, vv, &rr, &gg, &bb);
      rgb_to_hsv_inl (rr, gg, bb, &h, &s, &vx);
      out[i] = bin_of (h, s, vx);
    }
#endif
  }
};

/* Whether the bin map converts to HSV itself (Binner::run_rgb, run_yuv)
 * rather than through cvtColor: by default with the AVX2 form where the
 * CPU has it, unless LSPF_SIMD_HSV says "fused" (the 128-bit form alone)
 * or "opencv" (the tests run each way a machine can).  On x86 without
 * AVX2, OpenCV's conversion (dispatched at run time) takes fewer
 * instructions than the 128-bit form, whose 32-bit lane products SSE2
 * lacks; our own AVX2 form takes half the
 * time of cvtColor and the binning pass after it (docs/benchmarks.md,
 * "The bin map's HSV and the places' block sums in AVX2").  On ARM the
 * 128-bit form (its division tables' entries computed in float lanes on
 * arm64, read on armhf) is NEON and takes fewer instructions than
 * OpenCV's NEON on arm64 and than its scalar code on armhf (Debian's
 * armhf OpenCV is built without NEON): "The colour map in NEON on ARM".
 * Every way gives the same bins. */
#if CV_SIMD128 && (defined(__arm__) || defined(__aarch64__))
const bool FUSED_HSV_DEFAULT = true;
#else
const bool FUSED_HSV_DEFAULT = false;
#endif

/* Whether this CPU runs the AVX2 kernels (lspf-dsp-avx2.h). */
inline bool
cpu_has_avx2 ()
{
#if LSPF_HAVE_AVX2
  return __builtin_cpu_supports ("avx2");
#else
  return false;
#endif
}

inline bool
is_packed (LspfFormat f)
{
  return f < LSPF_FORMAT_I420;
}

/* One pixel the reference way: for the few that OpenCV cannot be asked
 * about without reading past a row. */
inline uint8_t
pixel_bin (const LspfFrame * f, int x, int y, const LspfBinning * bn)
{
  uint8_t r, g, b, h, s, v;

  lspf_frame_get_rgb (f, x, y, &r, &g, &b);
  lspf_rgb_to_hsv (r, g, b, &h, &s, &v);
  return lspf_hsv_to_bin (bn, h, s, v);
}

/* The bins of @rows rows of @w pixels, @scn (3 or 4) bytes each, R, G, B
 * first or (@bgr) B, G, R, rows @stride bytes apart, into @map: HSV by
 * cvtColor into st->hsv and then the binning, or both in one pass
 * (st->fused_hsv, Binner::run_rgb).  The same bins either way. */
void
hsv_bins (Simd * st, const Binner & bn, const uint8_t * src, size_t stride,
    int scn, bool bgr, int w, int rows, uint8_t * map, int map_stride)
{
  if (st->fused_hsv) {
    for (int j = 0; j < rows; j++)
      bn.run_rgb (src + j * stride, scn, bgr, map + (size_t) j * map_stride,
          w, st->avx2_hsv);
    return;
  }
  grow (st->hsv, (size_t) rows * w * 3);
  cv::Mat in (rows, w, CV_MAKETYPE (CV_8U, scn), (void *) src, stride);
  cv::Mat hsv (rows, w, CV_8UC3, st->hsv.data ());
  cv::cvtColor (in, hsv, bgr ? cv::COLOR_BGR2HSV : cv::COLOR_RGB2HSV);
  for (int j = 0; j < rows; j++)
    bn.run (st->hsv.data () + (size_t) j * w * 3,
        map + (size_t) j * map_stride, w);
}

/* Packed RGB: cvtColor straight from the frame (a Mat with its stride).
 * xRGB-like orders start one byte later and are read as RGBx; a pixel
 * at the end of a frame row is then done by hand, since its fourth byte
 * would be the first byte past the row. */
void
bin_map_packed (Simd * st, const LspfFrame * f, const LspfRect * r,
    const Binner & bn, const LspfBinning * binning, uint8_t * map,
    int map_stride)
{
  int bpp = (f->format == LSPF_FORMAT_RGB || f->format == LSPF_FORMAT_BGR)
      ? 3 : 4;
  int offset = 0;
  int w = r->width, cw;
  bool bgr = false;

  switch (f->format) {
    case LSPF_FORMAT_BGR:
    case LSPF_FORMAT_BGRX:
    case LSPF_FORMAT_BGRA:
      bgr = true;
      break;
    case LSPF_FORMAT_XRGB:
    case LSPF_FORMAT_ARGB:
      offset = 1;
      break;
    case LSPF_FORMAT_XBGR:
    case LSPF_FORMAT_ABGR:
      offset = 1;
      bgr = true;
      break;
    default:
      break;
  }
  cw = (offset && r->x + w == f->width) ? w - 1 : w;

  int strip = std::max (1, STRIP_PIXELS / std::max (cw, 1));

  for (int j0 = 0; j0 < r->height; j0 += strip) {
    int rows = std::min (strip, r->height - j0);

    if (cw > 0)
      hsv_bins (st, bn, f->planes[0] + (size_t) (r->y + j0) * f->strides[0]
          + (size_t) r->x * bpp + offset, f->strides[0], bpp, bgr, cw, rows,
          map + (size_t) j0 * map_stride, map_stride);
    for (int j = 0; j < rows && cw < w; j++)
      map[(size_t) (j0 + j) * map_stride + cw] =
          pixel_bin (f, f->width - 1, r->y + j0 + j, binning);
  }
}

/* cvtColor converts YUV as BT.601 limited range only; other matrices and
 * ranges go through these, the reference's arithmetic with each chroma
 * sample's terms found once for its pixels. */
inline void
yuv_pair_to_rgb (const LspfYuvCoeffs * c, const uint8_t * y2, int u, int v,
    uint8_t * out)
{
  int ru = c->cvr * (v - 128) + YUV_HALF;
  int gu = c->cvg * (v - 128) + c->cug * (u - 128) + YUV_HALF;
  int bu = c->cub * (u - 128) + YUV_HALF;

  for (int k = 0; k < 2; k++, out += 3) {
    int yy = (y2[k] > c->y_offset ? y2[k] - c->y_offset : 0) * c->cy;
    out[0] = yuv_descale (yy + ru);
    out[1] = yuv_descale (yy + gu);
    out[2] = yuv_descale (yy + bu);
  }
}

/* Packed I420 (aw even, ah rows, chroma rows of aw / 2) to RGB. */
void
i420_to_rgb (const LspfYuvCoeffs * c, const uint8_t * yp, int aw, int ah,
    uint8_t * rgb)
{
  const uint8_t *up = yp + (size_t) aw * ah, *vp = up + (size_t) aw * ah / 4;

  for (int j = 0; j < ah; j++) {
    const uint8_t *y = yp + (size_t) j * aw;
    const uint8_t *u = up + (size_t) (j / 2) * (aw / 2);
    const uint8_t *v = vp + (size_t) (j / 2) * (aw / 2);
    uint8_t *out = rgb + (size_t) j * aw * 3;

    for (int i = 0; i < aw; i += 2)
      yuv_pair_to_rgb (c, y + i, u[i / 2], v[i / 2], out + 3 * i);
  }
}

/* 4:2:2 rows (aw even pixels from @src, @stride apart) to RGB. */
void
yuv422_to_rgb (const LspfYuvCoeffs * c, LspfFormat fmt, const uint8_t * src,
    int stride, int aw, int ah, uint8_t * rgb)
{
  Yuv422Layout l = yuv422_layout (fmt);

  for (int j = 0; j < ah; j++) {
    const uint8_t *m = src + (size_t) j * stride;
    uint8_t *out = rgb + (size_t) j * aw * 3;

    for (int i = 0; i < aw; i += 2, m += 4) {
      uint8_t y2[2] = { m[l.y0], m[l.y0 + 2] };
      yuv_pair_to_rgb (c, y2, m[l.u], m[l.v], out + 3 * i);
    }
  }
}

/* Where the bin map converts to HSV itself, each row of the region from
 * the frame's planes to its bins in one pass (Binner::run_yuv, by
 * lspf_yuv_bins_avx2 with @avx2): no copy, no RGB between.  A region
 * starting on an odd pixel takes that one by hand, so that the rest
 * starts on a chroma pair. */
void
bin_map_yuv_rows (const LspfFrame * f, const LspfRect * r,
    const Binner & bn, const LspfBinning * binning, uint8_t * map,
    int map_stride, bool avx2)
{
  const LspfYuvCoeffs *cf = frame_coeffs (f);
  LspfYuvRow kind;
  bool odd = r->x & 1;
  int x = r->x + (odd ? 1 : 0), w = r->width - (odd ? 1 : 0);

  switch (f->format) {
    case LSPF_FORMAT_NV12:
      kind = LSPF_YUV_ROW_NV12;
      break;
    case LSPF_FORMAT_NV21:
      kind = LSPF_YUV_ROW_NV21;
      break;
    case LSPF_FORMAT_YUY2:
      kind = LSPF_YUV_ROW_YUY2;
      break;
    case LSPF_FORMAT_UYVY:
      kind = LSPF_YUV_ROW_UYVY;
      break;
    default:
      kind = LSPF_YUV_ROW_PLANAR;
      break;
  }
  for (int j = 0; j < r->height; j++) {
    int y = r->y + j;
    const uint8_t *row = f->planes[0] + (size_t) y * f->strides[0];
    const uint8_t *u = nullptr, *v = nullptr;
    uint8_t *out = map + (size_t) j * map_stride;

    if (odd)
      *out++ = pixel_bin (f, r->x, y, binning);
    if (w < 1)
      continue;
    if (kind == LSPF_YUV_ROW_YUY2 || kind == LSPF_YUV_ROW_UYVY) {
      row += (size_t) x * 2;
    } else {
      row += x;
      if (kind == LSPF_YUV_ROW_PLANAR) {
        /* YV12 holds V in the second plane */
        int ui = f->format == LSPF_FORMAT_I420 ? 1 : 2;
        u = f->planes[ui] + (size_t) (y / 2) * f->strides[ui] + x / 2;
        v = f->planes[3 - ui] + (size_t) (y / 2) * f->strides[3 - ui] + x / 2;
      } else {
        u = f->planes[1] + (size_t) (y / 2) * f->strides[1] + x;
      }
    }
    /* a row's unused chroma pointers point into what it reads, so that
     * the kernels' offsets are never taken of a null one (UBSan) */
    if (!u)
      u = row;
    if (!v)
      v = u;
    bn.run_yuv (cf, kind, row, u, v, out, w, avx2);
  }
}

/* YUV otherwise: the region, widened to whole chroma pairs, is converted
 * to RGB by cvtColor (or the functions above) from a copy in the layout
 * OpenCV wants (4:2:0: packed I420, odd edges padded by repeating the
 * last sample, whose result is not used; 4:2:2 is read in place), then
 * to HSV. */
void
bin_map_yuv (Simd * st, const LspfFrame * f, const LspfRect * r,
    const Binner & bn, uint8_t * map, int map_stride)
{
  bool is422 = f->format == LSPF_FORMAT_YUY2 || f->format == LSPF_FORMAT_UYVY;
  int ax0 = r->x & ~1, ax1 = (r->x + r->width + 1) & ~1;
  int aw = ax1 - ax0, dx = r->x - ax0;
  int strip = std::max (2, (STRIP_PIXELS / aw) & ~1);
  int yend = r->y + r->height;
  const LspfYuvCoeffs *cf = frame_coeffs (f);
  bool opencv = cf == lspf_yuv_coeffs (LSPF_YUV_BT601, LSPF_YUV_LIMITED);

  grow (st->rgb, (size_t) strip * aw * 3);
  if (!is422)
    grow (st->yuv, (size_t) strip * aw * 3 / 2);

  /* strips in frame rows, starting on an even row for 4:2:0 */
  for (int y0 = is422 ? r->y : (r->y & ~1); y0 < yend; y0 += strip) {
    int y1 = std::min (y0 + strip, yend);
    int ah = is422 ? y1 - y0 : ((y1 - y0 + 1) & ~1);
    int first = std::max (y0, r->y);
    cv::Mat rgb (ah, aw, CV_8UC3, st->rgb.data ());

    if (is422) {
      const uint8_t *src = f->planes[0] + (size_t) y0 * f->strides[0] +
          (size_t) ax0 * 2;
      if (opencv) {
        cv::Mat in (ah, aw, CV_8UC2, (void *) src, f->strides[0]);
        cv::cvtColor (in, rgb, f->format == LSPF_FORMAT_YUY2 ?
            cv::COLOR_YUV2RGB_YUY2 : cv::COLOR_YUV2RGB_UYVY);
      } else {
        yuv422_to_rgb (cf, f->format, src, f->strides[0], aw, ah,
            st->rgb.data ());
      }
    } else {
      uint8_t *yp = st->yuv.data ();
      uint8_t *up = yp + (size_t) aw * ah, *vp = up + (size_t) aw * ah / 4;
      int cw = aw / 2, yw = std::min (ax1, f->width) - ax0;

      for (int j = 0; j < ah; j++) {
        int y = std::min (y0 + j, f->height - 1);
        const uint8_t *s = f->planes[0] + (size_t) y * f->strides[0] + ax0;
        std::memcpy (yp + (size_t) j * aw, s, yw);
        if (yw < aw)
          yp[(size_t) j * aw + yw] = s[yw - 1];
      }
      for (int j = 0; j < ah / 2; j++) {
        int cy = y0 / 2 + j;
        const uint8_t *p1 = f->planes[1] + (size_t) cy * f->strides[1];
        uint8_t *ud = up + (size_t) j * cw, *vd = vp + (size_t) j * cw;

        if (f->format == LSPF_FORMAT_I420 || f->format == LSPF_FORMAT_YV12) {
          const uint8_t *p2 = f->planes[2] + (size_t) cy * f->strides[2];
          const uint8_t *u = f->format == LSPF_FORMAT_I420 ? p1 : p2;
          const uint8_t *v = f->format == LSPF_FORMAT_I420 ? p2 : p1;
          std::memcpy (ud, u + ax0 / 2, cw);
          std::memcpy (vd, v + ax0 / 2, cw);
        } else {
          const uint8_t *uv = p1 + ax0;
          int uo = f->format == LSPF_FORMAT_NV12 ? 0 : 1;
          for (int i = 0; i < cw; i++) {
            ud[i] = uv[2 * i + uo];
            vd[i] = uv[2 * i + 1 - uo];
          }
        }
      }
      if (opencv) {
        cv::Mat in (ah * 3 / 2, aw, CV_8UC1, yp);
        cv::cvtColor (in, rgb, cv::COLOR_YUV2RGB_I420);
      } else {
        i420_to_rgb (cf, yp, aw, ah, st->rgb.data ());
      }
    }

    /* HSV of the rows and columns of the region only */
    hsv_bins (st, bn, st->rgb.data () + ((size_t) (first - y0) * aw + dx) * 3,
        (size_t) aw * 3, 3, false, r->width, y1 - first,
        map + (size_t) (first - r->y) * map_stride, map_stride);
  }
}

void
simd_bin_map (const LspfDspOps * ops, const LspfFrame * f,
    const LspfRect * r, const LspfBinning * binning, uint8_t * map,
    int map_stride)
{
  Simd *st = get (ops);

  st->generation++;
  st->last_map = map;
  st->last_map_stride = map_stride;
  st->last_region = *r;
  /* as the reference: a region outside the frame writes nothing */
  if (r->x < 0 || r->y < 0 || r->width < 1 || r->height < 1
      || r->x > f->width - r->width || r->y > f->height - r->height)
    return;

  Binner bn (binning);
  if (is_packed (f->format))
    bin_map_packed (st, f, r, bn, binning, map, map_stride);
  else if (st->fused_hsv)
    bin_map_yuv_rows (f, r, bn, binning, map, map_stride, st->avx2_hsv);
  else
    bin_map_yuv (st, f, r, bn, map, map_stride);
}

/* ------------------------------------------------------------------ */
/* Edge-orientation map                                                 */

/* Side of the (dx, dy) table: dx, dy in [-255, 255]. */
const int GRAD_SIDE = 511;

/* Luma of the pixels x0 .. x0+w-1 of row y, as lspf_luma_row_ref: (66 R
 * + 129 G + 25 B + 128) >> 8, + 16 is exact in 16 bits (at most 220 *
 * 255 + 128 < 2^16), the Y bytes copied otherwise. */
void
luma_row (const LspfFrame * f, int y, int x0, int w, uint8_t * out)
{
  const uint8_t *row = f->planes[0] + (size_t) y * f->strides[0];
  int bpp, ro, go, bo, i = 0;

  if (lspf_format_rgb_layout (f->format, &bpp, &ro, &go, &bo)) {
    const uint8_t *p = row + (size_t) x0 * bpp;
#if CV_SIMD128
    const cv::v_uint16x8 k66 = cv::v_setall_u16 (66);
    const cv::v_uint16x8 k129 = cv::v_setall_u16 (129);
    const cv::v_uint16x8 k25 = cv::v_setall_u16 (25);
    const cv::v_uint16x8 k128 = cv::v_setall_u16 (128);
    const cv::v_uint16x8 k16 = cv::v_setall_u16 (16);
    for (; i + 16 <= w; i += 16) {
      cv::v_uint8x16 c[4];
      cv::v_uint16x8 r0, r1, g0, g1, b0, b1;
      if (bpp == 3)
        cv::v_load_deinterleave (p + (size_t) i * 3, c[0], c[1], c[2]);
      else
        cv::v_load_deinterleave (p + (size_t) i * 4, c[0], c[1], c[2], c[3]);
      cv::v_expand (c[ro], r0, r1);
      cv::v_expand (c[go], g0, g1);
      cv::v_expand (c[bo], b0, b1);
      cv::v_uint16x8 y0 = cv::v_add_wrap (cv::v_add_wrap (cv::v_mul_wrap (r0,
                  k66), cv::v_mul_wrap (g0, k129)),
          cv::v_add_wrap (cv::v_mul_wrap (b0, k25), k128));
      cv::v_uint16x8 y1 = cv::v_add_wrap (cv::v_add_wrap (cv::v_mul_wrap (r1,
                  k66), cv::v_mul_wrap (g1, k129)),
          cv::v_add_wrap (cv::v_mul_wrap (b1, k25), k128));
      y0 = cv::v_add_wrap (y0 >> 8, k16);
      y1 = cv::v_add_wrap (y1 >> 8, k16);
      cv::v_store (out + i, cv::v_pack (y0, y1));
    }
#endif
    for (; i < w; i++) {
      const uint8_t *q = p + (size_t) i * bpp;
      out[i] = (uint8_t) (((66 * q[ro] + 129 * q[go] + 25 * q[bo] + 128)
              >> 8) + 16);
    }
  } else if (f->format == LSPF_FORMAT_YUY2 || f->format == LSPF_FORMAT_UYVY) {
    const uint8_t *p = row + (size_t) x0 * 2;
    int yo = f->format == LSPF_FORMAT_YUY2 ? 0 : 1;
#if CV_SIMD128
    for (; i + 16 <= w; i += 16) {
      cv::v_uint8x16 a, b;
      cv::v_load_deinterleave (p + (size_t) i * 2, a, b);
      cv::v_store (out + i, yo ? b : a);
    }
#endif
    for (; i < w; i++)
      out[i] = p[(size_t) i * 2 + yo];
  } else {
    std::memcpy (out, row + x0, w);
  }
}

static void
simd_luma_row (const LspfDspOps *, const LspfFrame * f, int y, int x0, int w,
    uint8_t * out)
{
  luma_row (f, y, x0, w, out);
}

/* The table of lspf_grad_to_bin over [-255, 255]^2, built once per
 * (n_orient, g_min): equal to the reference by construction.  The bin
 * of (dx, dy) is that of (-dx, -dy) (unsigned orientation, and the flat
 * test is symmetric), so half of it is computed and mirrored. */
bool
ensure_grad_lut (Simd * st, int n_orient, int g_min)
{
  if (st->lut_ok && st->lut_orient == n_orient && st->lut_gmin == g_min)
    return true;
  st->lut_ok = false;
  try {
    grow (st->grad_lut, (size_t) GRAD_SIDE * GRAD_SIDE);
  }
  catch (...) {
    return false;
  }
  uint8_t *c = st->grad_lut.data () + (size_t) 255 * GRAD_SIDE + 255;
  for (int dy = 0; dy <= 255; dy++)
    for (int dx = dy ? -255 : 0; dx <= 255; dx++) {
      uint8_t b = lspf_grad_to_bin (dx, dy, n_orient, g_min);
      c[dy * GRAD_SIDE + dx] = b;
      c[-dy * GRAD_SIDE - dx] = b;
    }
  st->lut_orient = n_orient;
  st->lut_gmin = g_min;
  st->lut_ok = true;
  return true;
}

/* One row of the map: central differences of the padded luma rows
 * (pixel i of the region at index i + off, one replicated pixel past
 * each frame edge), each (dx, dy) looked up. */
void
grad_row (const uint8_t * up, const uint8_t * mid, const uint8_t * down,
    int off, int w, const uint8_t * lut_c, uint8_t * out)
{
  int i = 0;
#if CV_SIMD128
  /* index dx + 511 dy as one 16x16 -> 32-bit dot product of (dx, dy)
   * with (1, 511) */
  const cv::v_int16x8 coef = cv::v_reinterpret_as_s16 (cv::v_setall_u32
      ((uint32_t) GRAD_SIDE << 16 | 1u));
  int32_t idx[8];
  for (; i + 8 <= w; i += 8) {
    int p = i + off;
    cv::v_int16x8 l = cv::v_reinterpret_as_s16 (cv::v_load_expand (mid + p -
            1));
    cv::v_int16x8 r = cv::v_reinterpret_as_s16 (cv::v_load_expand (mid + p +
            1));
    cv::v_int16x8 u = cv::v_reinterpret_as_s16 (cv::v_load_expand (up + p));
    cv::v_int16x8 d = cv::v_reinterpret_as_s16 (cv::v_load_expand (down + p));
    cv::v_int16x8 dx = r - l, dy = d - u, z0, z1;
    cv::v_zip (dx, dy, z0, z1);
    cv::v_store (idx, cv::v_dotprod (z0, coef));
    cv::v_store (idx + 4, cv::v_dotprod (z1, coef));
    for (int k = 0; k < 8; k++)
      out[i + k] = lut_c[idx[k]];
  }
#endif
  for (; i < w; i++) {
    int p = i + off;
    out[i] = lut_c[(down[p] - up[p]) * GRAD_SIDE + mid[p + 1] - mid[p - 1]];
  }
}

void
simd_grad_map (const LspfDspOps * ops, const LspfFrame * f,
    const LspfRect * r, int n_orient, int g_min, uint8_t * map,
    int map_stride, uint8_t * scratch)
{
  Simd *st = get (ops);
  int x0 = r->x, y0 = r->y, w = r->width, h = r->height;

  if (x0 < 0 || y0 < 0 || w < 1 || h < 1 || x0 > f->width - w
      || y0 > f->height - h)
    return;
  /* the columns the reference reads: one more each side, in the frame */
  int bx0 = x0 > 0 ? x0 - 1 : 0;
  int bx1 = x0 + w < f->width ? x0 + w + 1 : f->width;
  int bw = bx1 - bx0, pitch = bw + 2, off = x0 - bx0 + 1;

  try {
    grow (st->luma, (size_t) 3 * pitch);
  }
  catch (...) {
    lspf_grad_map_ref (f, r, n_orient, g_min, map, map_stride, scratch);
    return;
  }
  if (!ensure_grad_lut (st, n_orient, g_min)) {
    lspf_grad_map_ref (f, r, n_orient, g_min, map, map_stride, scratch);
    return;
  }
  const uint8_t *lut_c = st->grad_lut.data () + (size_t) 255 * GRAD_SIDE +
      255;
  uint8_t *rows[3] = { st->luma.data (), st->luma.data () + pitch,
    st->luma.data () + 2 * pitch
  };
  auto load = [&](int y, uint8_t * dst) {
    luma_row (f, y, bx0, bw, dst + 1);
    dst[0] = dst[1];            /* the frame's edge pixel repeated */
    dst[bw + 1] = dst[bw];
  };

  load (y0 > 0 ? y0 - 1 : 0, rows[0]);
  load (y0, rows[1]);
  for (int j = 0; j < h; j++) {
    int y = y0 + j, yb = y + 1 < f->height ? y + 1 : y;
    load (yb, rows[2]);
    grad_row (rows[0], rows[1], rows[2], off, w, lut_c,
        map + (size_t) j * map_stride);
    uint8_t *tmp = rows[0];
    rows[0] = rows[1];
    rows[1] = rows[2];
    rows[2] = tmp;
  }
}

/* ------------------------------------------------------------------ */
#if defined(__aarch64__)
/* The places' block sums on arm64 (lspf_block_sums_ref's integers): 16
 * pixels' lik[v] a step by 64-byte table lookups (TBL), one per 64
 * entries up to the table's last nonzero one (one for a colour map of
 * 48 bins): TBL gives 0 for an index past 63, and v - 64 k (mod 256) is
 * past 63 for every v outside table k's entries; then the band's
 * columns summed in 16 bits (257 rows of 255 fit), then each block's. */
bool
block_sums_neon (const uint8_t * map, int stride, int rows, int s, int nb,
    const uint8_t * lik, uint64_t * out, uint16_t * cols)
{
  uint8x16x4_t tab[4];
  int w = nb * s, ntab = 0, x;

  if (rows > 257)
    return false;
  for (int k = 0; k < 256; k++)
    if (lik[k])
      ntab = k / 64 + 1;
  for (int k = 0; k < ntab; k++)
    tab[k] = vld1q_u8_x4 (lik + 64 * k);
  std::memset (cols, 0, sizeof (uint16_t) * w);
  for (int y = 0; y < rows && ntab > 0; y++) {
    const uint8_t *row = map + (size_t) y * stride;
    for (x = 0; x + 16 <= w; x += 16) {
      uint8x16_t v = vld1q_u8 (row + x);
      uint8x16_t l = vqtbl4q_u8 (tab[0], v);
      for (int k = 1; k < ntab; k++)
        l = vorrq_u8 (l, vqtbl4q_u8 (tab[k], vsubq_u8 (v,
                    vdupq_n_u8 ((uint8_t) (64 * k)))));
      vst1q_u16 (cols + x, vaddw_u8 (vld1q_u16 (cols + x),
              vget_low_u8 (l)));
      vst1q_u16 (cols + x + 8, vaddw_high_u8 (vld1q_u16 (cols + x + 8), l));
    }
    for (; x < w; x++)
      cols[x] = (uint16_t) (cols[x] + lik[row[x]]);
  }
  for (int b = 0; b < nb; b++) {
    const uint16_t *c = cols + (size_t) b * s;
    uint64_t a = 0;
    for (x = 0; x < s; x++)
      a += c[x];
    out[b] = a;
  }
  return true;
}
#endif

/* The places' block sums (lspf_block_sums_ref): AVX2 where the CPU has
 * it, NEON on arm64, else the reference. */
void
simd_block_sums (const LspfDspOps * ops, const uint8_t * map, int stride,
    int rows, int s, int nb, const uint8_t * lik, uint64_t * out)
{
#if LSPF_HAVE_AVX2 || defined(__aarch64__)
  Simd *st = get (ops);
#if LSPF_HAVE_AVX2
  bool fast = st->avx2;
#else
  bool fast = true;
#endif

  if (fast && s > 0 && nb > 0) {
    try {
      grow (st->place_cols, (size_t) nb * s);
    }
    catch (...) {
      lspf_block_sums_ref (map, stride, rows, s, nb, lik, out);
      return;
    }
#if LSPF_HAVE_AVX2
    if (lspf_block_sums_avx2 (map, stride, rows, s, nb, lik, out,
            st->place_cols.data ()))
      return;
#else
    if (block_sums_neon (map, stride, rows, s, nb, lik, out,
            st->place_cols.data ()))
      return;
#endif
  }
#else
  (void) ops;
#endif
  lspf_block_sums_ref (map, stride, rows, s, nb, lik, out);
}

/* Cell features: lspf_cell_features_ref, the same sums in the same order */

/* Columns of a patch row whose gradients are found at once, and the
 * pixels of a band of rows found at once (cell_band). */
const int CELL_CHUNK = 256;
const int BAND_PIXELS = 4 * CELL_CHUNK;

/* The gradients' orientation sectors and magnitudes as the reference
 * finds them, 8 pixels at a time.  The reference's three bisection steps
 * find the largest k with cos14[k] dy - sin14[k] dx >= 0 (the sign of an
 * exact cross product: true for the sectors' lower edges below the
 * gradient's angle, a prefix of k), so the sector is the count of those
 * tests that hold, k = 1..7.  With |dx|, |dy| < 2^14 (a resampled 8-bit
 * luma has 12 bits) they are exact in 16-bit lanes: k = 2, 4, 6 compare
 * dy - dx, dx and dx + dy with 0 (their sin14 and cos14 are 0 or
 * +-11585), the others are 16 x 16 -> 32-bit dot products of (dy, dx)
 * with (cos14, -sin14).  With @sgn, a gradient turned round for that
 * adds LSPF_CELL_ORIENT (lspf_cell_bin_signed).  A zero gradient goes to
 * the spare bin.  The magnitude is sqrt of the same exact double dx^2 +
 * dy^2, and sqrt is correctly rounded in vector form as in scalar
 * form. */
#if CV_SIMD128 && CV_SIMD128_64F
struct Grad8
{
  cv::v_int16x8 k1, k3, k5, k7, z16, spare, half;
  cv::v_uint16x8 lim;
  cv::v_int32x4 four;

  static cv::v_int16x8 pair (int lo, int hi)
  {
    return cv::v_reinterpret_as_s16 (cv::v_setall_u32 ((uint32_t) (uint16_t)
            hi << 16 | (uint16_t) lo));
  }

  explicit Grad8 (bool sgn)
  {
    k1 = pair (15137, -6270);
    k3 = pair (6270, -15137);
    k5 = pair (-6270, -15137);
    k7 = pair (-15137, -6270);
    z16 = cv::v_setzero_s16 ();
    spare = cv::v_setall_s16 (sgn ? LSPF_CELL_SIGNED_ORIENT : LSPF_CELL_ORIENT);
    /* added to the sector of a gradient turned round */
    half = cv::v_setall_s16 (sgn ? LSPF_CELL_ORIENT : 0);
    lim = cv::v_setall_u16 (1 << 14);
    four = cv::v_setall_s32 (4);
  }

  /* pixels k .. k+7 into @bins[0..7] and @mags[0..7] (their row
   * neighbours k - 1 and k + 8 are read); false, having written nothing,
   * where a difference is past the bound */
  inline bool operator () (const int *up, const int *row, const int *down,
      int k, int16_t * bins, double *mags) const
  {
    /* saturating packs: a difference past 16 bits fails the bound */
    cv::v_int16x8 dx = cv::v_pack (cv::v_load (row + k + 1) -
        cv::v_load (row + k - 1), cv::v_load (row + k + 5) -
        cv::v_load (row + k + 3));
    cv::v_int16x8 dy = cv::v_pack (cv::v_load (down + k) - cv::v_load (up +
            k), cv::v_load (down + k + 4) - cv::v_load (up + k + 4));
    if (cv::v_check_any ((cv::v_abs (dx) | cv::v_abs (dy)) >= lim))
      return false;
    /* unsigned orientation: the half plane dy > 0, or dy = 0, dx >= 0 */
    cv::v_int16x8 flip = (dy < z16) | ((dy == z16) & (dx < z16));
    cv::v_int16x8 ax = (dx ^ flip) - flip, ay = (dy ^ flip) - flip;
    cv::v_int16x8 p0, p1;
    cv::v_zip (ay, ax, p0, p1);
    /* 4 + the sign masks of the four dot products: their count >= 0 */
    cv::v_int32x4 c0 = four + (cv::v_dotprod (p0, k1) >> 31)
        + (cv::v_dotprod (p0, k3) >> 31) + (cv::v_dotprod (p0, k5) >> 31)
        + (cv::v_dotprod (p0, k7) >> 31);
    cv::v_int32x4 c1 = four + (cv::v_dotprod (p1, k1) >> 31)
        + (cv::v_dotprod (p1, k3) >> 31) + (cv::v_dotprod (p1, k5) >> 31)
        + (cv::v_dotprod (p1, k7) >> 31);
    cv::v_int16x8 n = cv::v_pack (c0, c1) - ((ay >= ax) + (ax <= z16)
        + (ax + ay <= z16)) + (flip & half);
    cv::v_store (bins, cv::v_select ((dx == z16) & (dy == z16), spare, n));
    /* dx^2 + dy^2 in double from the 14-bit differences: OpenCV's NEON
     * int32 -> double conversion goes through float, exact only below
     * 2^24, which the differences are and their squares not */
    cv::v_int32x4 x[2], y[2];
    cv::v_expand (dx, x[0], x[1]);
    cv::v_expand (dy, y[0], y[1]);
    for (int h = 0; h < 2; h++) {
      cv::v_float64x2 xl = cv::v_cvt_f64 (x[h]);
      cv::v_float64x2 xh = cv::v_cvt_f64_high (x[h]);
      cv::v_float64x2 yl = cv::v_cvt_f64 (y[h]);
      cv::v_float64x2 yh = cv::v_cvt_f64_high (y[h]);
      cv::v_store (mags + 4 * h, cv::v_sqrt (xl * xl + yl * yl));
      cv::v_store (mags + 4 * h + 2, cv::v_sqrt (xh * xh + yh * yh));
    }
    return true;
  }
};
#endif

/* Pixel @k of a row of @mw (its edges repeated) as the reference finds
 * it, into @bin and @mag. */
static inline void
cell_pixel (const int *up, const int *row, const int *down, int mw, int k,
    bool sgn, int16_t * bin, double *mag)
{
  int il = k > 0 ? k - 1 : k, ir = k + 1 < mw ? k + 1 : k;
  int dx = row[ir] - row[il], dy = down[k] - up[k];

  *bin = (int16_t) (sgn ? lspf_cell_bin_signed (dx, dy) :
      lspf_cell_bin (dx, dy));
  *mag = std::sqrt ((double) dx * dx + (double) dy * dy);
}

/* Pixels i0 .. i1-1 of row @row (@up, @down: the rows above and below,
 * edges repeated) into @bins and @mags.  Rows with larger differences
 * than the vector step's bound take the reference's scalar steps from
 * there on. */
void
cell_row (const int *up, const int *row, const int *down, int mw, int i0,
    int i1, bool sgn, int16_t * bins, double *mags)
{
  int i = i0;

  for (; i < i1 && (i == 0 || i + 1 >= mw); i++)
    cell_pixel (up, row, down, mw, i, sgn, bins + (i - i0), mags + (i - i0));
#if CV_SIMD128 && CV_SIMD128_64F
  {
    const Grad8 eight (sgn);
    auto step = [&](int k) {
      return eight (up, row, down, k, bins + (k - i0), mags + (k - i0));
    };
    bool ok = true;
    for (; ok && i + 8 <= i1 && i + 9 <= mw; i += 8)
      ok = step (i);
    if (!ok)
      i -= 8;                   /* that step wrote nothing */
    /* the last pixels before the row's edge pixel (or the chunk's end):
     * one more step ending there, over some pixels again (the same
     * values) */
    int end = std::min (i1, mw - 1), last = end - 8;
    if (ok && i < end && last >= std::max (i0, 1) && last < i && step (last))
      i = end;
  }
#endif
  for (; i < i1; i++)
    cell_pixel (up, row, down, mw, i, sgn, bins + (i - i0), mags + (i - i0));
}

/* The gradients of @rows whole rows of @mw at @row (rows with a row
 * above and below them in the patch: @row - @mw and @row + @rows @mw are
 * read) into @bins and @mags, row after row: one vector pass over the
 * rows as one span, then each row's two edge pixels as cell_row finds
 * them.  False where a difference is past the vector step's bound (the
 * caller then takes cell_row a row at a time). */
static bool
cell_band (const int *row, int mw, int rows, bool sgn, bool avx2,
    int16_t * bins, double *mags)
{
#if CV_SIMD128 && CV_SIMD128_64F
  const Grad8 eight (sgn);
  const int n = mw * rows;
  const int *up = row - mw, *down = row + mw;
  int k = 0;

  if (mw < 2 || n < 8)
    return false;
#if LSPF_HAVE_AVX2
  /* 16 at a time first; a group it stops at is past the bound */
  if (avx2 && (k = lspf_cell_grads_avx2 (up, row, down, n, sgn, bins,
              mags)) + 16 <= n)
    return false;
#else
  (void) avx2;
#endif
  for (; k + 8 <= n; k += 8)
    if (!eight (up, row, down, k, bins + k, mags + k))
      return false;
  if (k < n && !eight (up, row, down, n - 8, bins + n - 8, mags + n - 8))
    return false;
  /* the edge pixels, whose neighbours in the span are another row's */
  for (int r = 0; r < rows; r++) {
    size_t o = (size_t) r * mw;
    cell_pixel (up + o, row + o, down + o, mw, 0, sgn, bins + o, mags + o);
    cell_pixel (up + o, row + o, down + o, mw, mw - 1, sgn,
        bins + o + mw - 1, mags + o + mw - 1);
  }
  return true;
#else
  (void) row;
  (void) mw;
  (void) rows;
  (void) sgn;
  (void) avx2;
  (void) bins;
  (void) mags;
  return false;
#endif
}

/* lspf_cell_finish for @ncell neighbouring cells of a band, two at a
 * time: each lane sums its cell's squares in the reference's order and
 * divides as it does (IEEE division and sqrt are correctly rounded in
 * vector form too), the quotients stored side by side.  The divisions
 * are most of the time the cells take; two a step halve it. */
void
finish_cells (const double (*v)[LSPF_CELL_MAX_CHANNELS], const int64_t * lsum,
    int ncell, int cell, int flags, double *out, int nc, bool avx2)
{
  int c = 0;

#if CV_SIMD128 && CV_SIMD128_64F
  const int no = lspf_cell_orientations (flags);
  const double floor = (double) (cell * cell << LSPF_LUMA_FRAC);
  const cv::v_float64x2 floor2 = cv::v_setall_f64 (floor);
#if LSPF_HAVE_AVX2
  if (avx2)
    c = lspf_finish_cells_avx2 (v, ncell, no, floor, out, nc);
#else
  (void) avx2;
#endif
  for (; c + 2 <= ncell; c += 2) {
    cv::v_float64x2 x[LSPF_CELL_MAX_CHANNELS], norm = cv::v_setzero_f64 ();
    for (int k = 0; k < no; k++) {
      x[k] = cv::v_float64x2 (v[c][k], v[c + 1][k]);
      norm = norm + x[k] * x[k];
    }
    norm = cv::v_sqrt (norm) + floor2;
    for (int k = 0; k < no; k++)
      cv::v_store (out + (size_t) k * nc + c, x[k] / norm);
  }
  /* the vector forms leave the grey channel of their cells */
  if (flags & LSPF_CELL_GREY)
    for (int e = 0; e < c; e++)
      out[(size_t) no * nc + e] = lspf_cell_grey (lsum[e], cell);
#else
  (void) avx2;
#endif
  for (; c < ncell; c++)
    lspf_cell_finish (v[c], lsum[c], cell, flags, out + c, nc);
}

void
simd_cell_features (const LspfDspOps * ops, const int *p, int mw, int mh,
    int cell, int flags, double *out)
{
  const bool grey = (flags & LSPF_CELL_GREY) != 0;
  const bool sgn = (flags & LSPF_CELL_SIGNED) != 0;
  const bool avx2 = get (ops)->avx2_cells;

  if (cell < 1 || mw < cell || mh < cell)
    return;
  if (cell > CELL_CHUNK) {
    lspf_cell_features_ref (p, mw, mh, cell, flags, out);
    return;
  }
  const int cw = mw / cell, ch = mh / cell, nc = cw * ch;
  const int chunk = CELL_CHUNK / cell * cell;
  /* a band's rows at once where a chunk is a whole row */
  const bool whole = cw * cell == mw && mw <= chunk && cell * mw <= BAND_PIXELS;
  int16_t bins[BAND_PIXELS];
  double mags[BAND_PIXELS];
  /* the chunk's cells' sums: each gets its pixels in the reference's
   * order (rows down, then columns), row after row of the band */
  double v[CELL_CHUNK][LSPF_CELL_MAX_CHANNELS];
  int64_t lsum[CELL_CHUNK];

  for (int cy = 0; cy < ch; cy++) {
    for (int i0 = 0; i0 < cw * cell; i0 += chunk) {
      int i1 = std::min (i0 + chunk, cw * cell), ncell = (i1 - i0) / cell;
      /* whole rows of channels at once: the bins reach only those in use,
       * and the rest are never read */
      std::memset (v, 0, sizeof (v[0]) * ncell);
      std::memset (lsum, 0, sizeof (lsum[0]) * ncell);
      const int j0 = cy * cell;
      /* the patch's first and last rows repeat themselves above and
       * below: those bands a row at a time */
      const bool band = whole && j0 > 0 && j0 + cell < mh
          && cell_band (p + (size_t) j0 * mw, mw, cell, sgn, avx2, bins,
          mags);
      for (int j = j0; j < j0 + cell; j++) {
        int ju = j > 0 ? j - 1 : j, jd = j + 1 < mh ? j + 1 : j;
        const int *row = p + (size_t) j * mw;
        const int16_t *rb = bins;
        const double *rm = mags;
        if (band) {
          rb += (size_t) (j - j0) * mw;
          rm += (size_t) (j - j0) * mw;
        } else {
          cell_row (p + (size_t) ju * mw, row, p + (size_t) jd * mw, mw, i0,
              i1, sgn, bins, mags);
        }
        if (cell == 4) {
          /* the filters' cells, unrolled: the same additions in order */
          for (int c = 0; c < ncell; c++) {
            double *vc = v[c];
            const int16_t *b = rb + 4 * c;
            const double *m = rm + 4 * c;
            vc[b[0]] += m[0];
            vc[b[1]] += m[1];
            vc[b[2]] += m[2];
            vc[b[3]] += m[3];
          }
          if (grey)             /* the mean is read only with grey */
            for (int c = 0; c < ncell; c++) {
              const int *q = row + i0 + 4 * c;
              lsum[c] += (int64_t) q[0] + q[1] + q[2] + q[3];
            }
          continue;
        }
        for (int c = 0; c < ncell; c++) {
          double *vc = v[c];
          if (grey) {           /* the mean is read only with grey */
            int64_t ls = 0;
            for (int k = c * cell; k < (c + 1) * cell; k++) {
              vc[rb[k]] += rm[k];
              ls += row[i0 + k];
            }
            lsum[c] += ls;
          } else {
            for (int k = c * cell; k < (c + 1) * cell; k++)
              vc[rb[k]] += rm[k];
          }
        }
      }
      finish_cells (v, lsum, ncell, cell, flags,
          out + (size_t) cy * cw + i0 / cell, nc, avx2);
    }
  }
}

/* ------------------------------------------------------------------ */
/* Scores: lspf_measure_score, same operations in the same order        */

/* Bhattacharyya with the square roots of the counts from a table (sqrt is
 * correctly rounded, so the table holds the very same doubles); every
 * other case is the measure's one written form. */
double
score_one (const Simd * st, LspfMeasure m, const LspfRefHist * ref,
    const uint32_t * c, uint32_t total_u)
{
  int n = ref->n_bins;

  if (total_u == 0 || n < 1 || (unsigned) m >= LSPF_MEASURE_COUNT)
    return 0.0;
  if (m == LSPF_MEASURE_BHATTACHARYYA && total_u < SQRT_TABLE_MAX) {
    const double *sq = st->sqrt_table.data (), *sp = ref->sqrt_p;
    double bc = 0.0;
    int i = 0;

    /* every count is at most the total */
#if CV_SIMD128
    /* A zero count adds sp[i] * sq[0] = +0.0 or -0.0 (sp[i] is finite,
     * the square root of a share), which leaves bc as it is: bc starts
     * at +0.0 and a sum in round-to-nearest is -0.0 only when both terms
     * are.  So of each 16 bins only the nonzero counts are added, still
     * in bin order: the same double. */
    const cv::v_uint32x4 z = cv::v_setzero_u32 ();
    for (; i + 16 <= n; i += 16) {
      cv::v_int16x8 a = cv::v_pack (cv::v_reinterpret_as_s32 (cv::v_load (c
                  + i) == z), cv::v_reinterpret_as_s32 (cv::v_load (c + i +
                  4) == z));
      cv::v_int16x8 b = cv::v_pack (cv::v_reinterpret_as_s32 (cv::v_load (c
                  + i + 8) == z), cv::v_reinterpret_as_s32 (cv::v_load (c +
                  i + 12) == z));
      unsigned nz = ~(unsigned) cv::v_signmask (cv::v_pack (a, b)) & 0xffff;
      for (; nz; nz &= nz - 1) {
        int j = i + (int) trailingZeros32 (nz);
        bc += sp[j] * sq[c[j]];
      }
    }
#endif
    for (; i < n; i++)
      bc += sp[i] * sq[c[i]];
    return lspf_clamp01 (bc / sq[total_u]);
  }
  /* A direct call: UBSan checks C++ calls through C function pointers
   * with a runtime a C program does not load. */
  return lspf_measure_score (m, ref, c, total_u);
}

void
simd_scores (const LspfDspOps * ops, LspfMeasure measure,
    const LspfRefHist * ref, const uint32_t * hists, const uint32_t * totals,
    int n, double *scores)
{
  const Simd *st = get (ops);

  for (int k = 0; k < n; k++)
    scores[k] = score_one (st, measure, ref,
        hists + (size_t) k * ref->n_bins, totals[k]);
}

}                               /* namespace lspf_simd */

using namespace lspf_simd;

int
lspf_dsp_simd_init (LspfDspOps * ops, const char **why)
{
  Simd *st = new (std::nothrow) Simd;

  if (!st) {
    *why = "simd: out of memory";
    return -1;
  }
  try {
    st->sqrt_table.resize (SQRT_TABLE_MAX);
    for (uint32_t i = 0; i < SQRT_TABLE_MAX; i++)
      st->sqrt_table[i] = std::sqrt ((double) i);
  }
  catch (...) {
    delete st;
    *why = "simd: out of memory";
    return -1;
  }
  {
    const char *hsv = std::getenv ("LSPF_SIMD_HSV");
    const char *cells = std::getenv ("LSPF_SIMD_CELLS");
    bool avx2 = cpu_has_avx2 ();
    st->avx2 = avx2;
    /* LSPF_SIMD_CELLS=128: the cells' gradients by the 128-bit step
     * alone, as where there is no AVX2 (the tests run both) */
    st->avx2_cells = avx2 && !(cells && std::strcmp (cells, "128") == 0);
    if (hsv && std::strcmp (hsv, "fused") == 0) {
      st->fused_hsv = true;
    } else if (hsv && std::strcmp (hsv, "opencv") == 0) {
      st->fused_hsv = false;
    } else if (avx2) {
      st->fused_hsv = st->avx2_hsv = true;
    } else {
      st->fused_hsv = FUSED_HSV_DEFAULT;
    }
  }
  ops->name = "simd";
  ops->bin_map = simd_bin_map;
  ops->histograms = simd_histograms;
  ops->scores = simd_scores;
  ops->grad_map = simd_grad_map;
  ops->cell_features = simd_cell_features;
  ops->block_sums = simd_block_sums;
  ops->luma_row = simd_luma_row;
  ops->priv = st;
  return 0;
}

void
lspf_dsp_simd_fini (LspfDspOps * ops)
{
  delete get (ops);
  ops->priv = nullptr;
}

