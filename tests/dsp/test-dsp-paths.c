/* gst-lspf: every DSP path against the reference ("none") kernels
 *
 * Usage: test-dsp-paths PATH [random|colours|real]
 * PATH (simd, opencl) must give the reference's bytes for the bin map,
 * the edge-orientation map and the luma rows, its counts for the
 * histograms, its cell
 * features bit for bit, and its
 * scores (bit for bit when the path computes in double; within 1e-6
 * otherwise) on random frames of
 * odd sizes and strides in all 16 formats, on every RGB colour and YUV
 * triple, and on real frames; and the tracker must give the same boxes
 * on a real sequence.  Exit 77 (skipped) when PATH is not available here
 * or the sequences are absent.
 *
 * SPDX-License-Identifier: LGPL-2.1-or-later
 */
#include "lspf.h"
#include "test-util.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#ifdef HAVE_GST_DECODE
#include "benchmark-frames.h"
#endif

#define SKIP 77

static const LspfDspOps *ref;
static LspfDspOps *ops;
static int exact_scores;        /* the path computes scores in double */

/* ---------------------------------------------------------------------- */
/* Frames                                                                   */

typedef struct
{
  LspfFrame f;
  uint8_t *mem[3];
} TFrame;

static int
fmt_bpp (LspfFormat fmt)
{
  return fmt <= LSPF_FORMAT_BGR ? 3 : 4;
}

/* A frame of random bytes, each row padded by @pad bytes. */
static void
tframe_alloc (TFrame * t, LspfFormat fmt, int w, int h, int pad,
    uint64_t * rng)
{
  int cw = (w + 1) / 2, ch = (h + 1) / 2, p, np = 1;
  int rowb[3] = { 0 }, rows[3] = { h, 0, 0 };

  memset (t, 0, sizeof (*t));
  if (fmt < LSPF_FORMAT_I420) {
    rowb[0] = w * fmt_bpp (fmt);
  } else if (fmt <= LSPF_FORMAT_YV12) {
    np = 3;
    rowb[0] = w;
    rowb[1] = rowb[2] = cw;
    rows[1] = rows[2] = ch;
  } else if (fmt <= LSPF_FORMAT_NV21) {
    np = 2;
    rowb[0] = w;
    rowb[1] = 2 * cw;
    rows[1] = ch;
  } else {
    rowb[0] = 4 * cw;
  }
  t->f.format = fmt;
  t->f.width = w;
  t->f.height = h;
  for (p = 0; p < np; p++) {
    int stride = rowb[p] + pad;
    size_t bytes = (size_t) stride * rows[p], i;

    /* exactly the bytes the layout needs: the last row is not padded, so
     * a read past it is caught by ASan/valgrind */
    bytes -= pad;
    t->mem[p] = malloc (bytes);
    for (i = 0; i < bytes; i++)
      t->mem[p][i] = (uint8_t) test_rand (rng);
    t->f.planes[p] = t->mem[p];
    t->f.strides[p] = stride;
  }
}

static void
tframe_free (TFrame * t)
{
  for (int p = 0; p < 3; p++)
    free (t->mem[p]);
}

static void
binnings (LspfBinning bn[4])
{
  lspf_binning_init_default (&bn[0]);
  bn[1] = (LspfBinning) {
  32, 7, 16, 0, 0};
  bn[2] = (LspfBinning) {
  5, 3, 1, 255, 255};
  bn[3] = (LspfBinning) {
  1, 16, 16, 100, 10};
}

/* bin_map of @rg by both; returns the number of differing bytes. */
static int
compare_bin_map (const LspfFrame * f, const LspfRect * rg,
    const LspfBinning * bn, const char *what)
{
  int stride = rg->width + 3, bad = 0;
  size_t bytes = (size_t) stride * rg->height;
  uint8_t *a = malloc (bytes), *b = malloc (bytes);

  memset (a, 0xee, bytes);
  memset (b, 0xee, bytes);
  ref->bin_map (ref, f, rg, bn, a, stride);
  ops->bin_map (ops, f, rg, bn, b, stride);
  for (size_t i = 0; i < bytes; i++)
    if (a[i] != b[i])
      MISMATCH (bad, "%s: %s fmt %d %dx%d region %d,%d %dx%d byte %zu: "
          "%d vs %d", ops->name, what, f->format, f->width, f->height,
          rg->x, rg->y, rg->width, rg->height, i, a[i], b[i]);
  free (a);
  free (b);
  return bad;
}

/* Edge-orientation settings: the default and the extremes. */
static const int grad_cfgs[][2] = {
  {8, 16}, {16, 0}, {1, 1}, {3, 50}, {4, 1020}, {12, 7}
};

#define N_GRAD_CFGS ((int) (sizeof (grad_cfgs) / sizeof (grad_cfgs[0])))

/* grad_map of @rg by the path (or the reference, through which a path
 * without its own grad_map goes) and by lspf_grad_map_ref; returns the
 * number of differing bytes, the padding of each row included. */
static int
compare_grad_map (const LspfFrame * f, const LspfRect * rg, int n_orient,
    int g_min, const char *what)
{
  int stride = rg->width + 5, bad = 0;
  size_t bytes = (size_t) stride * rg->height;
  uint8_t *a = malloc (bytes), *b = malloc (bytes);
  uint8_t *sa = malloc (3 * ((size_t) rg->width + 2));
  uint8_t *sb = malloc (3 * ((size_t) rg->width + 2));

  memset (a, 0xee, bytes);
  memset (b, 0xee, bytes);
  lspf_grad_map_ref (f, rg, n_orient, g_min, a, stride, sa);
  if (ops->grad_map)
    ops->grad_map (ops, f, rg, n_orient, g_min, b, stride, sb);
  else
    lspf_grad_map_ref (f, rg, n_orient, g_min, b, stride, sb);
  for (size_t i = 0; i < bytes; i++)
    if (a[i] != b[i])
      MISMATCH (bad, "%s: grad %s fmt %d %dx%d region %d,%d %dx%d "
          "orient %d g_min %d byte %zu: %d vs %d", ops->name, what,
          f->format, f->width, f->height, rg->x, rg->y, rg->width,
          rg->height, n_orient, g_min, i, a[i], b[i]);
  free (a);
  free (b);
  free (sa);
  free (sb);
  return bad;
}

/* Frame sizes of the random tests: tiny, odd and common. */
static const int sizes[][2] = {
  {1, 1}, {2, 3}, {3, 2}, {17, 9}, {64, 48}, {333, 61}, {97, 131},
  {320, 240}
};

/* Region @k of a random test on a @w x @h frame: the whole frame for 0,
 * else anywhere in it, touching the right and bottom edges for 1. */
static void
random_region (uint64_t * rng, int w, int h, int k, LspfRect * rg)
{
  rg->x = rg->y = 0;
  rg->width = w;
  rg->height = h;
  if (k > 0) {
    rg->x = test_rand (rng) % w;
    rg->y = test_rand (rng) % h;
    rg->width = 1 + test_rand (rng) % (w - rg->x);
    rg->height = 1 + test_rand (rng) % (h - rg->y);
  }
  if (k == 1) {
    rg->width = w - rg->x;
    rg->height = h - rg->y;
  }
}

/* Edge maps on random frames: every format, odd sizes and strides,
 * regions anywhere, at each frame edge and corner, and the whole
 * frame; a region outside the frame must write nothing. */
static void
test_random_grad (void)
{
  uint64_t rng = 4242;
  int bad = 0, checked = 0;

  for (int fmt = 0; fmt < LSPF_FORMAT_COUNT; fmt++)
    for (size_t s = 0; s < sizeof (sizes) / sizeof (sizes[0]); s++) {
      TFrame t;
      int w = sizes[s][0], h = sizes[s][1];

      tframe_alloc (&t, fmt, w, h, (int) (test_rand (&rng) % 14), &rng);
      for (int k = 0; k < 16; k++) {
        LspfRect rg;
        const int *gc = grad_cfgs[k % N_GRAD_CFGS];
        random_region (&rng, w, h, k, &rg);
        switch (k) {
          case 2:              /* the top-left corner */
            rg.x = rg.y = 0;
            break;
          case 3:              /* the left edge, full height */
            rg.x = 0;
            rg.y = 0;
            rg.height = h;
            break;
          case 4:              /* the bottom row only */
            rg.y = h - 1;
            rg.height = 1;
            break;
          case 5:              /* the right column only */
            rg.x = w - 1;
            rg.width = 1;
            break;
          case 6:              /* the whole width, some rows */
            rg.x = 0;
            rg.width = w;
            break;
          default:
            break;
        }
        bad += compare_grad_map (&t.f, &rg, gc[0], gc[1], "random");
        checked++;
      }
      /* outside the frame: nothing written by either */
      {
        LspfRect out = { w - 1, 0, 2, h };
        bad += compare_grad_map (&t.f, &out, 8, 16, "outside");
      }
      tframe_free (&t);
    }
  CHECK (bad == 0, "%d edge map bytes differ on random frames (%d regions)",
      bad, checked);
}

/* A row's luma (lspf_luma_row_ref) in every format: random frames of odd
 * sizes and row padding, rows and spans at random, from one pixel to the
 * whole row, each ending at the frame's edge in turn; the byte past the
 * span untouched. */
static void
test_luma_rows (void)
{
  uint64_t rng = 9191;
  int bad = 0, checked = 0;

  for (int fmt = 0; fmt < LSPF_FORMAT_COUNT; fmt++)
    for (size_t s = 0; s < sizeof (sizes) / sizeof (sizes[0]); s++) {
      TFrame t;
      int w = sizes[s][0], h = sizes[s][1];
      uint8_t *a = malloc ((size_t) w + 1), *b = malloc ((size_t) w + 1);

      tframe_alloc (&t, fmt, w, h, (int) (test_rand (&rng) % 14), &rng);
      for (int k = 0; k < 24; k++) {
        int y = (int) (test_rand (&rng) % h);
        int n = k == 0 ? w : 1 + (int) (test_rand (&rng) % w);
        int x0 = k % 3 == 1 ? w - n : (int) (test_rand (&rng) % (w - n + 1));
        memset (a, 0xee, (size_t) w + 1);
        memset (b, 0xee, (size_t) w + 1);
        lspf_luma_row_ref (&t.f, y, x0, n, a);
        if (ops->luma_row)
          ops->luma_row (ops, &t.f, y, x0, n, b);
        else
          lspf_luma_row_ref (&t.f, y, x0, n, b);
        for (int i = 0; i <= n; i++)
          if (a[i] != b[i])
            MISMATCH (bad, "%s: luma fmt %d %dx%d row %d, %d from %d, byte "
                "%d: %d vs %d", ops->name, fmt, w, h, y, n, x0, i, a[i], b[i]);
        checked++;
      }
      free (a);
      free (b);
      tframe_free (&t);
    }
  CHECK (bad == 0, "%d luma bytes differ on random frames (%d rows)", bad,
      checked);
}

/* Every (dx, dy) in [-255, 255]^2 once, on a Y plane: a lattice of
 * pixels 3 apart whose four neighbours are set to give it that
 * gradient (lattice pixels' neighbours do not overlap). */
static void
test_all_gradients (void)
{
  int W = 3 * 511, H = 3 * 511, bad = 0;
  LspfRect all = { 0, 0, W, H };
  uint64_t rng = 99;
  TFrame t;

  tframe_alloc (&t, LSPF_FORMAT_I420, W, H, 3, &rng);
  for (int j = 0; j < 511; j++)
    for (int i = 0; i < 511; i++) {
      int dx = i - 255, dy = j - 255, x = 3 * i + 1, y = 3 * j + 1;
      int l = dx < 0 ? -dx : 0, u = dy < 0 ? -dy : 0;
      uint8_t *row = t.mem[0] + (size_t) y * t.f.strides[0];
      row[x - 1] = (uint8_t) l;
      row[x + 1] = (uint8_t) (l + dx);
      t.mem[0][(size_t) (y - 1) * t.f.strides[0] + x] = (uint8_t) u;
      t.mem[0][(size_t) (y + 1) * t.f.strides[0] + x] = (uint8_t) (u + dy);
    }
  for (int c = 0; c < N_GRAD_CFGS; c++)
    bad += compare_grad_map (&t.f, &all, grad_cfgs[c][0], grad_cfgs[c][1],
        "all gradients");
  tframe_free (&t);
  CHECK (bad == 0, "%d edge map bytes differ on all gradients", bad);
}

static void
test_random_frames (void)
{
  LspfBinning bn[4];
  uint64_t rng = 12345;
  int bad = 0;

  binnings (bn);
  for (int fmt = 0; fmt < LSPF_FORMAT_COUNT; fmt++)
    for (size_t s = 0; s < sizeof (sizes) / sizeof (sizes[0]); s++) {
      TFrame t;
      int w = sizes[s][0], h = sizes[s][1];

      tframe_alloc (&t, fmt, w, h, (int) (test_rand (&rng) % 14), &rng);
      for (int k = 0; k < 12; k++) {
        LspfRect rg;
        random_region (&rng, w, h, k, &rg);
        /* YUV: every matrix and range in turn (ignored for RGB) */
        t.f.matrix = (LspfYuvMatrix) (k % LSPF_YUV_MATRIX_COUNT);
        t.f.range = (LspfYuvRange) ((k / LSPF_YUV_MATRIX_COUNT) % 2);
        bad += compare_bin_map (&t.f, &rg, &bn[k % 4], "random");
      }
      tframe_free (&t);
    }
  CHECK (bad == 0, "%d bin map bytes differ on random frames", bad);
}

/* The bin map of @f read by every other matrix and range. */
static int
all_matrices (LspfFrame * f, const LspfRect * rg, const LspfBinning * bn,
    const char *what)
{
  int bad = 0;

  for (int m = 0; m < LSPF_YUV_MATRIX_COUNT; m++)
    for (int r = 0; r < LSPF_YUV_RANGE_COUNT; r++) {
      if (m == LSPF_YUV_BT601 && r == LSPF_YUV_LIMITED)
        continue;
      f->matrix = (LspfYuvMatrix) m;
      f->range = (LspfYuvRange) r;
      bad += compare_bin_map (f, rg, bn, what);
    }
  f->matrix = LSPF_YUV_BT601;
  f->range = LSPF_YUV_LIMITED;
  return bad;
}

/* Every RGB colour (packed formats) and every YUV triple (I420, YUY2) by
 * every matrix and range: the vector binning and the conversions on all
 * inputs. */
static void
test_all_colours (void)
{
  LspfBinning bn[4];
  uint64_t rng = 7;
  int bad = 0, W = 4096, H = 4096;
  LspfRect all = { 0, 0, W, H };
  TFrame t;

  binnings (bn);
  /* RGB: pixel i has colour i */
  tframe_alloc (&t, LSPF_FORMAT_RGB, W, H, 0, &rng);
  for (int i = 0; i < W * H; i++) {
    t.mem[0][3 * i] = (uint8_t) (i >> 16);
    t.mem[0][3 * i + 1] = (uint8_t) (i >> 8);
    t.mem[0][3 * i + 2] = (uint8_t) i;
  }
  for (int k = 0; k < 4; k++)
    bad += compare_bin_map (&t.f, &all, &bn[k], "all RGB");
  /* the luma of every colour, through the edge map */
  bad += compare_grad_map (&t.f, &all, 16, 0, "all RGB");
  tframe_free (&t);

  /* RGBx-like formats through one binning only */
  tframe_alloc (&t, LSPF_FORMAT_XBGR, W, H, 0, &rng);
  for (int i = 0; i < W * H; i++) {
    t.mem[0][4 * i + 1] = (uint8_t) (i >> 16);
    t.mem[0][4 * i + 2] = (uint8_t) (i >> 8);
    t.mem[0][4 * i + 3] = (uint8_t) i;
  }
  bad += compare_bin_map (&t.f, &all, &bn[0], "all xBGR");
  t.f.format = LSPF_FORMAT_RGBA;
  bad += compare_bin_map (&t.f, &all, &bn[0], "all RGBA");
  bad += compare_grad_map (&t.f, &all, 16, 0, "all RGBA");
  tframe_free (&t);

  /* 4:2:0: 2x2 block b has chroma (b & 0xffff) and lumas 4 (b >> 16) +
   * 0..3, so that every triple occurs */
  tframe_alloc (&t, LSPF_FORMAT_I420, W, H, 0, &rng);
  for (int by = 0; by < H / 2; by++)
    for (int bx = 0; bx < W / 2; bx++) {
      int b = by * (W / 2) + bx, uv = b & 0xffff, y4 = 4 * (b >> 16);
      t.mem[1][by * (W / 2) + bx] = (uint8_t) (uv >> 8);
      t.mem[2][by * (W / 2) + bx] = (uint8_t) uv;
      t.mem[0][(2 * by) * W + 2 * bx] = (uint8_t) y4;
      t.mem[0][(2 * by) * W + 2 * bx + 1] = (uint8_t) (y4 + 1);
      t.mem[0][(2 * by + 1) * W + 2 * bx] = (uint8_t) (y4 + 2);
      t.mem[0][(2 * by + 1) * W + 2 * bx + 1] = (uint8_t) (y4 + 3);
    }
  bad += compare_bin_map (&t.f, &all, &bn[0], "all I420");
  bad += compare_bin_map (&t.f, &all, &bn[1], "all I420");
  bad += all_matrices (&t.f, &all, &bn[0], "all I420");
  tframe_free (&t);

  /* 4:2:2: macropixel m has chroma (m & 0xffff), lumas 2 (m >> 16) + 0..1 */
  tframe_alloc (&t, LSPF_FORMAT_YUY2, W, H, 0, &rng);
  for (int m = 0; m < W * H / 2; m++) {
    int uv = m & 0xffff, y2 = 2 * (m >> 16);
    uint8_t *p = t.mem[0] + 4 * (size_t) m;
    p[0] = (uint8_t) y2;
    p[1] = (uint8_t) (uv >> 8);
    p[2] = (uint8_t) (y2 + 1);
    p[3] = (uint8_t) uv;
  }
  bad += compare_bin_map (&t.f, &all, &bn[0], "all YUY2");
  bad += all_matrices (&t.f, &all, &bn[0], "all YUY2");
  bad += compare_grad_map (&t.f, &all, 16, 0, "all YUY2");
  tframe_free (&t);
  CHECK (bad == 0, "%d bin map bytes differ on all colours", bad);
  test_all_gradients ();
}

/* ---------------------------------------------------------------------- */
/* Histograms and scores                                                    */

static int
compare_hists (const uint8_t * map, int stride, const LspfRect * rg,
    const LspfRect * boxes, int n, int n_bins, const char *what)
{
  size_t nh = (size_t) n * n_bins;
  uint32_t *ha = malloc (nh * 4 + 4), *hb = malloc (nh * 4 + 4);
  uint32_t *ta = malloc (n * 4 + 4), *tb = malloc (n * 4 + 4);
  int bad = 0;

  memset (hb, 0xab, nh * 4);
  memset (tb, 0xab, n * 4);
  ref->histograms (ref, map, stride, rg, boxes, n, n_bins, ha, ta);
  ops->histograms (ops, map, stride, rg, boxes, n, n_bins, hb, tb);
  for (int k = 0; k < n; k++) {
    if (ta[k] != tb[k])
      MISMATCH (bad, "%s: %s box %d (%d,%d %dx%d): total %u vs %u",
          ops->name, what, k, boxes[k].x, boxes[k].y, boxes[k].width,
          boxes[k].height, ta[k], tb[k]);
    else if (memcmp (ha + (size_t) k * n_bins, hb + (size_t) k * n_bins,
            n_bins * 4) != 0)
      MISMATCH (bad, "%s: %s box %d (%d,%d %dx%d): counts differ",
          ops->name, what, k, boxes[k].x, boxes[k].y, boxes[k].width,
          boxes[k].height);
  }
  free (ha);
  free (hb);
  free (ta);
  free (tb);
  return bad;
}

/* Tracker-like boxes: equal size around a centre, some outside. */
static void
tracker_boxes (LspfRect * b, int n, int cx, int cy, int bw, int bh,
    int spread, uint64_t * rng)
{
  for (int k = 0; k < n; k++) {
    b[k].width = bw;
    b[k].height = bh;
    b[k].x = cx - bw / 2 + (int) (test_rand (rng) % (2 * spread + 1))
        - spread;
    b[k].y = cy - bh / 2 + (int) (test_rand (rng) % (2 * spread + 1))
        - spread;
  }
}

/* A hill climb: boxes stepping around, as lspf_local_search asks, each
 * box as its @grid x @grid cells in one call (1: the box alone; 2: the
 * tracker's default grid). */
static int
climb (const uint8_t * map, int stride, const LspfRect * rg, LspfRect start,
    int step, int grid, int n_bins, uint64_t * rng, const char *what)
{
  static const int dx[8] = { 0, 1, 1, 1, 0, -1, -1, -1 };
  static const int dy[8] = { -1, -1, 0, 1, 1, 1, 0, -1 };
  int bad = 0;

  /* a device path pays a queue round trip a box: fewer steps there */
  for (int it = 0; it < (strcmp (ops->name, "simd") == 0 ? 20 : 4); it++) {
    int stop = (int) (test_rand (rng) % 9);
    for (int k = 0; k < 8; k++) {
      LspfRect b = start, c[4];
      b.x += dx[k] * step;
      b.y += dy[k] * step;
      for (int j = 0; j < grid * grid; j++) {
        int x0 = b.x + b.width * (j % grid) / grid;
        int x1 = b.x + b.width * (j % grid + 1) / grid;
        int y0 = b.y + b.height * (j / grid) / grid;
        int y1 = b.y + b.height * (j / grid + 1) / grid;
        c[j] = (LspfRect) {
        x0, y0, x1 - x0, y1 - y0};
      }
      bad += compare_hists (map, stride, rg, c, grid * grid, n_bins, what);
      if (k == stop) {
        start = b;
        break;
      }
    }
  }
  return bad;
}

static void
test_histograms (void)
{
  LspfBinning bn;
  uint64_t rng = 99;
  int bad = 0, n = 250;
  LspfRect *boxes = malloc (sizeof (LspfRect) * 400);

  lspf_binning_init_default (&bn);
  for (int round = 0; round < 6; round++) {
    int W = 100 + (int) (test_rand (&rng) % 400);
    int H = 80 + (int) (test_rand (&rng) % 300);
    TFrame t;
    LspfRect rg;
    int nb = lspf_binning_n_bins (&bn), stride;
    uint8_t *map;

    tframe_alloc (&t, round % 2 ? LSPF_FORMAT_I420 : LSPF_FORMAT_BGRX, W, H,
        1, &rng);
    /* a sub-region, as the tracker converts */
    rg.x = (int) (test_rand (&rng) % (W / 4));
    rg.y = (int) (test_rand (&rng) % (H / 4));
    rg.width = W - rg.x - (int) (test_rand (&rng) % (W / 4));
    rg.height = H - rg.y - (int) (test_rand (&rng) % (H / 4));
    stride = rg.width + (round % 3);
    map = calloc ((size_t) stride * rg.height, 1);
    /* the path's own map, so that it may use what it knows about it */
    ops->bin_map (ops, &t.f, &rg, &bn, map, stride);

    tracker_boxes (boxes, n, rg.x + rg.width / 2, rg.y + rg.height / 2, 40,
        80, 24, &rng);
    bad += compare_hists (map, stride, &rg, boxes, n, nb, "tracker boxes");
    bad += climb (map, stride, &rg, boxes[0], 2, 1, nb, &rng, "climb");
    bad += climb (map, stride, &rg, boxes[1], 5, 1, nb, &rng, "climb 5");
    bad += climb (map, stride, &rg, boxes[2], 2, 2, nb, &rng, "cells");
    bad += climb (map, stride, &rg, boxes[4], 7, 2, nb, &rng, "cells 7");
    /* near the edges: clipped boxes */
    tracker_boxes (boxes, n, rg.x, rg.y + rg.height, 40, 80, 30, &rng);
    bad += compare_hists (map, stride, &rg, boxes, n, nb, "clipped");
    bad += climb (map, stride, &rg, boxes[3], 3, 1, nb, &rng, "climb clipped");
    bad += climb (map, stride, &rg, boxes[6], 3, 2, nb, &rng,
        "cells clipped");
    /* random sizes, empty and outside boxes, duplicates */
    for (int k = 0; k < 300; k++) {
      boxes[k].x = (int) (test_rand (&rng) % (W + 40)) - 20;
      boxes[k].y = (int) (test_rand (&rng) % (H + 40)) - 20;
      boxes[k].width = (int) (test_rand (&rng) % 90) - 5;
      boxes[k].height = (int) (test_rand (&rng) % 90) - 5;
      if (k % 17 == 0)
        boxes[k] = boxes[k / 2];
    }
    boxes[7] = (LspfRect) {
    INT32_MAX - 5, INT32_MAX - 5, 100, 100};
    boxes[8] = (LspfRect) {
    -2000000000, 3, 2100000000, 10};
    bad += compare_hists (map, stride, &rg, boxes, 300, nb, "random boxes");
    for (int k = 0; k < 40; k++)
      bad += compare_hists (map, stride, &rg, &boxes[k], 1, nb, "single");
    /* a global search: boxes all over the region */
    for (int k = 0; k < n; k++) {
      boxes[k].x = rg.x + (int) (test_rand (&rng) % rg.width) - 20;
      boxes[k].y = rg.y + (int) (test_rand (&rng) % rg.height) - 40;
      boxes[k].width = 40;
      boxes[k].height = 80;
    }
    bad += compare_hists (map, stride, &rg, boxes, n, nb, "global");
    /* a map the path did not write: nothing remembered may be used */
    for (int k = 0; k < stride * rg.height; k++)
      map[k] = (uint8_t) (test_rand (&rng) % nb);
    bad += compare_hists (map, stride, &rg, boxes, n, nb, "foreign map");
    bad += climb (map, stride, &rg, boxes[5], 2, 1, nb, &rng, "foreign climb");
    bad += climb (map, stride, &rg, boxes[7], 2, 2, nb, &rng,
        "foreign cells");
    free (map);
    tframe_free (&t);
  }

  /* large boxes (counts past 16 bits) and many bins */
  {
    int W = 700, H = 500, nb = 240;
    uint8_t *map = malloc ((size_t) W * H);
    LspfRect rg = { 0, 0, W, H };
    for (int k = 0; k < W * H; k++)
      map[k] = (uint8_t) (k % 7 == 0 ? 3 : test_rand (&rng) % nb);
    tracker_boxes (boxes, 60, W / 2, H / 2, 300, 400, 40, &rng);
    bad += compare_hists (map, W, &rg, boxes, 60, nb, "large boxes");
    tracker_boxes (boxes, 60, W / 2, H / 2, 250, 250, 40, &rng);
    bad += compare_hists (map, W, &rg, boxes, 60, nb, "65536-pixel boxes");
    free (map);
  }
  /* columns taller than 16 bits */
  {
    int W = 3, H = 70000, nb = 72;
    uint8_t *map = malloc ((size_t) W * H);
    LspfRect rg = { 0, 0, W, H };
    for (int k = 0; k < W * H; k++)
      map[k] = (uint8_t) (test_rand (&rng) % nb);
    for (int k = 0; k < 5; k++)
      boxes[k] = (LspfRect) {
      k % 3, k * 10, 2, 69000};
    bad += compare_hists (map, W, &rg, boxes, 5, nb, "tall boxes");
    free (map);
  }
  free (boxes);
  CHECK (bad == 0, "%d histograms differ", bad);
}

static void
test_scores (void)
{
  uint64_t rng = 5;
  int bad = 0, n = 300;
  uint32_t *h = malloc (sizeof (uint32_t) * n * LSPF_MAX_BINS);
  uint32_t *tot = malloc (sizeof (uint32_t) * n);
  double *sa = malloc (sizeof (double) * n), *sb = malloc (sizeof (double) * n);
  static const int bins[] = { 72, 1, 5, 256, 240 };

  for (size_t bi = 0; bi < sizeof (bins) / sizeof (bins[0]); bi++) {
    int nb = bins[bi];
    uint32_t rc[LSPF_MAX_BINS];
    LspfRefHist rh;

    for (int round = 0; round < 3; round++) {
      for (int i = 0; i < nb; i++)
        rc[i] = round == 2 ? 7 : test_rand (&rng) % (i % 3 ? 50 : 3);
      rc[0] += 1;
      if (round == 2)
        rc[0] = 7;              /* uniform: zero variance */
      lspf_ref_hist_set (&rh, rc, nb);
      for (int k = 0; k < n; k++) {
        uint64_t t = 0;
        int kind = k % 6;
        for (int i = 0; i < nb; i++) {
          uint32_t c = kind == 0 ? rc[i] : kind == 1 ? 5 : kind == 2 ? 0
              : kind == 3 ? test_rand (&rng) % 100000
              : test_rand (&rng) % 200;
          h[(size_t) k * nb + i] = c;
          t += c;
        }
        tot[k] = (uint32_t) t;
      }
      for (int m = 0; m < LSPF_MEASURE_COUNT; m++) {
        ref->scores (ref, m, &rh, h, tot, n, sa);
        ops->scores (ops, m, &rh, h, tot, n, sb);
        for (int k = 0; k < n; k++) {
          int same = exact_scores ? memcmp (&sa[k], &sb[k], 8) == 0
              : fabs (sa[k] - sb[k]) <= 1e-6;
          if (!same)
            MISMATCH (bad, "%s: measure %d bins %d hist %d: %.17g vs %.17g",
                ops->name, m, nb, k, sa[k], sb[k]);
        }
      }
    }
  }
  free (h);
  free (tot);
  free (sa);
  free (sb);
  CHECK (bad == 0, "%d scores differ", bad);
}

/* The cell features of patch @p, by the path (the reference's where it
 * has no kernel) and by the reference, compared bit for bit; the output
 * is filled with a marker first, so that writing less or more shows. */
static int
compare_cells (const int *p, int mw, int mh, int cell, int flags,
    const char *what)
{
  int cells = cell > 0 ? mw / cell * (mh / cell) : 0;
  int n = cells * LSPF_CELL_MAX_CHANNELS;
  size_t sz = sizeof (double) * (n > 0 ? n : 1) + 64;
  double *a = malloc (sz), *b = malloc (sz);
  int bad = 0;

  memset (a, 0x5a, sz);
  memset (b, 0x5a, sz);
  lspf_cell_features_ref (p, mw, mh, cell, flags, a);
  if (ops->cell_features)
    ops->cell_features (ops, p, mw, mh, cell, flags, b);
  else
    lspf_cell_features_ref (p, mw, mh, cell, flags, b);
  if (memcmp (a, b, sz) != 0) {
    for (int i = 0; i < n; i++)
      if (memcmp (&a[i], &b[i], sizeof (double)) != 0)
        MISMATCH (bad, "%s: cells %s %dx%d cell %d flags %d value %d: "
            "%.17g vs %.17g", ops->name, what, mw, mh, cell, flags, i, a[i],
            b[i]);
    if (!bad)
      MISMATCH (bad, "%s: cells %s %dx%d: past the output", ops->name, what,
          mw, mh);
  }
  free (a);
  free (b);
  return bad;
}

/* Patches of every kind the filters read (the resampler's 12-bit luma:
 * random, smooth, flat, steps), wider values (the kernel's contract is
 * exactness for any values whose differences fit an int: 16 bits and
 * past them), gradients exactly on the sectors' edges, odd sizes, cells
 * from 1 to past the kernels' chunk. */
static void
test_cells (void)
{
  static const int shapes[][3] = {
    {128, 128, 4}, {32, 64, 4}, {20, 28, 4}, {23, 17, 4}, {5, 9, 4},
    {4, 4, 4}, {3, 8, 4}, {1, 1, 1}, {7, 1, 1}, {1, 6, 1}, {9, 9, 1},
    {33, 31, 2}, {48, 40, 8}, {600, 12, 3}, {1030, 8, 4}, {520, 520, 260},
    {64, 64, 5}, {0, 5, 1}, {6, 6, 0}
  };
  /* (dx, dy) on the edges of the 8 sectors, from the tables' sin and
   * cos, and their neighbours */
  static const int edges[][2] = {
    {16384, 0}, {15137, 6270}, {11585, 11585}, {6270, 15137}, {0, 16384},
    {-6270, 15137}, {-11585, 11585}, {-15137, 6270}, {1, 1}, {-1, 1},
    {1, 0}, {0, 1}, {-1, 0}, {0, -1}, {2, 5}, {5, 2}
  };
  uint64_t rng = 77;
  int bad = 0, tried = 0;

  for (size_t si = 0; si < sizeof (shapes) / sizeof (shapes[0]); si++) {
    int mw = shapes[si][0], mh = shapes[si][1], cell = shapes[si][2];
    size_t np = (size_t) (mw > 0 ? mw : 1) * (mh > 0 ? mh : 1);
    int *p = malloc (sizeof (int) * np);

    for (int kind = 0; kind < 8; kind++) {
      for (int j = 0; j < mh; j++)
        for (int i = 0; i < mw; i++) {
          int v;
          switch (kind) {
            case 0:            /* the resampler's range */
              v = test_rand (&rng) % 4081;
              break;
            case 1:            /* smooth */
              v = 2000 + (int) (1500 * sin (i * 0.3 + j * 0.11));
              break;
            case 2:            /* flat: every gradient zero */
              v = 1234;
              break;
            case 3:            /* steps: few gradients, many equal */
              v = ((i / 3 + j / 2) & 1) ? 4080 : 0;
              break;
            case 4:            /* 16 bits */
              v = test_rand (&rng) % 65536;
              break;
            case 5:            /* past 16 bits (the kernels' limit) */
              v = (int) (test_rand (&rng) % (1u << 24)) - (1 << 23);
              break;
            case 6:            /* a plane of one sector edge's gradient */
            {
              const int *e = edges[(si + j / 4) % 16];
              v = (e[0] * i + e[1] * j) / 2 % 30000;
              break;
            }
            default:           /* 16 bits, then one huge value */
              v = (i == mw / 2 && j == mh / 2) ? 1 << 20
                  : (int) (test_rand (&rng) % 65536);
              break;
          }
          p[(size_t) j * mw + i] = v;
        }
      /* grey or not, unsigned or signed orientations */
      for (int flags = 0; flags < 4; flags++) {
        bad += compare_cells (p, mw, mh, cell, flags, "patch");
        tried++;
      }
    }
    free (p);
  }
  printf ("%s: cell features of %d patches compared\n", ops->name, tried);
  CHECK (bad == 0, "%d cell feature values differ", bad);
}

/* ---------------------------------------------------------------------- */
/* Real frames                                                              */

#ifdef HAVE_GST_DECODE

static const char *
seq_dir (void)
{
  const char *d = getenv ("LSPF_SEQUENCES");
  return d ? d : LSPF_SOURCE_ROOT "/../shared/data/sequences";
}

/* Copies RGB frame @src into a new frame of packed format @fmt, or I420
 * frame @src into YV12/NV12/NV21/YUY2/UYVY (4:2:2 repeats each chroma
 * row).  Row padding 5 bytes. */
static void
convert_frame (const LspfFrame * src, LspfFormat fmt, TFrame * t)
{
  static const int offs[LSPF_FORMAT_I420][4] = {
    {0, 1, 2, -1}, {2, 1, 0, -1}, {0, 1, 2, 3}, {2, 1, 0, 3}, {1, 2, 3, 0},
    {3, 2, 1, 0}, {0, 1, 2, 3}, {2, 1, 0, 3}, {1, 2, 3, 0}, {3, 2, 1, 0}
  };
  uint64_t rng = 1;
  int w = src->width, h = src->height, cw = (w + 1) / 2;

  tframe_alloc (t, fmt, w, h, 5, &rng);
  for (int y = 0; y < h; y++) {
    const uint8_t *s = src->planes[0] + (size_t) y * src->strides[0];
    uint8_t *d = t->mem[0] + (size_t) y * t->f.strides[0];
    if (fmt < LSPF_FORMAT_I420) {
      int bpp = fmt_bpp (fmt);
      for (int x = 0; x < w; x++)
        for (int c = 0; c < 3; c++)
          d[x * bpp + offs[fmt][c]] = s[3 * x + c];
    } else {
      const uint8_t *u = src->planes[1] + (size_t) (y / 2) * src->strides[1];
      const uint8_t *v = src->planes[2] + (size_t) (y / 2) * src->strides[2];
      if (fmt == LSPF_FORMAT_YUY2 || fmt == LSPF_FORMAT_UYVY) {
        int yo = fmt == LSPF_FORMAT_YUY2 ? 0 : 1;
        for (int x = 0; x < w; x++) {
          d[2 * x + yo] = s[x];
          d[4 * (x / 2) + (1 - yo) + (x & 1 ? 2 : 0)] = x & 1 ? v[x / 2]
              : u[x / 2];
        }
      } else {
        memcpy (d, s, w);
        if (y % 2 == 0) {
          uint8_t *c1 = t->mem[1] + (size_t) (y / 2) * t->f.strides[1];
          for (int x = 0; x < cw; x++) {
            if (fmt == LSPF_FORMAT_I420 || fmt == LSPF_FORMAT_YV12) {
              uint8_t *c2 = t->mem[2] + (size_t) (y / 2) * t->f.strides[2];
              c1[x] = fmt == LSPF_FORMAT_I420 ? u[x] : v[x];
              c2[x] = fmt == LSPF_FORMAT_I420 ? v[x] : u[x];
            } else {
              c1[2 * x] = fmt == LSPF_FORMAT_NV12 ? u[x] : v[x];
              c1[2 * x + 1] = fmt == LSPF_FORMAT_NV12 ? v[x] : u[x];
            }
          }
        }
      }
    }
  }
}

typedef struct
{
  LspfRect box;
  int state;
} Track;

/* Runs the tracker with @k over @clip; the boxes into @out. */
static void
run_tracker (const LspfClip * clip, const LspfRect * init,
    const LspfConfig * cfg, const LspfDspOps * k, Track * out, int n)
{
  LspfTracker *t = lspf_tracker_new (cfg, k);
  LspfFrame f0 = lspf_clip_frame (clip, 0);
  LspfResult r;

  lspf_tracker_set_target (t, &f0, init, &r);
  out[0].box = r.box;
  out[0].state = r.state;
  for (int i = 1; i < n; i++) {
    LspfFrame f = lspf_clip_frame (clip, i);
    lspf_tracker_update (t, &f, &r);
    out[i].box = r.box;
    out[i].state = r.state;
  }
  lspf_tracker_free (t);
}

static double
iou (const LspfRect * a, const LspfRect * b)
{
  int x0 = a->x > b->x ? a->x : b->x, y0 = a->y > b->y ? a->y : b->y;
  int x1 = a->x + a->width < b->x + b->width ? a->x + a->width : b->x +
      b->width;
  int y1 = a->y + a->height < b->y + b->height ? a->y + a->height : b->y +
      b->height;
  double in = x1 > x0 && y1 > y0 ? (double) (x1 - x0) * (y1 - y0) : 0.0;
  return in / ((double) a->width * a->height + (double) b->width * b->height
      - in);
}

static int
test_real (void)
{
  char path[1024], init_path[1024];
  LspfClip rgb, yuv;
  LspfRect init;
  LspfBinning bn;
  int bad = 0;

  snprintf (path, sizeof (path), "%s/david/david.mpg", seq_dir ());
  snprintf (init_path, sizeof (init_path), "%s/david/init.txt", seq_dir ());
  if (lspf_read_init_box (init_path, 1.0, 1.0, &init) != 0) {
    printf ("SKIP: no sequence at %s (set LSPF_SEQUENCES)\n", path);
    return SKIP;
  }
  if (lspf_clip_decode (&yuv, path, "I420", LSPF_FORMAT_I420, 0, 0, 0) != 0
      || lspf_clip_decode (&rgb, path, "RGB", LSPF_FORMAT_RGB, 0, 0, 40)
      != 0) {
    printf ("SKIP: cannot decode %s\n", path);
    return SKIP;
  }

  /* every format, from real pixels, whole frame and tracker regions */
  lspf_binning_init_default (&bn);
  for (int i = 0; i < 40; i += 13)
    for (int fmt = 0; fmt < LSPF_FORMAT_COUNT; fmt++) {
      LspfFrame src = fmt < LSPF_FORMAT_I420 ? lspf_clip_frame (&rgb, i)
          : lspf_clip_frame (&yuv, i);
      LspfRect all = { 0, 0, src.width, src.height };
      LspfRect part = { 101, 33, 131, 171 };
      TFrame t;
      convert_frame (&src, fmt, &t);
      bad += compare_bin_map (&t.f, &all, &bn, "real");
      bad += compare_bin_map (&t.f, &part, &bn, "real part");
      {
        /* as a whole-frame search on 1 in 3 rows takes them
         * (sample-rows): one row, or a view of every third row where
         * no chroma row is shared */
        LspfRect row = { 101, 77, 131, 1 };
        LspfFrame v = t.f;
        bad += compare_bin_map (&t.f, &row, &bn, "real row");
        if (fmt != LSPF_FORMAT_I420 && fmt != LSPF_FORMAT_YV12
            && fmt != LSPF_FORMAT_NV12 && fmt != LSPF_FORMAT_NV21) {
          LspfRect vr = { 0, 5, v.width, (v.height + 2) / 3 - 5 };
          v.height = (v.height + 2) / 3;
          for (int p = 0; p < 3; p++)
            v.strides[p] *= 3;
          bad += compare_bin_map (&v, &vr, &bn, "real rows 1 in 3");
        }
      }
      bad += compare_grad_map (&t.f, &all, 8, 16, "real");
      bad += compare_grad_map (&t.f, &part, 8, 16, "real part");
      tframe_free (&t);
    }
  CHECK (bad == 0, "%d bin or edge map bytes differ on real frames", bad);

  /* end to end: the same boxes with each measure, local search on and
   * off; the whole sequence for the default configuration */
  {
    Track *a = calloc (yuv.n, sizeof (Track)), *b = calloc (yuv.n,
        sizeof (Track));
    for (int m = 0; m < LSPF_MEASURE_COUNT; m++)
      for (int ls = 1; ls >= 0; ls--) {
        LspfConfig cfg;
        /* the whole sequence once; a device path, paying a queue round
         * trip per local-search box, a part of it */
        int full = strcmp (ops->name, "simd") == 0 ? yuv.n : 300;
        int n = (m == 0 && ls) ? full : 120;
        int diff = 0, low = 0;
        double min_iou = 1.0;

        if (n > yuv.n)
          n = yuv.n;

        lspf_config_init (&cfg);
        cfg.measure = m;
        cfg.local_search = ls;
        run_tracker (&yuv, &init, &cfg, ref, a, n);
        run_tracker (&yuv, &init, &cfg, ops, b, n);
        for (int i = 0; i < n; i++) {
          double o = iou (&a[i].box, &b[i].box);
          if (memcmp (&a[i].box, &b[i].box, sizeof (LspfRect)) != 0
              || a[i].state != b[i].state)
            diff++;
          if (o < min_iou)
            min_iou = o;
          if (o < 0.99)
            low++;
        }
        printf ("%s: measure %d local search %d: %d frames, %d boxes "
            "differ, min IoU %.4f\n", ops->name, m, ls, n, diff, min_iou);
        if (exact_scores)
          CHECK (diff == 0, "measure %d ls %d: %d of %d boxes differ", m, ls,
              diff, n);
        else
          CHECK (low == 0, "measure %d ls %d: %d of %d frames IoU < 0.99",
              m, ls, low, n);
      }
    /* the paper's tracker (1x1, 512 colour bins, no edges, no filters),
     * and edges with other settings, so that both the table's grad_map
     * and its absence are covered */
    for (int v = 0; v < 2; v++) {
      LspfConfig cfg;
      int n = yuv.n < 120 ? yuv.n : 120, diff = 0;

      if (v == 0) {
        lspf_config_paper (&cfg);
      } else {
        lspf_config_init (&cfg);
        cfg.grad_bins = 16;
        cfg.grad_min = 4;
        cfg.grad_weight = 0.8;
      }
      run_tracker (&yuv, &init, &cfg, ref, a, n);
      run_tracker (&yuv, &init, &cfg, ops, b, n);
      for (int i = 0; i < n; i++)
        if (memcmp (&a[i].box, &b[i].box, sizeof (LspfRect)) != 0
            || a[i].state != b[i].state)
          diff++;
      printf ("%s: %s: %d frames, %d boxes differ\n", ops->name,
          v ? "16 orientations, g_min 4, edge weight 0.8"
          : "the paper's tracker", n, diff);
      if (exact_scores)
        CHECK (diff == 0, "variant %d: %d of %d boxes differ", v, diff, n);
    }
    free (a);
    free (b);
  }
  lspf_clip_clear (&rgb);
  lspf_clip_clear (&yuv);
  return 0;
}
#endif

/* Histograms of maps of few bins (the edge map's 9, and 1 to 17): boxes
 * 1 to 300 pixels wide over the region (a global search counts each
 * directly), single boxes, and boxes 700 rows tall on a map of one value
 * (a column's byte counter would wrap past 255 rows). */
static void
test_few_bins (void)
{
  uint64_t rng = 1234;
  int bad = 0;
  static const int bins[] = { 9, 1, 2, 16, 17, 9 };
  LspfRect *boxes = malloc (sizeof (LspfRect) * 250);

  for (int round = 0; round < 6; round++) {
    int nb = bins[round], W = 320 + (int) (test_rand (&rng) % 400);
    int H = round == 5 ? 720 : 200 + (int) (test_rand (&rng) % 200);
    int stride = W + round;
    LspfRect rg = { 0, 0, W, H };
    uint8_t *map = malloc ((size_t) stride * H);

    for (size_t i = 0; i < (size_t) stride * H; i++)
      map[i] = (uint8_t) (round == 5 ? 3 : test_rand (&rng) % nb);
    for (int k = 0; k < 250; k++) {
      boxes[k].x = (int) (test_rand (&rng) % W) - 20;
      boxes[k].y = (int) (test_rand (&rng) % H) - 20;
      boxes[k].width = 1 + (int) (test_rand (&rng) % 300);
      boxes[k].height = round == 5 ? 700 : 1 + (int) (test_rand (&rng) % 90);
      if (round == 5)
        boxes[k].y = (int) (test_rand (&rng) % 20);
    }
    bad += compare_hists (map, stride, &rg, boxes, 250, nb, "few bins");
    for (int k = 0; k < 20; k++)
      bad += compare_hists (map, stride, &rg, &boxes[k], 1, nb,
          "few bins, single");
    free (map);
  }
  free (boxes);
  CHECK (bad == 0, "%d histograms of few bins differ", bad);
}

/* The likely places' block sums (lspf_block_sums_ref), and the places
 * found with them: random maps, strides, bands of 1 to 300 rows (past
 * the 257 a 16-bit column sum holds), blocks of 1 to 70 columns, and
 * tables full, of a colour map's 48 bins, empty, with only their last
 * entry, or of 255 everywhere (the largest column sums). */
static void
test_block_sums (void)
{
  uint64_t rng = 777;
  int bad = 0, checked = 0;
  static const int band_rows[] = { 1, 2, 5, 16, 31, 257, 258, 300 };

  for (int k = 0; k < 64; k++) {
    int s = 1 + (int) (test_rand (&rng) % (k < 8 ? 4 : 70));
    int nb = 1 + (int) (test_rand (&rng) % 40);
    int kind = k % 6, vmax = k % 3 ? 256 : 48;
    /* all 255: 257 rows fill 16 bits exactly, 258 do not fit */
    int rows = kind == 5 ? (k < 32 ? 257 : 258) : band_rows[k % 8];
    int stride = nb * s + (int) (test_rand (&rng) % 40);
    uint8_t lik[256];
    uint8_t *map = malloc ((size_t) stride * rows);
    uint64_t *a = malloc (sizeof (uint64_t) * nb);
    uint64_t *b = malloc (sizeof (uint64_t) * nb);

    for (int v = 0; v < 256; v++) {
      int r = (int) (test_rand (&rng) % 256);
      lik[v] = (uint8_t) (kind == 0 ? r : kind == 1 ? (v < 48 ? r : 0)
          : kind == 2 ? 0 : kind == 3 ? (v == 255 ? r | 1 : 0)
          : kind == 4 ? (r % 3 ? r : 0) : 255);
    }
    for (size_t i = 0; i < (size_t) stride * rows; i++)
      map[i] = (uint8_t) (test_rand (&rng) % vmax);
    if (kind == 3)
      map[test_rand (&rng) % ((size_t) stride * rows)] = 255;
    lspf_block_sums_ref (map, stride, rows, s, nb, lik, a);
    if (ops->block_sums)
      ops->block_sums (ops, map, stride, rows, s, nb, lik, b);
    else
      lspf_block_sums_ref (map, stride, rows, s, nb, lik, b);
    for (int i = 0; i < nb; i++)
      if (a[i] != b[i])
        MISMATCH (bad, "%s: block sums %d rows, %d x %d columns, table %d:"
            " block %d: %llu vs %llu", ops->name, rows, nb, s, kind, i,
            (unsigned long long) a[i], (unsigned long long) b[i]);
    checked++;
    free (map);
    free (a);
    free (b);
  }

  /* the places themselves, through the path's sums and the reference's */
  for (int k = 0; k < 16; k++) {
    int w = 16 + (int) (test_rand (&rng) % 700);
    int h = 16 + (int) (test_rand (&rng) % 400);
    int bw = 1 + (int) (test_rand (&rng) % w);
    int bh = 1 + (int) (test_rand (&rng) % h);
    size_t need = lspf_places_work_size (w, h, bw, bh);
    uint8_t lik[256], *map = malloc ((size_t) w * h);
    uint64_t *work = malloc ((need ? need : 1) * sizeof (uint64_t));
    int pa[16], qa[16], pb[16], qb[16], na, nb;

    for (int v = 0; v < 256; v++)
      lik[v] = (uint8_t) (v < 48 ? test_rand (&rng) % 256 : 0);
    for (size_t i = 0; i < (size_t) w * h; i++)
      map[i] = (uint8_t) (test_rand (&rng) % 48);
    na = lspf_likely_places (map, w, h, w, lik, bw, bh, 16, pa, qa, work);
    nb = lspf_likely_places_with (ops, map, w, h, w, lik, bw, bh, 16, pb,
        qb, work);
    if (na != nb || memcmp (pa, pb, sizeof (int) * na)
        || memcmp (qa, qb, sizeof (int) * na))
      MISMATCH (bad, "%s: places of %dx%d boxes in %dx%d: %d vs %d found",
          ops->name, bw, bh, w, h, na, nb);
    checked++;
    free (map);
    free (work);
  }
  CHECK (bad == 0, "%d block sums or places differ (%d cases)", bad,
      checked);
}

int
main (int argc, char **argv)
{
  const char *name = argc > 1 ? argv[1] : "simd";
  const char *what = argc > 2 ? argv[2] : "random";
  const char *why = NULL;
  int path = lspf_dsp_path_from_name (name), ret = 0;
  LspfDspPath got;

  if (path < 0) {
    fprintf (stderr, "unknown path %s\n", name);
    return 1;
  }
  if (!lspf_dsp_path_available (path, &why)) {
    printf ("SKIP: %s is not available here: %s\n", name, why);
    return SKIP;
  }
  ref = lspf_dsp_ref_ops ();
  ops = lspf_dsp_new (path, &got, &why);
  if (got != (LspfDspPath) path) {
    printf ("SKIP: %s could not be created: %s\n", name, why);
    lspf_dsp_free (ops);
    return SKIP;
  }
  /* an OpenCL device without doubles scores in float */
  exact_scores = strcmp (ops->name, "opencl-float") != 0;
  printf ("testing %s (%s)\n", name, ops->name);

  if (strcmp (what, "random") == 0) {
    test_random_frames ();
    test_random_grad ();
    test_luma_rows ();
    test_histograms ();
    test_scores ();
    test_cells ();
    test_few_bins ();
    test_block_sums ();
  } else if (strcmp (what, "colours") == 0) {
    test_all_colours ();
  } else if (strcmp (what, "real") == 0) {
#ifdef HAVE_GST_DECODE
    ret = test_real ();
#else
    printf ("SKIP: built without GStreamer, cannot decode real frames\n");
    ret = SKIP;
#endif
  }
  lspf_dsp_free (ops);
  if (ret == SKIP)
    return SKIP;
  return test_summary (what);
}
