/* gst-lspf: the places of a bin map most like the target (shared kernel)
 *
 * A global search that throws its particles uniformly over a large frame
 * seldom lands one on a small target: a 30 x 30 target in 1280 x 720 is
 * a thousandth of the frame.  The colour likelihood of each pixel, the
 * target's share of its bin against the frame's (the object model of
 * DAT, Possegger et al., CVPR 2015, with the frame as the surroundings),
 * summed over boxes of the target's size at every place of a grid, says
 * where to look first.  It reads the bin map only, which every path makes
 * the same, so one implementation serves them all; it runs on the frames
 * of a global search only.  Integer arithmetic, exact.
 *
 * SPDX-License-Identifier: LGPL-2.1-or-later
 */
#include <string.h>

#include "lspf-dsp.h"

void
lspf_map_counts (const uint8_t * map, int w, int h, int stride,
    uint32_t * counts)
{
  /* Eight tables, a pixel in eight to each: runs of one bin (flat
   * background) would otherwise wait on the count just written. */
  uint32_t tab[8][256];
  int x, y;

  for (x = 0; x < 256; x++)
    counts[x] = 0;
  if (!map || w < 1 || h < 1 || stride < w)
    return;
  memset (tab, 0, sizeof (tab));
  for (y = 0; y < h; y++) {
    const uint8_t *row = map + (size_t) y * stride;
    for (x = 0; x + 8 <= w; x += 8) {
      tab[0][row[x]]++;
      tab[1][row[x + 1]]++;
      tab[2][row[x + 2]]++;
      tab[3][row[x + 3]]++;
      tab[4][row[x + 4]]++;
      tab[5][row[x + 5]]++;
      tab[6][row[x + 6]]++;
      tab[7][row[x + 7]]++;
    }
    for (; x < w; x++)
      tab[0][row[x]]++;
  }
  for (x = 0; x < 256; x++)
    counts[x] = tab[0][x] + tab[1][x] + tab[2][x] + tab[3][x] + tab[4][x]
        + tab[5][x] + tab[6][x] + tab[7][x];
}

/* The box's side in blocks of @s pixels, rounded, at least one. */
static int
blocks_of (int side, int s)
{
  int k = (side + s / 2) / s;
  return k < 1 ? 1 : k;
}

int
lspf_places_grid (int w, int h, int bw, int bh, int *step, int *kx, int *ky)
{
  int s;

  if (w < 1 || h < 1 || bw < 1 || bh < 1)
    return 0;
  s = (bw < bh ? bw : bh) / 4;
  if (s < 1)
    s = 1;
  while ((int64_t) (w / s) * (h / s) > LSPF_PLACES_GRID)
    s++;
  *step = s;
  *kx = blocks_of (bw, s);
  *ky = blocks_of (bh, s);
  return 1;
}

size_t
lspf_places_work_size (int w, int h, int bw, int bh)
{
  int s, kx, ky;

  if (!lspf_places_grid (w, h, bw, bh, &s, &kx, &ky))
    return 0;
  /* the blocks' sums table, then one score a place */
  return (size_t) (w / s + 1) * (h / s + 1) + (size_t) (w / s) * (h / s);
}

void
lspf_block_sums_ref (const uint8_t * map, int stride, int rows, int s,
    int nb, const uint8_t * lik, uint64_t * out)
{
  int y, b, i;

  for (b = 0; b < nb; b++)
    out[b] = 0;
  for (y = 0; y < rows; y++) {
    const uint8_t *row = map + (size_t) y * stride;
    for (b = 0; b < nb; b++) {
      /* two sums, so that the lookups do not wait on one another */
      const uint8_t *p = row + (size_t) b * s;
      uint32_t a0 = 0, a1 = 0;
      for (i = 0; i + 2 <= s; i += 2) {
        a0 += lik[p[i]];
        a1 += lik[p[i + 1]];
      }
      if (i < s)
        a0 += lik[p[i]];
      out[b] += a0 + a1;
    }
  }
}

/* The first column of the highest of the @n scores of @row. */
static int
row_best (const int64_t * row, int n)
{
  int x, bx = 0;

  for (x = 1; x < n; x++)
    if (row[x] > row[bx])
      bx = x;
  return bx;
}

int
lspf_likely_places (const uint8_t * map, int w, int h, int stride,
    const uint8_t * lik, int bw, int bh, int kmax, int *px, int *py,
    uint64_t * work)
{
  return lspf_likely_places_with (NULL, map, w, h, stride, lik, bw, bh, kmax,
      px, py, work);
}

int
lspf_likely_places_with (const LspfDspOps * ops, const uint8_t * map,
    int w, int h, int stride, const uint8_t * lik, int bw, int bh, int kmax,
    int *px, int *py, uint64_t * work)
{
  int s, nbx, nby, kx, ky, gx, gy, x, y, n = 0;
  size_t tw;
  uint64_t *sum;
  int64_t *score, *best_col;

  if (!map || !lik || !px || !py || !work || kmax < 1 || stride < w
      || !lspf_places_grid (w, h, bw, bh, &s, &kx, &ky))
    return 0;
  nbx = w / s;
  nby = h / s;
  if (nbx < 1 || nby < 1 || kx > nbx || ky > nby)
    return 0;
  tw = (size_t) nbx + 1;
  sum = work;
  score = (int64_t *) (work + tw * (nby + 1));

  /* Each block's likelihood, a band of blocks at a time (the pixels past
   * the last whole block are left out), then the table of sums of all
   * blocks above and left. */
  for (x = 0; x < (int) tw; x++)
    sum[x] = 0;
  for (y = 0; y < nby; y++) {
    const uint8_t *band = map + (size_t) y * s * stride;
    uint64_t *out = sum + (size_t) (y + 1) * tw;
    out[0] = 0;
    if (ops && ops->block_sums)
      ops->block_sums (ops, band, stride, s, s, nbx, lik, out + 1);
    else
      lspf_block_sums_ref (band, stride, s, s, nbx, lik, out + 1);
  }
  for (y = 1; y <= nby; y++)
    for (x = 1; x <= nbx; x++)
      sum[(size_t) y * tw + x] += sum[(size_t) (y - 1) * tw + x]
          + sum[(size_t) y * tw + x - 1] - sum[(size_t) (y - 1) * tw + x - 1];

  /* Every box of kx x ky blocks: the same number of pixels each, so the
   * sums compare as the means would. */
  gx = nbx - kx + 1;
  gy = nby - ky + 1;
  for (y = 0; y < gy; y++)
    for (x = 0; x < gx; x++) {
      const uint64_t *a = sum + (size_t) y * tw + x;
      const uint64_t *b = sum + (size_t) (y + ky) * tw + x;
      score[(size_t) y * gx + x] = (int64_t) (b[kx] - b[0] - a[kx] + a[0]);
    }

  /* The best box, then the best that overlaps none taken before (ties to
   * the first in row order): each row's best column is kept (in the
   * sums' room, free now), so that a choice reads one score a row and
   * rescans only the rows it covered. */
  best_col = (int64_t *) sum;
  for (y = 0; y < gy; y++)
    best_col[y] = row_best (score + (size_t) y * gx, gx);
  while (n < kmax) {
    int64_t best = -1;
    int bx = 0, by = 0;
    for (y = 0; y < gy; y++)
      if (score[(size_t) y * gx + best_col[y]] > best) {
        best = score[(size_t) y * gx + best_col[y]];
        bx = (int) best_col[y];
        by = y;
      }
    if (best < 0)
      break;
    px[n] = bx * s;
    py[n] = by * s;
    n++;
    for (y = by - ky + 1; y < by + ky; y++) {
      int64_t *r;
      if (y < 0 || y >= gy)
        continue;
      r = score + (size_t) y * gx;
      for (x = bx - kx + 1; x < bx + kx; x++)
        if (x >= 0 && x < gx)
          r[x] = -1;
      best_col[y] = row_best (r, gx);
    }
  }
  return n;
}
