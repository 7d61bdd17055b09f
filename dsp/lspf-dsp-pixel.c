/* gst-lspf: what every kernel path shares: formats, frames, HSV and YUV
 * conversions, binning
 *
 * Portable C11, no allocation, no mutable global state.  The colour
 * conversions are bit exact with OpenCV 4.6's 8-bit cvtColor; the exact
 * formulas are in docs/kernels.md.
 *
 * SPDX-License-Identifier: LGPL-2.1-or-later
 */
#include "lspf-dsp-pixel.h"

/* OpenCV fills these at run time with cvRound ((255 << 12) / (1. * i)) and
 * cvRound ((180 << 12) / (6. * i)).  Neither quotient is ever exactly
 * halfway between two integers for 1 <= i <= 255 (twice it, 2^13 * 255 / i
 * or 2^14 * 15 / i, is odd only if i has the factor 2^13 or 2^14), so
 * rounding half up in integers gives the same tables at compile time. */
#define SDIV(i) ((i) == 0 ? 0 : \
    (2 * (255 << HSV_SHIFT) + (i)) / (2 * (i) + ((i) == 0)))
#define HDIV(i) ((i) == 0 ? 0 : \
    (2 * (180 << HSV_SHIFT) + 6 * (i)) / (12 * (i) + ((i) == 0)))

#define T4(M, i) M (i), M ((i) + 1), M ((i) + 2), M ((i) + 3)
#define T16(M, i) T4 (M, i), T4 (M, (i) + 4), T4 (M, (i) + 8), T4 (M, (i) + 12)
#define T64(M, i) T16 (M, i), T16 (M, (i) + 16), T16 (M, (i) + 32), \
    T16 (M, (i) + 48)
#define T256(M) T64 (M, 0), T64 (M, 64), T64 (M, 128), T64 (M, 192)

const int lspf_sdiv_table[256] = { T256 (SDIV) };
const int lspf_hdiv_table180[256] = { T256 (HDIV) };

void
lspf_rgb_to_hsv (int r, int g, int b, uint8_t * h, uint8_t * s, uint8_t * v)
{
  int hh, ss, vv;

  rgb_to_hsv_inl (r & 255, g & 255, b & 255, &hh, &ss, &vv);
  *h = (uint8_t) hh;
  *s = (uint8_t) ss;
  *v = (uint8_t) vv;
}

void
lspf_yuv_to_rgb (int y, int u, int v, uint8_t * r, uint8_t * g, uint8_t * b)
{
  int rr, gg, bb;

  yuv_to_rgb_inl (y & 255, u & 255, v & 255, &rr, &gg, &bb);
  *r = (uint8_t) rr;
  *g = (uint8_t) gg;
  *b = (uint8_t) bb;
}

const PackedLayout lspf_packed_layouts[LSPF_FORMAT_I420] = {
  [LSPF_FORMAT_RGB] = {3, 0, 1, 2},
  [LSPF_FORMAT_BGR] = {3, 2, 1, 0},
  [LSPF_FORMAT_RGBX] = {4, 0, 1, 2},
  [LSPF_FORMAT_BGRX] = {4, 2, 1, 0},
  [LSPF_FORMAT_XRGB] = {4, 1, 2, 3},
  [LSPF_FORMAT_XBGR] = {4, 3, 2, 1},
  [LSPF_FORMAT_RGBA] = {4, 0, 1, 2},
  [LSPF_FORMAT_BGRA] = {4, 2, 1, 0},
  [LSPF_FORMAT_ARGB] = {4, 1, 2, 3},
  [LSPF_FORMAT_ABGR] = {4, 3, 2, 1},
};

int
lspf_format_rgb_layout (LspfFormat format, int *bpp, int *r, int *g, int *b)
{
  if (!is_packed_rgb (format))
    return 0;
  *bpp = lspf_packed_layouts[format].bpp;
  *r = lspf_packed_layouts[format].r;
  *g = lspf_packed_layouts[format].g;
  *b = lspf_packed_layouts[format].b;
  return 1;
}

int
lspf_frame_is_valid (const LspfFrame * f)
{
  long long w, cw;

  if (f == NULL || (int) f->format < 0 || f->format >= LSPF_FORMAT_COUNT)
    return 0;
  if (f->width < 1 || f->height < 1 || f->planes[0] == NULL)
    return 0;

  /* 64-bit so that huge widths cannot overflow the row size */
  w = f->width;
  cw = (w + 1) / 2;

  if (is_packed_rgb (f->format))
    return f->strides[0] >= w * lspf_packed_layouts[f->format].bpp;

  switch (f->format) {
    case LSPF_FORMAT_I420:
    case LSPF_FORMAT_YV12:
      return f->planes[1] != NULL && f->planes[2] != NULL
          && f->strides[0] >= w && f->strides[1] >= cw && f->strides[2] >= cw;
    case LSPF_FORMAT_NV12:
    case LSPF_FORMAT_NV21:
      return f->planes[1] != NULL && f->strides[0] >= w
          && f->strides[1] >= 2 * cw;
    case LSPF_FORMAT_YUY2:
    case LSPF_FORMAT_UYVY:
      return f->strides[0] >= 4 * cw;
    default:
      return 0;
  }
}

void
lspf_frame_get_rgb (const LspfFrame * f, int x, int y, uint8_t * r,
    uint8_t * g, uint8_t * b)
{
  const uint8_t *row = f->planes[0] + (size_t) y * f->strides[0];

  if (is_packed_rgb (f->format)) {
    const PackedLayout *l = &lspf_packed_layouts[f->format];
    const uint8_t *p = row + (size_t) x * l->bpp;

    *r = p[l->r];
    *g = p[l->g];
    *b = p[l->b];
  } else if (f->format == LSPF_FORMAT_YUY2 || f->format == LSPF_FORMAT_UYVY) {
    Yuv422Layout l = yuv422_layout (f->format);
    const uint8_t *m = row + (size_t) (x / 2) * 4;

    lspf_yuv_to_rgb (m[l.y0 + 2 * (x & 1)], m[l.u], m[l.v], r, g, b);
  } else {
    ChromaRow c = chroma_row_420 (f, y);
    size_t ci = (size_t) (x / 2) * c.step;

    lspf_yuv_to_rgb (row[x], c.u[ci], c.v[ci], r, g, b);
  }
}

/* ---------------------------------------------------------------------- */
/* Binning                                                                  */

int
lspf_binning_n_bins (const LspfBinning * b)
{
  int n;

  if (b == NULL)
    return 0;
  if (b->h_bins < 1 || b->h_bins > 32 || b->s_bins < 1 || b->s_bins > 16
      || b->v_bins < 1 || b->v_bins > 16)
    return 0;
  if (b->s_min < 0 || b->s_min > 255 || b->v_min < 0 || b->v_min > 255)
    return 0;
  n = b->h_bins * b->s_bins + b->v_bins;
  return n <= LSPF_MAX_BINS ? n : 0;
}

void
lspf_binning_init_default (LspfBinning * b)
{
  b->h_bins = LSPF_DEFAULT_H_BINS;
  b->s_bins = LSPF_DEFAULT_S_BINS;
  b->v_bins = LSPF_DEFAULT_V_BINS;
  b->s_min = LSPF_DEFAULT_S_MIN;
  b->v_min = LSPF_DEFAULT_V_MIN;
}
