/* gst-lspf tests: the likely places of a bin map
 *
 * lspf_likely_places() against a direct count (every box's pixels summed
 * one by one, the same greedy choice) on random maps, sizes, strides and
 * tables; then what the places mean: a blob of the target's bins is the
 * first place, places do not overlap, ties go to the first in row order,
 * the grid is bounded, and bad arguments give none.
 *
 * SPDX-License-Identifier: LGPL-2.1-or-later
 */
#include <stdlib.h>
#include <string.h>
#include "lspf-dsp.h"
#include "test-util.h"

/* The places on the kernel's grid (checked apart, test_grid()) by
 * summing every box's pixels directly. */
static int
direct_places (const uint8_t * map, int w, int h, int stride,
    const uint8_t * lik, int bw, int bh, int kmax, int *px, int *py)
{
  int s, kx, ky, gx, gy, x, y, n = 0;
  long long *score;

  if (!lspf_places_grid (w, h, bw, bh, &s, &kx, &ky))
    return 0;
  gx = w / s - kx + 1;
  gy = h / s - ky + 1;
  if (gx < 1 || gy < 1)
    return 0;
  score = malloc (sizeof (long long) * gx * gy);
  for (y = 0; y < gy; y++)
    for (x = 0; x < gx; x++) {
      long long sum = 0;
      int i, j;
      for (j = y * s; j < (y + ky) * s; j++)
        for (i = x * s; i < (x + kx) * s; i++)
          sum += lik[map[(size_t) j * stride + i]];
      score[y * gx + x] = sum;
    }
  while (n < kmax) {
    long long best = -1;
    int bx = 0, by = 0;
    for (y = 0; y < gy; y++)
      for (x = 0; x < gx; x++)
        if (score[y * gx + x] > best) {
          best = score[y * gx + x];
          bx = x;
          by = y;
        }
    if (best < 0)
      break;
    px[n] = bx * s;
    py[n] = by * s;
    n++;
    for (y = 0; y < gy; y++)
      for (x = 0; x < gx; x++)
        if (abs (x - bx) < kx && abs (y - by) < ky)
          score[y * gx + x] = -1;
  }
  free (score);
  return n;
}

static int
run (const uint8_t * map, int w, int h, int stride, const uint8_t * lik,
    int bw, int bh, int kmax, int *px, int *py)
{
  size_t need = lspf_places_work_size (w, h, bw, bh);
  uint64_t *work = malloc ((need ? need : 1) * sizeof (uint64_t));
  int n = lspf_likely_places (map, w, h, stride, lik, bw, bh, kmax, px, py,
      work);
  free (work);
  return n;
}

/* The grid: a quarter of the box's shorter side, at least 1, raised until
 * the map holds at most LSPF_PLACES_GRID blocks; the box rounded to whole
 * steps, at least one. */
static void
test_grid (void)
{
  static const struct
  {
    int w, h, bw, bh, s, kx, ky;
  } cases[] = {
    {320, 240, 40, 80, 10, 4, 8},
    {320, 240, 42, 81, 10, 4, 8},       /* 4.2 and 8.1 steps */
    {320, 240, 46, 86, 11, 4, 8},       /* 46 / 4 = 11: 4.2, 7.8 */
    {200, 200, 3, 9, 1, 3, 9},          /* a quarter of 3 is 0: 1 */
    {320, 240, 3, 9, 2, 2, 5},          /* 1 gives 76,800 blocks: 2 */
    {1280, 720, 30, 30, 7, 4, 4},       /* 182 x 102 blocks */
    {3840, 2160, 2, 2, 12, 1, 1},       /* 320 x 180 blocks */
    {3840, 2160, 8, 5, 12, 1, 1},       /* 8 / 12 and 5 / 12 round to 1 */
    {1024, 64, 1024, 64, 16, 64, 4},
  };
  int i, s, kx, ky;

  for (i = 0; i < (int) (sizeof (cases) / sizeof (cases[0])); i++) {
    int ok = lspf_places_grid (cases[i].w, cases[i].h, cases[i].bw,
        cases[i].bh, &s, &kx, &ky);
    CHECK (ok && s == cases[i].s && kx == cases[i].kx && ky == cases[i].ky,
        "%dx%d, box %dx%d: step %d, box %dx%d steps; want %d, %dx%d",
        cases[i].w, cases[i].h, cases[i].bw, cases[i].bh, s, kx, ky,
        cases[i].s, cases[i].kx, cases[i].ky);
    CHECK ((long long) (cases[i].w / s) * (cases[i].h / s) <= LSPF_PLACES_GRID,
        "case %d: %d x %d blocks", i, cases[i].w / s, cases[i].h / s);
  }
  CHECK (!lspf_places_grid (0, 240, 40, 80, &s, &kx, &ky), "no map");
  CHECK (!lspf_places_grid (320, 240, 40, 0, &s, &kx, &ky), "no box");
}

static void
test_against_direct (void)
{
  uint64_t st = 7;
  int trial, bad = 0;

  for (trial = 0; trial < 200; trial++) {
    int w = 8 + test_rand (&st) % 120, h = 8 + test_rand (&st) % 90;
    int stride = w + test_rand (&st) % 5;
    int bw = 1 + test_rand (&st) % w, bh = 1 + test_rand (&st) % h;
    int kmax = 1 + test_rand (&st) % 20, nb = 1 + test_rand (&st) % 48;
    uint8_t *map = malloc ((size_t) stride * h), lik[256];
    int px[20], py[20], qx[20], qy[20], n, m, i;

    for (i = 0; i < stride * h; i++)
      map[i] = (uint8_t) (test_rand (&st) % nb);
    for (i = 0; i < 256; i++)
      lik[i] = (uint8_t) (test_rand (&st) % 256);
    /* a few boxes of one bin, so that there are clear places */
    for (i = 0; i < 3; i++) {
      int x0 = test_rand (&st) % w, y0 = test_rand (&st) % h, x, y;
      for (y = y0; y < h && y < y0 + bh; y++)
        for (x = x0; x < w && x < x0 + bw; x++)
          map[(size_t) y * stride + x] = 0;
    }
    n = run (map, w, h, stride, lik, bw, bh, kmax, px, py);
    m = direct_places (map, w, h, stride, lik, bw, bh, kmax, qx, qy);
    if (n != m)
      MISMATCH (bad, "trial %d: %d places, directly %d", trial, n, m);
    for (i = 0; i < n && i < m; i++)
      if (px[i] != qx[i] || py[i] != qy[i])
        MISMATCH (bad, "trial %d place %d: %d,%d, directly %d,%d", trial, i,
            px[i], py[i], qx[i], qy[i]);
    free (map);
  }
  CHECK (bad == 0, "%d mismatches against the direct count", bad);
}

static void
test_meaning (void)
{
  enum { w = 200, h = 120, stride = 203 };
  static uint8_t map[stride * h];
  uint8_t lik[256];
  uint32_t counts[256];
  int px[8], py[8], n, i, j, x, y;

  memset (lik, 0, sizeof (lik));
  lik[1] = 255;
  lik[2] = 100;
  /* bin 0 everywhere, bin 3 in the rows' padding (never read) */
  memset (map, 0, sizeof (map));
  for (y = 0; y < h; y++)
    for (x = w; x < stride; x++)
      map[y * stride + x] = 3;
  lspf_map_counts (map, w, h, stride, counts);
  CHECK (counts[0] == w * h && counts[3] == 0, "counts: %u of bin 0, %u "
      "of the padding's", counts[0], counts[3]);

  /* Nothing likely: every score ties, the first place is the first box. */
  n = run (map, w, h, stride, lik, 20, 24, 1, px, py);
  CHECK (n == 1 && px[0] == 0 && py[0] == 0, "ties: %d places, %d,%d", n,
      px[0], py[0]);

  /* A 20 x 24 blob of bin 1 at (140, 60) and a fainter one of bin 2 at
   * (30, 20): the first place on the first, within a step (5), then the
   * second. */
  for (y = 60; y < 84; y++)
    for (x = 140; x < 160; x++)
      map[y * stride + x] = 1;
  for (y = 20; y < 44; y++)
    for (x = 30; x < 50; x++)
      map[y * stride + x] = 2;
  n = run (map, w, h, stride, lik, 20, 24, 8, px, py);
  CHECK (n == 8, "%d places of 8", n);
  CHECK (abs (px[0] - 140) < 5 && abs (py[0] - 60) < 5, "first place %d,%d, "
      "the blob at 140,60", px[0], py[0]);
  CHECK (abs (px[1] - 30) < 5 && abs (py[1] - 20) < 5, "second place %d,%d, "
      "the fainter blob at 30,20", px[1], py[1]);
  for (i = 0; i < n; i++)
    for (j = 0; j < i; j++)
      CHECK (abs (px[i] - px[j]) >= 20 || abs (py[i] - py[j]) >= 24,
          "places %d and %d overlap: %d,%d and %d,%d", i, j, px[i], py[i],
          px[j], py[j]);
  lspf_map_counts (map, w, h, stride, counts);
  CHECK (counts[1] == 480 && counts[2] == 480 && counts[0] == w * h - 960,
      "counts %u %u %u", counts[0], counts[1], counts[2]);

  /* Bad arguments and a box larger than the map: none. */
  CHECK (run (map, w, h, stride, lik, w + 1, 10, 4, px, py) == 0, "too wide");
  CHECK (run (map, w, h, stride, lik, 10, h + 1, 4, px, py) == 0, "too tall");
  CHECK (run (map, w, h, stride, lik, 0, 10, 4, px, py) == 0, "no width");
  CHECK (run (map, w, h, stride, lik, 10, 10, 0, px, py) == 0, "none asked");
  CHECK (run (map, w, h, w - 1, lik, 10, 10, 4, px, py) == 0, "short rows");
  CHECK (run (NULL, w, h, stride, lik, 10, 10, 4, px, py) == 0, "no map");
  CHECK (lspf_places_work_size (0, h, 10, 10) == 0, "no work for no map");
  CHECK (lspf_likely_places (map, w, h, stride, lik, 10, 10, 4, px, py,
          NULL) == 0, "no work");
  lspf_map_counts (NULL, w, h, stride, counts);
  CHECK (counts[0] == 0, "no map, no counts");
}

/* A 4K map and a box of 2 x 2 pixels: the grid is coarsened to at most
 * LSPF_PLACES_GRID blocks, so the work stays bounded. */
static void
test_bounded (void)
{
  enum { w = 3840, h = 2160 };
  uint8_t *map = calloc ((size_t) w * h, 1), lik[256];
  size_t need = lspf_places_work_size (w, h, 2, 2);
  int px[4], py[4], n;

  memset (lik, 0, sizeof (lik));
  lik[1] = 255;
  map[(size_t) 1000 * w + 3000] = 1;
  CHECK (need <= 2 * (size_t) LSPF_PLACES_GRID + w + h + 1, "work %zu values",
      need);
  n = run (map, w, h, w, lik, 2, 2, 4, px, py);
  /* 12 x 12 blocks: 320 x 180 of them */
  CHECK (n == 4 && px[0] == 3000 && py[0] == 996, "the one pixel at "
      "3000,1000: place %d,%d", px[0], py[0]);
  free (map);
}

int
main (void)
{
  test_grid ();
  test_against_direct ();
  test_meaning ();
  test_bounded ();
  return test_summary ("places");
}
