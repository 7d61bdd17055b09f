/* gst-lspf: the "simd" kernels' histograms of many boxes
 *
 * Boxes sorted by rows; a histogram per map column over the rows of the
 * current box ("column strips") is moved row by row from box to box, and
 * a box's histogram is the vector sum of its columns' strips, slid column
 * by column along a row of boxes of equal size.  One box (the local
 * search) is derived from the nearest box counted before on the same map
 * by adding and removing the strips that differ.  Equal to the reference
 * counts (lspf-dsp-ref.c), tested so.
 *
 * SPDX-License-Identifier: LGPL-2.1-or-later
 */
#include "lspf-dsp-simd.h"

#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <type_traits>

#include <opencv2/core.hpp>
#include <opencv2/core/hal/intrin.hpp>

namespace lspf_simd
{

/* ------------------------------------------------------------------ */
/* Histograms                                                           */

/* Clips @b to @region, into map coordinates; false when empty. */
inline bool
clip_box (const LspfRect * b, const LspfRect * region, Box * out)
{
  long long x0 = b->x, y0 = b->y;
  long long x1 = x0 + b->width, y1 = y0 + b->height;
  long long rx1 = (long long) region->x + region->width;
  long long ry1 = (long long) region->y + region->height;

  if (b->width <= 0 || b->height <= 0)
    return false;
  x0 = std::max (x0, (long long) region->x);
  y0 = std::max (y0, (long long) region->y);
  x1 = std::min (x1, rx1);
  y1 = std::min (y1, ry1);
  if (x1 <= x0 || y1 <= y0)
    return false;
  out->x0 = (int) (x0 - region->x);
  out->y0 = (int) (y0 - region->y);
  out->x1 = (int) (x1 - region->x);
  out->y1 = (int) (y1 - region->y);
  return true;
}

/* Adds (sign 1) or removes (sign -1) the map rectangle to @h, counted
 * modulo 2^32 (the end result is a true count, so it is exact). */
inline void
count_rect (const uint8_t * map, int stride, int x0, int y0, int x1, int y1,
    uint32_t * h, uint32_t sign)
{
  for (int y = y0; y < y1; y++) {
    const uint8_t *row = map + (size_t) y * stride;
    for (int x = x0; x < x1; x++)
      h[row[x]] += sign;
  }
}

/* Direct count into a 256-entry histogram, four interleaved copies to
 * break the store-to-load chains of runs of equal bins. */
void
count_direct (Simd * st, const uint8_t * map, int stride, const Box & b,
    uint32_t * h256, int n_bins = 256)
{
  grow (st->tmp32, 4 * 256);
  uint32_t *t = st->tmp32.data ();
  int w = b.x1 - b.x0;

  /* only the first @n_bins of h256 are meant (map values >= n_bins, a
   * caller's bug, land in counts nobody reads) */
  if (n_bins >= 256)
    std::memset (t, 0, 4 * 256 * sizeof (uint32_t));
  else
    for (int k = 0; k < 4; k++)
      std::memset (t + 256 * k, 0, n_bins * sizeof (uint32_t));
  for (int y = b.y0; y < b.y1; y++) {
    const uint8_t *row = map + (size_t) y * stride + b.x0;
    int x = 0;
    for (; x + 4 <= w; x += 4) {
      t[row[x]]++;
      t[256 + row[x + 1]]++;
      t[512 + row[x + 2]]++;
      t[768 + row[x + 3]]++;
    }
    for (; x < w; x++)
      t[row[x]]++;
  }
  for (int i = 0; i < n_bins && i < 256; i++)
    h256[i] = t[i] + t[256 + i] + t[512 + i] + t[768 + i];
}

/* The column strips: cols[(x - span0) * cstride + bin] counts the bins of
 * map column x over the window rows [wy0, wy1). */
struct Strips
{
  uint16_t *cols;
  int cstride, span0, span1;
  int wy0, wy1;
  const uint8_t *map;
  int stride;

  /* c[x * cstride + r[x]] += Sign for the columns [x, x1) (mod 2^16) */
  template<int Sign> static inline void
  step (uint16_t * c, const uint8_t * r, int x, int x1, int cstride)
  {
    for (; x < x1; x++)
      c[(size_t) x * cstride + r[x]] += (uint16_t) Sign;
  }

#if CV_SIMD128
  /* The strip offsets of 16 columns at once from their bins @r: each
   * column's start within the group plus its bin, below 2^16 where
   * grouped() (cstride <= 4096).  The increments stay scalar (no
   * scatter), but the address arithmetic and the loop are shared by 16
   * columns. */
  static inline void
  offsets16 (uint16_t * off, const cv::v_uint8x16 & r,
      const cv::v_uint16x8 & lo, const cv::v_uint16x8 & hi)
  {
    cv::v_uint16x8 a, b;
    cv::v_expand (r, a, b);
    cv::v_store (off, cv::v_add_wrap (a, lo));
    cv::v_store (off + 8, cv::v_add_wrap (b, hi));
  }

  /* g[off[k]] += Sign (mod 2^16) for the 16 offsets, written out by the
   * compiler: two instructions each */
  template<int Sign> static inline void
  bump16 (uint16_t * g, const uint16_t * off)
  {
#pragma GCC unroll 16
    for (int k = 0; k < 16; k++)
      g[off[k]] += (uint16_t) Sign;
  }

  /* lane k of lo/hi: k * cstride, (k + 8) * cstride */
  inline void
  lanes (cv::v_uint16x8 & lo, cv::v_uint16x8 & hi) const
  {
    uint16_t l[16];
    for (int k = 0; k < 16; k++)
      l[k] = (uint16_t) (k * cstride);
    lo = cv::v_load (l);
    hi = cv::v_load (l + 8);
  }
#endif

  /* 16 columns' offsets fit 16 bits: 15 * 4096 + 255 < 2^16 */
  inline bool
  grouped () const
  {
    return cstride <= 4096;
  }

  void row (int y, int sign)
  {
    const uint8_t *r = map + (size_t) y * stride;
    uint16_t *c = cols - (size_t) span0 * cstride;
    int x = span0;
#if CV_SIMD128
    if (grouped ()) {
      cv::v_uint16x8 lo, hi;
      uint16_t off[16];
      lanes (lo, hi);
      for (; x + 16 <= span1; x += 16) {
        uint16_t *g = c + (size_t) x * cstride;
        offsets16 (off, cv::v_load (r + x), lo, hi);
        if (sign > 0)
          bump16<1> (g, off);
        else
          bump16<-1> (g, off);
      }
    }
#endif
    if (sign > 0)
      step<1> (c, r, x, span1, cstride);
    else
      step<-1> (c, r, x, span1, cstride);
  }

  /* row (ya, 1) and row (yr, -1) in one pass over the span */
  void swap_rows (int ya, int yr)
  {
    const uint8_t *ra = map + (size_t) ya * stride;
    const uint8_t *rr = map + (size_t) yr * stride;
    uint16_t *c = cols - (size_t) span0 * cstride;
    int x = span0;
#if CV_SIMD128
    if (grouped ()) {
      cv::v_uint16x8 lo, hi;
      uint16_t oa[16], orr[16];
      lanes (lo, hi);
      for (; x + 16 <= span1; x += 16) {
        /* the same bins in and out, column by column (flat background):
         * every count stays as it is */
        cv::v_uint8x16 va = cv::v_load (ra + x), vr = cv::v_load (rr + x);
        if (cv::v_check_all (va == vr))
          continue;
        uint16_t *g = c + (size_t) x * cstride;
        offsets16 (oa, va, lo, hi);
        offsets16 (orr, vr, lo, hi);
        /* a column's in and out may hit the same bin: still two
         * increments in turn, as one at a time */
        bump16<1> (g, oa);
        bump16<-1> (g, orr);
      }
    }
#endif
    for (; x < span1; x++) {
      c[(size_t) x * cstride + ra[x]]++;
      c[(size_t) x * cstride + rr[x]]--;
    }
  }

  void move (int y0, int y1)
  {
    if (!(y0 < wy1 && wy0 < y1)) {
      /* disjoint: start from an empty window */
      std::memset (cols, 0, (size_t) (span1 - span0) * cstride *
          sizeof (uint16_t));
      wy0 = wy1 = y0;
    }
    /* down the map, the usual way between sorted boxes: a row in and a
     * row out together (modulo 2^16, the same counts in the end) */
    while (wy1 < y1 && wy0 < y0)
      swap_rows (wy1++, wy0++);
    while (wy0 > y0)
      row (--wy0, 1);
    while (wy1 < y1)
      row (wy1++, 1);
    while (wy0 < y0)
      row (wy0++, -1);
    while (wy1 > y1)
      row (--wy1, -1);
  }
};

/* acc (cstride u16) += (Sign 1) or -= (Sign -1) column x's strip,
 * modulo 2^16 (the plain vector operators saturate). */
template<int Sign> inline void
acc_col (uint16_t * acc, const uint16_t * col, int cstride)
{
  int i = 0;
#if CV_SIMD128
  for (; i + 8 <= cstride; i += 8) {
    cv::v_uint16x8 a = cv::v_load (acc + i), c = cv::v_load (col + i);
    cv::v_store (acc + i, Sign > 0 ? cv::v_add_wrap (a, c) :
        cv::v_sub_wrap (a, c));
  }
#endif
  for (; i < cstride; i++)
    acc[i] = (uint16_t) (Sign > 0 ? acc[i] + col[i] : acc[i] - col[i]);
}

inline void
add_col (uint16_t * acc, const uint16_t * col, int cstride)
{
  acc_col<1> (acc, col, cstride);
}

/* The strip sums with the accumulator in registers, V vectors (8 bins
 * each) at a time: one load and one add a vector and column instead of
 * the accumulator's load and store too.  Modulo 2^16 like add_col, so
 * the same counts in any order.  With A the strips are 16-byte aligned
 * (whole vectors a column, from an aligned start): then each load is
 * the add's memory operand, one instruction. */
#if CV_SIMD128
template<bool A> inline cv::v_uint16x8
load_strip (const uint16_t * p)
{
  return A ? cv::v_load_aligned (p) : cv::v_load (p);
}

/* Up to 6 vectors (the default 48 bins in one pass), as two arrays of
 * at most 3: the compiler keeps those in registers, not one of 5 or
 * more. */
template<int V, bool A> inline void
sum_cols_v (uint16_t * acc, const uint16_t * col, int n_cols, int cstride)
{
  const int P = (V + 1) / 2, Q = V - P;
  cv::v_uint16x8 a[P], b[Q > 0 ? Q : 1];
  for (int j = 0; j < P; j++)
    a[j] = cv::v_setzero_u16 ();
  for (int j = 0; j < Q; j++)
    b[j] = cv::v_setzero_u16 ();
  for (int x = 0; x < n_cols; x++, col += cstride) {
    for (int j = 0; j < P; j++)
      a[j] = cv::v_add_wrap (a[j], load_strip<A> (col + 8 * j));
    for (int j = 0; j < Q; j++)
      b[j] = cv::v_add_wrap (b[j], load_strip<A> (col + 8 * (P + j)));
  }
  for (int j = 0; j < P; j++)
    cv::v_store (acc + 8 * j, a[j]);
  for (int j = 0; j < Q; j++)
    cv::v_store (acc + 8 * (P + j), b[j]);
}

/* acc += the strips of columns [x + w) minus those of [x), n_cols of
 * each: a slide by n_cols along a row of boxes of width w.  Two arrays
 * as in sum_cols_v; here the inner loops need the unroll pragma too. */
template<int V, bool A> inline void
slide_cols_v (uint16_t * acc, const uint16_t * col, int n_cols, int w,
    int cstride)
{
  const int P = (V + 1) / 2, Q = V - P;
  cv::v_uint16x8 a[P], b[Q > 0 ? Q : 1];
  const uint16_t *in = col + (size_t) w * cstride;
  for (int j = 0; j < P; j++)
    a[j] = cv::v_load (acc + 8 * j);
  for (int j = 0; j < Q; j++)
    b[j] = cv::v_load (acc + 8 * (P + j));
  for (int x = 0; x < n_cols; x++, col += cstride, in += cstride) {
#pragma GCC unroll 4
    for (int j = 0; j < P; j++)
      a[j] = cv::v_add_wrap (cv::v_sub_wrap (a[j],
              load_strip<A> (col + 8 * j)), load_strip<A> (in + 8 * j));
#pragma GCC unroll 4
    for (int j = 0; j < Q; j++)
      b[j] = cv::v_add_wrap (cv::v_sub_wrap (b[j],
              load_strip<A> (col + 8 * (P + j))),
          load_strip<A> (in + 8 * (P + j)));
  }
  for (int j = 0; j < P; j++)
    cv::v_store (acc + 8 * j, a[j]);
  for (int j = 0; j < Q; j++)
    cv::v_store (acc + 8 * (P + j), b[j]);
}

/* f (V, i) for the last r < N + 1 vectors from bin i: one block. */
template<int N, typename F> inline int
by_rest (int r, int i, F f)
{
  if constexpr (N == 0)
    return i;
  else {
    if (r == N) {
      f (std::integral_constant<int, N> (), i);
      return i + 8 * N;
    }
    return by_rest<N - 1> (r, i, f);
  }
}

/* f (V, i) over the whole vectors of [0, cstride) in blocks of V <= Max
 * vectors from bin i, V a constant (std::integral_constant).  Returns
 * the bins done. */
template<int Max, typename F> inline int
by_blocks (int cstride, F f)
{
  int i = 0;
  for (; i + 8 * Max <= cstride; i += 8 * Max)
    f (std::integral_constant<int, Max> (), i);
  return by_rest<Max - 1> ((cstride - i) / 8, i, f);
}

inline bool
aligned16 (const void *p)
{
  return ((uintptr_t) p & 15) == 0;
}
#endif

/* acc[0 .. cstride) = the sum of the n_cols strips from @col. */
inline void
sum_cols (uint16_t * acc, const uint16_t * col, int n_cols, int cstride)
{
  int i = 0;
#if CV_SIMD128
  /* cstride is whole vectors: every column has col's alignment */
  if (aligned16 (col))
    i = by_blocks<6> (cstride, [&](auto v, int j) {
          sum_cols_v<decltype (v)::value, true> (acc + j, col + j, n_cols,
              cstride);
        });
  else
    i = by_blocks<6> (cstride, [&](auto v, int j) {
          sum_cols_v<decltype (v)::value, false> (acc + j, col + j, n_cols,
              cstride);
        });
#endif
  for (; i < cstride; i++) {
    uint16_t t = 0;
    for (int x = 0; x < n_cols; x++)
      t = (uint16_t) (t + col[(size_t) x * cstride + i]);
    acc[i] = t;
  }
}

/* slide_cols_v for all of acc[0 .. cstride). */
inline void
slide_cols (uint16_t * acc, const uint16_t * col, int n_cols, int w,
    int cstride)
{
  int i = 0;
#if CV_SIMD128
  if (aligned16 (col))
    i = by_blocks<6> (cstride, [&](auto v, int j) {
          slide_cols_v<decltype (v)::value, true> (acc + j, col + j, n_cols,
              w, cstride);
        });
  else
    i = by_blocks<6> (cstride, [&](auto v, int j) {
          slide_cols_v<decltype (v)::value, false> (acc + j, col + j,
              n_cols, w, cstride);
        });
#endif
  for (; i < cstride; i++) {
    uint16_t t = acc[i];
    for (int x = 0; x < n_cols; x++)
      t = (uint16_t) (t - col[(size_t) x * cstride + i]
          + col[(size_t) (x + w) * cstride + i]);
    acc[i] = t;
  }
}

/* acc32 += acc16, widened. */
inline void
flush16 (uint32_t * acc32, uint16_t * acc16, int cstride)
{
  int i = 0;
#if CV_SIMD128
  for (; i + 8 <= cstride; i += 8) {
    cv::v_uint32x4 a, b;
    cv::v_expand (cv::v_load (acc16 + i), a, b);
    cv::v_store (acc32 + i, cv::v_load (acc32 + i) + a);
    cv::v_store (acc32 + i + 4, cv::v_load (acc32 + i + 4) + b);
  }
#endif
  for (; i < cstride; i++)
    acc32[i] += acc16[i];
  std::memset (acc16, 0, cstride * sizeof (uint16_t));
}

/* hist[0 .. n_bins) = acc16's counts, widened. */
inline void
widen16 (uint32_t * hist, const uint16_t * acc16, int n_bins)
{
  int i = 0;
#if CV_SIMD128
  for (; i + 8 <= n_bins; i += 8) {
    cv::v_uint32x4 a, b;
    cv::v_expand (cv::v_load (acc16 + i), a, b);
    cv::v_store (hist + i, a);
    cv::v_store (hist + i + 4, b);
  }
#endif
  for (; i < n_bins; i++)
    hist[i] = acc16[i];
}

/* The map was written by this table's last bin_map and is read with the
 * same geometry: then histograms counted on it since stay valid (the
 * tracker never writes its map but through bin_map). */
inline bool
map_known (const Simd * st, const uint8_t * map, int stride,
    const LspfRect * region)
{
  return st->last_map == map && st->last_map_stride == stride
      && std::memcmp (&st->last_region, region, sizeof (LspfRect)) == 0;
}

/* Starts a new set of @n remembered histograms for the current map. */
void
reset_seen (Simd * st, int n_bins, int n)
{
  st->seen_generation = st->generation;
  st->seen_bins = n_bins;
  grow (st->seen_boxes, (size_t) n);
  grow (st->seen_hists, (size_t) n * n_bins);
  st->n_seen = n;
  for (int i = 0; i < n; i++)
    st->seen_boxes[i].width = 0;
}

inline void
remember (Simd * st, int slot, const Box & b, const uint32_t * h,
    int n_bins)
{
  LspfRect c = { b.x0, b.y0, b.x1 - b.x0, b.y1 - b.y0 };

  st->seen_boxes[slot] = c;
  std::memcpy (st->seen_hists.data () + (size_t) slot * n_bins, h,
      n_bins * sizeof (uint32_t));
}

/* Pixels to count to derive @b from remembered box @k (same size, they
 * must overlap), or -1. */
inline long long
diff_cost (const LspfRect & s, const Box & b)
{
  int w = b.x1 - b.x0, h = b.y1 - b.y0;

  if (s.width != w || s.height != h)
    return -1;
  long long dx = std::abs (s.x - b.x0), dy = std::abs (s.y - b.y0);
  if (dx >= w || dy >= h)
    return -1;
  /* the symmetric difference */
  return 2 * (dx * h + dy * w - dx * dy);
}

/* h256 = the counts of @b from remembered box @slot (same size,
 * overlapping: diff_cost >= 0). */
void
derive (const Simd * st, const uint8_t * map, int stride, int slot,
    const Box & b, uint32_t * h256, int n_bins)
{
  const LspfRect &s = st->seen_boxes[slot];
  int sx0 = s.x, sy0 = s.y, sx1 = s.x + s.width, sy1 = s.y + s.height;
  int ix0 = std::max (sx0, b.x0), ix1 = std::min (sx1, b.x1);
  int iy0 = std::max (sy0, b.y0), iy1 = std::min (sy1, b.y1);
  const uint32_t minus = (uint32_t) -1;

  /* modulo 2^32, exact since the result is a true count: the rows that
   * only one box covers (its full width), then the columns that only
   * one box covers within the shared rows */
  std::memset (h256, 0, 256 * sizeof (uint32_t));
  std::memcpy (h256, st->seen_hists.data () + (size_t) slot * n_bins,
      n_bins * sizeof (uint32_t));
  count_rect (map, stride, sx0, sy0, sx1, iy0, h256, minus);
  count_rect (map, stride, sx0, iy1, sx1, sy1, h256, minus);
  count_rect (map, stride, b.x0, b.y0, b.x1, iy0, h256, 1);
  count_rect (map, stride, b.x0, iy1, b.x1, b.y1, h256, 1);
  count_rect (map, stride, sx0, iy0, ix0, iy1, h256, minus);
  count_rect (map, stride, ix1, iy0, sx1, iy1, h256, minus);
  count_rect (map, stride, b.x0, iy0, ix0, iy1, h256, 1);
  count_rect (map, stride, ix1, iy0, b.x1, iy1, h256, 1);
}

/* One box (local search): derived from the remembered box whose
 * difference is cheapest to count, else counted directly.  Slot 0 holds
 * the last single box, from which the next search step usually is one
 * step away; the others hold the last batch's boxes. */
void
histogram_one (Simd * st, const uint8_t * map, int stride,
    const LspfRect * region, const LspfRect * box, int n_bins,
    uint32_t * hist, uint32_t * total)
{
  uint32_t h256[256];
  Box b;

  std::memset (hist, 0, n_bins * sizeof (uint32_t));
  *total = 0;
  if (!clip_box (box, region, &b))
    return;

  bool known = map_known (st, map, stride, region);
  if (known && (st->seen_generation != st->generation
          || st->seen_bins != n_bins || st->n_seen < 1))
    reset_seen (st, n_bins, 1);

  int w = b.x1 - b.x0, h = b.y1 - b.y0;
  long long area = (long long) w * h, best_cost = area;
  int best = -1;

  if (known) {
    long long c0 = diff_cost (st->seen_boxes[0], b);
    if (c0 >= 0 && c0 < best_cost) {
      best = 0;
      best_cost = c0;
    }
    /* a scan of the batch only when the last box is not a near one */
    if (best_cost * 4 > area)
      for (int k = 1; k < st->n_seen; k++) {
        long long c = diff_cost (st->seen_boxes[k], b);
        if (c >= 0 && c < best_cost) {
          best = k;
          best_cost = c;
        }
      }
  }

  if (best >= 0) {
    derive (st, map, stride, best, b, h256, n_bins);
  } else {
    count_direct (st, map, stride, b, h256);
  }
  std::memcpy (hist, h256, n_bins * sizeof (uint32_t));
  *total = (uint32_t) area;
  if (known)
    remember (st, 0, b, h256, n_bins);
}

/* A few boxes (the cells of one box of the local search): counted
 * directly, as the strips' set-up would cost more than it saves, or,
 * with @derive_ok, box k derived from slot k + 1 (the same cell of the last
 * call, a search step before) where that costs fewer pixels. */
void
count_batch_direct (Simd * st, const uint8_t * map, int stride,
    const LspfRect * region, const LspfRect * boxes, int n, int n_bins,
    uint32_t * hists, uint32_t * totals, bool known, bool derive_ok)
{
  uint32_t h256[256];

  for (int k = 0; k < n; k++) {
    Box b;
    if (!clip_box (&boxes[k], region, &b)) {
      if (known)
        st->seen_boxes[k + 1].width = 0;
      continue;
    }
    long long c = derive_ok ? diff_cost (st->seen_boxes[k + 1], b) : -1;
    if (c >= 0 && c < (long long) (b.x1 - b.x0) * (b.y1 - b.y0))
      derive (st, map, stride, k + 1, b, h256, n_bins);
    else
      count_direct (st, map, stride, b, h256, n_bins);
    std::memcpy (hists + (size_t) k * n_bins, h256,
        n_bins * sizeof (uint32_t));
    totals[k] = (uint32_t) ((long long) (b.x1 - b.x0) * (b.y1 - b.y0));
    if (known)
      remember (st, k + 1, b, h256, n_bins);
  }
}

/* Sorts the @m distinct @keys (m >= 1; @tmp has room for as many) by
 * their bits from 16 up, byte by byte from the lowest, each pass stable:
 * the order of a full sort, since the low 16 bits are the keys' order as
 * given.  Passes whose byte all keys share (boxes of one size, one row)
 * are skipped.  Returns @keys or @tmp, whichever holds the sorted keys. */
uint64_t *
radix_sort_keys (uint64_t * keys, uint64_t * tmp, int m)
{
  uint32_t count[6][256] = { };

  for (int k = 0; k < m; k++)
    for (int d = 0; d < 6; d++)
      count[d][(keys[k] >> (16 + 8 * d)) & 0xff]++;
  for (int d = 0; d < 6; d++) {
    uint32_t *c = count[d], sum = 0;
    if (c[(keys[0] >> (16 + 8 * d)) & 0xff] == (uint32_t) m)
      continue;
    for (int b = 0; b < 256; b++) {
      uint32_t v = c[b];
      c[b] = sum;
      sum += v;
    }
    for (int k = 0; k < m; k++)
      tmp[c[(keys[k] >> (16 + 8 * d)) & 0xff]++] = keys[k];
    std::swap (keys, tmp);
  }
  return keys;
}

/* Clips and sorts the non-empty boxes into st->boxes by rows, then
 * columns; the same boxes as the last call's (the other feature's map)
 * are not sorted again.  Returns how many, and their span of columns. */
int
sort_boxes (Simd * st, const LspfRect * region, const LspfRect * boxes,
    int n, int *span0_out, int *span1_out)
{
  int m = 0, span0 = region->width, span1 = 0;

  if (st->n_sorted == n && std::memcmp (&st->sorted_region, region,
          sizeof (LspfRect)) == 0 && std::memcmp (st->sorted_for.data (),
          boxes, (size_t) n * sizeof (LspfRect)) == 0) {
    *span0_out = st->span0_sorted;
    *span1_out = st->span1_sorted;
    return st->m_sorted;
  }
  grow (st->boxes, (size_t) n);
  grow (st->keys, (size_t) n);
  grow (st->sorted_for, (size_t) n);
  st->n_sorted = -1;
  st->pay_summed = false;
  for (int k = 0; k < n; k++) {
    Box b;
    if (!clip_box (&boxes[k], region, &b))
      continue;
    b.idx = k;
    st->boxes[m] = b;
    /* y0, y1, width, x0 (map coordinates, below 2^16 here) and the
     * position: one integer comparison a step */
    st->keys[m] = (uint64_t) b.y0 << 52 | (uint64_t) b.y1 << 40
        | (uint64_t) (b.x1 - b.x0) << 28 | (uint64_t) b.x0 << 16
        | (uint64_t) m;
    m++;
    span0 = std::min (span0, b.x0);
    span1 = std::max (span1, b.x1);
  }
  if (m == 0)
    return 0;
  if (region->width < 4096 && region->height < 4096 && m <= 65536) {
    grow (st->keys_tmp, (size_t) m);
    uint64_t *sorted = radix_sort_keys (st->keys.data (),
        st->keys_tmp.data (), m);
    grow (st->tmp_boxes, (size_t) m);
    for (int k = 0; k < m; k++)
      st->tmp_boxes[k] = st->boxes[sorted[k] & 0xffff];
    std::copy (st->tmp_boxes.begin (), st->tmp_boxes.begin () + m,
        st->boxes.begin ());
  } else {
    std::sort (st->boxes.begin (), st->boxes.begin () + m,
        [](const Box & a, const Box & b) {
          if (a.y0 != b.y0)
            return a.y0 < b.y0;
          if (a.y1 != b.y1)
            return a.y1 < b.y1;
          if (a.x1 - a.x0 != b.x1 - b.x0)
            return a.x1 - a.x0 < b.x1 - b.x0;
          return a.x0 < b.x0;
        });
  }
  std::memcpy (st->sorted_for.data (), boxes, (size_t) n *
      sizeof (LspfRect));
  st->sorted_region = *region;
  st->n_sorted = n;
  st->m_sorted = m;
  st->span0_sorted = span0;
  st->span1_sorted = span1;
  *span0_out = span0;
  *span1_out = span1;
  return m;
}

/* Strips or direct counts, for the whole call: building the window and
 * moving it row by row costs span increments a row, paid once for all
 * boxes; direct counting costs each box its area.  The sums over the
 * boxes do not depend on the map: made once for the sorted boxes, both
 * maps' calls use them. */
bool
strips_pay (Simd * st, int m, int span, int cstride)
{
  if (!st->pay_summed) {
    long long area = 0, rows = 0, width = 0;
    int wy0 = 0, wy1 = 0;

    for (int k = 0; k < m; k++) {
      const Box &b = st->boxes[k];
      int w = b.x1 - b.x0;
      area += (long long) w * (b.y1 - b.y0);
      if (b.y0 < wy1 && wy0 < b.y1)
        rows += std::abs (b.y0 - wy0) + std::abs (b.y1 - wy1);
      else
        rows += b.y1 - b.y0;
      wy0 = b.y0;
      wy1 = b.y1;
      width += w;
    }
    st->pay_area = area;
    st->pay_rows = rows;
    st->pay_width = width;
    st->pay_summed = true;
  }
  /* a strip sum: about a vector op per 8 bins of a column */
  return st->pay_rows * span + st->pay_width * (cstride / 8) * 2
      < st->pay_area;
}

/* The histogram of @b from the strips @s, into @hist; @prev is the box
 * @acc16 holds (or NULL), from which @b may slide.  Returns the box
 * @acc16 holds afterwards. */
const Box *
strip_histogram (Strips & s, uint16_t * acc16, uint32_t * acc32,
    const Box & b, const Box * prev, int n_bins, uint32_t * hist)
{
  int w = b.x1 - b.x0, h = b.y1 - b.y0, cstride = s.cstride;
  int span0 = s.span0;
  long long area = (long long) w * h;
  bool same_rows = s.wy0 == b.y0 && s.wy1 == b.y1;

  s.move (b.y0, b.y1);
  if (area < 65536 && prev && same_rows && prev->x1 - prev->x0 == w
      && 2 * (b.x0 - prev->x0) < w) {
    /* slide along the row: modulo 2^16, exact as the true count fits 16
     * bits */
    slide_cols (acc16, s.cols + (size_t) (prev->x0 - span0) * cstride,
        b.x0 - prev->x0, w, cstride);
    widen16 (hist, acc16, n_bins);
    return &b;
  }
  if (area < 65536) {
    sum_cols (acc16, s.cols + (size_t) (b.x0 - span0) * cstride, w,
        cstride);
    widen16 (hist, acc16, n_bins);
    return &b;
  }
  /* 16-bit partial sums of as many columns as cannot overflow */
  int per = std::max (1, 65535 / h);
  std::memset (acc16, 0, cstride * sizeof (uint16_t));
  std::memset (acc32, 0, cstride * sizeof (uint32_t));
  for (int x = b.x0, c = 0; x < b.x1; x++) {
    add_col (acc16, s.cols + (size_t) (x - span0) * cstride, cstride);
    if (++c == per) {
      flush16 (acc32, acc16, cstride);
      c = 0;
    }
  }
  flush16 (acc32, acc16, cstride);
  std::memcpy (hist, acc32, n_bins * sizeof (uint32_t));
  return nullptr;
}

void
simd_histograms (const LspfDspOps * ops, const uint8_t * map, int stride,
    const LspfRect * region, const LspfRect * boxes, int n, int n_bins,
    uint32_t * hists, uint32_t * totals)
{
  Simd *st = get (ops);

  if (n_bins < 1 || n < 1)
    return;
  if (n == 1) {
    histogram_one (st, map, stride, region, boxes, n_bins, hists, totals);
    return;
  }

  bool known = map_known (st, map, stride, region);

  if (n <= SMALL_BATCH) {
    /* the last call's boxes, counted on this map, stay usable: slot k + 1
     * is overwritten only after box k is made from it */
    bool derive_ok = known && st->seen_generation == st->generation
        && st->seen_bins == n_bins && st->n_seen >= n + 1;
    if (known && !derive_ok)
      reset_seen (st, n_bins, n + 1);
    std::memset (hists, 0, (size_t) n * n_bins * sizeof (uint32_t));
    std::memset (totals, 0, (size_t) n * sizeof (uint32_t));
    count_batch_direct (st, map, stride, region, boxes, n, n_bins, hists,
        totals, known, derive_ok);
    if (derive_ok) {
      /* as reset_seen would have left them, but with the new boxes */
      st->n_seen = n + 1;
      st->seen_boxes[0].width = 0;
    }
    return;
  }

  if (known)
    reset_seen (st, n_bins, n + 1);

  int span0, span1;
  int m = sort_boxes (st, region, boxes, n, &span0, &span1);
  /* every box left out of the sorted ones (empty, or outside the region)
   * gets zero counts; the others are written in full below */
  if (m < n) {
    std::vector<uint8_t> &kept = st->kept;
    grow (kept, (size_t) n);
    std::memset (kept.data (), 0, (size_t) n);
    for (int k = 0; k < m; k++)
      kept[st->boxes[k].idx] = 1;
    for (int k = 0; k < n; k++)
      if (!kept[k]) {
        std::memset (hists + (size_t) k * n_bins, 0,
            n_bins * sizeof (uint32_t));
        totals[k] = 0;
      }
  }
  if (m == 0)
    return;

  /* 16-bit strips, padded to whole vectors, and room past the last one
   * for map values >= n_bins (a caller bug, but no overrun) */
  int cstride = (n_bins + 7) & ~7;
  int span = span1 - span0;
  /* no clearing here: the first window move finds its rows disjoint
   * from the empty window [0, 0) and clears the strips it uses; the
   * padding is only ever written by invalid map values */
  grow (st->cols, (size_t) span * cstride + 256);
  grow (st->acc16, (size_t) cstride);
  grow (st->acc32, (size_t) cstride);
  Strips s = { st->cols.data (), cstride, span0, span1, 0, 0, map, stride };
  uint16_t *acc16 = st->acc16.data ();
  uint32_t *acc32 = st->acc32.data ();
  uint32_t h256[256];
  const Box *prev = nullptr;    /* the box acc16 holds, for sliding */
  bool use_strips = strips_pay (st, m, span, cstride);

  for (int k = 0; k < m; k++) {
    const Box &b = st->boxes[k];
    int h = b.y1 - b.y0;
    uint32_t *hist = hists + (size_t) b.idx * n_bins;

    /* strips are 16-bit: a column of 65536 rows would wrap */
    if (!use_strips || h >= 65536) {
      count_direct (st, map, stride, b, h256, n_bins);
      std::memcpy (hist, h256, n_bins * sizeof (uint32_t));
      prev = nullptr;
    } else {
      prev = strip_histogram (s, acc16, acc32, b, prev, n_bins, hist);
    }
    totals[b.idx] = (uint32_t) ((long long) (b.x1 - b.x0) * h);
    if (known)
      remember (st, k + 1, b, hist, n_bins);
  }
}

}                               /* namespace lspf_simd */
