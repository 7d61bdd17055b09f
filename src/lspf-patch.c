/* gst-lspf: resampled luma patches, cell features and transforms
 *
 * What the correlation filters (the scale filter, lspf-scale.c, and the
 * template term, lspf-template.c) read of a frame.  Pixels are read as
 * integers and everything after is +, -, *, / and sqrt, so the filters
 * give the same answers on every machine and with every DSP path.
 *
 * SPDX-License-Identifier: LGPL-2.1-or-later
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "lspf-patch.h"

/* ---- trigonometry and the FFT ---- */

void
lspf_sincos_turn (int k, int n, double *s, double *c)
{
  static const double pi = 3.14159265358979323846;
  int kk, oct, i;
  double x, x2, sn, cs, t, tmp;

  /* Eighths of a turn are exact: reduce to [0, pi/4) by octant
   * symmetries, odd octants mirrored. */
  kk = (int) ((((int64_t) k % n) + n) % n) * 8;
  oct = kk / n;
  x = (double) (kk - oct * n) / n;
  if (oct & 1)
    x = 1.0 - x;
  x *= pi / 4.0;
  x2 = x * x;
  /* Taylor series to degree 19 and 18: below 1e-17 on [0, pi/4]. */
  sn = 0.0;
  t = x;
  for (i = 1; i <= 19; i += 2) {
    sn += t;
    t = -t * x2 / ((i + 1) * (i + 2));
  }
  cs = 0.0;
  t = 1.0;
  for (i = 0; i <= 18; i += 2) {
    cs += t;
    t = -t * x2 / ((i + 1) * (i + 2));
  }
  switch (oct) {
    case 0:
      break;
    case 1:                    /* pi/2 - x */
      tmp = sn;
      sn = cs;
      cs = tmp;
      break;
    case 2:                    /* pi/2 + x */
      tmp = sn;
      sn = cs;
      cs = -tmp;
      break;
    case 3:                    /* pi - x */
      cs = -cs;
      break;
    case 4:                    /* pi + x */
      sn = -sn;
      cs = -cs;
      break;
    case 5:                    /* 3pi/2 - x */
      tmp = sn;
      sn = -cs;
      cs = -tmp;
      break;
    case 6:                    /* 3pi/2 + x */
      tmp = sn;
      sn = -cs;
      cs = tmp;
      break;
    default:                   /* 2pi - x */
      sn = -sn;
      break;
  }
  *s = sn;
  *c = cs;
}

void
lspf_fft_twiddles (int n, double *tw_re, double *tw_im)
{
  int k;

  for (k = 0; k < n / 2; k++) {
    lspf_sincos_turn (k, n, &tw_im[k], &tw_re[k]);
    tw_im[k] = -tw_im[k];       /* e^{-2 pi i k / n} */
  }
}

void
lspf_fft (double *re, double *im, int n, int stride, int inverse,
    const double *tw_re, const double *tw_im)
{
  int i, j, len, k;

  /* Bit reversal, then iterative radix-2 butterflies. */
  for (i = 1, j = 0; i < n; i++) {
    int bit = n >> 1;
    for (; j & bit; bit >>= 1)
      j ^= bit;
    j ^= bit;
    if (i < j) {
      double tr = re[i * stride], ti = im[i * stride];
      re[i * stride] = re[j * stride];
      im[i * stride] = im[j * stride];
      re[j * stride] = tr;
      im[j * stride] = ti;
    }
  }
  for (len = 2; len <= n; len <<= 1) {
    int half = len >> 1, step = n / len;
    for (i = 0; i < n; i += len) {
      for (k = 0; k < half; k++) {
        double wr = tw_re[k * step];
        double wi = inverse ? -tw_im[k * step] : tw_im[k * step];
        int a = (i + k) * stride, b = (i + k + half) * stride;
        double xr = re[b] * wr - im[b] * wi;
        double xi = re[b] * wi + im[b] * wr;
        re[b] = re[a] - xr;
        im[b] = im[a] - xi;
        re[a] += xr;
        im[a] += xi;
      }
    }
  }
}

/* ---- reading the frame ---- */

/* Luma of pixel (x, y) of @f, as the edge map reads it: Y of YUV; from
 * RGB (66 R + 129 G + 25 B + 128) >> 8, + 16. */
static int
luma_at (const LspfFrame * f, int x, int y)
{
  const uint8_t *row = f->planes[0] + (size_t) y * f->strides[0];
  int bpp, ro, go, bo;

  if (lspf_format_rgb_layout (f->format, &bpp, &ro, &go, &bo)) {
    const uint8_t *p = row + (size_t) x * bpp;
    return ((66 * p[ro] + 129 * p[go] + 25 * p[bo] + 128) >> 8) + 16;
  }
  if (f->format == LSPF_FORMAT_YUY2)
    return row[(size_t) x * 2];
  if (f->format == LSPF_FORMAT_UYVY)
    return row[(size_t) x * 2 + 1];
  return row[x];
}

static int
clampi (int v, int lo, int hi)
{
  return v < lo ? lo : (v > hi ? hi : v);
}

/* Regions are bounded: a patch reads at most this many cells, whatever
 * it was asked (a hostile box of 10^8 pixels is read coarser). */
#define MAX_REGION_CELLS (1 << 20)

int
lspf_sampler_prepare (LspfLumaSampler * s, const LspfFrame * f, double x0,
    double y0, double x1, double y1, int step)
{
  size_t need;
  int i, j;

  if (step < 1)
    step = 1;
  if (!(x1 - x0 < 1e9) || !(y1 - y0 < 1e9))
    return LSPF_ERROR_INVALID;
  while ((x1 - x0) / step * ((y1 - y0) / step) > MAX_REGION_CELLS)
    step *= 2;
  s->step = step;
  s->x0 = (int) floor (x0) - 1;
  s->y0 = (int) floor (y0) - 1;
  s->w = (int) ceil ((x1 - x0) / step) + 3;
  s->h = (int) ceil ((y1 - y0) / step) + 3;
  need = (size_t) (s->w + 1) * (s->h + 1);
  if (need > s->cap) {
    uint32_t *m = realloc (s->sat, need * sizeof (uint32_t));
    if (!m)
      return LSPF_ERROR_NO_MEMORY;
    s->sat = m;
    s->cap = need;
  }
  memset (s->sat, 0, sizeof (uint32_t) * (s->w + 1));
  for (j = 0; j < s->h; j++) {
    uint32_t run = 0;
    int64_t yy = (int64_t) s->y0 + (int64_t) j * step;
    int y = (int) (yy < 0 ? 0 : (yy >= f->height ? f->height - 1 : yy));
    uint32_t *up = s->sat + (size_t) j * (s->w + 1);
    uint32_t *row = up + (s->w + 1);
    row[0] = 0;
    for (i = 0; i < s->w; i++) {
      int64_t xx = (int64_t) s->x0 + (int64_t) i * step;
      int x = (int) (xx < 0 ? 0 : (xx >= f->width ? f->width - 1 : xx));
      run += (uint32_t) luma_at (f, x, y);
      row[i + 1] = up[i + 1] + run;
    }
  }
  return LSPF_OK;
}

/* Mean of the region's cells [x0, x1) x [y0, y1), clamped to it. */
static int
area_mean (const LspfLumaSampler * s, int x0, int y0, int x1, int y1)
{
  size_t st = (size_t) s->w + 1;
  uint64_t sum;
  uint64_t n;

  x0 = clampi (x0, 0, s->w - 1);
  y0 = clampi (y0, 0, s->h - 1);
  x1 = clampi (x1, x0 + 1, s->w);
  y1 = clampi (y1, y0 + 1, s->h);
  sum = (uint64_t) s->sat[y1 * st + x1] + s->sat[y0 * st + x0]
      - s->sat[y0 * st + x1] - s->sat[y1 * st + x0];
  n = (uint64_t) (x1 - x0) * (uint64_t) (y1 - y0);
  return (int) (((sum << LSPF_LUMA_FRAC) + n / 2) / n);
}

/* Region cell of frame coordinate @v (x when @axis is 0). */
static int
cell_of (const LspfLumaSampler * s, double v, int axis)
{
  double c = (v - (axis ? s->y0 : s->x0)) / s->step;
  return c < -1e8 ? -100000000 : (c > 1e8 ? 100000000 : (int) floor (c));
}

void
lspf_sampler_patch (const LspfLumaSampler * s, double left, double top,
    double pw, double ph, int mw, int mh, int *out)
{
  int i, j;

  for (j = 0; j < mh; j++) {
    int y0 = cell_of (s, top + ph * j / mh, 1);
    int y1 = cell_of (s, top + ph * (j + 1) / mh, 1);
    for (i = 0; i < mw; i++) {
      int x0 = cell_of (s, left + pw * i / mw, 0);
      int x1 = cell_of (s, left + pw * (i + 1) / mw, 0);
      out[j * mw + i] = area_mean (s, x0, y0, x1, y1);
    }
  }
}

void
lspf_sampler_clear (LspfLumaSampler * s)
{
  free (s->sat);
  memset (s, 0, sizeof (*s));
}

/* ---- cell features ---- */

void
lspf_cell_features (const int *p, int mw, int mh, int cell, int grey,
    double *out)
{
  int cw = mw / cell, ch = mh / cell, nc = cw * ch, cx, cy, i, j, k;
  double v[LSPF_CELL_ORIENT];

  for (cy = 0; cy < ch; cy++) {
    for (cx = 0; cx < cw; cx++) {
      double norm = 0.0;
      int64_t lsum = 0;
      int idx = cy * cw + cx;
      memset (v, 0, sizeof (v));
      for (j = cy * cell; j < (cy + 1) * cell; j++) {
        int ju = j > 0 ? j - 1 : j, jd = j + 1 < mh ? j + 1 : j;
        for (i = cx * cell; i < (cx + 1) * cell; i++) {
          int il = i > 0 ? i - 1 : i, ir = i + 1 < mw ? i + 1 : i;
          int dx = p[j * mw + ir] - p[j * mw + il];
          int dy = p[jd * mw + i] - p[ju * mw + i];
          int b = lspf_grad_to_bin (dx, dy, LSPF_CELL_ORIENT, 1);
          if (b < LSPF_CELL_ORIENT)
            v[b] += sqrt ((double) dx * dx + (double) dy * dy);
          lsum += p[j * mw + i];
        }
      }
      for (k = 0; k < LSPF_CELL_ORIENT; k++)
        norm += v[k] * v[k];
      /* The floor keeps flat cells (noise only) near zero. */
      norm = sqrt (norm) + (double) (cell * cell << LSPF_LUMA_FRAC);
      for (k = 0; k < LSPF_CELL_ORIENT; k++)
        out[(size_t) k * nc + idx] = v[k] / norm;
      if (grey)
        out[(size_t) LSPF_CELL_ORIENT * nc + idx] = (double) lsum /
            ((double) (cell * cell) * (255 << LSPF_LUMA_FRAC)) - 0.5;
    }
  }
}
