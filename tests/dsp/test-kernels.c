/* gst-lspf: tests of the reference kernels (no OpenCV needed)
 *
 * SPDX-License-Identifier: LGPL-2.1-or-later
 */
#include "lspf-dsp.h"
#include "lspf-dsp-impl.h"
#include "test-util.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

/* ---------------------------------------------------------------------- */
/* HSV                                                                      */

static void
check_hsv (int r, int g, int b, int eh, int es, int ev)
{
  uint8_t h, s, v;

  lspf_rgb_to_hsv (r, g, b, &h, &s, &v);
  CHECK (h == eh && s == es && v == ev,
      "rgb (%d,%d,%d): hsv (%d,%d,%d), expected (%d,%d,%d)", r, g, b, h, s, v,
      eh, es, ev);
}

static void
test_hsv_known (void)
{
  int k;

  /* hdiv[255] = round (122880 / 255) = 482, sdiv[255] = 4096.
   * green:   h' = B-R+2d = 510:  (510*482 + 2048) >> 12 = 60
   * blue:    h' = R-G+4d = 1020: (1020*482 + 2048) >> 12 = 120
   * yellow:  V = R, h' = G-B = 255: (255*482 + 2048) >> 12 = 30
   * cyan:    V = G, h' = 765: (765*482 + 2048) >> 12 = 90
   * magenta: V = R, h' = -255: floor (-120862 / 4096) = -30, + 180 = 150 */
  check_hsv (255, 0, 0, 0, 255, 255);
  check_hsv (0, 255, 0, 60, 255, 255);
  check_hsv (0, 0, 255, 120, 255, 255);
  check_hsv (255, 255, 0, 30, 255, 255);
  check_hsv (0, 255, 255, 90, 255, 255);
  check_hsv (255, 0, 255, 150, 255, 255);
  check_hsv (0, 0, 0, 0, 0, 0);
  check_hsv (255, 255, 255, 0, 0, 255);
  for (k = 1; k < 255; k += 7)
    check_hsv (k, k, k, 0, 0, k);
  /* d = 1, V = R = 1, h' = -1: hdiv[1] = 122880, floor (-120832 / 4096)
   * = -30 -> 150; sdiv[1] = 1044480: S = (1044480 + 2048) >> 12 = 255 */
  check_hsv (1, 0, 1, 150, 255, 1);
  /* half red: V = 128, d = 128, sdiv[128] = 8160: S = 255 */
  check_hsv (128, 0, 0, 0, 255, 128);
}

/* The algorithm of OpenCV written out again with its run-time tables
 * (cvRound = lrint in the default rounding mode) and an arithmetic shift;
 * checks the compile-time tables and the branch order on all 2^24
 * colours. */
static void
test_hsv_all_vs_formula (void)
{
  int sdiv[256], hdiv[256], i, ties = 0, bad = 0;
  int r, g, b;

  sdiv[0] = hdiv[0] = 0;
  for (i = 1; i < 256; i++) {
    double qs = (255 << 12) / (1. * i), qh = (180 << 12) / (6. * i);

    /* no quotient is halfway: half-even and half-up rounding agree */
    if (qs - floor (qs) == 0.5 || qh - floor (qh) == 0.5)
      ties++;
    sdiv[i] = (int) lrint (qs);
    hdiv[i] = (int) lrint (qh);
  }
  CHECK (ties == 0, "%d tables entries are exact ties", ties);

  for (r = 0; r < 256; r++)
    for (g = 0; g < 256; g++)
      for (b = 0; b < 256; b++) {
        int v = b, vmin = b, d, h, s, vr, vg;
        uint8_t oh, os, ov;

        v = v < g ? g : v;
        v = v < r ? r : v;
        vmin = vmin > g ? g : vmin;
        vmin = vmin > r ? r : vmin;
        d = v - vmin;
        vr = v == r ? -1 : 0;
        vg = v == g ? -1 : 0;
        s = (d * sdiv[v] + (1 << 11)) >> 12;
        h = (vr & (g - b)) + (~vr & ((vg & (b - r + 2 * d))
                + ((~vg) & (r - g + 4 * d))));
        h = (int) floor ((h * hdiv[d] + (1 << 11)) / 4096.0);
        h += h < 0 ? 180 : 0;

        lspf_rgb_to_hsv (r, g, b, &oh, &os, &ov);
        if (oh != h || os != s || ov != v)
          MISMATCH (bad, "rgb (%d,%d,%d): (%d,%d,%d) vs formula (%d,%d,%d)",
              r, g, b, oh, os, ov, h, s, v);
      }
  CHECK (bad == 0, "%d of 2^24 colours differ from the formula", bad);
}

/* Against the textbook float HSV: within one unit, hue circularly. */
static void
test_hsv_float (void)
{
  uint64_t rng = 0x9e3779b97f4a7c15ULL;
  int n, bad = 0, max_err = 0;

  for (n = 0; n < 200000; n++) {
    uint32_t x = test_rand (&rng);
    int r = x & 255, g = (x >> 8) & 255, b = (x >> 16) & 255;
    int mx = r > g ? (r > b ? r : b) : (g > b ? g : b);
    int mn = r < g ? (r < b ? r : b) : (g < b ? g : b);
    double d = mx - mn, fh = 0.0, fs = mx ? 255.0 * d / mx : 0.0;
    uint8_t h, s, v;
    double dh, ds;

    if (d > 0) {
      if (mx == r)
        fh = 60.0 * (g - b) / d;
      else if (mx == g)
        fh = 60.0 * (b - r) / d + 120.0;
      else
        fh = 60.0 * (r - g) / d + 240.0;
      if (fh < 0)
        fh += 360.0;
    }
    fh /= 2.0;

    lspf_rgb_to_hsv (r, g, b, &h, &s, &v);
    dh = fabs (h - fh);
    if (dh > 90.0)
      dh = 180.0 - dh;
    ds = fabs (s - fs);
    if (dh > max_err)
      max_err = (int) ceil (dh);
    if (dh > 1.0 || ds > 1.0 || v != mx || h >= 180)
      MISMATCH (bad, "rgb (%d,%d,%d): hsv (%d,%d,%d), float (%.2f,%.2f,%d)",
          r, g, b, h, s, v, fh, fs, mx);
  }
  CHECK (bad == 0, "%d random colours off by more than 1", bad);
}

/* ---------------------------------------------------------------------- */
/* YUV                                                                      */

static void
test_yuv_float (void)
{
  int y, u, v, bad = 0;
  uint8_t r, g, b;

  /* all 2^24 triples against float BT.601 (Y below 16 clamps as in
   * OpenCV) */
  for (y = 0; y < 256; y++)
    for (u = 0; u < 256; u++)
      for (v = 0; v < 256; v++) {
        double yy = 1.164 * (y > 16 ? y - 16 : 0);
        double fr = yy + 1.596 * (v - 128);
        double fg = yy - 0.813 * (v - 128) - 0.391 * (u - 128);
        double fb = yy + 2.018 * (u - 128);

        fr = fr < 0 ? 0 : fr > 255 ? 255 : fr;
        fg = fg < 0 ? 0 : fg > 255 ? 255 : fg;
        fb = fb < 0 ? 0 : fb > 255 ? 255 : fb;
        lspf_yuv_to_rgb (y, u, v, &r, &g, &b);
        if (fabs (r - fr) > 2 || fabs (g - fg) > 2 || fabs (b - fb) > 2)
          MISMATCH (bad, "yuv (%d,%d,%d): rgb (%d,%d,%d) float (%.1f,%.1f,%.1f)",
              y, u, v, r, g, b, fr, fg, fb);
      }
  CHECK (bad == 0, "%d YUV triples off by more than 2", bad);

  /* black, white and grey of limited range */
  lspf_yuv_to_rgb (16, 128, 128, &r, &g, &b);
  CHECK (r == 0 && g == 0 && b == 0, "black: %d %d %d", r, g, b);
  lspf_yuv_to_rgb (235, 128, 128, &r, &g, &b);
  CHECK (r == 255 && g == 255 && b == 255, "white: %d %d %d", r, g, b);
  lspf_yuv_to_rgb (0, 128, 128, &r, &g, &b);
  CHECK (r == 0 && g == 0 && b == 0, "below black: %d %d %d", r, g, b);
  /* (110 * 1220542 + 2^19) >> 20 = 128 */
  lspf_yuv_to_rgb (126, 128, 128, &r, &g, &b);
  CHECK (r == 128 && g == 128 && b == 128, "grey: %d %d %d", r, g, b);
}

/* Every matrix and range: the table's coefficients are the exact matrix
 * rounded to 20 bits (BT.601 limited range: OpenCV's), and the integer
 * conversion is within 1 of the exact one on a grid of triples; for
 * limited range over the whole byte range, clamped. */
static void
test_yuv_matrices (void)
{
  static const double krkb[LSPF_YUV_MATRIX_COUNT][2] = {
    {0.299, 0.114}, {0.2126, 0.0722}, {0.2627, 0.0593}, {0.212, 0.087},
    {0.30, 0.11}
  };
  int bad = 0;

  for (int m = 0; m < LSPF_YUV_MATRIX_COUNT; m++)
    for (int rg = 0; rg < LSPF_YUV_RANGE_COUNT; rg++) {
      const LspfYuvCoeffs *c = lspf_yuv_coeffs (m, rg);
      double kr = krkb[m][0], kb = krkb[m][1], kg = 1.0 - kr - kb;
      double ys = rg ? 1.0 : 255.0 / 219.0, cs = rg ? 1.0 : 255.0 / 224.0;
      double e[5] = { ys, 2 * (1 - kr) * cs, -2 * kr * (1 - kr) / kg * cs,
        -2 * kb * (1 - kb) / kg * cs, 2 * (1 - kb) * cs
      };
      int got[5] = { c->cy, c->cvr, c->cvg, c->cug, c->cub };
      int opencv = m == LSPF_YUV_BT601 && rg == LSPF_YUV_LIMITED;

      CHECK (lspf_yuv_matrix_names[m].nick != NULL, "matrix %d unnamed", m);
      CHECK (c->y_offset == (rg ? 0 : 16), "%s range %d: offset %d",
          lspf_yuv_matrix_names[m].nick, rg, c->y_offset);
      for (int k = 0; k < 5; k++) {
        /* OpenCV's 1.164, 1.596 ... are within 0.2 % */
        double want = e[k] * (1 << 20), tol = opencv ? 2e-3 * fabs (want) :
            0.5;
        CHECK (fabs (got[k] - want) <= tol, "%s range %d: coefficient %d "
            "is %d, the matrix gives %.1f", lspf_yuv_matrix_names[m].nick,
            rg, k, got[k], want);
      }
      for (int y = 0; y < 256; y++)
        for (int u = 0; u < 256; u += 5)
          for (int v = 0; v < 256; v += 3) {
            uint8_t r, g, b;
            double yy = ys * (y > c->y_offset ? y - c->y_offset : 0);
            double f[3] = { yy + e[1] * (v - 128),
              yy + e[2] * (v - 128) + e[3] * (u - 128),
              yy + e[4] * (u - 128)
            };

            lspf_yuv_to_rgb_with (c, y, u, v, &r, &g, &b);
            for (int k = 0; k < 3; k++)
              f[k] = f[k] < 0 ? 0 : f[k] > 255 ? 255 : f[k];
            if (fabs (r - f[0]) > 1 || fabs (g - f[1]) > 1
                || fabs (b - f[2]) > 1)
              MISMATCH (bad, "%s range %d: yuv (%d,%d,%d) gives (%d,%d,%d), "
                  "exact (%.2f,%.2f,%.2f)", lspf_yuv_matrix_names[m].nick, rg,
                  y, u, v, r, g, b, f[0], f[1], f[2]);
          }
    }
  CHECK (bad == 0, "%d conversions off by more than 1", bad);
  /* full range keeps black and white at 0 and 255 */
  {
    uint8_t r, g, b;
    lspf_yuv_to_rgb_with (lspf_yuv_coeffs (LSPF_YUV_BT709, LSPF_YUV_FULL),
        255, 128, 128, &r, &g, &b);
    CHECK (r == 255 && g == 255 && b == 255, "full white: %d %d %d", r, g, b);
    lspf_yuv_to_rgb_with (lspf_yuv_coeffs (LSPF_YUV_BT709, LSPF_YUV_FULL),
        0, 128, 128, &r, &g, &b);
    CHECK (r == 0 && g == 0 && b == 0, "full black: %d %d %d", r, g, b);
  }
}

/* A frame reads by its own matrix and range: lspf_frame_get_rgb and the
 * bin map of each YUV format agree with lspf_yuv_to_rgb_with. */
static void
test_frame_matrix (void)
{
  /* one 2x2 I420 frame and one 2x1 YUY2 frame of the same pixel */
  uint8_t yp[4] = { 120, 120, 120, 120 }, up[1] = { 100 }, vp[1] = { 180 };
  uint8_t yuy2[4] = { 120, 100, 120, 180 };
  LspfFrame fi = { LSPF_FORMAT_I420, 2, 2, {yp, up, vp}, {2, 1, 1} };
  LspfFrame fy = { LSPF_FORMAT_YUY2, 2, 1, {yuy2, NULL, NULL}, {4, 0, 0} };
  const LspfDspOps *ops = lspf_dsp_ref_ops ();
  LspfBinning bn;
  LspfRect all = { 0, 0, 2, 1 };
  int differ = 0;

  lspf_binning_init_default (&bn);
  for (int m = 0; m < LSPF_YUV_MATRIX_COUNT; m++)
    for (int rg = 0; rg < LSPF_YUV_RANGE_COUNT; rg++) {
      uint8_t r, g, b, r2, g2, b2, h, s, v, map[2];
      uint8_t r601, g601, b601;

      fi.matrix = fy.matrix = m;
      fi.range = fy.range = rg;
      CHECK (lspf_frame_is_valid (&fi) && lspf_frame_is_valid (&fy),
          "matrix %d range %d refused", m, rg);
      lspf_yuv_to_rgb_with (lspf_yuv_coeffs (m, rg), 120, 100, 180, &r, &g,
          &b);
      lspf_frame_get_rgb (&fi, 1, 1, &r2, &g2, &b2);
      CHECK (r == r2 && g == g2 && b == b2, "I420 %d/%d get_rgb", m, rg);
      lspf_frame_get_rgb (&fy, 1, 0, &r2, &g2, &b2);
      CHECK (r == r2 && g == g2 && b == b2, "YUY2 %d/%d get_rgb", m, rg);
      lspf_rgb_to_hsv (r, g, b, &h, &s, &v);
      ops->bin_map (ops, &fi, &all, &bn, map, 2);
      CHECK (map[1] == lspf_hsv_to_bin (&bn, h, s, v), "I420 %d/%d bin", m,
          rg);
      ops->bin_map (ops, &fy, &all, &bn, map, 2);
      CHECK (map[1] == lspf_hsv_to_bin (&bn, h, s, v), "YUY2 %d/%d bin", m,
          rg);
      lspf_yuv_to_rgb (120, 100, 180, &r601, &g601, &b601);
      differ += r != r601 || g != g601 || b != b601;
    }
  /* the choice matters: every other conversion reads this pixel otherwise */
  CHECK (differ == LSPF_YUV_MATRIX_COUNT * LSPF_YUV_RANGE_COUNT - 1,
      "%d conversions differ from BT.601 limited", differ);
  fi.matrix = LSPF_YUV_MATRIX_COUNT;
  CHECK (!lspf_frame_is_valid (&fi), "unknown matrix accepted");
  fi.matrix = 0;
  fi.range = (LspfYuvRange) - 1;
  CHECK (!lspf_frame_is_valid (&fi), "unknown range accepted");
}

/* ---------------------------------------------------------------------- */
/* Bins                                                                     */

static void
test_binning (void)
{
  LspfBinning b;
  int n;

  lspf_binning_init_default (&b);
  CHECK (b.h_bins == 8 && b.s_bins == 4 && b.v_bins == 16 && b.s_min == 50
      && b.v_min == 51, "default %d %d %d %d %d", b.h_bins, b.s_bins,
      b.v_bins, b.s_min, b.v_min);
  n = lspf_binning_n_bins (&b);
  CHECK (n == 48, "default n_bins %d", n);
  /* The rest of these tests use 8 x 8 + 8 bins, worked out by hand. */
  b.s_bins = 8;
  b.v_bins = 8;
  b.s_min = 26;
  n = lspf_binning_n_bins (&b);

  CHECK (lspf_binning_n_bins (NULL) == 0, "NULL");
  b.h_bins = 0;
  CHECK (lspf_binning_n_bins (&b) == 0, "h_bins 0");
  b.h_bins = 33;
  CHECK (lspf_binning_n_bins (&b) == 0, "h_bins 33");
  b.h_bins = 32;
  b.s_bins = 16;
  b.v_bins = 16;
  /* 32 * 16 + 16 = 528 > 256 */
  CHECK (lspf_binning_n_bins (&b) == 0, "528 bins");
  b.h_bins = 15;
  b.s_bins = 16;
  b.v_bins = 16;
  CHECK (lspf_binning_n_bins (&b) == 256, "256 bins: %d",
      lspf_binning_n_bins (&b));
  b.v_bins = 17;
  CHECK (lspf_binning_n_bins (&b) == 0, "v_bins 17");
  b.v_bins = 1;
  b.s_bins = 17;
  CHECK (lspf_binning_n_bins (&b) == 0, "s_bins 17");
  b.s_bins = 1;
  b.h_bins = 1;
  CHECK (lspf_binning_n_bins (&b) == 2, "1x1+1: %d", lspf_binning_n_bins (&b));
  b.s_min = -1;
  CHECK (lspf_binning_n_bins (&b) == 0, "s_min -1");
  b.s_min = 256;
  CHECK (lspf_binning_n_bins (&b) == 0, "s_min 256");
  b.s_min = 255;
  b.v_min = 256;
  CHECK (lspf_binning_n_bins (&b) == 0, "v_min 256");
  b.v_min = -1;
  CHECK (lspf_binning_n_bins (&b) == 0, "v_min -1");
  b.v_min = 0;
  CHECK (lspf_binning_n_bins (&b) == 2, "edges valid");
}

static void
test_bins (void)
{
  LspfBinning b;
  int n, h, s, v, bad = 0;

  lspf_binning_init_default (&b);
  b.s_bins = 8;
  b.v_bins = 8;
  b.s_min = 26;
  n = lspf_binning_n_bins (&b);

  /* grey or dark: V-only bins 64..71 */
  CHECK (lspf_hsv_to_bin (&b, 0, 0, 0) == 64, "black");
  CHECK (lspf_hsv_to_bin (&b, 0, 0, 255) == 71, "white");
  CHECK (lspf_hsv_to_bin (&b, 100, 25, 200) == 64 + 200 * 8 / 256,
      "s below s_min");
  CHECK (lspf_hsv_to_bin (&b, 100, 255, 50) == 64 + 50 * 8 / 256,
      "v below v_min");
  /* chromatic: (h*8/180)*8 + s*8/256 */
  CHECK (lspf_hsv_to_bin (&b, 0, 26, 51) == 0 * 8 + 26 * 8 / 256,
      "thresholds are inclusive");
  CHECK (lspf_hsv_to_bin (&b, 179, 255, 255) == 7 * 8 + 7, "h 179 s 255: %d",
      lspf_hsv_to_bin (&b, 179, 255, 255));
  CHECK (lspf_hsv_to_bin (&b, 90, 128, 128) == 4 * 8 + 4, "middle");

  /* every HSV value lands in a bin below n_bins, V-only iff grey/dark */
  for (h = 0; h < 180; h++)
    for (s = 0; s < 256; s++)
      for (v = 0; v < 256; v += 5) {
        int bin = lspf_hsv_to_bin (&b, h, s, v);
        int grey = s < b.s_min || v < b.v_min;

        if (bin >= n || (grey != (bin >= b.h_bins * b.s_bins)))
          MISMATCH (bad, "hsv (%d,%d,%d) -> bin %d", h, s, v, bin);
      }
  CHECK (bad == 0, "%d HSV values in a wrong bin", bad);

  /* the largest binning still fits a byte */
  b.h_bins = 15;
  b.s_bins = 16;
  b.v_bins = 16;
  CHECK (lspf_hsv_to_bin (&b, 179, 255, 255) == 14 * 16 + 15, "max hs");
  CHECK (lspf_hsv_to_bin (&b, 179, 0, 255) == 255, "max v");
}

/* ---------------------------------------------------------------------- */
/* Measures                                                                 */

#define EPS 1e-12

static double
score_of (LspfMeasure m, const uint32_t * ref_counts, const uint32_t * c,
    int n)
{
  LspfRefHist ref;
  uint32_t total = 0;
  int i;

  if (lspf_ref_hist_set (&ref, ref_counts, n) != 0)
    return -1.0;
  for (i = 0; i < n; i++)
    total += c[i];
  return lspf_measure_score (m, &ref, c, total);
}

static void
test_measures (void)
{
  uint32_t a[4] = { 1, 1, 0, 2 }, b[4] = { 2, 0, 1, 1 }, c[4] = { 1, 0, 1, 2 };
  uint32_t a3[4] = { 3, 3, 0, 6 }, uni[4] = { 1, 1, 1, 1 };
  uint32_t uni3[4] = { 3, 3, 3, 3 }, one[4] = { 1, 0, 0, 0 };
  uint32_t d1[2] = { 1, 0 }, d2[2] = { 0, 5 }, zero[4] = { 0, 0, 0, 0 };
  uint32_t big[LSPF_MAX_BINS];
  LspfRefHist ref;
  double sc;
  int m, i;

  CHECK (lspf_ref_hist_set (&ref, zero, 4) == -1, "empty reference");
  CHECK (lspf_ref_hist_set (&ref, a, 0) == -1, "0 bins");
  CHECK (lspf_ref_hist_set (&ref, a, LSPF_MAX_BINS + 1) == -1, "too many");
  CHECK (lspf_ref_hist_set (&ref, a, 4) == 0, "set");
  /* p = (.25, .25, 0, .5), mean .25, deviations (0, 0, -.25, .25) */
  CHECK (ref.n_bins == 4 && ref.p[3] == 0.5 && ref.sqrt_p[0] == 0.5
      && ref.mean == 0.25 && fabs (ref.dev_norm - sqrt (0.125)) < EPS,
      "ref fields %d %g %g %g %g", ref.n_bins, ref.p[3], ref.sqrt_p[0],
      ref.mean, ref.dev_norm);

  for (m = 0; m < LSPF_MEASURE_COUNT; m++) {
    sc = score_of (m, a, a, 4);
    CHECK (fabs (sc - 1.0) < EPS, "%s identical: %.17g",
        lspf_measure_names[m].nick, sc);
    sc = score_of (m, a, a3, 4);
    CHECK (fabs (sc - 1.0) < EPS, "%s scaled: %.17g",
        lspf_measure_names[m].nick, sc);
    sc = score_of (m, d1, d2, 2);
    CHECK (fabs (sc) < EPS, "%s disjoint: %.17g",
        lspf_measure_names[m].nick, sc);
    /* an empty candidate scores 0 */
    lspf_ref_hist_set (&ref, a, 4);
    sc = lspf_measure_score (m, &ref, zero, 0);
    CHECK (sc == 0.0, "%s empty: %g", lspf_measure_names[m].nick, sc);
  }
  CHECK (lspf_measure_score (LSPF_MEASURE_COUNT, &ref, a, 4) == 0.0,
      "unknown measure");
  for (m = 0; m < LSPF_MEASURE_COUNT; m++)
    CHECK (lspf_measure_funcs[m] != NULL, "measure %d has no formula", m);

  /* p = (.25, .25, 0, .5), q = (.5, 0, .25, .25):
   * BC = sqrt (.125) + sqrt (.125) = 1/sqrt 2 */
  sc = score_of (LSPF_MEASURE_BHATTACHARYYA, a, b, 4);
  CHECK (fabs (sc - 1.0 / sqrt (2.0)) < EPS, "bhattacharyya %.17g", sc);
  /* chi2 = .0625/.75 + .0625/.25 + .0625/.25 + .0625/.75 = 2/3,
   * score = 1 - 1/3 */
  sc = score_of (LSPF_MEASURE_CHI_SQUARE, a, b, 4);
  CHECK (fabs (sc - 2.0 / 3.0) < EPS, "chi-square %.17g", sc);
  /* min: .25 + 0 + 0 + .25 */
  sc = score_of (LSPF_MEASURE_INTERSECTION, a, b, 4);
  CHECK (fabs (sc - 0.5) < EPS, "intersection %.17g", sc);
  /* deviations of p (0, 0, -.25, .25) and q (.25, -.25, 0, 0) are
   * orthogonal: r = 0 */
  sc = score_of (LSPF_MEASURE_CORRELATION, a, b, 4);
  CHECK (fabs (sc) < EPS, "correlation orthogonal %.17g", sc);
  /* q = (.25, 0, .25, .5), deviations (0, -.25, 0, .25):
   * r = .0625 / (sqrt .125 * sqrt .125) = .5 */
  sc = score_of (LSPF_MEASURE_CORRELATION, a, c, 4);
  CHECK (fabs (sc - 0.5) < EPS, "correlation %.17g", sc);
  /* anti-correlated: r = -1 -> 0 */
  sc = score_of (LSPF_MEASURE_CORRELATION, b, c, 4);
  CHECK (sc >= 0.0 && sc < 1.0, "correlation range %.17g", sc);
  /* constant histograms: equal -> 1, one constant -> 0 */
  sc = score_of (LSPF_MEASURE_CORRELATION, uni, uni3, 4);
  CHECK (sc == 1.0, "correlation both uniform %.17g", sc);
  sc = score_of (LSPF_MEASURE_CORRELATION, uni, one, 4);
  CHECK (sc == 0.0, "correlation uniform ref %.17g", sc);
  sc = score_of (LSPF_MEASURE_CORRELATION, one, uni, 4);
  CHECK (sc == 0.0, "correlation uniform candidate %.17g", sc);
  /* a uniform pair also scores 1 on the others */
  sc = score_of (LSPF_MEASURE_BHATTACHARYYA, uni, uni3, 4);
  CHECK (fabs (sc - 1.0) < EPS, "bhattacharyya uniform %.17g", sc);

  /* random histograms: every score in [0, 1], and the ops table agrees */
  {
    uint64_t rng = 12345;
    uint32_t hists[3 * LSPF_MAX_BINS], totals[3];
    double scores[3];
    const LspfDspOps *ops = lspf_dsp_ref_ops ();
    int bad = 0, k;

    for (i = 0; i < LSPF_MAX_BINS; i++)
      big[i] = test_rand (&rng) % 50;
    lspf_ref_hist_set (&ref, big, LSPF_MAX_BINS);
    for (k = 0; k < 3; k++) {
      totals[k] = 0;
      for (i = 0; i < LSPF_MAX_BINS; i++) {
        hists[k * LSPF_MAX_BINS + i] = test_rand (&rng) % (k * 30 + 1);
        totals[k] += hists[k * LSPF_MAX_BINS + i];
      }
    }
    for (m = 0; m < LSPF_MEASURE_COUNT; m++) {
      ops->scores (ops, m, &ref, hists, totals, 3, scores);
      for (k = 0; k < 3; k++) {
        double one_score = lspf_measure_score (m, &ref,
            hists + k * LSPF_MAX_BINS, totals[k]);

        if (!(scores[k] >= 0.0 && scores[k] <= 1.0)
            || scores[k] != one_score)
          MISMATCH (bad, "%s box %d: %.17g vs %.17g",
              lspf_measure_names[m].nick, k, scores[k], one_score);
      }
    }
    CHECK (bad == 0, "%d random scores wrong", bad);
  }
}

/* ---------------------------------------------------------------------- */
/* Histograms of boxes                                                      */

static void
test_histograms (void)
{
  enum
  { RW = 10, RH = 8, STRIDE = 13, NB = 7, NBOX = 9 };
  const LspfRect region = { 5, 3, RW, RH };
  const LspfRect boxes[NBOX] = {
    {6, 4, 3, 2},               /* inside */
    {5, 3, RW, RH},             /* the region */
    {0, 0, 8, 6},               /* over the top-left corner */
    {12, 9, 10, 10},            /* over the bottom-right corner */
    {-100, -100, 1000, 1000},   /* around it */
    {20, 3, 4, 4},              /* right of it */
    {6, 4, 0, 3},               /* no width */
    {6, 4, -3, 3},              /* negative width */
    {14, 10, 1, 1},             /* its last pixel */
  };
  uint8_t map[RH * STRIDE];
  uint32_t hists[NBOX * NB], totals[NBOX];
  const LspfDspOps *ops = lspf_dsp_ref_ops ();
  int k, x, y, i;

  /* map pixel (i, j) is frame pixel (region.x + i, region.y + j) */
  for (y = 0; y < RH; y++)
    for (x = 0; x < STRIDE; x++)
      map[y * STRIDE + x] = x < RW ? (uint8_t) ((x * 3 + y * 5) % NB) : 0xee;
  memset (hists, 0xab, sizeof (hists));
  memset (totals, 0xab, sizeof (totals));

  ops->histograms (ops, map, STRIDE, &region, boxes, NBOX, NB, hists, totals);

  for (k = 0; k < NBOX; k++) {
    uint32_t expect[NB] = { 0 }, etotal = 0;
    int same = 1;

    for (y = region.y; y < region.y + RH; y++)
      for (x = region.x; x < region.x + RW; x++)
        if (x >= boxes[k].x && x < boxes[k].x + boxes[k].width
            && y >= boxes[k].y && y < boxes[k].y + boxes[k].height) {
          expect[map[(y - region.y) * STRIDE + x - region.x]]++;
          etotal++;
        }
    for (i = 0; i < NB; i++)
      same &= hists[k * NB + i] == expect[i];
    CHECK (same && totals[k] == etotal, "box %d: total %u, expected %u", k,
        totals[k], etotal);
  }
  CHECK (totals[0] == 6 && totals[1] == RW * RH && totals[2] == 3 * 3
      && totals[3] == 3 * 2 && totals[4] == RW * RH && totals[5] == 0
      && totals[6] == 0 && totals[7] == 0 && totals[8] == 1,
      "totals %u %u %u %u %u %u %u %u %u", totals[0], totals[1], totals[2],
      totals[3], totals[4], totals[5], totals[6], totals[7], totals[8]);

  /* the counts of an empty box are all 0 */
  for (i = 0; i < NB; i++)
    CHECK (hists[5 * NB + i] == 0 && hists[7 * NB + i] == 0, "bin %d", i);
}

/* ---------------------------------------------------------------------- */
/* Frames and bin maps                                                      */

static const char *format_names[LSPF_FORMAT_COUNT] = {
  "RGB", "BGR", "RGBx", "BGRx", "xRGB", "xBGR", "RGBA", "BGRA", "ARGB",
  "ABGR", "I420", "YV12", "NV12", "NV21", "YUY2", "UYVY"
};

/* Minimum bytes of one row of each plane, and plane heights. */
static int
plane_layout (LspfFormat fmt, int w, int h, int row_bytes[3], int rows[3])
{
  int cw = (w + 1) / 2, ch = (h + 1) / 2;

  row_bytes[1] = row_bytes[2] = rows[1] = rows[2] = 0;
  rows[0] = h;
  switch (fmt) {
    case LSPF_FORMAT_RGB:
    case LSPF_FORMAT_BGR:
      row_bytes[0] = 3 * w;
      return 1;
    case LSPF_FORMAT_I420:
    case LSPF_FORMAT_YV12:
      row_bytes[0] = w;
      row_bytes[1] = row_bytes[2] = cw;
      rows[1] = rows[2] = ch;
      return 3;
    case LSPF_FORMAT_NV12:
    case LSPF_FORMAT_NV21:
      row_bytes[0] = w;
      row_bytes[1] = 2 * cw;
      rows[1] = ch;
      return 2;
    case LSPF_FORMAT_YUY2:
    case LSPF_FORMAT_UYVY:
      row_bytes[0] = 4 * cw;
      return 1;
    default:
      row_bytes[0] = 4 * w;
      return 1;
  }
}

typedef struct
{
  LspfFrame f;
  uint8_t *mem[3];
} TestFrame;

static void
test_frame_alloc (TestFrame * t, LspfFormat fmt, int w, int h, int pad,
    uint64_t * rng)
{
  int row_bytes[3], rows[3], np, p;
  size_t i;

  memset (t, 0, sizeof (*t));
  np = plane_layout (fmt, w, h, row_bytes, rows);
  t->f.format = fmt;
  t->f.width = w;
  t->f.height = h;
  for (p = 0; p < np; p++) {
    size_t size;

    t->f.strides[p] = row_bytes[p] + pad;
    size = (size_t) t->f.strides[p] * rows[p];
    t->mem[p] = malloc (size);
    for (i = 0; i < size; i++)
      t->mem[p][i] = (uint8_t) test_rand (rng);
    t->f.planes[p] = t->mem[p];
  }
}

static void
test_frame_free (TestFrame * t)
{
  int p;

  for (p = 0; p < 3; p++)
    free (t->mem[p]);
}

/* Pixel (x, y) read by plane indexing written out per format, to check
 * lspf_frame_get_rgb independently. */
static void
pixel_expected (const LspfFrame * f, int x, int y, uint8_t * r, uint8_t * g,
    uint8_t * b)
{
  static const int off[10][4] = {
    /* bpp, r, g, b */
    {3, 0, 1, 2}, {3, 2, 1, 0}, {4, 0, 1, 2}, {4, 2, 1, 0}, {4, 1, 2, 3},
    {4, 3, 2, 1}, {4, 0, 1, 2}, {4, 2, 1, 0}, {4, 1, 2, 3}, {4, 3, 2, 1}
  };
  const uint8_t *p0 = f->planes[0] + y * f->strides[0];
  const uint8_t *p1 = f->planes[1] ? f->planes[1] + (y / 2) * f->strides[1]
      : NULL;
  const uint8_t *p2 = f->planes[2] ? f->planes[2] + (y / 2) * f->strides[2]
      : NULL;
  int yy, u, v;

  if (f->format < LSPF_FORMAT_I420) {
    const int *o = off[f->format];
    *r = p0[x * o[0] + o[1]];
    *g = p0[x * o[0] + o[2]];
    *b = p0[x * o[0] + o[3]];
    return;
  }
  switch (f->format) {
    case LSPF_FORMAT_I420:
      yy = p0[x];
      u = p1[x / 2];
      v = p2[x / 2];
      break;
    case LSPF_FORMAT_YV12:
      yy = p0[x];
      v = p1[x / 2];
      u = p2[x / 2];
      break;
    case LSPF_FORMAT_NV12:
      yy = p0[x];
      u = p1[x / 2 * 2];
      v = p1[x / 2 * 2 + 1];
      break;
    case LSPF_FORMAT_NV21:
      yy = p0[x];
      v = p1[x / 2 * 2];
      u = p1[x / 2 * 2 + 1];
      break;
    case LSPF_FORMAT_YUY2:
      yy = p0[x / 2 * 4 + (x % 2) * 2];
      u = p0[x / 2 * 4 + 1];
      v = p0[x / 2 * 4 + 3];
      break;
    default:                   /* UYVY */
      yy = p0[x / 2 * 4 + 1 + (x % 2) * 2];
      u = p0[x / 2 * 4];
      v = p0[x / 2 * 4 + 2];
      break;
  }
  lspf_yuv_to_rgb (yy, u, v, r, g, b);
}

static void
check_bin_map (const LspfFrame * f, const LspfRect * rg, const LspfBinning * bn)
{
  const LspfDspOps *ops = lspf_dsp_ref_ops ();
  int stride = rg->width + 5, x, y, bad = 0, outside = 0;
  uint8_t *map = malloc ((size_t) stride * rg->height);

  memset (map, 0xee, (size_t) stride * rg->height);
  ops->bin_map (ops, f, rg, bn, map, stride);
  for (y = 0; y < rg->height; y++) {
    for (x = 0; x < rg->width; x++) {
      uint8_t r, g, b, h, s, v, er, eg, eb, bin;

      lspf_frame_get_rgb (f, rg->x + x, rg->y + y, &r, &g, &b);
      pixel_expected (f, rg->x + x, rg->y + y, &er, &eg, &eb);
      lspf_rgb_to_hsv (r, g, b, &h, &s, &v);
      bin = lspf_hsv_to_bin (bn, h, s, v);
      if (r != er || g != eg || b != eb)
        MISMATCH (bad, "%s %dx%d pixel (%d,%d): get_rgb (%d,%d,%d) vs "
            "(%d,%d,%d)", format_names[f->format], f->width, f->height,
            rg->x + x, rg->y + y, r, g, b, er, eg, eb);
      if (map[y * stride + x] != bin)
        MISMATCH (bad, "%s %dx%d pixel (%d,%d): bin %d, expected %d",
            format_names[f->format], f->width, f->height, rg->x + x,
            rg->y + y, map[y * stride + x], bin);
    }
    for (; x < stride; x++)
      outside += map[y * stride + x] != 0xee;
  }
  CHECK (bad == 0 && outside == 0,
      "%s %dx%d region (%d,%d %dx%d): %d wrong, %d written past the width",
      format_names[f->format], f->width, f->height, rg->x, rg->y, rg->width,
      rg->height, bad, outside);
  free (map);
}

static void
test_bin_map (void)
{
  static const int sizes[][2] = { {1, 1}, {3, 5}, {17, 9}, {2, 2}, {8, 6} };
  uint64_t rng = 777;
  LspfBinning def, wide;
  int fmt, si, pad;

  lspf_binning_init_default (&def);
  wide.h_bins = 15;
  wide.s_bins = 16;
  wide.v_bins = 16;
  wide.s_min = 0;
  wide.v_min = 10;

  for (fmt = 0; fmt < LSPF_FORMAT_COUNT; fmt++)
    for (si = 0; si < (int) (sizeof (sizes) / sizeof (sizes[0])); si++)
      for (pad = 0; pad <= 7; pad += 7) {
        int w = sizes[si][0], h = sizes[si][1];
        TestFrame t;
        LspfRect full = { 0, 0, w, h };

        test_frame_alloc (&t, fmt, w, h, pad, &rng);
        CHECK (lspf_frame_is_valid (&t.f), "%s %dx%d pad %d valid",
            format_names[fmt], w, h, pad);
        check_bin_map (&t.f, &full, &def);
        check_bin_map (&t.f, &full, &wide);
        if (w > 2 && h > 2) {
          /* odd origin: the first pixel is the second of a chroma pair */
          LspfRect inner = { 1, 1, w - 2, h - 1 };
          check_bin_map (&t.f, &inner, &def);
        }
        test_frame_free (&t);
      }
}

/* Contract violations the reference survives without writing out of
 * bounds: a region outside the frame, map values >= n_bins. */
static void
test_misuse (void)
{
  const LspfDspOps *ops = lspf_dsp_ref_ops ();
  static const uint8_t pix[3 * 4 * 4] = { 0 };
  LspfFrame f = { LSPF_FORMAT_RGB, 4, 4, {pix, NULL, NULL}, {12, 0, 0} };
  const LspfRect bad_regions[] = {
    {1, 0, 4, 4}, {0, 1, 4, 4}, {-1, 0, 2, 2}, {0, 0, 0, 2}, {3, 3, 2, 1}
  };
  LspfBinning bn;
  uint8_t map[64], big_map[4] = { 0, 1, 200, 255 };
  uint32_t hist[3 + 4], total;
  LspfRect region = { 0, 0, 4, 1 }, box = { 0, 0, 4, 1 };
  int i, untouched = 1;

  lspf_binning_init_default (&bn);
  for (i = 0; i < (int) (sizeof (bad_regions) / sizeof (bad_regions[0]));
      i++) {
    memset (map, 0xee, sizeof (map));
    ops->bin_map (ops, &f, &bad_regions[i], &bn, map, 8);
    untouched &= map[0] == 0xee && map[63] == 0xee;
  }
  CHECK (untouched, "bin_map wrote for a region outside the frame");

  memset (hist, 0xab, sizeof (hist));
  ops->histograms (ops, big_map, 4, &region, &box, 1, 3, hist, &total);
  CHECK (hist[0] == 1 && hist[1] == 1 && hist[2] == 0 && total == 4
      && hist[3] == 0xabababab, "out-of-range bins: %u %u %u total %u, "
      "next %08x", hist[0], hist[1], hist[2], total, hist[3]);
}

static void
test_get_rgb_packed (void)
{
  /* one pixel R=10 G=20 B=30 with alpha/padding 99, per byte order */
  static const uint8_t bytes[10][4] = {
    {10, 20, 30, 99}, {30, 20, 10, 99}, {10, 20, 30, 99}, {30, 20, 10, 99},
    {99, 10, 20, 30}, {99, 30, 20, 10}, {10, 20, 30, 99}, {30, 20, 10, 99},
    {99, 10, 20, 30}, {99, 30, 20, 10}
  };
  int fmt;

  for (fmt = 0; fmt < LSPF_FORMAT_I420; fmt++) {
    LspfFrame f = { fmt, 1, 1, {bytes[fmt], NULL, NULL}, {4, 0, 0} };
    uint8_t r, g, b;

    lspf_frame_get_rgb (&f, 0, 0, &r, &g, &b);
    CHECK (r == 10 && g == 20 && b == 30, "%s: %d %d %d", format_names[fmt],
        r, g, b);
  }
}

static void
test_frame_valid (void)
{
  static uint8_t buf[4096];
  LspfFrame f;
  int fmt;

  CHECK (!lspf_frame_is_valid (NULL), "NULL frame");
  for (fmt = 0; fmt < LSPF_FORMAT_COUNT; fmt++) {
    int row_bytes[3], rows[3], np, p, w = 3, h = 3;

    np = plane_layout (fmt, w, h, row_bytes, rows);
    memset (&f, 0, sizeof (f));
    f.format = fmt;
    f.width = w;
    f.height = h;
    for (p = 0; p < np; p++) {
      f.planes[p] = buf;
      f.strides[p] = row_bytes[p];
    }
    CHECK (lspf_frame_is_valid (&f), "%s minimal strides", format_names[fmt]);
    for (p = 0; p < np; p++) {
      LspfFrame g = f;

      g.strides[p]--;
      CHECK (!lspf_frame_is_valid (&g), "%s plane %d stride %d too small",
          format_names[fmt], p, g.strides[p]);
      g = f;
      g.planes[p] = NULL;
      CHECK (!lspf_frame_is_valid (&g), "%s plane %d NULL", format_names[fmt],
          p);
    }
    {
      LspfFrame g = f;

      g.width = 0;
      CHECK (!lspf_frame_is_valid (&g), "%s width 0", format_names[fmt]);
      g = f;
      g.height = -1;
      CHECK (!lspf_frame_is_valid (&g), "%s height -1", format_names[fmt]);
    }
  }
  /* odd width 3: two macropixels (8 bytes) a row, NV12 UV row 4 bytes */
  memset (&f, 0, sizeof (f));
  f.format = LSPF_FORMAT_YUY2;
  f.width = 3;
  f.height = 1;
  f.planes[0] = buf;
  f.strides[0] = 8;
  CHECK (lspf_frame_is_valid (&f), "YUY2 3 wide, stride 8");
  f.strides[0] = 7;
  CHECK (!lspf_frame_is_valid (&f), "YUY2 3 wide, stride 7");
  f.format = LSPF_FORMAT_NV12;
  f.strides[0] = 3;
  f.planes[1] = buf;
  f.strides[1] = 4;
  CHECK (lspf_frame_is_valid (&f), "NV12 3 wide");
  f.strides[1] = 3;
  CHECK (!lspf_frame_is_valid (&f), "NV12 3 wide, UV stride 3");
  f.strides[1] = 4;
  f.format = LSPF_FORMAT_COUNT;
  CHECK (!lspf_frame_is_valid (&f), "format COUNT");
  f.format = (LspfFormat) - 1;
  CHECK (!lspf_frame_is_valid (&f), "format -1");
  /* a width whose row size overflows int */
  f.format = LSPF_FORMAT_RGBA;
  f.width = 0x40000000;
  f.strides[0] = 0x7fffffff;
  CHECK (!lspf_frame_is_valid (&f), "huge width");
}

static void
test_ops (void)
{
  const LspfDspOps *ops = lspf_dsp_ref_ops ();

  CHECK (ops != NULL && strcmp (ops->name, "none") == 0 && ops->bin_map
      && ops->histograms && ops->scores, "reference ops table");
}

int
main (void)
{
  test_ops ();
  test_hsv_known ();
  test_hsv_all_vs_formula ();
  test_hsv_float ();
  test_yuv_float ();
  test_yuv_matrices ();
  test_frame_matrix ();
  test_binning ();
  test_bins ();
  test_measures ();
  test_histograms ();
  test_get_rgb_packed ();
  test_frame_valid ();
  test_misuse ();
  test_bin_map ();
  return test_summary ("kernels");
}
