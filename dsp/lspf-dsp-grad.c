/* gst-lspf: edge orientation map (reference kernel)
 *
 * A second feature beside colour: the orientation of the luma gradient of
 * each pixel, quantised, with one extra bin for flat pixels.  Colour alone
 * cannot tell a grey face from a grey wall; the layout of its edges can.
 * Integer arithmetic only, so every implementation can equal it exactly.
 *
 * SPDX-License-Identifier: LGPL-2.1-or-later
 */
#include "lspf-dsp.h"

/* BT.601 limited range, as the YUV formats carry it; from RGB by an
 * integer formula, so every path can equal it. */
void
lspf_luma_row_ref (const LspfFrame * f, int y, int x0, int w, uint8_t * out)
{
  const uint8_t *row = f->planes[0] + (size_t) y * f->strides[0];
  int i, bpp, ro, go, bo;

  if (lspf_format_rgb_layout (f->format, &bpp, &ro, &go, &bo)) {
    const uint8_t *p = row + (size_t) x0 * bpp;
    for (i = 0; i < w; i++, p += bpp)
      out[i] = (uint8_t) (((66 * p[ro] + 129 * p[go] + 25 * p[bo] + 128) >> 8)
          + 16);
  } else if (f->format == LSPF_FORMAT_YUY2) {
    for (i = 0; i < w; i++)
      out[i] = row[(size_t) (x0 + i) * 2];
  } else if (f->format == LSPF_FORMAT_UYVY) {
    for (i = 0; i < w; i++)
      out[i] = row[(size_t) (x0 + i) * 2 + 1];
  } else {
    for (i = 0; i < w; i++)
      out[i] = row[x0 + i];
  }
}

uint8_t
lspf_grad_to_bin (int dx, int dy, int n_orient, int g_min)
{
  int ax, ay, sector;

  if ((dx < 0 ? -dx : dx) + (dy < 0 ? -dy : dy) < g_min || (dx == 0
          && dy == 0))
    return (uint8_t) n_orient;
  /* Unsigned orientation: (dx, dy) and (-dx, -dy) are the same edge. */
  if (dy < 0 || (dy == 0 && dx < 0)) {
    dx = -dx;
    dy = -dy;
  }
  /* Angle in [0, 180) as a fraction of 180 without atan: the sector
   * of 180/n_orient degrees is found by bisection on the tangent,
   * comparing dy * cos(t) with dx * sin(t) in fixed point. */
  ax = dx;
  ay = dy;
  {
    /* sin and cos of k * 180 / 32 degrees, k = 0..32, times 2^14. */
    static const int sin14[33] = {
      0, 1606, 3196, 4756, 6270, 7723, 9102, 10394, 11585, 12665, 13623,
      14449, 15137, 15679, 16069, 16305, 16384, 16305, 16069, 15679, 15137,
      14449, 13623, 12665, 11585, 10394, 9102, 7723, 6270, 4756, 3196, 1606,
      0
    };
    static const int cos14[33] = {
      16384, 16305, 16069, 15679, 15137, 14449, 13623, 12665, 11585, 10394,
      9102, 7723, 6270, 4756, 3196, 1606, 0, -1606, -3196, -4756, -6270,
      -7723, -9102, -10394, -11585, -12665, -13623, -14449, -15137, -15679,
      -16069, -16305, -16384
    };
    /* The angle is at least k*180/32 when the cross product of the unit
     * vector at that angle with (ax, ay) is >= 0.  32 steps of 5.625
     * degrees; n_orient divides into them. */
    int lo = 0, hi = 32;
    while (hi - lo > 1) {
      int mid = (lo + hi) / 2;
      if ((int64_t) cos14[mid] * ay - (int64_t) sin14[mid] * ax >= 0)
        lo = mid;
      else
        hi = mid;
    }
    sector = lo * n_orient / 32;
  }
  return (uint8_t) (sector < n_orient ? sector : n_orient - 1);
}

void
lspf_grad_map_ref (const LspfFrame * f, const LspfRect * region,
    int n_orient, int g_min, uint8_t * map, int map_stride, uint8_t * scratch)
{
  int x0 = region->x, y0 = region->y, w = region->width, h = region->height;
  /* One pixel of border on each side, clamped to the frame, so that the
   * map does not depend on where the region ends. */
  int bx0 = x0 > 0 ? x0 - 1 : 0;
  int bx1 = x0 + w < f->width ? x0 + w + 1 : f->width;
  int bw = bx1 - bx0, j, i;
  uint8_t *rows[3];

  if (x0 < 0 || y0 < 0 || w < 1 || h < 1 || x0 > f->width - w
      || y0 > f->height - h)
    return;
  rows[0] = scratch;
  rows[1] = scratch + bw;
  rows[2] = scratch + 2 * bw;
  /* Rows y-1, y, y+1 in a ring: each luma row is computed once. */
  lspf_luma_row_ref (f, y0 > 0 ? y0 - 1 : 0, bx0, bw, rows[0]);
  lspf_luma_row_ref (f, y0, bx0, bw, rows[1]);
  for (j = 0; j < h; j++) {
    int y = y0 + j, yb = y + 1 < f->height ? y + 1 : y;
    uint8_t *out = map + (size_t) j * map_stride;
    const uint8_t *up, *mid, *down;

    lspf_luma_row_ref (f, yb, bx0, bw, rows[2]);
    up = rows[0];
    mid = rows[1];
    down = rows[2];
    for (i = 0; i < w; i++) {
      int x = x0 + i - bx0;
      int xl = x > 0 ? x - 1 : 0, xr = x + 1 < bw ? x + 1 : x;
      int dx = mid[xr] - mid[xl];
      int dy = down[x] - up[x];
      out[i] = lspf_grad_to_bin (dx, dy, n_orient, g_min);
    }
    /* Shift the ring: the middle row becomes the upper one. */
    {
      uint8_t *tmp = rows[0];
      rows[0] = rows[1];
      rows[1] = rows[2];
      rows[2] = tmp;
    }
  }
}
