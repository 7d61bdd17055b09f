/* gst-lspf: the state of the "simd" kernels, shared by their files
 *
 * Private to dsp/: lspf-dsp-simd.cpp (bin map, edge map, scores, the
 * table) and lspf-dsp-simd-hist.cpp (histograms of many boxes), and to
 * the dsp tests of their helpers.
 *
 * SPDX-License-Identifier: LGPL-2.1-or-later
 */
#ifndef LSPF_DSP_SIMD_H
#define LSPF_DSP_SIMD_H

#include "lspf-dsp-impl.h"

#include <cstring>
#include <vector>

namespace lspf_simd
{


/* Pixels per strip of the bin map: the HSV and RGB scratch of one strip
 * (3 bytes a pixel each) stay in L2, and cvtColor stays below its
 * threading threshold (2^16 pixels), which does not pay at these sizes. */
const int STRIP_PIXELS = 16384;

/* Largest total for which sqrt is tabulated (a 256x256 box). */
const uint32_t SQRT_TABLE_MAX = 65536;

/* Calls of at most this many boxes count each box directly. */
const int SMALL_BATCH = 8;

struct Box
{
  int x0, y0, x1, y1;           /* clipped, map coordinates */
  int idx;
};

struct Simd
{
  /* bin map */
  std::vector<uint8_t> yuv, rgb, hsv;
  bool fused_hsv = false;       /* HSV by Binner::run_rgb, not cvtColor */
  bool avx2_hsv = false;        /* ... and there by lspf_hsv_bins_avx2 */

  /* whether the CPU runs the AVX2 kernels (lspf-dsp-avx2.h), and the
   * column sums of the places' block sums (AVX2 or NEON) */
  bool avx2 = false;
  bool avx2_cells = false;      /* the cells' gradients 16 at a time */
  std::vector<uint16_t> place_cols;
  uint64_t generation = 0;      /* bumped by every bin_map */
  const uint8_t *last_map = nullptr;
  int last_map_stride = 0;
  LspfRect last_region = { 0, 0, 0, 0 };

  /* histograms */
  std::vector<Box> boxes;
  /* the last batch's input and its sorted, clipped boxes: the tracker
   * asks for the colour and then the edge histograms of the same boxes */
  std::vector<LspfRect> sorted_for;
  LspfRect sorted_region = { 0, 0, 0, 0 };
  int n_sorted = -1, m_sorted = 0, span0_sorted = 0, span1_sorted = 0;
  /* strips_pay's sums over the sorted boxes, valid with them */
  bool pay_summed = false;
  long long pay_area = 0, pay_rows = 0, pay_width = 0;
  std::vector<uint64_t> keys, keys_tmp;
  std::vector<Box> tmp_boxes;
  std::vector<uint16_t> cols;   /* per map column: cstride counts */
  std::vector<uint16_t> acc16;
  std::vector<uint32_t> acc32, tmp32;
  std::vector<uint8_t> kept;    /* per box of a batch: sorted (counted) */

  /* histograms counted on the current map, for single-box requests */
  std::vector<LspfRect> seen_boxes;   /* clipped, map coordinates */
  std::vector<uint32_t> seen_hists;
  int n_seen = 0;
  int seen_bins = 0;
  uint64_t seen_generation = 0; /* the bin_map they were counted on */

  std::vector<double> sqrt_table;

  /* edge map: the bin of every (dx, dy) in [-255, 255]^2 for the
   * (n_orient, g_min) it was built for, and three padded luma rows */
  std::vector<uint8_t> grad_lut;
  int lut_orient = 0, lut_gmin = 0;
  bool lut_ok = false;
  std::vector<uint8_t> luma;
};

inline Simd *
get (const LspfDspOps * ops)
{
  return static_cast<Simd *> (ops->priv);
}

template<typename T> inline void
grow (std::vector<T> &v, size_t n)
{
  if (v.size () < n)
    v.resize (n);
}

/* The sort of the boxes' keys (lspf-dsp-simd-hist.cpp; its test is
 * tests/dsp/test-simd-sort.cpp) */
uint64_t *radix_sort_keys (uint64_t * keys, uint64_t * tmp, int m);

void simd_histograms (const LspfDspOps * ops, const uint8_t * map,
    int stride, const LspfRect * region, const LspfRect * boxes, int n,
    int n_bins, uint32_t * hists, uint32_t * totals);

}                               /* namespace lspf_simd */

#endif /* LSPF_DSP_SIMD_H */
