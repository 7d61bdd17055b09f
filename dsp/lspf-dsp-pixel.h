/* gst-lspf: pixels, formats and colour conversions, for the kernels
 *
 * Private to dsp/: the inline forms of the conversions that every path
 * shares, so that a kernel converts a pixel exactly as lspf_rgb_to_hsv()
 * and lspf_yuv_to_rgb() do (docs/kernels.md).
 *
 * SPDX-License-Identifier: LGPL-2.1-or-later
 */
#ifndef LSPF_DSP_PIXEL_H
#define LSPF_DSP_PIXEL_H

#include "lspf-dsp.h"

#ifdef __cplusplus
extern "C" {
#endif

/* ---------------------------------------------------------------------- */
/* RGB -> HSV                                                               */

#define HSV_SHIFT 12

/* round ((255 << 12) / i) and round ((180 << 12) / (6 i)), 0 for i = 0:
 * OpenCV's tables (lspf-dsp-pixel.c). */
extern const int lspf_sdiv_table[256];
extern const int lspf_hdiv_table180[256];

/* floor (x / 4096): OpenCV relies on an arithmetic right shift of a
 * negative int, which C leaves implementation-defined. */
static inline int
floor_shift12 (int x)
{
  return x >= 0 ? x >> HSV_SHIFT : -((-x + (1 << HSV_SHIFT) - 1) >> HSV_SHIFT);
}

static inline void
rgb_to_hsv_inl (int r, int g, int b, int *h_out, int *s_out, int *v_out)
{
  int v = r, vmin = r, d, h;

  if (g > v)
    v = g;
  if (b > v)
    v = b;
  if (g < vmin)
    vmin = g;
  if (b < vmin)
    vmin = b;
  d = v - vmin;

  /* same branch order as OpenCV: R wins ties, then G */
  if (v == r)
    h = g - b;
  else if (v == g)
    h = b - r + 2 * d;
  else
    h = r - g + 4 * d;

  h = floor_shift12 (h * lspf_hdiv_table180[d] + (1 << (HSV_SHIFT - 1)));
  if (h < 0)
    h += 180;

  *h_out = h;
  *s_out = (d * lspf_sdiv_table[v] + (1 << (HSV_SHIFT - 1))) >> HSV_SHIFT;
  *v_out = v;
}

static inline uint8_t
rgb_to_bin (const LspfBinning * bn, int r, int g, int b)
{
  int h, s, v;

  rgb_to_hsv_inl (r, g, b, &h, &s, &v);
  return lspf_hsv_to_bin (bn, h, s, v);
}

/* ---------------------------------------------------------------------- */
/* YUV -> RGB (20-bit fixed point, LspfYuvCoeffs)                           */

#define YUV_SHIFT 20
#define YUV_HALF (1 << (YUV_SHIFT - 1))

/* (x >> 20) saturated to 0..255; a negative x gives 0 whether the shift
 * floors or truncates, so no implementation-defined shift is needed. */
static inline uint8_t
yuv_descale (int x)
{
  if (x < 0)
    return 0;
  x >>= YUV_SHIFT;
  return (uint8_t) (x > 255 ? 255 : x);
}

static inline void
yuv_to_rgb_inl (const LspfYuvCoeffs * c, int y, int u, int v, int *r,
    int *g, int *b)
{
  int yy = (y > c->y_offset ? y - c->y_offset : 0) * c->cy;

  u -= 128;
  v -= 128;
  *r = yuv_descale (yy + c->cvr * v + YUV_HALF);
  *g = yuv_descale (yy + c->cvg * v + c->cug * u + YUV_HALF);
  *b = yuv_descale (yy + c->cub * u + YUV_HALF);
}

/* How a row of YUV pixels lies in memory (the simd path's row
 * kernels). */
typedef enum
{
  LSPF_YUV_ROW_PLANAR,          /* Y; U, V rows of a sample a pixel pair */
  LSPF_YUV_ROW_NV12,            /* Y; UV pairs */
  LSPF_YUV_ROW_NV21,            /* Y; VU pairs */
  LSPF_YUV_ROW_YUY2,            /* YUYV macropixels */
  LSPF_YUV_ROW_UYVY             /* UYVY macropixels */
} LspfYuvRow;

/* By matrix and range; lspf_yuv_coeffs() reads it. */
extern const LspfYuvCoeffs
    lspf_yuv_coeff_table[LSPF_YUV_MATRIX_COUNT][LSPF_YUV_RANGE_COUNT];

/* The conversion a (valid) YUV view names. */
static inline const LspfYuvCoeffs *
frame_coeffs (const LspfFrame * f)
{
  return &lspf_yuv_coeff_table[f->matrix][f->range];
}

/* ---------------------------------------------------------------------- */
/* Frames                                                                   */

/* Byte offsets of R, G, B and bytes per pixel of the packed RGB formats,
 * in LspfFormat order. */
typedef struct
{
  int bpp, r, g, b;
} PackedLayout;

extern const PackedLayout lspf_packed_layouts[LSPF_FORMAT_I420];

static inline int
is_packed_rgb (LspfFormat fmt)
{
  return fmt >= LSPF_FORMAT_RGB && fmt < LSPF_FORMAT_I420;
}

/* Byte offsets in a 4-byte 4:2:2 macropixel. */
typedef struct
{
  int y0, u, v;
} Yuv422Layout;

static inline Yuv422Layout
yuv422_layout (LspfFormat fmt)
{
  Yuv422Layout yuy2 = { 0, 1, 3 }, uyvy = { 1, 0, 2 };

  return fmt == LSPF_FORMAT_YUY2 ? yuy2 : uyvy;
}

/* Y row, and the chroma sample pointers of chroma row @y for the 4:2:0
 * formats: U at u[(x / 2) * step], V at v[(x / 2) * step]. */
typedef struct
{
  const uint8_t *u, *v;
  int step;
} ChromaRow;

static inline ChromaRow
chroma_row_420 (const LspfFrame * f, int y)
{
  ChromaRow c;
  const uint8_t *p1 = f->planes[1] + (size_t) (y / 2) * f->strides[1];

  switch (f->format) {
    case LSPF_FORMAT_I420:
      c.u = p1;
      c.v = f->planes[2] + (size_t) (y / 2) * f->strides[2];
      c.step = 1;
      break;
    case LSPF_FORMAT_YV12:
      c.v = p1;
      c.u = f->planes[2] + (size_t) (y / 2) * f->strides[2];
      c.step = 1;
      break;
    case LSPF_FORMAT_NV12:
      c.u = p1;
      c.v = p1 + 1;
      c.step = 2;
      break;
    default:                   /* NV21 */
      c.v = p1;
      c.u = p1 + 1;
      c.step = 2;
      break;
  }
  return c;
}

#ifdef __cplusplus
}
#endif
#endif /* LSPF_DSP_PIXEL_H */
