/* gst-lspf: the histogram measures
 *
 * The one written form of each measure (docs/kernels.md): the reference
 * path and lspf_measure_score() call it, and so does every other path
 * where it has no faster form of its own (the simd path's Bhattacharyya
 * takes its square roots from a table; the OpenCL source has its own copy,
 * tested equal).  A new measure is its formula here, its row in
 * lspf_measure_funcs and lspf_measure_names, and its enum entry
 * (docs/hacking.md).
 *
 * SPDX-License-Identifier: LGPL-2.1-or-later
 */
#include "lspf-dsp-impl.h"

#include <math.h>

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

static double
score_bhattacharyya (const LspfRefHist * ref, const uint32_t * c,
    double total)
{
  double bc = 0.0;
  int i;

  /* sum sqrt (p_i * c_i / total) = sum (sqrt p_i * sqrt c_i) / sqrt total */
  for (i = 0; i < ref->n_bins; i++)
    bc += ref->sqrt_p[i] * sqrt ((double) c[i]);
  return lspf_clamp01 (bc / sqrt (total));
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
  return lspf_clamp01 (1.0 - chi2 / 2.0);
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
  return lspf_clamp01 (num / denom);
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
  return lspf_clamp01 (sum);
}

/* By LspfMeasure, as lspf_measure_funcs. */
const LspfName lspf_measure_names[LSPF_MEASURE_COUNT + 1] = {
  {"bhattacharyya", "Bhattacharyya coefficient"},
  {"chi-square", "Chi-square distance"},
  {"correlation", "Correlation"},
  {"intersection", "Histogram intersection"},
  {NULL, NULL}
};

const LspfMeasureFunc lspf_measure_funcs[LSPF_MEASURE_COUNT] = {
  [LSPF_MEASURE_BHATTACHARYYA] = score_bhattacharyya,
  [LSPF_MEASURE_CHI_SQUARE] = score_chi_square,
  [LSPF_MEASURE_CORRELATION] = score_correlation,
  [LSPF_MEASURE_INTERSECTION] = score_intersection,
};

double
lspf_measure_score (LspfMeasure m, const LspfRefHist * ref,
    const uint32_t * c, uint32_t total)
{
  if (total == 0 || ref->n_bins < 1 || (unsigned) m >= LSPF_MEASURE_COUNT)
    return 0.0;
  return lspf_measure_funcs[m] (ref, c, total);
}
