/* gst-lspf: what the kernel implementations export to lspf-dsp-select.c
 *
 * Private to dsp/.  Each implementation fills a LspfDspOps table (its
 * state in ops->priv) and frees that state again; the selector owns the
 * table itself.
 *
 * SPDX-License-Identifier: LGPL-2.1-or-later
 */
#ifndef LSPF_DSP_IMPL_H
#define LSPF_DSP_IMPL_H

#include "lspf-dsp.h"

#ifdef __cplusplus
extern "C" {
#endif

/* @x clamped to [0,1]; NaN gives 0. */
static inline double
lspf_clamp01 (double x)
{
  return x >= 0.0 ? (x <= 1.0 ? x : 1.0) : 0.0;
}

/* The score in [0,1] of counts @c (@ref->n_bins of them, @total > 0
 * pixels) against @ref, by one measure's formula. */
typedef double (*LspfMeasureFunc) (const LspfRefHist * ref,
    const uint32_t * c, double total);

/* The formula of each measure, by LspfMeasure (lspf-dsp-measure.c). */
extern const LspfMeasureFunc lspf_measure_funcs[LSPF_MEASURE_COUNT];

/* One cell's features from its orientation sums @v (the sectors of
 * @flags, LspfCellFlags) and luma sum @lsum: channel c at @out[c * @nc]
 * (lspf_cell_features_ref's normalisation). */
void lspf_cell_finish (const double *v, int64_t lsum, int cell, int flags,
    double *out, int nc);

/* Its grey channel: the mean luma of a cell summing to @lsum, in
 * [-0.5, 0.5] (every form of the kernel takes it from here). */
static inline double
lspf_cell_grey (int64_t lsum, int cell)
{
  return (double) lsum / ((double) (cell * cell) * (255 << LSPF_LUMA_FRAC))
      - 0.5;
}

/* Fills @ops with the simd kernels; 0, or -1 with a static reason. */
int lspf_dsp_simd_init (LspfDspOps * ops, const char **why);
void lspf_dsp_simd_fini (LspfDspOps * ops);

/* TRUE when OpenCL has the device lspf_dsp_new() would choose. */
int lspf_dsp_opencl_probe (const char **why);
/* Fills @ops with the OpenCL kernels on that device; 0, or -1 with a
 * static reason. */
int lspf_dsp_opencl_init (LspfDspOps * ops, const char **why);
void lspf_dsp_opencl_fini (LspfDspOps * ops);

#ifdef __cplusplus
}
#endif
#endif /* LSPF_DSP_IMPL_H */
