/* gst-lspf: the simd path's AVX2 kernels (lspf-dsp-*-avx2.c)
 *
 * Private to dsp/.  Each file is the only code built with -mavx2 and is
 * called only where the CPU has AVX2.
 *
 * SPDX-License-Identifier: LGPL-2.1-or-later
 */
#ifndef LSPF_DSP_AVX2_H
#define LSPF_DSP_AVX2_H

#include <stdint.h>

#include "lspf-dsp-pixel.h"

#ifdef __cplusplus
extern "C" {
#endif

/* A binning's parameters (LspfBinning), with its first grey bin. */
typedef struct
{
  int h_bins, s_bins, v_bins, s_min, v_min, grey_base;
} LspfHsvBins;

/* The bins (lspf_rgb_to_hsv, then lspf_hsv_to_bin) of the first pixels
 * of the @w at @px, @scn (3 or 4) bytes each, R, G, B first or, with
 * @bgr, B, G, R, into @out: as many as make whole groups of 32, whose
 * number it returns (0 when @scn is neither).  Reads @scn bytes of each
 * of those pixels and nothing past them (lspf-dsp-hsv-avx2.c). */
int lspf_hsv_bins_avx2 (const LspfHsvBins * b, const uint8_t * px, int scn,
    int bgr, uint8_t * out, int w);

/* The bins (yuv_to_rgb_inl by @c, lspf_rgb_to_hsv, lspf_hsv_to_bin) of
 * @w pixels from an even pixel of a row of layout @kind into @out: @p
 * its lumas (4:2:2: its macropixels), @u its chroma row (planar: the U
 * row; semi-planar: the pairs; 4:2:2: unused), @v the V row (planar
 * only), each at the first pixel's sample; the unused ones point
 * anywhere but NULL (offsets are taken of them, not reads).  Reads the
 * bytes of those pixels and their chroma samples only
 * (lspf-dsp-hsv-avx2.c). */
void lspf_yuv_bins_avx2 (const LspfHsvBins * b, const LspfYuvCoeffs * c,
    LspfYuvRow kind, const uint8_t * p, const uint8_t * u, const uint8_t * v,
    uint8_t * out, int w);

/* The cell features' gradient sectors and magnitudes of pixels 0 .. @n-1
 * of a span of patch rows (@up, @down: the span a row above and below;
 * @sgn: signed sectors), as the simd path's 8-pixel step finds them, 16
 * at a time into @bins and @mags: whole groups of 16 up to the first
 * with a difference past that step's bound.  Returns how many pixels
 * were done; reads @row[-1 .. @n] (lspf-dsp-cells-avx2.c). */
int lspf_cell_grads_avx2 (const int *up, const int *row, const int *down,
    int n, int sgn, int16_t * bins, double *mags);

/* The orientation channels of cells 0 .. n-1 of @v (@no of them) as the
 * simd path's cell finishing writes them, 4 cells at a time: each
 * divided by the sqrt of its cell's sum of squares (from +0.0, in
 * channel order) plus @floor, channel k of cell c at @out[k @nc + c].
 * Returns how many cells were done, whole groups of 4 (the rest and the
 * grey channel are the caller's) (lspf-dsp-cells-avx2.c). */
int lspf_finish_cells_avx2 (const double (*v)[LSPF_CELL_MAX_CHANNELS],
    int ncell, int no, double floor, double *out, int nc);

/* Rows a column sum of lspf_block_sums_avx2() holds in 16 bits. */
#define LSPF_BLOCK_SUMS_AVX2_ROWS 257

/* lspf_block_sums_ref() for @rows up to LSPF_BLOCK_SUMS_AVX2_ROWS, with
 * @cols (@nb x @s values) as its column sums; returns 0, having done
 * nothing, for more rows (lspf-dsp-places-avx2.c). */
int lspf_block_sums_avx2 (const uint8_t * map, int stride, int rows, int s,
    int nb, const uint8_t * lik, uint64_t * out, uint16_t * cols);

#ifdef __cplusplus
}
#endif

#endif
