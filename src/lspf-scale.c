/* gst-lspf: a discriminative scale filter (DSST)
 *
 * The colour histograms say where the target is but not how big it is: a
 * box shrunk into the target's most uniform part matches as well as the
 * whole (docs/accuracy.md).  So the size comes from a separate
 * one-dimensional correlation filter over scales, as in Danelljan et al.,
 * "Accurate Scale Estimation for Robust Visual Tracking" (BMVC 2014):
 * samples of the target at LSPF_SCALE_COUNT scales around the current one
 * are resized to one small model size, described by gradient-orientation
 * cell features, and the filter learnt over the scale axis (in the
 * Fourier domain of that axis) answers most strongly at the true scale.
 *
 * Everything is computed with +, -, *, / and sqrt, and integers where the
 * pixels are read, so the filter is equal on every machine and does not
 * depend on the DSP path.
 *
 * SPDX-License-Identifier: LGPL-2.1-or-later
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "lspf-scale.h"
#include "lspf-patch.h"

/* Model samples hold at most this many pixels (DSST's
 * scale_model_max_area), in cells of CELL x CELL pixels of ORIENT
 * gradient orientation bins. */
#define MODEL_AREA 512
#define CELL 4
#define ORIENT LSPF_CELL_ORIENT
/* The filter's regularisation and the width of its desired answer
 * (DSST: lambda 0.01, sigma = N / sqrt(33) / 4). */
#define LAMBDA 0.01
#define SIGMA_FACTOR 0.25

struct _LspfScaleFilter
{
  int tw, th;                   /* target at scale 1 */
  int mw, mh;                   /* model sample size, multiples of CELL */
  int dim;                      /* features per sample */
  int trained;
  double factor[LSPF_SCALE_COUNT];      /* STEP^(k - middle) */
  double ln_step;               /* ln STEP, for its fractional powers */
  double window[LSPF_SCALE_COUNT];      /* Hann over the scales */
  double g_re[LSPF_SCALE_COUNT], g_im[LSPF_SCALE_COUNT];
  double tw_re[LSPF_SCALE_COUNT], tw_im[LSPF_SCALE_COUNT];      /* twiddles */
  unsigned char tidx[LSPF_SCALE_COUNT][LSPF_SCALE_COUNT];       /* k i mod n */
  double den[LSPF_SCALE_COUNT];
  double *num_re, *num_im;      /* COUNT x dim, by scale */
  double *x;                    /* features, dim x COUNT */
  double *xf_re, *xf_im;        /* their DFT over the scales */
  int *patch;                   /* mw x mh resampled luma */
  double *col;                  /* one sample's features */
  LspfLumaSampler sampler;
  /* Where the samples in x / xf were taken (fresh: 0 where they are
   * not usable), so that an update at a detection's place and scale
   * reuses them. */
  int fresh;
  double at_cx, at_cy, at_scale;
};

#if LSPF_HAVE_V4D
/* dft_real's step over the features, four at a time: how many it did. */
LSPF_AVX static int
dft_step4 (const double *LSPF_RESTRICT xr, double c, double sn, int dim,
    double *LSPF_RESTRICT fr, double *LSPF_RESTRICT fi)
{
  const lspf_v4d vc = { c, c, c, c }, vs = { sn, sn, sn, sn };
  int l;

  for (l = 0; l + 3 < dim; l += 4) {
    lspf_v4d v, o;
    LSPF_V4_LOAD (v, xr + l);
    LSPF_V4_LOAD (o, fr + l);
    o = o + v * vc;
    LSPF_V4_STORE (fr + l, o);
    LSPF_V4_LOAD (o, fi + l);
    o = o - v * vs;
    LSPF_V4_STORE (fi + l, o);
  }
  return l;
}
#endif

/* The DFT over the scales (17 points: direct) of @dim real signals, @x
 * sample by sample, into @re / @im frequency by frequency: each
 * feature's sums are taken over the samples in order, over neighbouring
 * memory.  The twiddles mirror exactly, so X(n - k) = conj X(k) to the
 * last bit: the first half is summed, the rest copied. */
static void
dft_real (const LspfScaleFilter * s, const double *x, int dim, double *re,
    double *im)
{
  const int n = LSPF_SCALE_COUNT;
#if LSPF_HAVE_V4D
  const int avx = lspf_have_avx ();
#endif
  int k, i, l;

  memset (re, 0, sizeof (double) * dim * (n / 2 + 1));
  memset (im, 0, sizeof (double) * dim * (n / 2 + 1));
  for (k = 0; k <= n / 2; k++) {
    double *LSPF_RESTRICT fr = re + (size_t) k * dim;
    double *LSPF_RESTRICT fi = im + (size_t) k * dim;
    for (i = 0; i < n; i++) {
      const double *LSPF_RESTRICT xr = x + (size_t) i * dim;
      const double c = s->tw_re[s->tidx[k][i]], sn = s->tw_im[s->tidx[k][i]];
      l = 0;
#if LSPF_HAVE_V4D
      if (avx)
        l = dft_step4 (xr, c, sn, dim, fr, fi);
#endif
#if LSPF_HAVE_V2D
      {
        const lspf_v2d vc = { c, c }, vs = { sn, sn };
        for (; l + 1 < dim; l += 2) {
          lspf_v2d v = lspf_v2d_load (xr + l);
          lspf_v2d_store (fr + l, lspf_v2d_load (fr + l) + v * vc);
          lspf_v2d_store (fi + l, lspf_v2d_load (fi + l) - v * vs);
        }
      }
#endif
      for (; l < dim; l++) {
        fr[l] += xr[l] * c;
        fi[l] -= xr[l] * sn;
      }
    }
  }
  for (k = n / 2 + 1; k < n; k++) {
    const size_t o = (size_t) k * dim, m = (size_t) (n - k) * dim;
    memcpy (re + o, re + m, sizeof (double) * dim);
    for (l = 0; l < dim; l++)
      im[o + l] = -im[m + l];
  }
}

/* Whether the target is under the model's area, so sampled up
 * (model_size()): by exact area means then, since whole-pixel samples
 * would carry nothing more. */
static inline int
sampled_up (const LspfScaleFilter * s)
{
  return (double) s->tw * s->th < MODEL_AREA;
}

/* The features of the samples at scale @scale * factor[k] around
 * (@cx, @cy), Hann-windowed over k, into s->x (sample by sample), and
 * their DFT over k into s->xf_re/im (frequency by frequency). */
static int
samples (LspfScaleFilter * s, const LspfDspOps * ops, const LspfFrame * f,
    double cx, double cy, double scale)
{
  const int n = LSPF_SCALE_COUNT;
  double big = scale * s->factor[n - 1], small = scale * s->factor[0];
  double fx = s->tw * small / s->mw, fy = s->th * small / s->mh;
  int k, l;

  s->fresh = 0;
  /* Read every step-th pixel, a step no larger than a model pixel of the
   * smallest sample: the cost follows the model's size. */
  if (lspf_sampler_prepare (&s->sampler, ops, f, cx - s->tw * big * 0.5,
          cy - s->th * big * 0.5, cx + s->tw * big * 0.5,
          cy + s->th * big * 0.5, (int) floor (fx < fy ? fx : fy)) != LSPF_OK)
    return LSPF_ERROR_NO_MEMORY;
  for (k = 0; k < n; k++) {
    double pw = s->tw * scale * s->factor[k];
    double ph = s->th * scale * s->factor[k];
    if (sampled_up (s))
      lspf_sampler_patch_exact (&s->sampler, cx - pw * 0.5, cy - ph * 0.5,
          pw, ph, s->mw, s->mh, s->patch);
    else
      lspf_sampler_patch (&s->sampler, cx - pw * 0.5, cy - ph * 0.5, pw, ph,
          s->mw, s->mh, s->patch);
    lspf_cell_features (ops, s->patch, s->mw, s->mh, CELL, 0, s->col);
    for (l = 0; l < s->dim; l++)
      s->x[(size_t) k * s->dim + l] = s->col[l] * s->window[k];
  }

  dft_real (s, s->x, s->dim, s->xf_re, s->xf_im);
  s->fresh = 1;
  s->at_cx = cx;
  s->at_cy = cy;
  s->at_scale = scale;
  return LSPF_OK;
}

/* ---- the filter ---- */

/* ln x for x near 1 (the step): 2 atanh (z), z = (x - 1) / (x + 1), by
 * its series, + - * / only, so the same bits on every machine, as
 * everything after it. */
static double
ln_near_one (double x)
{
  double z = (x - 1.0) / (x + 1.0), t = z, sum = 0.0;
  int i;

  for (i = 1; i < 40; i += 2, t *= z * z)
    sum += t / i;
  return 2.0 * sum;
}

/* STEP^d, d the peak's offset from scale @arg between its neighbours:
 * the vertex of a parabola through the three answers (KCF's sub-pixel
 * peak).  The strongest of the 17 scales alone moves by whole steps of
 * 3 %: a slower change is learnt into the model before it adds up to
 * one, and the size stays behind for good. */
static double
peak_offset (const LspfScaleFilter * s, const double *ans, int arg)
{
  double a, b, c, curv, d;

  if (arg == 0 || arg == LSPF_SCALE_COUNT - 1)
    return 1.0;
  a = ans[arg - 1];
  b = ans[arg];
  c = ans[arg + 1];
  curv = a - 2.0 * b + c;
  if (!(curv < 0.0))
    return 1.0;
  /* b is the largest, so |d| <= 1/2; not so only where an answer is
   * not finite. */
  d = 0.5 * (a - c) / curv;
  if (!(d >= -0.5 && d <= 0.5))
    return 1.0;
  return d < 0.0 ? lspf_exp_neg (-d * s->ln_step)
      : 1.0 / lspf_exp_neg (d * s->ln_step);
}

LspfScaleFilter *
lspf_scale_new (void)
{
  LspfScaleFilter *s = calloc (1, sizeof (LspfScaleFilter));
  const int n = LSPF_SCALE_COUNT;
  double sigma = n / sqrt (33.0) * SIGMA_FACTOR;
  int k, mid = n / 2;

  if (!s)
    return NULL;
  s->ln_step = ln_near_one (LSPF_SCALE_STEP);
  for (k = 0; k < n; k++) {
    int i;
    for (i = 0; i < n; i++)
      s->tidx[k][i] = (unsigned char) ((k * i) % n);
  }
  for (k = 0; k < n; k++) {
    int d = k - mid, i;
    double f = 1.0, g;
    for (i = 0; i < (d < 0 ? -d : d); i++)
      f = d < 0 ? f / LSPF_SCALE_STEP : f * LSPF_SCALE_STEP;
    s->factor[k] = f;
    /* The second half mirrors the first exactly (the reduction to an
     * octant rounds the two sides differently), so the transform of real
     * samples is conjugate-symmetric to the last bit: half of it is
     * computed (samples()). */
    if (k <= n / 2) {
      lspf_sincos_turn (k, n, &s->tw_im[k], &s->tw_re[k]);
    } else {
      s->tw_re[k] = s->tw_re[n - k];
      s->tw_im[k] = -s->tw_im[n - k];
    }
    /* Hann window (MATLAB's hann (n): zero-free, n + 1 points). */
    {
      double sn, cs;
      lspf_sincos_turn (k + 1, n + 1, &sn, &cs);
      s->window[k] = 0.5 * (1.0 - cs);
    }
    g = lspf_exp_neg (0.5 * d * d / (sigma * sigma));
    s->g_re[k] = g;             /* transformed below */
  }
  {
    double gr[LSPF_SCALE_COUNT];
    memcpy (gr, s->g_re, sizeof (gr));
    dft_real (s, gr, 1, s->g_re, s->g_im);
  }
  return s;
}

void
lspf_scale_share_luma (LspfScaleFilter * s, LspfLumaCache * cache)
{
  s->sampler.cache = cache;
}

void
lspf_scale_free (LspfScaleFilter * s)
{
  if (!s)
    return;
  free (s->num_re);
  free (s->num_im);
  free (s->x);
  free (s->xf_re);
  free (s->xf_im);
  free (s->patch);
  free (s->col);
  lspf_sampler_clear (&s->sampler);
  free (s);
}

static int
clampi (int v, int lo, int hi)
{
  return v < lo ? lo : (v > hi ? hi : v);
}

/* Model size for a @tw x @th target: about MODEL_AREA pixels, the
 * target's aspect, whole cells, at least 2 x 2 cells.  DSST keeps a
 * smaller target at its own size; but then, under about 33 pixels a
 * side, a scale step (3 %) moves its sample's borders by less than a
 * pixel, and the 17 samples hardly differ: the filter holds the first
 * size however the target grows (docs/accuracy.md, "The scale filter on
 * small targets").  Such a target is sampled up to the model's size by
 * exact area means (samples()), which see the steps. */
static void
model_size (int tw, int th, int *mw, int *mh)
{
  double k, area = (double) tw * th;

  k = sqrt (MODEL_AREA / (area >= 1.0 ? area : 1.0));
  *mw = (int) floor (tw * k / CELL + 0.5) * CELL;
  *mh = (int) floor (th * k / CELL + 0.5) * CELL;
  *mw = clampi (*mw, 2 * CELL, MODEL_AREA / (2 * CELL));
  *mh = clampi (*mh, 2 * CELL, MODEL_AREA / (2 * CELL));
  while (*mw * *mh > MODEL_AREA + 2 * CELL * CELL * 16) {
    if (*mw > *mh)
      *mw -= CELL;
    else
      *mh -= CELL;
  }
}

int
lspf_scale_init (LspfScaleFilter * s, const LspfDspOps * ops,
    const LspfFrame * frame, double cx, double cy, int tw, int th,
    double scale)
{
  int mw, mh, dim;
  size_t nd;

  model_size (tw, th, &mw, &mh);
  dim = (mw / CELL) * (mh / CELL) * ORIENT;
  nd = (size_t) dim * LSPF_SCALE_COUNT;
  if (dim != s->dim || mw != s->mw || mh != s->mh) {
    double *a = malloc (sizeof (double) * nd);
    double *b = malloc (sizeof (double) * nd);
    double *c = malloc (sizeof (double) * nd);
    double *d = malloc (sizeof (double) * nd);
    double *e = malloc (sizeof (double) * nd);
    int *p = malloc (sizeof (int) * mw * mh);
    double *q = malloc (sizeof (double) * dim);
    if (!a || !b || !c || !d || !e || !p || !q) {
      free (q);
      free (a);
      free (b);
      free (c);
      free (d);
      free (e);
      free (p);
      return LSPF_ERROR_NO_MEMORY;
    }
    free (s->num_re);
    free (s->num_im);
    free (s->x);
    free (s->xf_re);
    free (s->xf_im);
    free (s->patch);
    free (s->col);
    s->col = q;
    s->num_re = a;
    s->num_im = b;
    s->x = c;
    s->xf_re = d;
    s->xf_im = e;
    s->patch = p;
  }
  s->tw = tw;
  s->th = th;
  s->mw = mw;
  s->mh = mh;
  s->dim = dim;
  s->trained = 0;
  lspf_scale_update (s, ops, frame, cx, cy, scale, 1.0);
  return s->trained ? LSPF_OK : LSPF_ERROR_NO_MEMORY;
}

void
lspf_scale_sample (LspfScaleFilter * s, const LspfDspOps * ops,
    const LspfFrame * frame, double cx, double cy, double scale)
{
  if (s->dim > 0)
    samples (s, ops, frame, cx, cy, scale);
}

int
lspf_scale_sampled (const LspfScaleFilter * s, double cx, double cy,
    double scale)
{
  return s->fresh && s->at_cx == cx && s->at_cy == cy && s->at_scale == scale;
}

void
lspf_scale_update (LspfScaleFilter * s, const LspfDspOps * ops,
    const LspfFrame * frame, double cx, double cy, double scale, double rate)
{
  const int n = LSPF_SCALE_COUNT;
  int k, l;

  if (s->dim == 0)
    return;
  /* frame NULL: the samples of the last detection, if it was here. */
  if (!frame) {
    if (!lspf_scale_sampled (s, cx, cy, scale))
      return;
  } else if (samples (s, ops, frame, cx, cy, scale) != LSPF_OK) {
    return;
  }
  if (!s->trained) {
    /* Nothing learnt to blend with (and the buffers hold garbage). */
    memset (s->num_re, 0, sizeof (double) * s->dim * n);
    memset (s->num_im, 0, sizeof (double) * s->dim * n);
    memset (s->den, 0, sizeof (s->den));
    rate = 1.0;
  }
  for (k = 0; k < n; k++) {
    double den = 0.0;
    for (l = 0; l < s->dim; l++) {
      size_t o = (size_t) k * s->dim + l;
      double xr = s->xf_re[o], xi = s->xf_im[o];
      /* num = G conj(X), den = sum |X|^2 */
      double nr = s->g_re[k] * xr + s->g_im[k] * xi;
      double ni = s->g_im[k] * xr - s->g_re[k] * xi;
      s->num_re[o] = (1.0 - rate) * s->num_re[o] + rate * nr;
      s->num_im[o] = (1.0 - rate) * s->num_im[o] + rate * ni;
      den += xr * xr + xi * xi;
    }
    s->den[k] = (1.0 - rate) * s->den[k] + rate * den;
  }
  s->trained = 1;
}

double
lspf_scale_detect (LspfScaleFilter * s, const LspfDspOps * ops,
    const LspfFrame * frame, double cx, double cy, double scale)
{
  const int n = LSPF_SCALE_COUNT;
  double yr[LSPF_SCALE_COUNT], yi[LSPF_SCALE_COUNT], ans[LSPF_SCALE_COUNT];
  double best = 0.0;
  int k, l, i, arg = n / 2;

  s->fresh = 0;
  if (!s->trained || samples (s, ops, frame, cx, cy, scale) != LSPF_OK)
    return scale;
  /* Y = sum_l num_l X_l / (den + lambda), answer = real (IDFT (Y)). */
  for (k = 0; k < n; k++) {
    double re = 0.0, im = 0.0, d = s->den[k] + LAMBDA;
    for (l = 0; l < s->dim; l++) {
      size_t o = (size_t) k * s->dim + l;
      re += s->num_re[o] * s->xf_re[o] - s->num_im[o] * s->xf_im[o];
      im += s->num_re[o] * s->xf_im[o] + s->num_im[o] * s->xf_re[o];
    }
    yr[k] = re / d;
    yi[k] = im / d;
  }
  for (i = 0; i < n; i++) {
    double v = 0.0;
    for (k = 0; k < n; k++) {
      int t = s->tidx[k][i];
      v += yr[k] * s->tw_re[t] - yi[k] * s->tw_im[t];
    }
    ans[i] = v;
    if (i == 0 || v > best) {
      best = v;
      arg = i;
    }
  }
  return scale * s->factor[arg] * peak_offset (s, ans, arg);
}
