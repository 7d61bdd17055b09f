/* gst-lspf: kernels of the local-search particle filter
 *
 * The arithmetic that the LSPF paper offloads to the DSP: colour conversion
 * to HSV, HSV -> histogram bin, histograms of many boxes, and the four
 * histogram measures.  Plain C, no GStreamer types.  Every accelerated
 * implementation fills the same LspfDspOps table and is tested for equal
 * results against the reference ("none") implementation.
 *
 * SPDX-License-Identifier: LGPL-2.1-or-later
 */
#ifndef LSPF_DSP_H
#define LSPF_DSP_H

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

/**
 * LspfName:
 * @nick: the short name: the element's enum value nick, the tools' keys
 * @desc: a few words for people
 *
 * The names of one value of an enumeration.  Lists of them are indexed by
 * the value and end with a {NULL, NULL} entry; they are the one place the
 * names are written (element, tools and tests read them).
 */
typedef struct
{
  const char *nick;
  const char *desc;
} LspfName;

/**
 * LspfFormat:
 *
 * Pixel layouts a frame view may have.  Packed RGB formats name their bytes
 * in memory order (as GStreamer does: RGBx is R,G,B,x).  YUV formats are
 * 8-bit, of the matrix and range a frame names (LspfYuvMatrix,
 * LspfYuvRange); chroma is subsampled 2x2 (I420, YV12, NV12, NV21) or 2x1
 * (YUY2, UYVY).
 */
typedef enum
{
  LSPF_FORMAT_RGB = 0,
  LSPF_FORMAT_BGR,
  LSPF_FORMAT_RGBX,
  LSPF_FORMAT_BGRX,
  LSPF_FORMAT_XRGB,
  LSPF_FORMAT_XBGR,
  LSPF_FORMAT_RGBA,
  LSPF_FORMAT_BGRA,
  LSPF_FORMAT_ARGB,
  LSPF_FORMAT_ABGR,
  LSPF_FORMAT_I420,             /* planes Y, U, V */
  LSPF_FORMAT_YV12,             /* planes Y, V, U */
  LSPF_FORMAT_NV12,             /* planes Y, UV */
  LSPF_FORMAT_NV21,             /* planes Y, VU */
  LSPF_FORMAT_YUY2,             /* Y0 U Y1 V */
  LSPF_FORMAT_UYVY,             /* U Y0 V Y1 */
  LSPF_FORMAT_COUNT
} LspfFormat;

/**
 * LspfYuvMatrix:
 *
 * The YUV -> RGB matrices (GStreamer's GstVideoColorMatrix values that
 * have one), by their luma weights Kr and Kb: BT.601 (0.299, 0.114),
 * BT.709 (0.2126, 0.0722), BT.2020 (0.2627, 0.0593), SMPTE 240M (0.212,
 * 0.087), FCC (0.30, 0.11).  0 is BT.601, the matrix of SD video and of
 * OpenCV's cvtColor.
 */
typedef enum
{
  LSPF_YUV_BT601 = 0,
  LSPF_YUV_BT709,
  LSPF_YUV_BT2020,
  LSPF_YUV_SMPTE240M,
  LSPF_YUV_FCC,
  LSPF_YUV_MATRIX_COUNT
} LspfYuvMatrix;

/* The names of the matrices, by LspfYuvMatrix ("bt601", ...). */
extern const LspfName lspf_yuv_matrix_names[LSPF_YUV_MATRIX_COUNT + 1];

/**
 * LspfYuvRange:
 * @LSPF_YUV_LIMITED: Y in 16..235, U and V in 16..240 (0 is this one)
 * @LSPF_YUV_FULL: Y, U and V in 0..255 (JPEG, many webcams' MJPEG)
 */
typedef enum
{
  LSPF_YUV_LIMITED = 0,
  LSPF_YUV_FULL,
  LSPF_YUV_RANGE_COUNT
} LspfYuvRange;

/**
 * LspfFrame:
 * @format: pixel layout
 * @width: width in pixels (>= 1)
 * @height: height in pixels (>= 1)
 * @planes: first byte of each plane (unused ones NULL)
 * @strides: bytes from one row to the next in each plane
 * @matrix: YUV formats: the YUV -> RGB matrix (ignored for RGB)
 * @range: YUV formats: the range of the samples (ignored for RGB)
 *
 * A view of a frame owned by the caller: never copied.  For YUV formats
 * with subsampled chroma the chroma planes have ceil(width/2) (and
 * ceil(height/2)) samples, as GStreamer lays them out for odd sizes.  A
 * view filled with zeros past its strides is BT.601 limited range.
 */
typedef struct
{
  LspfFormat format;
  int width;
  int height;
  const uint8_t *planes[3];
  int strides[3];
  LspfYuvMatrix matrix;
  LspfYuvRange range;
} LspfFrame;

/**
 * LspfRect:
 *
 * An integer rectangle in frame pixels: top-left corner and size.
 */
typedef struct
{
  int x;
  int y;
  int width;
  int height;
} LspfRect;

/**
 * LspfMeasure:
 *
 * The histogram comparisons of the LSPF paper (equations 1-5).  Each is
 * mapped to a match score in [0,1], 1 for identical histograms; see
 * docs/kernels.md for the exact formulas.
 */
typedef enum
{
  LSPF_MEASURE_BHATTACHARYYA = 0,
  LSPF_MEASURE_CHI_SQUARE,
  LSPF_MEASURE_CORRELATION,
  LSPF_MEASURE_INTERSECTION,
  LSPF_MEASURE_COUNT
} LspfMeasure;

/* The names of the measures, by LspfMeasure. */
extern const LspfName lspf_measure_names[LSPF_MEASURE_COUNT + 1];

/* Largest number of histogram bins (a bin index fits one byte). */
#define LSPF_MAX_BINS 256

/**
 * LspfBinning:
 * @h_bins: hue bins (1..32)
 * @s_bins: saturation bins (1..16)
 * @v_bins: value bins used for grey and dark pixels (1..16)
 * @s_min: pixels with S below this (0..255) have no reliable hue
 * @v_min: pixels with V below this (0..255) have no reliable hue
 *
 * How an HSV pixel maps to a bin (Perez et al. 2002): chromatic pixels go
 * to one of h_bins * s_bins hue-saturation bins, grey or dark ones to one
 * of v_bins value-only bins after them.  h_bins * s_bins + v_bins must not
 * exceed LSPF_MAX_BINS.
 */
typedef struct
{
  int h_bins;
  int s_bins;
  int v_bins;
  int s_min;
  int v_min;
} LspfBinning;

/* Number of bins of @b, or 0 when @b is out of range. */
int lspf_binning_n_bins (const LspfBinning * b);

/* The default binning: 8 x 4 hue-saturation bins + 16 value bins, s_min
 * 50 and v_min 51 (about 20% of full scale; Perez et al. use 10% and
 * 20%), chosen by measurement (docs/accuracy.md). */
#define LSPF_DEFAULT_H_BINS 8
#define LSPF_DEFAULT_S_BINS 4
#define LSPF_DEFAULT_V_BINS 16
#define LSPF_DEFAULT_S_MIN 50
#define LSPF_DEFAULT_V_MIN 51

/* Fills @b with the default binning. */
void lspf_binning_init_default (LspfBinning * b);

/**
 * lspf_hsv_to_bin:
 *
 * The bin of (h, s, v) under @b (integer division):
 *   h_bins*s_bins + v*v_bins/256                 if s < s_min or v < v_min
 *   (h*h_bins/180)*s_bins + s*s_bins/256         otherwise
 */
static inline uint8_t
lspf_hsv_to_bin (const LspfBinning * b, int h, int s, int v)
{
  if (s < b->s_min || v < b->v_min)
    return (uint8_t) (b->h_bins * b->s_bins + v * b->v_bins / 256);
  return (uint8_t) ((h * b->h_bins / 180) * b->s_bins + s * b->s_bins / 256);
}

/**
 * lspf_rgb_to_hsv:
 *
 * The integer RGB -> HSV of OpenCV's 8-bit cv::cvtColor (COLOR_RGB2HSV),
 * bit for bit: R, G, B in [0,255]; H in [0,180) (degrees / 2), S and V
 * in [0,255].
 *   V = max(R,G,B), d = V - min(R,G,B)
 *   S = (d * round(255*4096/V) + 2048) >> 12            (0 when V = 0)
 *   H = (h' * round(180*4096/(6*d)) + 2048) >> 12, +180 if negative,
 *   h' = G-B if V=R;  B-R+2d if V=G;  R-G+4d otherwise  (0 when d = 0)
 * where >> floors (also for negative h') and round() is OpenCV's cvRound
 * of the double quotient; no quotient is a tie, so how halves round does
 * not matter.
 */
void lspf_rgb_to_hsv (int r, int g, int b, uint8_t * h, uint8_t * s,
    uint8_t * v);

/**
 * lspf_yuv_to_rgb:
 *
 * The integer BT.601 limited-range YUV -> RGB of OpenCV's
 * cv::cvtColor (COLOR_YUV2RGB_I420 and friends), bit for bit:
 *   Y' = max(0, Y-16) * 1220542, u = U-128, v = V-128
 *   R = clamp((Y' + 1673527 v + 2^19) >> 20)
 *   G = clamp((Y' - 852492 v - 409993 u + 2^19) >> 20)
 *   B = clamp((Y' + 2116026 u + 2^19) >> 20)
 * with Y, U, V in [0,255], >> flooring and clamp() to [0,255].
 */
void lspf_yuv_to_rgb (int y, int u, int v, uint8_t * r, uint8_t * g,
    uint8_t * b);

/**
 * LspfYuvCoeffs:
 * @y_offset: subtracted from Y first, which is clamped at 0 (16 or 0)
 * @cy: Y scale
 * @cvr, @cvg, @cug, @cub: the V and U terms of R, G and B
 *
 * An integer YUV -> RGB conversion, 20-bit fixed point:
 *   Y' = max(0, Y - y_offset) * cy, u = U-128, v = V-128
 *   R = clamp((Y' + cvr v + 2^19) >> 20)
 *   G = clamp((Y' + cvg v + cug u + 2^19) >> 20)
 *   B = clamp((Y' + cub u + 2^19) >> 20)
 * BT.601 limited range has OpenCV's coefficients (lspf_yuv_to_rgb); the
 * others are the matrix's exact values, rounded (docs/kernels.md).
 */
typedef struct
{
  int y_offset;
  int cy, cvr, cvg, cug, cub;
} LspfYuvCoeffs;

/* The conversion of @matrix and @range (both must be in range). */
const LspfYuvCoeffs *lspf_yuv_coeffs (LspfYuvMatrix matrix,
    LspfYuvRange range);

/* YUV -> RGB by @c, as above. */
void lspf_yuv_to_rgb_with (const LspfYuvCoeffs * c, int y, int u, int v,
    uint8_t * r, uint8_t * g, uint8_t * b);

/* TRUE when @f is a usable view: known format, matrix and range, size
 * >= 1, planes set, strides large enough.  Kernels assume a valid frame. */
int lspf_frame_is_valid (const LspfFrame * f);

/* For packed RGB formats: bytes per pixel and the byte offsets of R, G
 * and B in a pixel; returns 0 (and sets nothing) for other formats. */
int lspf_format_rgb_layout (LspfFormat format, int *bpp, int *r, int *g,
    int *b);

/* Reads pixel (x, y) of @f as RGB (YUV converted by the frame's matrix and
 * range, lspf_yuv_to_rgb_with; with an odd width the last pixel of a row
 * uses the chroma of its pair, as if the pair were complete).  @f must be
 * valid and (x, y) inside it. */
void lspf_frame_get_rgb (const LspfFrame * f, int x, int y, uint8_t * r,
    uint8_t * g, uint8_t * b);

/**
 * LspfRefHist:
 *
 * A reference histogram prepared for fast comparison: normalised bins and
 * the per-measure constants derived from them once per target.
 */
typedef struct
{
  int n_bins;
  double p[LSPF_MAX_BINS];      /* normalised, sums to 1 */
  double sqrt_p[LSPF_MAX_BINS]; /* for Bhattacharyya */
  double mean;                  /* 1 / n_bins */
  double dev_norm;              /* sqrt (sum (p - mean)^2), for correlation */
} LspfRefHist;

/* Prepares @ref from integer counts (total > 0); returns 0, or -1 when the
 * histogram is empty. */
int lspf_ref_hist_set (LspfRefHist * ref, const uint32_t * counts,
    int n_bins);

/* Score in [0,1] of counts @c (@ref->n_bins of them, @total pixels)
 * against @ref; 0 when @total is 0.  Double precision, bins summed from 0
 * upwards, only sqrt() from libm: identical on every machine. */
double lspf_measure_score (LspfMeasure m, const LspfRefHist * ref,
    const uint32_t * c, uint32_t total);

/**
 * LspfDspOps:
 * @name: the implementation's name ("none", "simd", "opencl")
 * @bin_map: converts @region of @frame to a map of bins, one byte a pixel,
 *   row @map_stride bytes; map pixel (0,0) is frame pixel (@region->x,
 *   @region->y); @region must lie inside the frame (the reference writes
 *   nothing otherwise)
 * @histograms: counts, for each of @n boxes, the bins of the map pixels
 *   that the box covers; boxes are in frame coordinates and are clipped to
 *   @region (the map's extent); writes @n * @n_bins counts to @hists (box
 *   i at @hists + i * @n_bins) and each box's clipped pixel count to
 *   @totals (0, with all counts 0, for an empty box); map values must be
 *   below @n_bins in every row of a box, between the leftmost and the
 *   rightmost box's columns, not only inside the boxes
 * @scores: the score (lspf_measure_score) of each of @n histograms,
 *   @ref->n_bins counts apart in @hists, against @ref
 * @grad_map: (optional) the edge-orientation map, byte for byte as
 *   lspf_grad_map_ref() with the same arguments (@scratch as there, for
 *   an implementation that needs no more); NULL: callers use
 *   lspf_grad_map_ref()
 * @cell_features: (optional) the correlation filters' cell features, bit
 *   for bit as lspf_cell_features_ref() with the same arguments (@flags:
 *   LspfCellFlags); NULL: callers use lspf_cell_features_ref()
 * @block_sums: (optional) the sums of the likely places' blocks, as
 *   lspf_block_sums_ref() with the same arguments; NULL: callers use
 *   lspf_block_sums_ref()
 * @luma_row: (optional) a row's luma, byte for byte as lspf_luma_row_ref()
 *   with the same arguments; NULL: callers use lspf_luma_row_ref()
 *
 * One table of kernels.  An implementation may keep state in @priv.
 * Members added later (@grad_map, @cell_features, @block_sums, @luma_row)
 * come after
 * @priv, so tables written with positional initialisers before them stay
 * valid (the new members are NULL).
 */
typedef struct _LspfDspOps LspfDspOps;
struct _LspfDspOps
{
  const char *name;
  void (*bin_map) (const LspfDspOps * ops, const LspfFrame * frame,
      const LspfRect * region, const LspfBinning * binning, uint8_t * map,
      int map_stride);
  void (*histograms) (const LspfDspOps * ops, const uint8_t * map,
      int map_stride, const LspfRect * region, const LspfRect * boxes, int n,
      int n_bins, uint32_t * hists, uint32_t * totals);
  void (*scores) (const LspfDspOps * ops, LspfMeasure measure,
      const LspfRefHist * ref, const uint32_t * hists,
      const uint32_t * totals, int n, double *scores);
  void *priv;
  void (*grad_map) (const LspfDspOps * ops, const LspfFrame * frame,
      const LspfRect * region, int n_orient, int g_min, uint8_t * map,
      int map_stride, uint8_t * scratch);
  void (*cell_features) (const LspfDspOps * ops, const int *patch, int mw,
      int mh, int cell, int flags, double *out);
  void (*block_sums) (const LspfDspOps * ops, const uint8_t * map,
      int stride, int rows, int s, int nb, const uint8_t * lik,
      uint64_t * out);
  void (*luma_row) (const LspfDspOps * ops, const LspfFrame * frame, int y,
      int x0, int w, uint8_t * out);
};

/* The reference kernels: portable C, the "none" DSP path. */
const LspfDspOps *lspf_dsp_ref_ops (void);

/* ---- edge orientation, the second feature ---- */

/* Largest number of gradient orientation bins. */
#define LSPF_MAX_ORIENT 16

/**
 * lspf_grad_to_bin:
 * @dx, @dy: luma differences I(x+1,y) - I(x-1,y) and I(x,y+1) - I(x,y-1)
 * @n_orient: orientation bins (1..LSPF_MAX_ORIENT, dividing 32 evenly is
 *   exact; others round down)
 * @g_min: |dx| + |dy| below this is a flat pixel
 *
 * The bin of a gradient: @n_orient for a flat pixel, else its unsigned
 * orientation (0..180 degrees) quantised to @n_orient equal sectors,
 * found on a 5.625-degree grid by integer comparisons (no atan).
 */
uint8_t lspf_grad_to_bin (int dx, int dy, int n_orient, int g_min);

/**
 * lspf_grad_map_ref:
 * @scratch: 3 * (@region->width + 2) bytes
 *
 * The gradient bin (lspf_grad_to_bin) of each pixel of @region, from the
 * luma (Y of YUV formats; (66 R + 129 G + 25 B + 128) >> 8, + 16 from RGB)
 * by central differences, the frame's edge pixels repeated outside it.
 * Pixels outside the region but inside the frame are used, so the map of
 * a pixel does not depend on the region.  @n_orient + 1 bins.
 */
void lspf_grad_map_ref (const LspfFrame * frame, const LspfRect * region,
    int n_orient, int g_min, uint8_t * map, int map_stride,
    uint8_t * scratch);

/**
 * lspf_luma_row_ref:
 *
 * The luma of pixels @x0 .. @x0 + @w - 1 of row @y of @frame into @out,
 * as lspf_grad_map_ref() reads it: Y of YUV formats; (66 R + 129 G + 25 B
 * + 128) >> 8, + 16 from RGB.  The pixels must lie inside the frame.
 */
void lspf_luma_row_ref (const LspfFrame * frame, int y, int x0, int w,
    uint8_t * out);


/* ---- gradient-orientation cells, the correlation filters' features ---- */

/* Fixed-point fraction bits of a resampled luma value (a patch's). */
#define LSPF_LUMA_FRAC 4
/* Gradient orientation bins of a cell feature: unsigned sectors of 180
 * degrees, or with LSPF_CELL_SIGNED twice as many of 360 degrees; one
 * more channel holds the cell's mean luma where asked for. */
#define LSPF_CELL_ORIENT 8
#define LSPF_CELL_SIGNED_ORIENT (2 * LSPF_CELL_ORIENT)
/* The most channels a cell has. */
#define LSPF_CELL_MAX_CHANNELS (LSPF_CELL_SIGNED_ORIENT + 1)

/**
 * LspfCellFlags:
 * @LSPF_CELL_GREY: add the cells' mean luma as one more channel
 * @LSPF_CELL_SIGNED: orientations over 360 degrees (the gradient's
 *   direction, dark to bright, counts), LSPF_CELL_SIGNED_ORIENT sectors:
 *   sector k of the unsigned LSPF_CELL_ORIENT where the gradient points
 *   into dy > 0 (or dy = 0, dx > 0), k + LSPF_CELL_ORIENT where it points
 *   the other way
 */
typedef enum
{
  LSPF_CELL_GREY = 1 << 0,
  LSPF_CELL_SIGNED = 1 << 1
} LspfCellFlags;

/* The orientation channels a cell has with @flags (LspfCellFlags). */
static inline int
lspf_cell_orientations (int flags)
{
  return (flags & LSPF_CELL_SIGNED) ? LSPF_CELL_SIGNED_ORIENT :
      LSPF_CELL_ORIENT;
}

/* The channels a cell has with @flags: its orientations, then its grey
 * mean with LSPF_CELL_GREY. */
static inline int
lspf_cell_channels (int flags)
{
  return lspf_cell_orientations (flags) + ((flags & LSPF_CELL_GREY) ? 1 : 0);
}

/**
 * lspf_cell_features_ref:
 * @patch: @mw x @mh luma values, rows @mw apart (LSPF_LUMA_FRAC fraction
 *   bits; any values whose differences fit an int are read exactly)
 * @cell: cell side in pixels; @mw and @mh are cut down to multiples of it
 * @flags: LspfCellFlags
 * @out: lspf_cell_channels (@flags) * (@mw / @cell) * (@mh / @cell)
 *   doubles
 *
 * Per cell, the magnitudes of the luma gradients (central differences,
 * the patch's edge values repeated) summed by orientation (LSPF_CELL_ORIENT
 * unsigned sectors, lspf_grad_to_bin's, or with LSPF_CELL_SIGNED
 * lspf_cell_bin_signed's), in row order, normalised to unit length with
 * a floor; then, with LSPF_CELL_GREY, the cell's mean luma in [-0.5,
 * 0.5].  Channel-major: channel c of cell i at @out[c * n_cells + i],
 * cells in rows.  Nothing is written when @cell, @mw or @mh is below 1 or
 * the patch is smaller than a cell.
 */
void lspf_cell_features_ref (const int *patch, int mw, int mh, int cell,
    int flags, double *out);

/* The orientation sector lspf_cell_features_ref() gives the gradient
 * (@dx, @dy): lspf_grad_to_bin (dx, dy, LSPF_CELL_ORIENT, 1). */
int lspf_cell_bin (int dx, int dy);

/* The sector of LSPF_CELL_SIGNED: lspf_cell_bin (@dx, @dy), plus
 * LSPF_CELL_ORIENT where (@dx, @dy) points into dy < 0 (or dy = 0,
 * dx < 0); LSPF_CELL_SIGNED_ORIENT for a zero gradient. */
int lspf_cell_bin_signed (int dx, int dy);


/* ---- where a global search looks first (lspf-dsp-places.c) ---- */

/* The most box positions lspf_likely_places() scores in one frame. */
#define LSPF_PLACES_GRID 65536

/* The number of pixels of each value in the @w x @h bin map @map (rows
 * @stride apart) into @counts[256]; all zero for a bad map. */
void lspf_map_counts (const uint8_t * map, int w, int h, int stride,
    uint32_t * counts);

/* The grid lspf_likely_places() scores @bw x @bh boxes on in a @w x @h
 * map: its step @step in pixels, a quarter of the box's shorter side (at
 * least 1, raised until the map holds at most LSPF_PLACES_GRID blocks),
 * and the box in whole steps, @kx x @ky (rounded, at least 1).  0 for a
 * bad size, else 1. */
int lspf_places_grid (int w, int h, int bw, int bh, int *step, int *kx,
    int *ky);

/* The uint64_t values of work lspf_likely_places() needs; 0 for a bad
 * size. */
size_t lspf_places_work_size (int w, int h, int bw, int bh);

/* For each of @nb blocks of @s columns side by side from the first
 * column of the first @rows rows of @map (@stride apart), the sum of
 * @lik[v] (256 entries) over its pixels' values v, into @out[@nb]: a
 * band of lspf_likely_places()'s blocks. */
void lspf_block_sums_ref (const uint8_t * map, int stride, int rows, int s,
    int nb, const uint8_t * lik, uint64_t * out);

/**
 * lspf_likely_places:
 * @map: a @w x @h bin map, rows @stride apart
 * @lik: each bin value's likelihood of being the target's, 0-255 (256
 *   entries)
 * @bw: @bh: the box's size in pixels
 * @kmax: the most places wanted
 * @px: @py: out: the places' top-left corners in the map, best first
 * @work: lspf_places_work_size (@w, @h, @bw, @bh) values
 *
 * The places of @bw x @bh boxes where @lik summed over the box is highest,
 * on a grid of a quarter of the box's shorter side (coarser where the map
 * would give over LSPF_PLACES_GRID positions), the box rounded to whole
 * steps; each overlapping none before it.  Returns how many were found:
 * 0 for bad arguments or a box larger than the map.
 */
int lspf_likely_places (const uint8_t * map, int w, int h, int stride,
    const uint8_t * lik, int bw, int bh, int kmax, int *px, int *py,
    uint64_t * work);

/* lspf_likely_places(), its blocks summed by @ops's block_sums (the
 * reference's where @ops is NULL or has none): the same places. */
int lspf_likely_places_with (const LspfDspOps * ops, const uint8_t * map,
    int w, int h, int stride, const uint8_t * lik, int bw, int bh, int kmax,
    int *px, int *py, uint64_t * work);


/* ---- choosing an implementation ---- */

/**
 * LspfDspPath:
 * @LSPF_DSP_PATH_NONE: the portable C reference kernels
 * @LSPF_DSP_PATH_SIMD: the optimised CPU kernels (OpenCV, vector code,
 *   incremental histograms); results identical to "none"
 * @LSPF_DSP_PATH_OPENCL: the kernels offloaded through OpenCL 1.2
 * @LSPF_DSP_PATH_AUTO: the best path this build and machine have
 *
 * The kernel implementations lspf_dsp_new() can create.
 */
typedef enum
{
  LSPF_DSP_PATH_NONE = 0,
  LSPF_DSP_PATH_SIMD,
  LSPF_DSP_PATH_OPENCL,
  LSPF_DSP_PATH_AUTO,
  LSPF_DSP_PATH_COUNT
} LspfDspPath;

/* The names of the paths, by LspfDspPath. */
extern const LspfName lspf_dsp_path_names[LSPF_DSP_PATH_COUNT + 1];

/* "none", "simd", "opencl" or "auto"; NULL for an unknown value. */
const char *lspf_dsp_path_name (LspfDspPath path);

/* The path named @name (as lspf_dsp_path_name), or -1. */
int lspf_dsp_path_from_name (const char *name);

/* TRUE when @path is built in and usable here (for OpenCL: a platform and
 * a device, chosen as lspf_dsp_new does, exist); @why (may be NULL) gets a
 * static reason when not.  AUTO and NONE are always available. */
int lspf_dsp_path_available (LspfDspPath path, const char **why);

/**
 * lspf_dsp_new:
 * @path: the requested path
 * @resolved: (out) (optional): the path the table implements
 * @why_fallback: (out) (optional): NULL, or a static reason why @path
 *   (or, for AUTO, a better path) could not be used
 *
 * A new kernel table of its own state (OpenCL context and buffers,
 * caches), for one tracker: tables are independent and each may be used
 * from its own thread, one thread at a time.  An unavailable path falls
 * back to the best available one (SIMD, then NONE), never fails.  AUTO
 * picks SIMD when built, else OpenCL when a device exists, else NONE.
 * The OpenCL device is chosen by the environment variable
 * LSPF_OPENCL_DEVICE (an index in the list of all platforms' devices, or
 * a substring of the device or platform name), else the first GPU, else
 * the first device.  Returns NULL only when memory is short.  Free with
 * lspf_dsp_free().
 */
LspfDspOps *lspf_dsp_new (LspfDspPath path, LspfDspPath * resolved,
    const char **why_fallback);

/* The path lspf_dsp_new (@path) would give now, by the availability of
 * each path (lspf_dsp_path_available()), for naming it before a table
 * exists; never AUTO. */
LspfDspPath lspf_dsp_path_resolve (LspfDspPath path);

/* Frees a table from lspf_dsp_new(); NULL is ignored. */
void lspf_dsp_free (LspfDspOps * ops);

#ifdef __cplusplus
}
#endif
#endif /* LSPF_DSP_H */
