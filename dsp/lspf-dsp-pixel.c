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

/* BT.601 limited range is OpenCV's (the decimal 1.164, 1.596, 0.813,
 * 0.391, 2.018 of the classic formula, within 0.2 % of the exact matrix)
 * so that its results stay cvtColor's.  The others are the exact matrix
 * rounded to 20 bits: for Kr, Kb, Kg = 1 - Kr - Kb, and the range's
 * scales ys (255/219 limited, 1 full) and cs (255/224, 1):
 *   cy = ys, cvr = 2 (1 - Kr) cs, cub = 2 (1 - Kb) cs,
 *   cvg = -2 Kr (1 - Kr) / Kg cs, cug = -2 Kb (1 - Kb) / Kg cs.
 * No sum overflows: |Y'| + |terms| < 0.28 * 2^31. */
const LspfYuvCoeffs
    lspf_yuv_coeff_table[LSPF_YUV_MATRIX_COUNT][LSPF_YUV_RANGE_COUNT] = {
  [LSPF_YUV_BT601] = {
        {16, 1220542, 1673527, -852492, -409993, 2116026},
        {0, 1048576, 1470104, -748826, -360853, 1858077}},
  [LSPF_YUV_BT709] = {
        {16, 1220945, 1879825, -558796, -223607, 2215014},
        {0, 1048576, 1651297, -490864, -196424, 1945738}},
  [LSPF_YUV_BT2020] = {
        {16, 1220945, 1760217, -682019, -196426, 2245811},
        {0, 1048576, 1546230, -599107, -172546, 1972791}},
  [LSPF_YUV_SMPTE240M] = {
        {16, 1220945, 1881258, -568940, -270517, 2179681},
        {0, 1048576, 1652556, -499774, -237630, 1914700}},
  [LSPF_YUV_FCC] = {
        {16, 1220945, 1671168, -849746, -396144, 2124771},
        {0, 1048576, 1468006, -746444, -347985, 1866465}},
};

const LspfName lspf_yuv_matrix_names[LSPF_YUV_MATRIX_COUNT + 1] = {
  {"bt601", "ITU-R BT.601"},
  {"bt709", "ITU-R BT.709"},
  {"bt2020", "ITU-R BT.2020"},
  {"smpte240m", "SMPTE 240M"},
  {"fcc", "FCC (NTSC 1953)"},
  {NULL, NULL}
};

const LspfYuvCoeffs *
lspf_yuv_coeffs (LspfYuvMatrix matrix, LspfYuvRange range)
{
  if ((int) matrix < 0 || matrix >= LSPF_YUV_MATRIX_COUNT)
    matrix = LSPF_YUV_BT601;
  if ((int) range < 0 || range >= LSPF_YUV_RANGE_COUNT)
    range = LSPF_YUV_LIMITED;
  return &lspf_yuv_coeff_table[matrix][range];
}

void
lspf_yuv_to_rgb_with (const LspfYuvCoeffs * c, int y, int u, int v,
    uint8_t * r, uint8_t * g, uint8_t * b)
{
  int rr, gg, bb;

  yuv_to_rgb_inl (c, y & 255, u & 255, v & 255, &rr, &gg, &bb);
  *r = (uint8_t) rr;
  *g = (uint8_t) gg;
  *b = (uint8_t) bb;
}

void
lspf_yuv_to_rgb (int y, int u, int v, uint8_t * r, uint8_t * g, uint8_t * b)
{
  lspf_yuv_to_rgb_with (&lspf_yuv_coeff_table[LSPF_YUV_BT601]
      [LSPF_YUV_LIMITED], y, u, v, r, g, b);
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
  if ((int) f->matrix < 0 || f->matrix >= LSPF_YUV_MATRIX_COUNT
      || (int) f->range < 0 || f->range >= LSPF_YUV_RANGE_COUNT)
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

    lspf_yuv_to_rgb_with (frame_coeffs (f), m[l.y0 + 2 * (x & 1)], m[l.u],
        m[l.v], r, g, b);
  } else {
    ChromaRow c = chroma_row_420 (f, y);
    size_t ci = (size_t) (x / 2) * c.step;

    lspf_yuv_to_rgb_with (frame_coeffs (f), row[x], c.u[ci], c.v[ci], r, g,
        b);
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
