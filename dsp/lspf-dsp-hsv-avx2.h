/* gst-lspf: packed RGB to colour bins with AVX2 (lspf-dsp-hsv-avx2.c)
 *
 * Private to dsp/.
 *
 * SPDX-License-Identifier: LGPL-2.1-or-later
 */
#ifndef LSPF_DSP_HSV_AVX2_H
#define LSPF_DSP_HSV_AVX2_H

#include <stdint.h>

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
 * of those pixels and nothing past them.  Only where the CPU has AVX2. */
int lspf_hsv_bins_avx2 (const LspfHsvBins * b, const uint8_t * px, int scn,
    int bgr, uint8_t * out, int w);

#ifdef __cplusplus
}
#endif

#endif
