/* gst-lspf: reference ("none") kernels
 *
 * Portable C11, no allocation, no mutable global state.  Every other DSP
 * implementation is tested for equal results against these functions, and
 * the colour conversions are bit exact with OpenCV 4.6's 8-bit cvtColor.
 * The exact formulas are in docs/kernels.md.
 *
 * SPDX-License-Identifier: LGPL-2.1-or-later
 */
#include "lspf-dsp.h"

#include <math.h>
#include <string.h>

/* ---------------------------------------------------------------------- */
/* RGB -> HSV                                                               */

#define HSV_SHIFT 12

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

static const int sdiv_table[256] = { T256 (SDIV) };
static const int hdiv_table180[256] = { T256 (HDIV) };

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

  h = floor_shift12 (h * hdiv_table180[d] + (1 << (HSV_SHIFT - 1)));
  if (h < 0)
    h += 180;

  *h_out = h;
  *s_out = (d * sdiv_table[v] + (1 << (HSV_SHIFT - 1))) >> HSV_SHIFT;
  *v_out = v;
}

void
lspf_rgb_to_hsv (int r, int g, int b, uint8_t * h, uint8_t * s, uint8_t * v)
{
  int hh, ss, vv;

  rgb_to_hsv_inl (r & 255, g & 255, b & 255, &hh, &ss, &vv);
  *h = (uint8_t) hh;
  *s = (uint8_t) ss;
  *v = (uint8_t) vv;
}

static inline uint8_t
rgb_to_bin (const LspfBinning * bn, int r, int g, int b)
{
  int h, s, v;

  rgb_to_hsv_inl (r, g, b, &h, &s, &v);
  return lspf_hsv_to_bin (bn, h, s, v);
}

/* ---------------------------------------------------------------------- */
/* YUV -> RGB (BT.601 limited range, 20-bit fixed point)                    */

#define YUV_SHIFT 20
#define YUV_CY 1220542
#define YUV_CUB 2116026
#define YUV_CUG (-409993)
#define YUV_CVG (-852492)
#define YUV_CVR 1673527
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
yuv_to_rgb_inl (int y, int u, int v, int *r, int *g, int *b)
{
  int yy = (y > 16 ? y - 16 : 0) * YUV_CY;

  u -= 128;
  v -= 128;
  *r = yuv_descale (yy + YUV_CVR * v + YUV_HALF);
  *g = yuv_descale (yy + YUV_CVG * v + YUV_CUG * u + YUV_HALF);
  *b = yuv_descale (yy + YUV_CUB * u + YUV_HALF);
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

/* ---------------------------------------------------------------------- */
/* Frames                                                                   */

/* Byte offsets of R, G, B and bytes per pixel of the packed RGB formats,
 * in LspfFormat order. */
typedef struct
{
  int bpp, r, g, b;
} PackedLayout;

static const PackedLayout packed_layouts[LSPF_FORMAT_I420] = {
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

static inline int
is_packed_rgb (LspfFormat fmt)
{
  return fmt >= LSPF_FORMAT_RGB && fmt < LSPF_FORMAT_I420;
}

int
lspf_format_rgb_layout (LspfFormat format, int *bpp, int *r, int *g, int *b)
{
  if (!is_packed_rgb (format))
    return 0;
  *bpp = packed_layouts[format].bpp;
  *r = packed_layouts[format].r;
  *g = packed_layouts[format].g;
  *b = packed_layouts[format].b;
  return 1;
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
    return f->strides[0] >= w * packed_layouts[f->format].bpp;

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

void
lspf_frame_get_rgb (const LspfFrame * f, int x, int y, uint8_t * r,
    uint8_t * g, uint8_t * b)
{
  const uint8_t *row = f->planes[0] + (size_t) y * f->strides[0];

  if (is_packed_rgb (f->format)) {
    const PackedLayout *l = &packed_layouts[f->format];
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

const LspfName lspf_measure_names[LSPF_MEASURE_COUNT + 1] = {
  {"bhattacharyya", "Bhattacharyya coefficient"},
  {"chi-square", "Chi-square distance"},
  {"correlation", "Correlation"},
  {"intersection", "Histogram intersection"},
  {NULL, NULL}
};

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

/* ---------------------------------------------------------------------- */
/* Measures                                                                 */

int
lspf_ref_hist_set (LspfRefHist * ref, const uint32_t * counts, int n_bins)
{
  uint64_t total = 0;
  double dev = 0.0, mean;
  int i;

  ref->n_bins = 0;
  if (n_bins < 1 || n_bins > LSPF_MAX_BINS)
    return -1;
  for (i = 0; i < n_bins; i++)
    total += counts[i];
  if (total == 0)
    return -1;

  /* p and q are both formed as count / total, so that identical counts
   * give bit-identical p and q */
  mean = 1.0 / n_bins;
  for (i = 0; i < n_bins; i++) {
    double p = (double) counts[i] / (double) total;
    double d = p - mean;

    ref->p[i] = p;
    ref->sqrt_p[i] = sqrt (p);
    dev += d * d;
  }
  for (; i < LSPF_MAX_BINS; i++)
    ref->p[i] = ref->sqrt_p[i] = 0.0;

  ref->n_bins = n_bins;
  ref->mean = mean;
  ref->dev_norm = sqrt (dev);
  return 0;
}

static inline double
clamp01 (double x)
{
  /* also maps NaN to 0 */
  return x >= 0.0 ? (x <= 1.0 ? x : 1.0) : 0.0;
}

static double
score_bhattacharyya (const LspfRefHist * ref, const uint32_t * c,
    double total)
{
  double bc = 0.0;
  int i;

  /* sum sqrt (p_i * c_i / total) = sum (sqrt p_i * sqrt c_i) / sqrt total */
  for (i = 0; i < ref->n_bins; i++)
    bc += ref->sqrt_p[i] * sqrt ((double) c[i]);
  return clamp01 (bc / sqrt (total));
}

static double
score_chi_square (const LspfRefHist * ref, const uint32_t * c, double total)
{
  double chi2 = 0.0;
  int i;

  for (i = 0; i < ref->n_bins; i++) {
    double p = ref->p[i], q = (double) c[i] / total, sum = p + q;

    if (sum > 0.0) {
      double d = p - q;
      chi2 += d * d / sum;
    }
  }
  return clamp01 (1.0 - chi2 / 2.0);
}

static double
score_correlation (const LspfRefHist * ref, const uint32_t * c,
    double total)
{
  double num = 0.0, dev = 0.0, mean = ref->mean, denom;
  int i;

  for (i = 0; i < ref->n_bins; i++) {
    double dq = (double) c[i] / total - mean;

    num += (ref->p[i] - mean) * dq;
    dev += dq * dq;
  }
  /* a normalised histogram with zero variance is the uniform one */
  if (ref->dev_norm == 0.0 || dev == 0.0)
    return ref->dev_norm == 0.0 && dev == 0.0 ? 1.0 : 0.0;
  denom = ref->dev_norm * sqrt (dev);
  return clamp01 (num / denom);
}

static double
score_intersection (const LspfRefHist * ref, const uint32_t * c,
    double total)
{
  double sum = 0.0;
  int i;

  for (i = 0; i < ref->n_bins; i++) {
    double p = ref->p[i], q = (double) c[i] / total;

    sum += p < q ? p : q;
  }
  return clamp01 (sum);
}

double
lspf_measure_score (LspfMeasure m, const LspfRefHist * ref,
    const uint32_t * c, uint32_t total)
{
  if (total == 0 || ref->n_bins < 1)
    return 0.0;

  switch (m) {
    case LSPF_MEASURE_BHATTACHARYYA:
      return score_bhattacharyya (ref, c, total);
    case LSPF_MEASURE_CHI_SQUARE:
      return score_chi_square (ref, c, total);
    case LSPF_MEASURE_CORRELATION:
      return score_correlation (ref, c, total);
    case LSPF_MEASURE_INTERSECTION:
      return score_intersection (ref, c, total);
    default:
      return 0.0;
  }
}

/* ---------------------------------------------------------------------- */
/* The "none" kernels                                                       */

static void
ref_bin_map (const LspfDspOps * ops, const LspfFrame * f,
    const LspfRect * region, const LspfBinning * bn, uint8_t * map,
    int map_stride)
{
  int x0 = region->x, y0 = region->y, w = region->width, h = region->height;
  int i, j;

  /* a region outside the frame is a caller bug: write nothing rather
   * than read out of bounds */
  if (x0 < 0 || y0 < 0 || w < 1 || h < 1 || x0 > f->width - w
      || y0 > f->height - h)
    return;

  for (j = 0; j < h; j++) {
    int y = y0 + j;
    const uint8_t *row = f->planes[0] + (size_t) y * f->strides[0];
    uint8_t *out = map + (size_t) j * map_stride;

    if (is_packed_rgb (f->format)) {
      const PackedLayout l = packed_layouts[f->format];
      const uint8_t *p = row + (size_t) x0 * l.bpp;

      for (i = 0; i < w; i++, p += l.bpp)
        out[i] = rgb_to_bin (bn, p[l.r], p[l.g], p[l.b]);
    } else if (f->format == LSPF_FORMAT_YUY2
        || f->format == LSPF_FORMAT_UYVY) {
      const Yuv422Layout l = yuv422_layout (f->format);

      for (i = 0; i < w; i++) {
        int x = x0 + i, r, g, b;
        const uint8_t *m = row + (size_t) (x / 2) * 4;

        yuv_to_rgb_inl (m[l.y0 + 2 * (x & 1)], m[l.u], m[l.v], &r, &g, &b);
        out[i] = rgb_to_bin (bn, r, g, b);
      }
    } else {
      const ChromaRow c = chroma_row_420 (f, y);

      for (i = 0; i < w; i++) {
        int x = x0 + i, r, g, b;
        size_t ci = (size_t) (x / 2) * c.step;

        yuv_to_rgb_inl (row[x], c.u[ci], c.v[ci], &r, &g, &b);
        out[i] = rgb_to_bin (bn, r, g, b);
      }
    }
  }
}

static void
ref_histograms (const LspfDspOps * ops, const uint8_t * map, int map_stride,
    const LspfRect * region, const LspfRect * boxes, int n, int n_bins,
    uint32_t * hists, uint32_t * totals)
{
  /* counted into a full-size local histogram so that a map value >=
   * n_bins can never write outside the caller's row of counts */
  uint32_t tmp[LSPF_MAX_BINS];
  int copy = n_bins < LSPF_MAX_BINS ? n_bins : LSPF_MAX_BINS;
  long long rx0 = region->x, ry0 = region->y;
  long long rx1 = rx0 + region->width, ry1 = ry0 + region->height;
  int k;

  if (n_bins < 1)
    return;

  for (k = 0; k < n; k++) {
    const LspfRect *bx = &boxes[k];
    uint32_t *hist = hists + (size_t) k * n_bins;
    long long x0 = bx->x, y0 = bx->y;
    long long x1 = x0 + bx->width, y1 = y0 + bx->height;
    long long x, y;

    memset (hist, 0, (size_t) n_bins * sizeof (uint32_t));
    totals[k] = 0;

    if (x0 < rx0)
      x0 = rx0;
    if (y0 < ry0)
      y0 = ry0;
    if (x1 > rx1)
      x1 = rx1;
    if (y1 > ry1)
      y1 = ry1;
    if (x1 <= x0 || y1 <= y0)
      continue;

    memset (tmp, 0, sizeof (tmp));
    for (y = y0; y < y1; y++) {
      const uint8_t *row = map + (size_t) (y - ry0) * map_stride;

      for (x = x0 - rx0; x < x1 - rx0; x++)
        tmp[row[x]]++;
    }
    memcpy (hist, tmp, (size_t) copy * sizeof (uint32_t));
    totals[k] = (uint32_t) ((x1 - x0) * (y1 - y0));
  }
}

static void
ref_scores (const LspfDspOps * ops, LspfMeasure measure,
    const LspfRefHist * ref, const uint32_t * hists, const uint32_t * totals,
    int n, double *scores)
{
  int k;

  for (k = 0; k < n; k++)
    scores[k] = lspf_measure_score (measure, ref,
        hists + (size_t) k * ref->n_bins, totals[k]);
}

static void
ref_grad_map (const LspfDspOps * ops, const LspfFrame * f,
    const LspfRect * region, int n_orient, int g_min, uint8_t * map,
    int map_stride, uint8_t * scratch)
{
  lspf_grad_map_ref (f, region, n_orient, g_min, map, map_stride, scratch);
}

static const LspfDspOps ref_ops = {
  "none",
  ref_bin_map,
  ref_histograms,
  ref_scores,
  NULL,
  ref_grad_map
};

const LspfDspOps *
lspf_dsp_ref_ops (void)
{
  return &ref_ops;
}
