/* gst-lspf: gradient-orientation cell features (reference kernel)
 *
 * What the correlation filters (the template term and the scale filter,
 * src/) read of a resampled luma patch: per cell, the gradient magnitudes
 * summed by orientation, over 180 degrees or (LSPF_CELL_SIGNED) 360.
 * Integers in, then only +, -, *, / and sqrt, so every implementation can
 * equal it to the last bit.
 *
 * SPDX-License-Identifier: LGPL-2.1-or-later
 */
#include <math.h>
#include <string.h>

#include "lspf-dsp-impl.h"

/* lspf_grad_to_bin (dx, dy, LSPF_CELL_ORIENT, 1), in three bisection
 * steps instead of five: with 8 sectors of the 32 its table holds, the
 * last two steps cannot move lo / 4 (tests/core check both agree); with
 * @sgn, LSPF_CELL_ORIENT more where the gradient was turned round, and
 * the spare bin after the 16 (lspf_cell_bin_signed). */
static inline int
cell_bin (int dx, int dy, int sgn)
{
  /* sin and cos of 0, 22.5, .. 157.5 degrees and 180, times 2^14, as
   * lspf_grad_to_bin's sin14[4 k] and cos14[4 k]. */
  static const int sin14[9] = { 0, 6270, 11585, 15137, 16384, 15137,
    11585, 6270, 0
  };
  static const int cos14[9] = { 16384, 15137, 11585, 6270, 0, -6270,
    -11585, -15137, -16384
  };
  int lo = 0, mid, turned = 0;

  if (dx == 0 && dy == 0)
    return sgn ? LSPF_CELL_SIGNED_ORIENT : LSPF_CELL_ORIENT;
  if (dy < 0 || (dy == 0 && dx < 0)) {
    dx = -dx;
    dy = -dy;
    turned = LSPF_CELL_ORIENT;
  }
  mid = 4;
  if ((int64_t) cos14[mid] * dy - (int64_t) sin14[mid] * dx >= 0)
    lo = mid;
  mid = lo + 2;
  if ((int64_t) cos14[mid] * dy - (int64_t) sin14[mid] * dx >= 0)
    lo = mid;
  mid = lo + 1;
  if ((int64_t) cos14[mid] * dy - (int64_t) sin14[mid] * dx >= 0)
    lo = mid;
  return sgn ? lo + turned : lo;
}

int
lspf_cell_bin (int dx, int dy)
{
  return cell_bin (dx, dy, 0);
}

int
lspf_cell_bin_signed (int dx, int dy)
{
  return cell_bin (dx, dy, 1);
}

void
lspf_cell_features_ref (const int *p, int mw, int mh, int cell, int flags,
    double *out)
{
  int cw, ch, nc, cx, cy, i, j, sgn = (flags & LSPF_CELL_SIGNED) != 0;
  double v[LSPF_CELL_MAX_CHANNELS];

  if (cell < 1 || mw < cell || mh < cell)
    return;
  cw = mw / cell;
  ch = mh / cell;
  nc = cw * ch;
  for (cy = 0; cy < ch; cy++) {
    for (cx = 0; cx < cw; cx++) {
      int64_t lsum = 0;
      int idx = cy * cw + cx;
      memset (v, 0, sizeof (v));
      for (j = cy * cell; j < (cy + 1) * cell; j++) {
        int ju = j > 0 ? j - 1 : j, jd = j + 1 < mh ? j + 1 : j;
        const int *row = p + (size_t) j * mw;
        const int *rup = p + (size_t) ju * mw, *rdn = p + (size_t) jd * mw;
        for (i = cx * cell; i < (cx + 1) * cell; i++) {
          int il = i > 0 ? i - 1 : i, ir = i + 1 < mw ? i + 1 : i;
          int dx = row[ir] - row[il];
          int dy = rdn[i] - rup[i];
          int b = cell_bin (dx, dy, sgn);
          /* A flat pixel adds its zero magnitude to the spare bin. */
          v[b] += sqrt ((double) dx * dx + (double) dy * dy);
          lsum += row[i];
        }
      }
      lspf_cell_finish (v, lsum, cell, flags, out + idx, nc);
    }
  }
}

void
lspf_cell_finish (const double *v, int64_t lsum, int cell, int flags,
    double *out, int nc)
{
  const int no = lspf_cell_orientations (flags);
  double norm = 0.0;
  int k;

  for (k = 0; k < no; k++)
    norm += v[k] * v[k];
  /* The floor keeps flat cells (noise only) near zero. */
  norm = sqrt (norm) + (double) (cell * cell << LSPF_LUMA_FRAC);
  for (k = 0; k < no; k++)
    out[(size_t) k * nc] = v[k] / norm;
  if (flags & LSPF_CELL_GREY)
    out[(size_t) no * nc] = lspf_cell_grey (lsum, cell);
}
