/* gst-lspf: the template term, a discriminative correlation filter
 *
 * Colour histograms tell the target from its background but not from a
 * look-alike of the same colours (another player of the same team), nor a
 * grey target from grey surroundings.  The layout of its gradients does:
 * a multi-channel linear correlation filter (Bolme et al. 2010; Danelljan
 * et al. 2014) learnt on gradient-orientation cells and grey, answering
 * every place of a window around the last estimate at once through the
 * FFT.  The particles' scores blend its answer with the colour match, as
 * Staple (Bertinetto et al., CVPR 2016) blends its filter and colour
 * scores.
 *
 * The cells' orientations are signed by default (template_signed), over
 * 360 degrees: the contrast-sensitive half of Felzenszwalb et al.'s HOG
 * (TPAMI 2010), which DSST, Staple and CSRT read.  A bright target on
 * dark and a dark one on bright then differ, as do an edge's two sides.
 *
 * The window is a square of side sqrt((w + p) (h + p)), p = (w + h) / 2
 * (Staple's), resampled to GRID x GRID cells of CELL x CELL pixels; the
 * desired answer is a Gaussian of sqrt(w h) / 16 (KCF's
 * output_sigma_factor) centred on the target.
 *
 * SPDX-License-Identifier: LGPL-2.1-or-later
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "lspf-template.h"
#include "lspf-patch.h"

#define GRID 32
#define CELL 4
#define SIDE (GRID * CELL)
/* Room for the most feature channels: signed orientations and grey. */
#define CHANNELS LSPF_CELL_MAX_CHANNELS
#define NC (GRID * GRID)
#define LAMBDA 0.01
#define SIGMA_FACTOR (1.0 / 16.0)
/* Bolme et al. 2010 (MOSSE), sec. 3.5: the sidelobe is the answer outside
 * an 11 x 11 window around the peak. */
#define PSR_HALF 5

struct _LspfTemplate
{
  int features;                 /* LspfCellFlags of the cells */
  int trained;
  double cs;                    /* frame pixels per cell of the window */
  double wcx, wcy;              /* window centre of the last detection */
  double num_re[CHANNELS][NC], num_im[CHANNELS][NC];
  double den[NC];
  double y_re[NC], y_im[NC];    /* FFT of the desired answer */
  double win2[NC];              /* Hann window over the plane */
  /* the frequencies k with their mirrors m = -k, k <= m, in k's order:
   * the 4 that are their own and half the others */
  unsigned short pair_k[NC / 2 + 2], pair_m[NC / 2 + 2];
  int n_pairs;
  double x[CHANNELS * NC];      /* features, then their FFT in place */
  double xi[CHANNELS * NC];
  double resp[NC];              /* the last answer, circular */
  double psr;                   /* its peak-to-sidelobe ratio */
  int sampled;                  /* x, xi hold the window's features: */
  double scx, scy, sw, sh;      /* that window's centre and box */
  double tw_re[GRID / 2], tw_im[GRID / 2];
  int patch[SIDE * SIDE];
  double label_sigma;           /* of the answer, in cells */
  LspfLumaSampler sampler;
};

LspfTemplate *
lspf_template_new (void)
{
  LspfTemplate *f = calloc (1, sizeof (LspfTemplate));
  double win[GRID];             /* over a side */
  int i, j;

  if (!f)
    return NULL;
  lspf_fft_twiddles (GRID, f->tw_re, f->tw_im);
  for (i = 0; i < GRID; i++) {
    double sn, cs;
    lspf_sincos_turn (i, GRID, &sn, &cs);
    win[i] = 0.5 * (1.0 - cs);
  }
  for (j = 0; j < GRID; j++)
    for (i = 0; i < GRID; i++) {
      int k = j * GRID + i, m = ((GRID - j) % GRID) * GRID + (GRID - i) % GRID;
      f->win2[k] = win[i] * win[j];
      if (m >= k) {
        f->pair_k[f->n_pairs] = (unsigned short) k;
        f->pair_m[f->n_pairs++] = (unsigned short) m;
      }
    }
  return f;
}

void
lspf_template_free (LspfTemplate * f)
{
  if (!f)
    return;
  lspf_sampler_clear (&f->sampler);
  free (f);
}

void
lspf_template_share_luma (LspfTemplate * f, LspfLumaCache * cache)
{
  f->sampler.cache = cache;
}

#if LSPF_HAVE_V2D
#if GRID % 2
#error "transpose() moves 2 x 2 blocks: GRID must be even"
#endif
#if defined(__clang__)
#define V2_LO(a, b) __builtin_shufflevector (a, b, 0, 2)
#define V2_HI(a, b) __builtin_shufflevector (a, b, 1, 3)
#else
typedef long long v2i __attribute__ ((vector_size (16)));
#define V2_LO(a, b) __builtin_shuffle (a, b, (v2i) { 0, 2 })
#define V2_HI(a, b) __builtin_shuffle (a, b, (v2i) { 1, 3 })
#endif

/* The 2 x 2 block at row @j, column @i of @a, transposed: its columns
 * as @lo and @hi. */
static inline void
block_t (const double *a, int j, int i, lspf_v2d * lo, lspf_v2d * hi)
{
  lspf_v2d r0 = lspf_v2d_load (a + j * GRID + i);
  lspf_v2d r1 = lspf_v2d_load (a + (j + 1) * GRID + i);

  *lo = V2_LO (r0, r1);
  *hi = V2_HI (r0, r1);
}
#endif

/* Transposes the GRID x GRID plane @a in place. */
static void
transpose (double *a)
{
  int i, j;

#if LSPF_HAVE_V2D
  /* In 2 x 2 blocks (GRID is even), each pair of blocks across the
   * diagonal swapped transposed: the same values moved, with half the
   * loads and stores. */
  for (j = 0; j < GRID; j += 2) {
    lspf_v2d lo, hi, plo, phi;
    block_t (a, j, j, &lo, &hi);
    lspf_v2d_store (a + j * GRID + j, lo);
    lspf_v2d_store (a + (j + 1) * GRID + j, hi);
    for (i = j + 2; i < GRID; i += 2) {
      block_t (a, j, i, &lo, &hi);
      block_t (a, i, j, &plo, &phi);
      lspf_v2d_store (a + i * GRID + j, lo);
      lspf_v2d_store (a + (i + 1) * GRID + j, hi);
      lspf_v2d_store (a + j * GRID + i, plo);
      lspf_v2d_store (a + (j + 1) * GRID + i, phi);
    }
  }
#else
  for (j = 0; j < GRID; j++)
    for (i = j + 1; i < GRID; i++) {
      double t = a[j * GRID + i];
      a[j * GRID + i] = a[i * GRID + j];
      a[i * GRID + j] = t;
    }
#endif
}

/* 2-D FFT of a GRID x GRID plane. */
static void
fft2 (LspfTemplate * f, double *re, double *im, int inverse, int real)
{
  /* The rows, then the columns, all 32 of each at once; the rows as the
   * columns of the transposed plane, where neighbouring transforms lie
   * side by side.  @real: @im is zero, its own transpose. */
  transpose (re);
  if (!real)
    transpose (im);
  lspf_fft_many (re, im, GRID, GRID, GRID, 1, inverse, f->tw_re, f->tw_im);
  transpose (re);
  transpose (im);
  lspf_fft_many (re, im, GRID, GRID, GRID, 1, inverse, f->tw_re, f->tw_im);
}

static double
window_side (double w, double h)
{
  double p = (w + h) * 0.5;
  return sqrt ((w + p) * (h + p));
}

/* Windowed features of the window around (@cx, @cy), FFT'd in f->x/xi. */
static int
features (LspfTemplate * f, const LspfDspOps * ops, const LspfFrame * frame,
    double cx, double cy, double w, double h)
{
  double side = window_side (w, h), left = cx - side * 0.5,
      top = cy - side * 0.5;
  const int nch = lspf_cell_channels (f->features);
  int c, i, k, ret;

  f->cs = side / GRID;
  f->sampled = 0;
  ret = lspf_sampler_prepare (&f->sampler, ops, frame, left, top,
      left + side, top + side, (int) floor (side / SIDE));
  if (ret != LSPF_OK)
    return ret;
  lspf_sampler_patch (&f->sampler, left, top, side, side, SIDE, SIDE,
      f->patch);
  lspf_cell_features (ops, f->patch, SIDE, SIDE, CELL, f->features, f->x);
  for (c = 0; c < nch; c++) {
    double *LSPF_RESTRICT re = f->x + c * NC;
    const double *LSPF_RESTRICT w2 = f->win2;
#if LSPF_HAVE_V2D
    /* two at a time: NC is even (GRID is) */
    for (k = 0; k < NC; k += 2)
      lspf_v2d_store (re + k, lspf_v2d_load (re + k) * lspf_v2d_load (w2 +
              k));
#else
    for (k = 0; k < NC; k++)
      re[k] *= w2[k];
#endif
  }
  /* Two real channels a, b in one complex transform Z of a + i b, then
   * split by symmetry: A(k) = (Z(k) + conj Z(-k)) / 2,
   * B(k) = (Z(k) - conj Z(-k)) / 2i.  One transform for two channels. */
  for (c = 0; c + 1 < nch; c += 2) {
    double *ar = f->x + c * NC, *ai = f->xi + c * NC;
    double *br = f->x + (c + 1) * NC, *bi = f->xi + (c + 1) * NC;
    double zr[NC], zi[NC];
    memcpy (zr, ar, sizeof (zr));
    memcpy (zi, br, sizeof (zi));
    fft2 (f, zr, zi, 0, 0);
    /* Each frequency k with its mirror m = -k at once: the sums are the
     * same both ways round and the differences the same but for their
     * signs (IEEE addition commutes and rounds symmetrically). */
    for (i = 0; i < f->n_pairs; i++) {
      int m = f->pair_m[i];
      double s_r, s_i, d_r, d_i;
      k = f->pair_k[i];
      s_r = (zr[k] + zr[m]) * 0.5;
      s_i = (zi[k] + zi[m]) * 0.5;
      d_r = (zr[m] - zr[k]) * 0.5;
      d_i = (zi[k] - zi[m]) * 0.5;
      /* the mirror first: k = m (four points) keeps the +0 of k */
      ar[m] = ar[k] = s_r;
      ai[m] = -d_i;
      ai[k] = d_i;
      br[m] = br[k] = s_i;
      bi[m] = -d_r;
      bi[k] = d_r;
    }
  }
  if (c < nch) {
    double *re = f->x + c * NC, *im = f->xi + c * NC;
    memset (im, 0, sizeof (double) * NC);
    fft2 (f, re, im, 0, 1);
  }
  f->sampled = 1;
  f->scx = cx;
  f->scy = cy;
  f->sw = w;
  f->sh = h;
  return LSPF_OK;
}

/* The desired answer for a @w x @h target, FFT'd: a Gaussian at the
 * origin (circularly). */
static void
make_label (LspfTemplate * f, double w, double h)
{
  double sigma = sqrt (w * h) * SIGMA_FACTOR / f->cs;
  int i, j;

  if (sigma < 0.5)
    sigma = 0.5;
  f->label_sigma = sigma;
  for (j = 0; j < GRID; j++) {
    int dy = j < GRID / 2 ? j : j - GRID;
    for (i = 0; i < GRID; i++) {
      int dx = i < GRID / 2 ? i : i - GRID;
      f->y_re[j * GRID + i] =
          lspf_exp_neg (0.5 * (dx * dx + dy * dy) / (sigma * sigma));
      f->y_im[j * GRID + i] = 0.0;
    }
  }
  fft2 (f, f->y_re, f->y_im, 0, 1);
}

int
lspf_template_init (LspfTemplate * f, const LspfDspOps * ops,
    const LspfFrame * frame, double cx, double cy, double w, double h,
    int signed_orient)
{
  int ret;

  f->trained = 0;
  f->features = LSPF_CELL_GREY | (signed_orient ? LSPF_CELL_SIGNED : 0);
  ret = features (f, ops, frame, cx, cy, w, h);
  if (ret != LSPF_OK)
    return ret;
  make_label (f, w, h);
  lspf_template_update (f, ops, NULL, cx, cy, w, h, 1.0);
  return LSPF_OK;
}

#if LSPF_HAVE_V4D
/* learn's loop over the frequencies of one channel, four at a time:
 * how many it did. */
LSPF_AVX static int
learn4 (const double *LSPF_RESTRICT xr, const double *LSPF_RESTRICT xc,
    const double *LSPF_RESTRICT yr, const double *LSPF_RESTRICT yi,
    double *LSPF_RESTRICT nre, double *LSPF_RESTRICT nim,
    double *LSPF_RESTRICT dn, double rate)
{
  const lspf_v4d keep = { 1.0 - rate, 1.0 - rate, 1.0 - rate, 1.0 - rate };
  const lspf_v4d r = { rate, rate, rate, rate };
  int k;

  for (k = 0; k + 3 < NC; k += 4) {
    lspf_v4d a, b, gr, gi, nr, ni, o;
    LSPF_V4_LOAD (a, xr + k);
    LSPF_V4_LOAD (b, xc + k);
    LSPF_V4_LOAD (gr, yr + k);
    LSPF_V4_LOAD (gi, yi + k);
    nr = gr * a + gi * b;
    ni = gi * a - gr * b;
    LSPF_V4_LOAD (o, nre + k);
    o = keep * o + r * nr;
    LSPF_V4_STORE (nre + k, o);
    LSPF_V4_LOAD (o, nim + k);
    o = keep * o + r * ni;
    LSPF_V4_STORE (nim + k, o);
    LSPF_V4_LOAD (o, dn + k);
    o = o + (a * a + b * b);
    LSPF_V4_STORE (dn + k, o);
  }
  return k;
}
#endif

/* Learns the FFT'd features @x, @xi at @rate.  Channel by channel, so
 * that each loop runs over neighbouring memory; each frequency's sum over
 * the channels is still taken in channel order. */
static void
learn (LspfTemplate * f, const double *x, const double *xi, double rate)
{
  const int nch = lspf_cell_channels (f->features);
#if LSPF_HAVE_V4D
  const int avx = lspf_have_avx ();
#endif
  double den[NC];
  int c, k;

  if (!f->trained)
    rate = 1.0;
  memset (den, 0, sizeof (den));
  for (c = 0; c < nch; c++) {
    const double *LSPF_RESTRICT xr = x + c * NC;
    const double *LSPF_RESTRICT xc = xi + c * NC;
    const double *LSPF_RESTRICT yr = f->y_re, *LSPF_RESTRICT yi = f->y_im;
    double *LSPF_RESTRICT nre = f->num_re[c], *LSPF_RESTRICT nim =
        f->num_im[c];
    double *LSPF_RESTRICT dn = den;
    k = 0;
#if LSPF_HAVE_V4D
    if (avx)
      k = learn4 (xr, xc, yr, yi, nre, nim, dn, rate);
#endif
#if LSPF_HAVE_V2D
    {
      const lspf_v2d keep = { 1.0 - rate, 1.0 - rate }, r = { rate, rate };
      for (; k + 1 < NC; k += 2) {
        lspf_v2d a = lspf_v2d_load (xr + k), b = lspf_v2d_load (xc + k);
        lspf_v2d gr = lspf_v2d_load (yr + k), gi = lspf_v2d_load (yi + k);
        lspf_v2d nr = gr * a + gi * b, ni = gi * a - gr * b;
        lspf_v2d_store (nre + k, keep * lspf_v2d_load (nre + k) + r * nr);
        lspf_v2d_store (nim + k, keep * lspf_v2d_load (nim + k) + r * ni);
        lspf_v2d_store (dn + k, lspf_v2d_load (dn + k) + (a * a + b * b));
      }
    }
#endif
    for (; k < NC; k++) {
      /* num = Y conj(X), den = sum |X|^2 */
      double nr = yr[k] * xr[k] + yi[k] * xc[k];
      double ni = yi[k] * xr[k] - yr[k] * xc[k];
      nre[k] = (1.0 - rate) * nre[k] + rate * nr;
      nim[k] = (1.0 - rate) * nim[k] + rate * ni;
      dn[k] += xr[k] * xr[k] + xc[k] * xc[k];
    }
  }
  for (k = 0; k < NC; k++)
    f->den[k] = (1.0 - rate) * f->den[k] + rate * den[k];
  f->trained = 1;
}

void
lspf_template_update (LspfTemplate * f, const LspfDspOps * ops,
    const LspfFrame * frame, double cx, double cy, double w, double h,
    double rate)
{
  /* frame NULL: the features of the window are made already. */
  if (frame && features (f, ops, frame, cx, cy, w, h) != LSPF_OK)
    return;
  learn (f, f->x, f->xi, rate);
}

void
lspf_template_update_from (LspfTemplate * f, const LspfTemplate * src,
    double rate)
{
  if (src->features == f->features)
    learn (f, src->x, src->xi, rate);
}


/* Bolme's peak-to-sidelobe ratio of the answer @r: (peak - mean) / std
 * of the sidelobe, the answer outside the (circular) 11 x 11 window around
 * the peak.  0 for a flat answer. */
static double
psr (const double *r)
{
  double sum = 0.0, sum2 = 0.0, mean, var;
  int k, best = 0, n = 0;

  for (k = 1; k < NC; k++)
    if (r[k] > r[best])
      best = k;
  for (k = 0; k < NC; k++) {
    int di = abs (k % GRID - best % GRID), dj = abs (k / GRID - best / GRID);
    if (di > GRID / 2)
      di = GRID - di;
    if (dj > GRID / 2)
      dj = GRID - dj;
    if (di <= PSR_HALF && dj <= PSR_HALF)
      continue;
    sum += r[k];
    sum2 += r[k] * r[k];
    n++;
  }
  mean = sum / n;
  var = sum2 / n - mean * mean;
  if (!(var > 1e-24))
    return 0.0;
  return (r[best] - mean) / sqrt (var);
}

#if LSPF_HAVE_V4D
/* answer's sum over one channel, four frequencies at a time. */
LSPF_AVX static void
answer4 (const double *LSPF_RESTRICT nre, const double *LSPF_RESTRICT nim,
    const double *LSPF_RESTRICT xr, const double *LSPF_RESTRICT xc,
    double *LSPF_RESTRICT re, double *LSPF_RESTRICT im)
{
  int k;

  for (k = 0; k + 3 < NC; k += 4) {
    lspf_v4d a, b, p, q, o;
    LSPF_V4_LOAD (a, nre + k);
    LSPF_V4_LOAD (b, nim + k);
    LSPF_V4_LOAD (p, xr + k);
    LSPF_V4_LOAD (q, xc + k);
    LSPF_V4_LOAD (o, re + k);
    o += a * p - b * q;
    LSPF_V4_STORE (re + k, o);
    LSPF_V4_LOAD (o, im + k);
    o += a * q + b * p;
    LSPF_V4_STORE (im + k, o);
  }
}
#endif

/* The answer of @f's filter to the FFT'd features @x, @xi of a window
 * centred on (@cx, @cy), @cs frame pixels a cell. */
static void
answer (LspfTemplate * f, const double *x, const double *xi, double cx,
    double cy, double cs)
{
  const int nch = lspf_cell_channels (f->features);
#if LSPF_HAVE_V4D
  const int avx = lspf_have_avx ();
#endif
  double re[NC], im[NC];
  int c, k;

  f->wcx = cx;
  f->wcy = cy;
  f->cs = cs;
  /* Y = sum_c num_c X_c / (den + lambda), channel by channel over
   * neighbouring memory, each frequency's sum in channel order. */
  memset (re, 0, sizeof (re));
  memset (im, 0, sizeof (im));
  for (c = 0; c < nch; c++) {
    const double *nre = f->num_re[c], *nim = f->num_im[c];
    const double *xr = x + c * NC, *xc = xi + c * NC;
#if LSPF_HAVE_V4D
    if (avx) {
      answer4 (nre, nim, xr, xc, re, im);
      continue;
    }
#endif
    for (k = 0; k < NC; k++) {
      re[k] += nre[k] * xr[k] - nim[k] * xc[k];
      im[k] += nre[k] * xc[k] + nim[k] * xr[k];
    }
  }
  for (k = 0; k < NC; k++) {
    double d = f->den[k] + LAMBDA;
    re[k] /= d;
    im[k] /= d;
  }
  fft2 (f, re, im, 1, 0);
  for (k = 0; k < NC; k++)
    f->resp[k] = re[k] / NC;
  f->psr = psr (f->resp);
}

/* No answer yet, in the window centred on (@cx, @cy). */
static void
clear_answer (LspfTemplate * f, double cx, double cy)
{
  memset (f->resp, 0, sizeof (f->resp));
  f->psr = 0.0;
  f->wcx = cx;
  f->wcy = cy;
}

int
lspf_template_detect (LspfTemplate * f, const LspfDspOps * ops,
    const LspfFrame * frame, double cx, double cy, double w, double h)
{
  int ret;

  clear_answer (f, cx, cy);
  if (!f->trained)
    return LSPF_ERROR_NO_TARGET;
  ret = features (f, ops, frame, cx, cy, w, h);
  if (ret != LSPF_OK)
    return ret;
  answer (f, f->x, f->xi, cx, cy, f->cs);
  return LSPF_OK;
}

void
lspf_template_detect_from (LspfTemplate * f, const LspfTemplate * src)
{
  clear_answer (f, src->scx, src->scy);
  if (!f->trained || !src->sampled || src->features != f->features)
    return;
  answer (f, src->x, src->xi, src->scx, src->scy, src->cs);
}

int
lspf_template_sampled (const LspfTemplate * f, double cx, double cy,
    double w, double h)
{
  return f->sampled && f->scx == cx && f->scy == cy && f->sw == w
      && f->sh == h;
}

/* The answer at cell offset (i, j) from the window centre, circular. */
static double
resp_at (const LspfTemplate * f, int i, int j)
{
  i = ((i % GRID) + GRID) % GRID;
  j = ((j % GRID) + GRID) % GRID;
  return f->resp[j * GRID + i];
}

double
lspf_template_at (const LspfTemplate * f, double x, double y)
{
  double u = (x - f->wcx) / f->cs, v = (y - f->wcy) / f->cs, a, b, r;
  int i, j;

  /* Beyond half the window the answer wraps around: not a place. */
  if (!(f->cs > 0.0) || !(fabs (u) < GRID / 2 - 1) || !(fabs (v) < GRID / 2
          - 1))
    return 0.0;
  i = (int) floor (u);
  j = (int) floor (v);
  a = u - i;
  b = v - j;
  r = (1.0 - a) * (1.0 - b) * resp_at (f, i, j) + a * (1.0 - b) *
      resp_at (f, i + 1, j) + (1.0 - a) * b * resp_at (f, i, j + 1) +
      a * b * resp_at (f, i + 1, j + 1);
  return r < 0.0 ? 0.0 : (r > 1.0 ? 1.0 : r);
}

double
lspf_template_peak (const LspfTemplate * f, double *x, double *y)
{
  int k, best = 0;

  for (k = 1; k < NC; k++)
    if (f->resp[k] > f->resp[best])
      best = k;
  {
    int i = best % GRID, j = best / GRID;
    if (i >= GRID / 2)
      i -= GRID;
    if (j >= GRID / 2)
      j -= GRID;
    *x = f->wcx + i * f->cs;
    *y = f->wcy + j * f->cs;
  }
  return f->resp[best];
}

double
lspf_template_psr (const LspfTemplate * f)
{
  return f->psr;
}
