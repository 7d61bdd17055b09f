/* gst-lspf: resampled luma patches, their cell features and the
 * transforms the correlation filters use (private to src/)
 *
 * SPDX-License-Identifier: LGPL-2.1-or-later
 */
#ifndef LSPF_PATCH_H
#define LSPF_PATCH_H

#include <stddef.h>
#include <string.h>
#include "lspf.h"

#if defined(__GNUC__)
/* Pointers that alias nothing else in their loop: the compiler may then
 * vectorise it (element by element, so with the same results). */
#define LSPF_RESTRICT __restrict
#define LSPF_HAVE_V2D 1
#else
#define LSPF_RESTRICT
#define LSPF_HAVE_V2D 0
#endif

#if LSPF_HAVE_V2D
/* Two doubles operated on element by element (GCC's and Clang's vector
 * extension): the same IEEE results as two scalar operations. */
typedef double lspf_v2d __attribute__ ((vector_size (16)));

static inline lspf_v2d
lspf_v2d_load (const double *p)
{
  lspf_v2d v;
  memcpy (&v, p, sizeof (v));
  return v;
}

static inline void
lspf_v2d_store (double *p, lspf_v2d v)
{
  memcpy (p, &v, sizeof (v));
}
#endif

#if LSPF_HAVE_V2D && (defined(__x86_64__) || defined(__i386__))
/* Four doubles, for the loops that take an AVX form where the CPU has it
 * (lspf_have_avx(): the build targets the baseline x86).  Element by
 * element the same IEEE operations as their other forms (AVX has no
 * fused multiply-add and the build contracts none): the same bits. */
#define LSPF_HAVE_V4D 1
typedef double lspf_v4d __attribute__ ((vector_size (32)));
#define LSPF_AVX __attribute__ ((target ("avx")))
#define LSPF_V4_LOAD(v, p) memcpy (&(v), (p), sizeof (lspf_v4d))
#define LSPF_V4_STORE(p, v) memcpy ((p), &(v), sizeof (lspf_v4d))
#else
#define LSPF_HAVE_V4D 0
#endif

/* Whether those loops take their AVX forms: on x86 with AVX, unless
 * lspf_use_avx (0) said not to (the tests that compare both forms). */
int lspf_have_avx (void);
void lspf_use_avx (int on);

/* The luma of a packed RGB frame, each pixel found once a frame however
 * many patches read it (the filters sample overlapping windows several
 * times a frame).  Row by row, one span of columns converted a row.  Its
 * owner says when the frame's pixels are new (lspf_luma_cache_forget);
 * one thread at a time uses it. */
typedef struct
{
  uint8_t *plane;               /* the frame's size, rows w apart */
  size_t cap;
  int *span;                    /* per row: columns [lo, hi) found */
  size_t span_cap;
  const LspfFrame *frame;       /* what it holds rows of; NULL: none */
  int w, h;
} LspfLumaCache;

/* The next frame read through @c is new, even at the same address. */
void lspf_luma_cache_forget (LspfLumaCache * c);

void lspf_luma_cache_clear (LspfLumaCache * c);

/* Reads rectangles of a frame's luma through a summed-area table of a
 * region, decimated: the cost follows the patch's size, not the frame's
 * or the target's.  A patch row finer than the region reads its pixels
 * from the frame itself; the table is built only for the first row that
 * is not. */
typedef struct
{
  int x0, y0, w, h, step;
  uint32_t *sat;
  size_t cap;
  int *cols;                    /* byte offset in a row of each column */
  size_t cols_cap;
  const LspfFrame *frame;       /* the frame prepared, and its layout */
  int rgb, ro, go, bo;
  int built;                    /* sat holds the region's table */
  LspfLumaCache *cache;         /* where RGB frames' luma is kept, or NULL
                                 * (its owner's, set once) */
  int cached;                   /* this region's rows come from it */
  const LspfDspOps *ops;        /* whose luma_row fills the cache's rows */
} LspfLumaSampler;

/* Covers the frame rectangle [@x0, @x1) x [@y0, @y1) (may stick out of
 * the frame: edge pixels repeat) read every @step pixels.  @frame is read
 * by the patches that follow and must outlive them.  Rows the cache lacks
 * are converted by @ops' luma_row, the calling thread's table
 * (lspf_luma_row_ref() where @ops is NULL or has none: the same bytes).
 * LSPF_OK or LSPF_ERROR_NO_MEMORY. */
int lspf_sampler_prepare (LspfLumaSampler * s, const LspfDspOps * ops,
    const LspfFrame * frame, double x0, double y0, double x1, double y1,
    int step);

/* The @pw x @ph frame rectangle at (@left, @top) resampled to @mw x @mh
 * area means in @out (fixed point, LSPF_LUMA_FRAC bits). */
void lspf_sampler_patch (LspfLumaSampler * s, double left, double top,
    double pw, double ph, int mw, int mh, int *out);

/* As lspf_sampler_patch(), but each patch pixel the exact mean over its
 * real-valued rectangle: region cells cut by its borders count by the
 * share of them inside.  Whole cells cannot tell apart rectangles that
 * differ by less than a cell, such as a small target's scale steps; this
 * can, at a few times the reads. */
void lspf_sampler_patch_exact (LspfLumaSampler * s, double left, double top,
    double pw, double ph, int mw, int mh, int *out);

void lspf_sampler_clear (LspfLumaSampler * s);

/* The cell features of a patch (lspf_cell_features_ref) by @ops' kernel,
 * the reference's where it has none: the same bits either way. */
static inline void
lspf_cell_features (const LspfDspOps * ops, const int *patch, int mw, int mh,
    int cell, int flags, double *out)
{
  if (ops && ops->cell_features)
    ops->cell_features (ops, patch, mw, mh, cell, flags, out);
  else
    lspf_cell_features_ref (patch, mw, mh, cell, flags, out);
}

/* sin and cos of 2 pi @k / @n with +, * and / only: equal on every
 * machine (libm's may differ in the last bit between platforms). */
void lspf_sincos_turn (int k, int n, double *s, double *c);

/* In-place complex FFT of @n (a power of 2) points, @stride apart;
 * @inverse: the unscaled inverse.  @tw_re/@tw_im: lspf_fft_twiddles. */
void lspf_fft (double *re, double *im, int n, int stride, int inverse,
    const double *tw_re, const double *tw_im);

/* @count such FFTs at once, the m-th starting @dist * m points after
 * @re and @im: each gives what lspf_fft gives it alone. */
void lspf_fft_many (double *re, double *im, int n, int stride, int count,
    int dist, int inverse, const double *tw_re, const double *tw_im);

/* The n / 2 twiddles of an @n-point FFT. */
void lspf_fft_twiddles (int n, double *tw_re, double *tw_im);

#endif /* LSPF_PATCH_H */
