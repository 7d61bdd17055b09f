/* gst-lspf: the reference ("none") kernels
 *
 * The table of the portable C kernels: the shared conversions
 * (lspf-dsp-pixel.h) and measures (lspf-dsp-measure.c) applied pixel by
 * pixel and box by box.  Every other path is tested for equal results
 * against it.  No allocation, no mutable global state.
 *
 * SPDX-License-Identifier: LGPL-2.1-or-later
 */
#include "lspf-dsp-pixel.h"

#include <string.h>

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
      const PackedLayout l = lspf_packed_layouts[f->format];
      const uint8_t *p = row + (size_t) x0 * l.bpp;

      for (i = 0; i < w; i++, p += l.bpp)
        out[i] = rgb_to_bin (bn, p[l.r], p[l.g], p[l.b]);
    } else if (f->format == LSPF_FORMAT_YUY2
        || f->format == LSPF_FORMAT_UYVY) {
      const Yuv422Layout l = yuv422_layout (f->format);
      const LspfYuvCoeffs *cf = frame_coeffs (f);

      for (i = 0; i < w; i++) {
        int x = x0 + i, r, g, b;
        const uint8_t *m = row + (size_t) (x / 2) * 4;

        yuv_to_rgb_inl (cf, m[l.y0 + 2 * (x & 1)], m[l.u], m[l.v], &r, &g,
            &b);
        out[i] = rgb_to_bin (bn, r, g, b);
      }
    } else {
      const ChromaRow c = chroma_row_420 (f, y);
      const LspfYuvCoeffs *cf = frame_coeffs (f);

      for (i = 0; i < w; i++) {
        int x = x0 + i, r, g, b;
        size_t ci = (size_t) (x / 2) * c.step;

        yuv_to_rgb_inl (cf, row[x], c.u[ci], c.v[ci], &r, &g, &b);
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

static void
ref_cell_features (const LspfDspOps * ops, const int *patch, int mw, int mh,
    int cell, int flags, double *out)
{
  lspf_cell_features_ref (patch, mw, mh, cell, flags, out);
}

static void
ref_block_sums (const LspfDspOps * ops, const uint8_t * map, int stride,
    int rows, int s, int nb, const uint8_t * lik, uint64_t * out)
{
  lspf_block_sums_ref (map, stride, rows, s, nb, lik, out);
}

static void
ref_luma_row (const LspfDspOps * ops, const LspfFrame * f, int y, int x0,
    int w, uint8_t * out)
{
  lspf_luma_row_ref (f, y, x0, w, out);
}

static const LspfDspOps ref_ops = {
  "none",
  ref_bin_map,
  ref_histograms,
  ref_scores,
  NULL,
  ref_grad_map,
  ref_cell_features,
  ref_block_sums,
  ref_luma_row
};

const LspfDspOps *
lspf_dsp_ref_ops (void)
{
  return &ref_ops;
}
