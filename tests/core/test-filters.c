/* gst-lspf: tests of the correlation filters and what they are built of
 *
 * The deterministic sine and cosine against libm, the FFT against a
 * direct DFT and its radix-2 stages, the luma sampler against its
 * cells' means, the scale filter on a target that grows and shrinks, the
 * template term on a target that moves and beside a look-alike of the
 * same colours, its peak-to-sidelobe ratio, and hostile sizes.
 *
 * SPDX-License-Identifier: LGPL-2.1-or-later
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "lspf.h"
#include "lspf-patch.h"
#include "lspf-scale.h"
#include "lspf-template.h"
#include "test-util.h"
#include "lspf-synth.h"

/* The cell features' shortcut of the orientation sector agrees with the
 * edge map's everywhere a resampled luma difference can reach. */
static void
test_cell_bin (void)
{
  int dx, dy, bad = 0;
  const int m = 255 << LSPF_LUMA_FRAC;

  for (dy = -m; dy <= m; dy += (dy > -64 && dy < 64) ? 1 : 7)
    for (dx = -m; dx <= m; dx += (dx > -64 && dx < 64) ? 1 : 7) {
      int u = lspf_cell_bin (dx, dy), s = lspf_cell_bin_signed (dx, dy);
      int turned = dy < 0 || (dy == 0 && dx < 0);
      bad += u != lspf_grad_to_bin (dx, dy, LSPF_CELL_ORIENT, 1);
      /* signed: the unsigned sector, the other half for a gradient
       * pointing the other way; a zero gradient in the spare bin */
      if (dx == 0 && dy == 0)
        bad += s != LSPF_CELL_SIGNED_ORIENT;
      else
        bad += s != u + (turned ? LSPF_CELL_ORIENT : 0);
    }
  CHECK (bad == 0, "%d gradients in another sector", bad);
  CHECK (lspf_cell_bin_signed (5, 1) == 0 && lspf_cell_bin_signed (-5, -1)
      == LSPF_CELL_ORIENT && lspf_cell_bin_signed (0, 3) == 4
      && lspf_cell_bin_signed (0, -3) == 12, "signed sectors");
}

static void
test_sincos (void)
{
  int n, k, bad = 0;
  double worst = 0.0;

  for (n = 1; n <= 70; n++) {
    for (k = -n; k <= 2 * n; k++) {
      double s, c, a = 2.0 * M_PI * (((k % n) + n) % n) / n;
      double e;
      lspf_sincos_turn (k, n, &s, &c);
      e = fmax (fabs (s - sin (a)), fabs (c - cos (a)));
      if (e > worst)
        worst = e;
      if (e > 2e-15)
        MISMATCH (bad, "n %d k %d: %.17g %.17g", n, k, s, c);
    }
  }
  CHECK (bad == 0, "%d angles off by up to %g", bad, worst);
}

static void
test_fft (void)
{
  enum { N = 32 };
  double re[N], im[N], dr[N], di[N], twr[N / 2], twi[N / 2];
  uint64_t st = 7;
  int i, k, bad = 0;

  lspf_fft_twiddles (N, twr, twi);
  for (i = 0; i < N; i++) {
    re[i] = test_rand (&st) / 4294967296.0 - 0.5;
    im[i] = test_rand (&st) / 4294967296.0 - 0.5;
  }
  for (k = 0; k < N; k++) {
    dr[k] = di[k] = 0.0;
    for (i = 0; i < N; i++) {
      double a = -2.0 * M_PI * k * i / N;
      dr[k] += re[i] * cos (a) - im[i] * sin (a);
      di[k] += re[i] * sin (a) + im[i] * cos (a);
    }
  }
  {
    double r2[N], i2[N];
    memcpy (r2, re, sizeof (re));
    memcpy (i2, im, sizeof (im));
    lspf_fft (r2, i2, N, 1, 0, twr, twi);
    for (k = 0; k < N; k++)
      if (fabs (r2[k] - dr[k]) > 1e-12 || fabs (i2[k] - di[k]) > 1e-12)
        MISMATCH (bad, "bin %d: %g %g against %g %g", k, r2[k], i2[k],
            dr[k], di[k]);
    /* The inverse, divided by N, gives the signal back. */
    lspf_fft (r2, i2, N, 1, 1, twr, twi);
    for (i = 0; i < N; i++)
      if (fabs (r2[i] / N - re[i]) > 1e-14 || fabs (i2[i] / N - im[i]) > 1e-14)
        MISMATCH (bad, "inverse %d", i);
  }
  CHECK (bad == 0, "%d FFT mismatches", bad);

  /* Several transforms at once, side by side (an odd count, so that
   * pairs and a single one are taken) or apart, give each bit for bit
   * what it gives alone. */
  {
    enum { M = 5 };
    double br[N * M], bi[N * M], er[N * M], ei[N * M], one_r[N], one_i[N];
    int m, d, inv, same = 1;
    for (d = 0; d < 2; d++) {
      for (inv = 0; inv < 2; inv++) {
        int stride = d ? 1 : M, dist = d ? N : 1;
        for (i = 0; i < N * M; i++) {
          br[i] = test_rand (&st) / 4294967296.0 - 0.5;
          bi[i] = test_rand (&st) / 4294967296.0 - 0.5;
        }
        for (m = 0; m < M; m++) {
          for (i = 0; i < N; i++) {
            one_r[i] = br[m * dist + i * stride];
            one_i[i] = bi[m * dist + i * stride];
          }
          lspf_fft (one_r, one_i, N, 1, inv, twr, twi);
          for (i = 0; i < N; i++) {
            er[m * dist + i * stride] = one_r[i];
            ei[m * dist + i * stride] = one_i[i];
          }
        }
        lspf_fft_many (br, bi, N, stride, M, dist, inv, twr, twi);
        same &= memcmp (br, er, sizeof (br)) == 0
            && memcmp (bi, ei, sizeof (bi)) == 0;
      }
    }
    CHECK (same, "transforms at once differ from one at a time");
  }
}

/* The FFT two stages at a time gives, bit for bit, what its radix-2
 * stages one after the other give (written out here), for every size,
 * count, layout and direction. */
static void
radix2 (double *re, double *im, int n, int inverse, const double *twr,
    const double *twi)
{
  int i, j, len, k;

  for (i = 1, j = 0; i < n; i++) {
    int bit = n >> 1;
    for (; j & bit; bit >>= 1)
      j ^= bit;
    j ^= bit;
    if (i < j) {
      double t = re[i];
      re[i] = re[j];
      re[j] = t;
      t = im[i];
      im[i] = im[j];
      im[j] = t;
    }
  }
  for (len = 2; len <= n; len <<= 1)
    for (i = 0; i < n; i += len)
      for (k = 0; k < len / 2; k++) {
        int a = i + k, b = a + len / 2;
        double wr = twr[k * (n / len)];
        double wi = inverse ? -twi[k * (n / len)] : twi[k * (n / len)];
        double xr = re[b] * wr - im[b] * wi, xi = re[b] * wi + im[b] * wr;
        re[b] = re[a] - xr;
        im[b] = im[a] - xi;
        re[a] += xr;
        im[a] += xi;
      }
}

static void
test_fft_stages (void)
{
  enum { MAXN = 128, M = 5 };
  static double br[MAXN * M], bi[MAXN * M], er[MAXN * M], ei[MAXN * M];
  double one_r[MAXN], one_i[MAXN], twr[MAXN / 2], twi[MAXN / 2];
  uint64_t st = 11;
  int n, cnt, d, inv, i, m, bad = 0;

  for (n = 1; n <= MAXN; n <<= 1) {
    lspf_fft_twiddles (n, twr, twi);
    for (cnt = 1; cnt <= M; cnt++)
      for (d = 0; d < 2; d++)
        for (inv = 0; inv < 2; inv++) {
          int stride = d ? 1 : cnt, dist = d ? n : 1, sz = n * cnt;
          for (i = 0; i < sz; i++) {
            br[i] = test_rand (&st) / 4294967296.0 - 0.5;
            bi[i] = test_rand (&st) / 4294967296.0 - 0.5;
          }
          for (m = 0; m < cnt; m++) {
            for (i = 0; i < n; i++) {
              one_r[i] = br[m * dist + i * stride];
              one_i[i] = bi[m * dist + i * stride];
            }
            radix2 (one_r, one_i, n, inv, twr, twi);
            for (i = 0; i < n; i++) {
              er[m * dist + i * stride] = one_r[i];
              ei[m * dist + i * stride] = one_i[i];
            }
          }
          lspf_fft_many (br, bi, n, stride, cnt, dist, inv, twr, twi);
          if (memcmp (br, er, sizeof (double) * sz)
              || memcmp (bi, ei, sizeof (double) * sz))
            MISMATCH (bad, "n %d, %d transforms %s, %s", n, cnt,
                d ? "apart" : "side by side", inv ? "inverse" : "forward");
        }
  }
  CHECK (bad == 0, "%d batches differ from the stages one by one", bad);
}

/* The region cell of frame coordinate @v, clamped to [@lo, @hi]. */
/* A sampler's region [x0, x1) x [y0, y1) at @step, and the patch read:
 * the rectangle at (left, top), pw x ph, into mw x mh pixels. */
typedef struct
{
  double x0, y0, x1, y1;
  int step;
  double left, top, pw, ph;
  int mw, mh;
} SamplerCase;

/* A @w x @h frame of random luma (the seed @seed), its chroma planes the
 * same bytes: the samplers read the luma only. */
static LspfFrame
noise_frame (uint8_t * luma, int w, int h, uint64_t seed)
{
  LspfFrame f;
  int i;

  for (i = 0; i < w * h; i++)
    luma[i] = (uint8_t) (test_rand (&seed) >> 24);
  memset (&f, 0, sizeof (f));
  f.format = LSPF_FORMAT_I420;
  f.width = w;
  f.height = h;
  f.planes[0] = f.planes[1] = f.planes[2] = luma;
  f.strides[0] = w;
  f.strides[1] = f.strides[2] = w / 2;
  return f;
}

static int
cell_index (double v, int origin, int step, int lo, int hi)
{
  double c = floor ((v - origin) / step);
  return c < lo ? lo : (c > hi ? hi : (int) c);
}

/* A patch pixel is the rounded mean of the region cells it covers (each
 * cell the luma every step-th pixel, edge pixels repeated), as written
 * out here: patches finer and coarser than the region (the first read
 * from the frame, the second through the region's table), and finer
 * across than down, or on some rows only, regions out of
 * the frame, steps 1 to 3, columns of more cells than the sampler holds
 * at once, and more columns than it handles at once. */
static void
test_sampler (void)
{
  enum { W = 1500, H = 23 };
  static const SamplerCase cases[] = {
    {10, 2, 60, 20, 1, 12.5, 3.25, 40, 15, 64, 32},
    {10, 2, 60, 20, 1, 12.5, 3.25, 40, 15, 8, 5},
    /* finer across only; finer on some rows and not others */
    {10, 2, 60, 20, 1, 12.5, 3.25, 40, 15, 64, 5},
    {10, 2, 60, 20, 1, 12.5, 3.25, 40, 15, 64, 10},
    {-7.5, -4, 30, 30, 2, -7.5, -4, 37.5, 34, 16, 16},
    {100, 0, 400, 23, 3, 101, 1, 290, 20, 33, 7},
    {0, 0, 1400, 23, 1, 0, 0, 1400, 23, 7, 3},
    {5, 5, 1300, 20, 1, 5, 5, 1290, 14, 1200, 4},
  };
  static uint8_t luma[W * H];
  LspfFrame f = noise_frame (luma, W, H, 5);
  int c, i, j, bad = 0;

  for (c = 0; c < (int) (sizeof (cases) / sizeof (cases[0])); c++) {
    LspfLumaSampler s;
    int *out = malloc (sizeof (int) * cases[c].mw * cases[c].mh), wrong = 0;

    memset (&s, 0, sizeof (s));
    CHECK (out && lspf_sampler_prepare (&s, NULL, &f, cases[c].x0,
            cases[c].y0, cases[c].x1, cases[c].y1, cases[c].step) == LSPF_OK,
        "case %d: prepared", c);
    lspf_sampler_patch (&s, cases[c].left, cases[c].top, cases[c].pw,
        cases[c].ph, cases[c].mw, cases[c].mh, out);
    for (j = 0; j < cases[c].mh; j++) {
      double t = cases[c].top, ph = cases[c].ph;
      int mh = cases[c].mh;
      int y0 = cell_index (t + ph * j / mh, s.y0, s.step, 0, s.h - 1);
      int y1 = cell_index (t + ph * (j + 1) / mh, s.y0, s.step, y0 + 1, s.h);
      for (i = 0; i < cases[c].mw; i++) {
        double l = cases[c].left, pw = cases[c].pw;
        int mw = cases[c].mw, cx, cy;
        int x0 = cell_index (l + pw * i / mw, s.x0, s.step, 0, s.w - 1);
        int x1 = cell_index (l + pw * (i + 1) / mw, s.x0, s.step, x0 + 1,
            s.w);
        int64_t sum = 0, n = (int64_t) (x1 - x0) * (y1 - y0);
        for (cy = y0; cy < y1; cy++)
          for (cx = x0; cx < x1; cx++) {
            int x = s.x0 + cx * s.step, y = s.y0 + cy * s.step;
            x = x < 0 ? 0 : (x >= W ? W - 1 : x);
            y = y < 0 ? 0 : (y >= H ? H - 1 : y);
            sum += luma[y * W + x];
          }
        if (out[j * mw + i] != (int) ((sum * (1 << LSPF_LUMA_FRAC) + n / 2)
                / n))
          wrong++;
      }
    }
    if (wrong)
      MISMATCH (bad, "case %d: %d patch pixels wrong", c, wrong);
    /* Read again after a coarse patch of the whole region (its table
     * built by then, if it was not): the same pixels. */
    {
      size_t np = (size_t) cases[c].mw * cases[c].mh;
      int *again = malloc (sizeof (int) * np), coarse[9];
      CHECK (again != NULL, "case %d: memory", c);
      lspf_sampler_patch (&s, cases[c].x0, cases[c].y0,
          cases[c].x1 - cases[c].x0, cases[c].y1 - cases[c].y0, 3, 3, coarse);
      lspf_sampler_patch (&s, cases[c].left, cases[c].top, cases[c].pw,
          cases[c].ph, cases[c].mw, cases[c].mh, again);
      if (memcmp (again, out, sizeof (int) * np) != 0)
        MISMATCH (bad, "case %d: read again, not the same", c);
      free (again);
    }
    free (out);
    lspf_sampler_clear (&s);
  }
  CHECK (bad == 0, "%d patches differ from the cells' means", bad);
}

/* lspf_sampler_patch_exact(): each patch pixel the mean of the region
 * cells under its real-valued rectangle, each counted by the share of it
 * inside, as written out here (within a unit of the rounding, the sums'
 * order differing): patches finer than the region (a cell cut by up to
 * four pixels) and coarser (runs of whole cells between cut ones), steps 1
 * to 3, rectangles out of the frame and of the region (edge cells
 * repeat). */
static void
test_sampler_exact (void)
{
  enum { W = 90, H = 70 };
  static const SamplerCase cases[] = {
    {10, 5, 40, 30, 1, 12.3, 7.9, 17.4, 11.1, 28, 16},
    {10, 5, 40, 30, 1, 12.3, 7.9, 17.4, 11.1, 5, 3},
    {0, 0, 90, 70, 2, 3.7, 2.2, 80.5, 61.3, 12, 9},
    {-6, -4, 30, 30, 3, -5.5, -3.25, 34.1, 33.3, 7, 40},
    {20, 20, 50, 50, 1, 15.2, 44.6, 40.7, 12.9, 10, 6},
  };
  static uint8_t luma[W * H];
  LspfFrame f = noise_frame (luma, W, H, 11);
  int c, i, j, bad = 0;

  for (c = 0; c < (int) (sizeof (cases) / sizeof (cases[0])); c++) {
    LspfLumaSampler s;
    int mw = cases[c].mw, mh = cases[c].mh, wrong = 0;
    int *out = malloc (sizeof (int) * mw * mh);

    memset (&s, 0, sizeof (s));
    CHECK (out && lspf_sampler_prepare (&s, NULL, &f, cases[c].x0,
            cases[c].y0, cases[c].x1, cases[c].y1, cases[c].step) == LSPF_OK,
        "exact case %d: prepared", c);
    lspf_sampler_patch_exact (&s, cases[c].left, cases[c].top, cases[c].pw,
        cases[c].ph, mw, mh, out);
    for (j = 0; j < mh; j++) {
      double ph = cases[c].ph, t = cases[c].top;
      double v0 = (t + ph * j / mh - s.y0) / s.step;
      double v1 = (t + ph * (j + 1) / mh - s.y0) / s.step;
      v0 = v0 < 0 ? 0 : (v0 > s.h - 1 ? s.h - 1 : v0);
      v1 = v1 > s.h ? s.h : v1;
      v1 = v1 < v0 + 1e-3 ? v0 + 1e-3 : v1;
      for (i = 0; i < mw; i++) {
        double pw = cases[c].pw, l = cases[c].left, sum = 0.0, area = 0.0;
        double u0 = (l + pw * i / mw - s.x0) / s.step;
        double u1 = (l + pw * (i + 1) / mw - s.x0) / s.step;
        int cx, cy, want;
        u0 = u0 < 0 ? 0 : (u0 > s.w - 1 ? s.w - 1 : u0);
        u1 = u1 > s.w ? s.w : u1;
        u1 = u1 < u0 + 1e-3 ? u0 + 1e-3 : u1;
        for (cy = (int) floor (v0); cy < v1; cy++)
          for (cx = (int) floor (u0); cx < u1; cx++) {
            double ox = fmin (u1, cx + 1.0) - fmax (u0, cx);
            double oy = fmin (v1, cy + 1.0) - fmax (v0, cy);
            int x = s.x0 + cx * s.step, y = s.y0 + cy * s.step;
            x = x < 0 ? 0 : (x >= W ? W - 1 : x);
            y = y < 0 ? 0 : (y >= H ? H - 1 : y);
            sum += ox * oy * luma[y * W + x];
            area += ox * oy;
          }
        want = (int) floor (sum / area * (1 << LSPF_LUMA_FRAC) + 0.5);
        if (abs (out[j * mw + i] - want) > 1)
          wrong++;
      }
    }
    if (wrong)
      MISMATCH (bad, "exact case %d: %d patch pixels wrong", c, wrong);
    free (out);
    lspf_sampler_clear (&s);
  }
  CHECK (bad == 0, "%d exact patches differ from the cells' shares", bad);
}

/* The luma at the point (@px, @py) of pixel (@x, @y) of a textured grey
 * disc-and-bars target of radius @r at (@cx, @cy) over a plain darker
 * background: its size is told by its edges. */
static int
target_luma (double px, double py, int x, int y, double cx, double cy,
    double r, int offset)
{
  double dx = (px - cx) / r, dy = (py - cy) / r;
  int v = 60 + ((x * 7 + y * 3) % 11);

  if (dx * dx + dy * dy < 1.0) {
    /* Rings and a bar, in the target's own coordinates. */
    int ring = (int) floor (sqrt (dx * dx + dy * dy) * 4.0 + offset);
    v = (ring & 1) ? 220 : 120;
    if (fabs (dy) < 0.15)
      v = 30;
  }
  return v;
}

/* The target, each pixel its luma at the pixel's corner point. */
static void
draw_target (uint8_t * rgb, int w, int h, double cx, double cy, double r,
    int offset)
{
  int x, y;

  for (y = 0; y < h; y++) {
    for (x = 0; x < w; x++) {
      int v = target_luma (x, y, x, y, cx, cy, r, offset);
      rgb[(y * w + x) * 3] = rgb[(y * w + x) * 3 + 1] =
          rgb[(y * w + x) * 3 + 2] = (uint8_t) v;
    }
  }
}

/* draw_target() as a camera sees it: each pixel the mean of 4 x 4 points
 * over its area, so that a target growing by less than a pixel changes
 * the pixels on its borders a little (a point-sampled one changes them
 * only as a border crosses a pixel's corner). */
static void
draw_target_area (uint8_t * rgb, int w, int h, double cx, double cy,
    double r)
{
  int x, y, i, j;

  for (y = 0; y < h; y++) {
    for (x = 0; x < w; x++) {
      int sum = 0;
      for (j = 0; j < 4; j++)
        for (i = 0; i < 4; i++)
          sum += target_luma (x + (i + 0.5) / 4, y + (j + 0.5) / 4, x, y,
              cx, cy, r, 0);
      rgb[(y * w + x) * 3] = rgb[(y * w + x) * 3 + 1] =
          rgb[(y * w + x) * 3 + 2] = (uint8_t) ((sum + 8) / 16);
    }
  }
}

static LspfFrame
rgb_frame (uint8_t * rgb, int w, int h)
{
  LspfFrame f;

  memset (&f, 0, sizeof (f));
  f.format = LSPF_FORMAT_RGB;
  f.width = w;
  f.height = h;
  f.planes[0] = rgb;
  f.strides[0] = 3 * w;
  return f;
}

/* The sampler reading an RGB frame's luma through a cache gives the
 * patches it gives reading the frame itself: for regions in and out of
 * the frame, read in turn (the rows' spans growing either way), in RGB
 * and BGRx, and after the frame's pixels change at the same address and
 * the cache is told; its rows converted by the reference and by the simd
 * path's kernel (where built). */
static void
test_luma_cache (void)
{
  enum { W = 97, H = 61, MW = 40, MH = 24 };
  static const double regions[][5] = {
    {30, 20, 60, 50, 1}, {-10, -6, 20, 14, 1}, {70, 40, 110, 70, 1},
    {5, 5, 90, 55, 2}, {0, 0, 97, 61, 1}, {40, 30, 45, 33, 1},
  };
  static uint8_t px[W * H * 4];
  static int a[MW * MH], b[MW * MH];
  LspfLumaCache cache;
  LspfDspPath got;
  LspfDspOps *simd = lspf_dsp_new (LSPF_DSP_PATH_SIMD, &got, NULL);
  const LspfDspOps *paths[2] = { NULL,
    got == LSPF_DSP_PATH_SIMD ? simd : NULL
  };
  uint64_t st = 17;
  int fmt, round, r, i, bad = 0;

  memset (&cache, 0, sizeof (cache));
  for (fmt = 0; fmt < 4; fmt++) {
    LspfFrame f = rgb_frame (px, W, H);
    if (fmt >= 2 && !paths[1])
      break;
    if (fmt & 1) {
      f.format = LSPF_FORMAT_BGRX;
      f.strides[0] = 4 * W;
    }
    for (round = 0; round < 2; round++) {
      /* new pixels where the last ones were */
      for (i = 0; i < W * H * 4; i++)
        px[i] = (uint8_t) (test_rand (&st) >> 24);
      lspf_luma_cache_forget (&cache);
      for (r = 0; r < (int) (sizeof (regions) / sizeof (regions[0])); r++) {
        const double *g = regions[r];
        LspfLumaSampler plain, kept;
        int k;
        memset (&plain, 0, sizeof (plain));
        memset (&kept, 0, sizeof (kept));
        kept.cache = &cache;
        CHECK (lspf_sampler_prepare (&plain, NULL, &f, g[0], g[1], g[2],
                g[3], (int) g[4]) == LSPF_OK
            && lspf_sampler_prepare (&kept, paths[fmt / 2], &f, g[0], g[1],
                g[2], g[3], (int) g[4]) == LSPF_OK, "region %d prepared", r);
        CHECK (kept.cached, "region %d read through the cache", r);
        /* finer than the region (pixels read), then coarser (the table) */
        for (k = 0; k < 2; k++) {
          int mw = k ? 7 : MW, mh = k ? 5 : MH;
          double w = g[2] - g[0], h = g[3] - g[1];
          lspf_sampler_patch (&plain, g[0], g[1], w, h, mw, mh, a);
          lspf_sampler_patch (&kept, g[0], g[1], w, h, mw, mh, b);
          if (memcmp (a, b, sizeof (int) * mw * mh))
            MISMATCH (bad, "format %d, round %d, region %d, patch %d", fmt,
                round, r, k);
        }
        lspf_sampler_clear (&plain);
        lspf_sampler_clear (&kept);
      }
    }
  }
  lspf_luma_cache_clear (&cache);
  lspf_dsp_free (simd);
  CHECK (bad == 0, "%d patches differ through the cache", bad);
}

static void
test_scale_filter (void)
{
  enum { W = 200, H = 160 };
  uint8_t *rgb = malloc (W * H * 3);
  LspfScaleFilter *s = lspf_scale_new ();
  LspfFrame f = rgb_frame (rgb, W, H);
  double scale = 1.0, r;
  int i, ok;

  draw_target (rgb, W, H, 100, 80, 30, 0);
  ok = lspf_scale_init (s, NULL, &f, 100, 80, 60, 60, 1.0) == LSPF_OK;
  CHECK (ok, "init");
  /* The same frame: the same scale. */
  CHECK (lspf_scale_detect (s, NULL, &f, 100, 80, 1.0) == 1.0, "self");
  /* Grow by 1.5x over 30 frames, then shrink to 0.7x: the estimate
   * follows within a step or two. */
  for (i = 1; i <= 60; i++) {
    r = i <= 30 ? 30 * (1.0 + 0.5 * i / 30) : 45 * (1.0 - 0.35 * (i - 30)
        / 30.0);
    draw_target (rgb, W, H, 100, 80, r, 0);
    scale = lspf_scale_detect (s, NULL, &f, 100, 80, scale);
    lspf_scale_update (s, NULL, &f, 100, 80, scale, 0.025);
    if (getenv ("TEST_VERBOSE"))
      printf ("%d truth %.3f scale %.3f\n", i, r / 30, scale);
    if (i == 30)
      CHECK (fabs (scale / 1.5 - 1.0) < 0.08, "grown to %.3f, not 1.5",
          scale);
  }
  CHECK (fabs (scale / (r / 30) - 1.0) < 0.2, "shrunk to %.3f, not %.3f",
      scale, r / 30);
  /* A slow change, 1.5x over 300 frames (0.11-0.17 % a frame), adds up
   * to one of the filter's 3 % steps only after 18-27 frames and is
   * learnt into the model on the way: read at the strongest scale alone,
   * the estimate stays at 1.00.  Read between its neighbours, it follows
   * (1.32; the rest is still learnt in). */
  draw_target (rgb, W, H, 100, 80, 30, 0);
  CHECK (lspf_scale_init (s, NULL, &f, 100, 80, 60, 60, 1.0)
      == LSPF_OK, "init again");
  scale = 1.0;
  for (i = 1; i <= 300; i++) {
    r = 30 * (1.0 + 0.5 * i / 300);
    draw_target (rgb, W, H, 100, 80, r, 0);
    scale = lspf_scale_detect (s, NULL, &f, 100, 80, scale);
    lspf_scale_update (s, NULL, &f, 100, 80, scale, 0.025);
    if (getenv ("TEST_VERBOSE") && i % 20 == 0)
      printf ("%d truth %.3f scale %.3f\n", i, r / 30, scale);
  }
  CHECK (scale > 1.25, "slow growth to 1.5: %.3f, not half of it", scale);

  /* A small target, 16 pixels across, 1.5x over 60 frames: a scale step
   * is half a pixel of it, and whole-pixel samples held it at 1.00; the
   * exact samples of its model follow (1.47). */
  draw_target_area (rgb, W, H, 100, 80, 8);
  CHECK (lspf_scale_init (s, NULL, &f, 100, 80, 16, 16, 1.0)
      == LSPF_OK, "init small");
  scale = 1.0;
  for (i = 1; i <= 60; i++) {
    r = 8 * (1.0 + 0.5 * i / 60);
    draw_target_area (rgb, W, H, 100, 80, r);
    scale = lspf_scale_detect (s, NULL, &f, 100, 80, scale);
    lspf_scale_update (s, NULL, &f, 100, 80, scale, 0.025);
    if (getenv ("TEST_VERBOSE") && i % 10 == 0)
      printf ("%d truth %.3f scale %.3f (small)\n", i, r / 8, scale);
  }
  CHECK (scale > 1.3, "small target grown to 1.5: %.3f", scale);
  /* Hostile: a huge box far outside the frame reads only edge pixels,
   * with bounded cost, and answers without crashing. */
  CHECK (lspf_scale_init (s, NULL, &f, -1e7, 1e7, 100000, 100000,
          1.0) == LSPF_OK, "huge box");
  scale = lspf_scale_detect (s, NULL, &f, 1e7, -1e7, 1.0);
  CHECK (scale > 0.0 && scale < 2.0, "huge box scale %g", scale);
  lspf_scale_free (s);
  free (rgb);
}

/* The template on cells of signed (@sgn) or unsigned orientations. */
static void
template_case (int sgn)
{
  enum { W = 240, H = 160 };
  uint8_t *rgb = malloc (W * H * 3);
  LspfTemplate *t = lspf_template_new ();
  LspfFrame f = rgb_frame (rgb, W, H);
  double px, py, a, b;

  draw_target (rgb, W, H, 100, 80, 20, 0);
  CHECK (lspf_template_init (t, NULL, &f, 100, 80, 40, 40, sgn) == LSPF_OK,
      "init");
  /* Moved 9 px right and 6 down: the peak follows. */
  draw_target (rgb, W, H, 109, 86, 20, 0);
  CHECK (lspf_template_detect (t, NULL, &f, 100, 80, 40, 40) == LSPF_OK,
      "detect");
  lspf_template_peak (t, &px, &py);
  CHECK (fabs (px - 109) < 4.0 && fabs (py - 86) < 4.0, "peak at %.1f,%.1f",
      px, py);
  a = lspf_template_at (t, 109, 86);
  b = lspf_template_at (t, 100, 80);
  CHECK (a > 0.4 && a > b + 0.2, "answer %.3f at the target, %.3f beside",
      a, b);
  /* Bolme's peak-to-sidelobe ratio: in his tracking range on the target,
   * under his failure cue of 7 on noise without it. */
  a = lspf_template_psr (t);
  CHECK (a >= 20.0, "PSR %.1f on the target", a);
  {
    uint64_t st = 11;
    int i;
    for (i = 0; i < W * H * 3; i++)
      rgb[i] = (uint8_t) (test_rand (&st) >> 24);
  }
  lspf_template_detect (t, NULL, &f, 100, 80, 40, 40);
  a = lspf_template_psr (t);
  CHECK (a < 7.0, "PSR %.1f on noise", a);
  /* A look-alike with the same grey levels but another layout (rings
   * shifted by half a period) answers lower than the target. */
  draw_target (rgb, W, H, 100, 80, 20, 1);
  lspf_template_detect (t, NULL, &f, 100, 80, 40, 40);
  b = lspf_template_at (t, 100, 80);
  draw_target (rgb, W, H, 100, 80, 20, 0);
  lspf_template_detect (t, NULL, &f, 100, 80, 40, 40);
  a = lspf_template_at (t, 100, 80);
  CHECK (a > b + 0.2, "target %.3f, look-alike %.3f", a, b);
  /* Out of the window: no answer. */
  CHECK (lspf_template_at (t, 100 + 500, 80) == 0.0, "outside");
  {
    /* A second filter answering the first one's sampling (the judge on
     * a still estimate) answers as its own sampling of the same window
     * would, to the bit; another window is not that sampling. */
    LspfTemplate *j = lspf_template_new ();
    double r1, r2, p1, p2, x1, y1, x2, y2;
    draw_target (rgb, W, H, 104, 83, 20, 0);
    CHECK (lspf_template_init (j, NULL, &f, 100, 80, 40, 40, sgn) == LSPF_OK,
        "second init");
    draw_target (rgb, W, H, 107, 85, 20, 0);
    CHECK (lspf_template_sampled (j, 100, 80, 40, 40)
        && !lspf_template_sampled (j, 100, 81, 40, 40)
        && !lspf_template_sampled (j, 100, 80, 40, 42), "sampled window");
    lspf_template_detect (j, NULL, &f, 100, 80, 40, 40);
    r1 = lspf_template_at (j, 106, 84);
    p1 = lspf_template_psr (j);
    lspf_template_peak (j, &x1, &y1);
    lspf_template_detect (t, NULL, &f, 100, 80, 40, 40);
    lspf_template_detect_from (j, t);
    r2 = lspf_template_at (j, 106, 84);
    p2 = lspf_template_psr (j);
    lspf_template_peak (j, &x2, &y2);
    CHECK (r1 == r2 && p1 == p2 && x1 == x2 && y1 == y2,
        "answer %.17g / %.17g, PSR %.17g / %.17g", r1, r2, p1, p2);
    lspf_template_free (j);
  }
  /* Hostile sizes. */
  lspf_template_init (t, NULL, &f, 1e9, -1e9, 1e9, 1e9, sgn);
  lspf_template_detect (t, NULL, &f, 0, 0, 1, 1);
  a = lspf_template_at (t, 0, 0);
  CHECK (a >= 0.0 && a <= 1.0, "tiny box answer %g", a);
  lspf_template_free (t);
  free (rgb);
}

/* Signed orientations tell a target from its negative (bright on dark
 * against dark on bright), which unsigned ones cannot: they see the same
 * edges there. */
static void
template_negative (int sgn, double *pos, double *neg)
{
  enum { W = 240, H = 160 };
  uint8_t *rgb = malloc (W * H * 3);
  LspfTemplate *t = lspf_template_new ();
  LspfFrame f = rgb_frame (rgb, W, H);
  int i;

  draw_target (rgb, W, H, 100, 80, 20, 0);
  CHECK (lspf_template_init (t, NULL, &f, 100, 80, 40, 40, sgn) == LSPF_OK,
      "init");
  lspf_template_detect (t, NULL, &f, 100, 80, 40, 40);
  *pos = lspf_template_at (t, 100, 80);
  for (i = 0; i < W * H * 3; i++)
    rgb[i] = (uint8_t) (255 - rgb[i]);
  lspf_template_detect (t, NULL, &f, 100, 80, 40, 40);
  *neg = lspf_template_at (t, 100, 80);
  lspf_template_free (t);
  free (rgb);
}

static void
test_template (void)
{
  double sp, sn, up, un;

  template_case (1);
  template_case (0);
  template_negative (1, &sp, &sn);
  template_negative (0, &up, &un);
  printf ("target / its negative: signed %.3f / %.3f, unsigned %.3f / "
      "%.3f\n", sp, sn, up, un);
  CHECK (sp > 0.8 && up > 0.8, "the target itself: %.3f, %.3f", sp, up);
  CHECK (sn < un - 0.2 && sn < sp - 0.4, "its negative: signed %.3f, "
      "unsigned %.3f", sn, un);
}

/* A tracker with both filters over a moving synthetic target, every
 * frame's result into @out (@n frames). */
static void
track_synth (LspfResult * out, int n)
{
  enum { W = 160, H = 120, TW = 24, TH = 30 };
  uint8_t *rgb = malloc (W * H * 3);
  LspfConfig cfg;
  LspfTracker *t;
  LspfRect box = { 40, 40, TW, TH };
  LspfFrame f = rgb_frame (rgb, W, H);
  int i;

  lspf_config_init (&cfg);
  t = lspf_tracker_new (&cfg, NULL);
  synth_background (rgb, W, H, 3 * W, 5);
  synth_target (rgb, W, H, 3 * W, box.x, box.y, TW, TH);
  lspf_tracker_set_target (t, &f, &box, &out[0]);
  for (i = 1; i < n; i++) {
    synth_background (rgb, W, H, 3 * W, 5 + i % 3);
    synth_target (rgb, W, H, 3 * W, 40 + i, 40 + i / 2, TW + i / 8, TH);
    lspf_tracker_update (t, &f, &out[i]);
  }
  lspf_tracker_free (t);
  free (rgb);
}

/* The AVX forms of the filters' loops (the FFT, the template's learning
 * and answer, the scale filter's transform) give the bits of the others:
 * the same results, frame by frame, with them and without. */
static void
test_avx_same (void)
{
  enum { N = 40 };
  static LspfResult a[N], b[N];
  int i, bad = 0;

  if (!lspf_have_avx ()) {
    printf ("no AVX on this machine: its forms are not compared\n");
    return;
  }
  track_synth (a, N);
  lspf_use_avx (0);
  CHECK (!lspf_have_avx (), "AVX kept off");
  track_synth (b, N);
  lspf_use_avx (1);
  for (i = 0; i < N; i++)
    if (a[i].state != b[i].state || memcmp (&a[i].box, &b[i].box,
            sizeof (LspfRect)) || a[i].cx != b[i].cx || a[i].cy != b[i].cy
        || a[i].scale != b[i].scale || a[i].score != b[i].score
        || a[i].confidence != b[i].confidence || a[i].spread != b[i].spread)
      MISMATCH (bad, "frame %d", i);
  CHECK (bad == 0, "%d frames differ with AVX and without", bad);
  CHECK (a[N - 1].state == LSPF_STATE_TRACKING, "a target followed");
}

/* The tracker with both filters on: it follows the synthetic target as
 * well as without them, and frames of any size, boxes half outside and
 * changes of size stay safe. */
static void
test_tracker_with_filters (void)
{
  enum { W = 160, H = 120, TW = 24, TH = 30 };
  static const int sizes[][2] = { {1, 1}, {2, 3}, {37, 23}, {W, H} };
  uint8_t *rgb = malloc (W * H * 3);
  LspfConfig cfg;
  LspfTracker *t;
  LspfResult res;
  LspfRect box = { 40, 40, TW, TH };
  int i, k, far = 0, outside = 0;

  lspf_config_init (&cfg);
  cfg.template_weight = 0.5;
  cfg.scale_rate = 0.025;
  t = lspf_tracker_new (&cfg, NULL);
  CHECK (t != NULL, "tracker");
  synth_background (rgb, W, H, 3 * W, 5);
  synth_target (rgb, W, H, 3 * W, box.x, box.y, TW, TH);
  {
    LspfFrame f = rgb_frame (rgb, W, H);
    CHECK (lspf_tracker_set_target (t, &f, &box, &res) == LSPF_OK, "target");
  }
  for (i = 1; i <= 60; i++) {
    int x = 40 + i, y = 40 + i / 2;
    LspfFrame f = rgb_frame (rgb, W, H);
    synth_background (rgb, W, H, 3 * W, 5);
    synth_target (rgb, W, H, 3 * W, x, y, TW, TH);
    lspf_tracker_update (t, &f, &res);
    if (fabs (res.cx - (x + TW / 2.0)) > 6 || fabs (res.cy - (y + TH / 2.0))
        > 6)
      far++;
  }
  CHECK (far <= 3, "%d of 60 frames more than 6 px off", far);
  CHECK (res.scale > 0.8 && res.scale < 1.25, "scale %.3f of a target that "
      "keeps its size", res.scale);
  /* Tiny frames and back. */
  for (k = 0; k < 4; k++) {
    for (i = 0; i < 3; i++) {
      LspfFrame f = rgb_frame (rgb, sizes[k][0], sizes[k][1]);
      LspfRect odd = { sizes[k][0] - 1, -5, 1000, 3 };
      if (i == 1)
        lspf_tracker_set_target (t, &f, &odd, &res);
      if (lspf_tracker_update (t, &f, &res) == LSPF_OK
          && (res.box.x < 0 || res.box.y < 0
              || res.box.x + res.box.width > f.width
              || res.box.y + res.box.height > f.height))
        outside++;
    }
  }
  CHECK (outside == 0, "%d boxes outside their frame", outside);
  lspf_tracker_free (t);
  free (rgb);
}

int
main (void)
{
  test_sincos ();
  test_cell_bin ();
  test_fft ();
  test_fft_stages ();
  test_sampler ();
  test_sampler_exact ();
  test_luma_cache ();
  test_scale_filter ();
  test_template ();
  test_tracker_with_filters ();
  test_avx_same ();
  return test_summary ("filters");
}
