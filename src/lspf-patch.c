/* gst-lspf: resampled luma patches and transforms
 *
 * What the correlation filters (the scale filter, lspf-scale.c, and the
 * template term, lspf-template.c) read of a frame.  Pixels are read as
 * integers and everything after is +, -, *, / and sqrt, so the filters
 * give the same answers on every machine and with every DSP path.
 *
 * SPDX-License-Identifier: LGPL-2.1-or-later
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "lspf-patch.h"

/* ---- trigonometry and the FFT ---- */

static int avx_off;             /* set by tests only, before any use */

int
lspf_have_avx (void)
{
#if LSPF_HAVE_V4D
  return !avx_off && __builtin_cpu_supports ("avx");
#else
  return 0;
#endif
}

void
lspf_use_avx (int on)
{
  avx_off = !on;
}

void
lspf_sincos_turn (int k, int n, double *s, double *c)
{
  static const double pi = 3.14159265358979323846;
  int kk, oct, i;
  double x, x2, sn, cs, t, tmp;

  /* Eighths of a turn are exact: reduce to [0, pi/4) by octant
   * symmetries, odd octants mirrored. */
  kk = (int) ((((int64_t) k % n) + n) % n) * 8;
  oct = kk / n;
  x = (double) (kk - oct * n) / n;
  if (oct & 1)
    x = 1.0 - x;
  x *= pi / 4.0;
  x2 = x * x;
  /* Taylor series to degree 19 and 18: below 1e-17 on [0, pi/4]. */
  sn = 0.0;
  t = x;
  for (i = 1; i <= 19; i += 2) {
    sn += t;
    t = -t * x2 / ((i + 1) * (i + 2));
  }
  cs = 0.0;
  t = 1.0;
  for (i = 0; i <= 18; i += 2) {
    cs += t;
    t = -t * x2 / ((i + 1) * (i + 2));
  }
  switch (oct) {
    case 0:
      break;
    case 1:                    /* pi/2 - x */
      tmp = sn;
      sn = cs;
      cs = tmp;
      break;
    case 2:                    /* pi/2 + x */
      tmp = sn;
      sn = cs;
      cs = -tmp;
      break;
    case 3:                    /* pi - x */
      cs = -cs;
      break;
    case 4:                    /* pi + x */
      sn = -sn;
      cs = -cs;
      break;
    case 5:                    /* 3pi/2 - x */
      tmp = sn;
      sn = -cs;
      cs = -tmp;
      break;
    case 6:                    /* 3pi/2 + x */
      tmp = sn;
      sn = -cs;
      cs = tmp;
      break;
    default:                   /* 2pi - x */
      sn = -sn;
      break;
  }
  *s = sn;
  *c = cs;
}

void
lspf_fft_twiddles (int n, double *tw_re, double *tw_im)
{
  int k;

  for (k = 0; k < n / 2; k++) {
    lspf_sincos_turn (k, n, &tw_im[k], &tw_re[k]);
    tw_im[k] = -tw_im[k];       /* e^{-2 pi i k / n} */
  }
}

/* One butterfly: b = a - w b, a = a + w b (the order of the
 * operations is the transforms' definition: every form below keeps it). */
#define BUTTERFLY(T, ra, ia, rb, ib, wr, wi) do {                       \
    T xr_ = (rb) * (wr) - (ib) * (wi), xi_ = (rb) * (wi) + (ib) * (wr); \
    (rb) = (ra) - xr_;                                                  \
    (ib) = (ia) - xi_;                                                  \
    (ra) = (ra) + xr_;                                                  \
    (ia) = (ia) + xi_;                                                  \
  } while (0)

typedef struct
{
  double r, i;
} Twiddle;

/* fused_stages' step on the transforms m.. of the vector type T (loads
 * and stores LD (v, p) and ST (p, v); twiddles a_*, b_*, c_*): the two
 * stages' butterflies on each of the four points. */
#define FUSED_STEP(T, LD, ST) do {                                      \
    T x0, y0, x1, y1, x2, y2, x3, y3;                                   \
    LD (x0, r0 + m);                                                    \
    LD (y0, i0 + m);                                                    \
    LD (x1, r1 + m);                                                    \
    LD (y1, i1 + m);                                                    \
    LD (x2, r2 + m);                                                    \
    LD (y2, i2 + m);                                                    \
    LD (x3, r3 + m);                                                    \
    LD (y3, i3 + m);                                                    \
    BUTTERFLY (T, x0, y0, x1, y1, a_r, a_i);                            \
    BUTTERFLY (T, x2, y2, x3, y3, a_r, a_i);                            \
    BUTTERFLY (T, x0, y0, x2, y2, b_r, b_i);                            \
    BUTTERFLY (T, x1, y1, x3, y3, c_r, c_i);                            \
    ST (r0 + m, x0);                                                    \
    ST (i0 + m, y0);                                                    \
    ST (r1 + m, x1);                                                    \
    ST (i1 + m, y1);                                                    \
    ST (r2 + m, x2);                                                    \
    ST (i2 + m, y2);                                                    \
    ST (r3 + m, x3);                                                    \
    ST (i3 + m, y3);                                                    \
  } while (0)

#if LSPF_HAVE_V2D
#define V2_LOAD(v, p) ((v) = lspf_v2d_load (p))
#define V2_STORE(p, v) lspf_v2d_store ((p), (v))
#endif

#if LSPF_HAVE_V4D
/* fused_stages' and one_stage's loops over neighbouring transforms, four
 * at a time: how many they did (a multiple of 4). */
LSPF_AVX static int
fused_stages4 (double *LSPF_RESTRICT r0, double *LSPF_RESTRICT i0,
    double *LSPF_RESTRICT r1, double *LSPF_RESTRICT i1,
    double *LSPF_RESTRICT r2, double *LSPF_RESTRICT i2,
    double *LSPF_RESTRICT r3, double *LSPF_RESTRICT i3, int count,
    Twiddle w0, Twiddle w1, Twiddle w2)
{
  const lspf_v4d a_r = { w0.r, w0.r, w0.r, w0.r };
  const lspf_v4d a_i = { w0.i, w0.i, w0.i, w0.i };
  const lspf_v4d b_r = { w1.r, w1.r, w1.r, w1.r };
  const lspf_v4d b_i = { w1.i, w1.i, w1.i, w1.i };
  const lspf_v4d c_r = { w2.r, w2.r, w2.r, w2.r };
  const lspf_v4d c_i = { w2.i, w2.i, w2.i, w2.i };
  int m;

  for (m = 0; m + 3 < count; m += 4)
    FUSED_STEP (lspf_v4d, LSPF_V4_LOAD, LSPF_V4_STORE);
  return m;
}

LSPF_AVX static int
one_stage4 (double *LSPF_RESTRICT ra, double *LSPF_RESTRICT ia,
    double *LSPF_RESTRICT rb, double *LSPF_RESTRICT ib, int count,
    Twiddle w)
{
  const lspf_v4d vwr = { w.r, w.r, w.r, w.r };
  const lspf_v4d vwi = { w.i, w.i, w.i, w.i };
  int m;

  for (m = 0; m + 3 < count; m += 4) {
    lspf_v4d xa, ya, xb, yb;
    LSPF_V4_LOAD (xa, ra + m);
    LSPF_V4_LOAD (ya, ia + m);
    LSPF_V4_LOAD (xb, rb + m);
    LSPF_V4_LOAD (yb, ib + m);
    BUTTERFLY (lspf_v4d, xa, ya, xb, yb, vwr, vwi);
    LSPF_V4_STORE (rb + m, xb);
    LSPF_V4_STORE (ib + m, yb);
    LSPF_V4_STORE (ra + m, xa);
    LSPF_V4_STORE (ia + m, ya);
  }
  return m;
}
#endif

/* The butterflies of two stages, of halves h and 2 h, at once (a
 * radix-2^2 step), on the four points at offsets @p0, @p1, @p2, @p3 (a
 * block's k, k + h, k + 2 h, k + 3 h) of @count transforms @dist apart:
 * each point gets the two stages' operations in their order, with a
 * quarter of the loads and stores.  @w0: the first stage's twiddle; @w1,
 * @w2: the second's for the points k and k + h. */

static void
fused_stages (double *re, double *im, size_t p0, size_t p1, size_t p2,
    size_t p3, int count, int dist, int wide, Twiddle w0, Twiddle w1,
    Twiddle w2)
{
  double *LSPF_RESTRICT r0 = re + p0, *LSPF_RESTRICT i0 = im + p0;
  double *LSPF_RESTRICT r1 = re + p1, *LSPF_RESTRICT i1 = im + p1;
  double *LSPF_RESTRICT r2 = re + p2, *LSPF_RESTRICT i2 = im + p2;
  double *LSPF_RESTRICT r3 = re + p3, *LSPF_RESTRICT i3 = im + p3;
  int m = 0;

#if LSPF_HAVE_V4D
  if (wide)
    m = fused_stages4 (r0, i0, r1, i1, r2, i2, r3, i3, count, w0, w1, w2);
#else
  (void) wide;
#endif
#if LSPF_HAVE_V2D
  /* Neighbouring transforms two by two: element-wise the same IEEE
   * operations as the loop below. */
  if (dist == 1) {
    const lspf_v2d a_r = { w0.r, w0.r }, a_i = { w0.i, w0.i };
    const lspf_v2d b_r = { w1.r, w1.r }, b_i = { w1.i, w1.i };
    const lspf_v2d c_r = { w2.r, w2.r }, c_i = { w2.i, w2.i };
    for (; m + 1 < count; m += 2)
      FUSED_STEP (lspf_v2d, V2_LOAD, V2_STORE);
  }
#endif
  for (; m < count; m++) {
    size_t o = (size_t) m * dist;
    double x0 = r0[o], y0 = i0[o], x1 = r1[o], y1 = i1[o];
    double x2 = r2[o], y2 = i2[o], x3 = r3[o], y3 = i3[o];
    BUTTERFLY (double, x0, y0, x1, y1, w0.r, w0.i);
    BUTTERFLY (double, x2, y2, x3, y3, w0.r, w0.i);
    BUTTERFLY (double, x0, y0, x2, y2, w1.r, w1.i);
    BUTTERFLY (double, x1, y1, x3, y3, w2.r, w2.i);
    r0[o] = x0;
    i0[o] = y0;
    r1[o] = x1;
    i1[o] = y1;
    r2[o] = x2;
    i2[o] = y2;
    r3[o] = x3;
    i3[o] = y3;
  }
}

/* The butterflies of one stage alone, on the points at offsets @pa and
 * @pb (k and k + h) of @count transforms @dist apart. */
static void
one_stage (double *re, double *im, size_t pa, size_t pb, int count,
    int dist, int wide, Twiddle w)
{
  double *LSPF_RESTRICT ra = re + pa, *LSPF_RESTRICT ia = im + pa;
  double *LSPF_RESTRICT rb = re + pb, *LSPF_RESTRICT ib = im + pb;
  int m = 0;

#if LSPF_HAVE_V4D
  if (wide)
    m = one_stage4 (ra, ia, rb, ib, count, w);
#else
  (void) wide;
#endif
#if LSPF_HAVE_V2D
  if (dist == 1) {
    const lspf_v2d vwr = { w.r, w.r }, vwi = { w.i, w.i };
    for (; m + 1 < count; m += 2) {
      lspf_v2d xa = lspf_v2d_load (ra + m), ya = lspf_v2d_load (ia + m);
      lspf_v2d xb = lspf_v2d_load (rb + m), yb = lspf_v2d_load (ib + m);
      BUTTERFLY (lspf_v2d, xa, ya, xb, yb, vwr, vwi);
      lspf_v2d_store (rb + m, xb);
      lspf_v2d_store (ib + m, yb);
      lspf_v2d_store (ra + m, xa);
      lspf_v2d_store (ia + m, ya);
    }
  }
#endif
  for (; m < count; m++) {
    size_t o = (size_t) m * dist;
    BUTTERFLY (double, ra[o], ia[o], rb[o], ib[o], w.r, w.i);
  }
}

static Twiddle
twiddle (const double *tw_re, const double *tw_im, int k, int inverse)
{
  Twiddle w = { tw_re[k], inverse ? -tw_im[k] : tw_im[k] };
  return w;
}

void
lspf_fft_many (double *re, double *im, int n, int stride, int count,
    int dist, int inverse, const double *tw_re, const double *tw_im)
{
  /* Four neighbouring transforms at a time (AVX): asked once. */
  const int wide = dist == 1 && count >= 4 && lspf_have_avx ();
  int i, j, len, k, m;

  /* Bit reversal, then iterative radix-2 butterflies, two stages at a
   * time where two are left; each butterfly for all @count transforms
   * at once (they are independent: the same operations as one transform
   * after the other, in fewer loads of the twiddles and, with @dist 1,
   * on neighbouring memory). */
  for (i = 1, j = 0; i < n; i++) {
    int bit = n >> 1;
    for (; j & bit; bit >>= 1)
      j ^= bit;
    j ^= bit;
    if (i < j) {
      double *ra = re + (size_t) i * stride, *ia = im + (size_t) i * stride;
      double *rb = re + (size_t) j * stride, *ib = im + (size_t) j * stride;
      for (m = 0; m < count; m++) {
        size_t o = (size_t) m * dist;
        double tr = ra[o], ti = ia[o];
        ra[o] = rb[o];
        ia[o] = ib[o];
        rb[o] = tr;
        ib[o] = ti;
      }
    }
  }
  for (len = 2; len <= n; len <<= 2) {
    int half = len >> 1;
    if (2 * len <= n) {
      /* The stages of blocks of len and 2 len: a block of 2 len holds
       * two of the first and one of the second. */
      int s1 = n / len, s2 = n / (2 * len);
      for (i = 0; i < n; i += 2 * len)
        for (k = 0; k < half; k++)
          fused_stages (re, im, (size_t) (i + k) * stride,
              (size_t) (i + k + half) * stride,
              (size_t) (i + k + len) * stride,
              (size_t) (i + k + len + half) * stride, count, dist, wide,
              twiddle (tw_re, tw_im, k * s1, inverse),
              twiddle (tw_re, tw_im, k * s2, inverse),
              twiddle (tw_re, tw_im, (k + half) * s2, inverse));
    } else {
      int step = n / len;
      for (i = 0; i < n; i += len)
        for (k = 0; k < half; k++)
          one_stage (re, im, (size_t) (i + k) * stride,
              (size_t) (i + k + half) * stride, count, dist, wide,
              twiddle (tw_re, tw_im, k * step, inverse));
    }
  }
}

void
lspf_fft (double *re, double *im, int n, int stride, int inverse,
    const double *tw_re, const double *tw_im)
{
  lspf_fft_many (re, im, n, stride, 1, 0, inverse, tw_re, tw_im);
}

/* ---- reading the frame ---- */

/* Luma as the edge map reads it: Y of YUV; from RGB (66 R + 129 G + 25 B
 * + 128) >> 8, + 16. */
static inline int
rgb_luma (const uint8_t * p, int ro, int go, int bo)
{
  return ((66 * p[ro] + 129 * p[go] + 25 * p[bo] + 128) >> 8) + 16;
}

void
lspf_luma_cache_forget (LspfLumaCache * c)
{
  c->frame = NULL;
}

void
lspf_luma_cache_clear (LspfLumaCache * c)
{
  free (c->plane);
  free (c->span);
  memset (c, 0, sizeof (*c));
}

/* Makes @c hold @f's rows (none found yet) unless it does: 0, or -1 where
 * memory is short (then the sampler reads the frame itself). */
static int
luma_cache_take (LspfLumaCache * c, const LspfFrame * f)
{
  size_t need = (size_t) f->width * f->height, rows = 2 * (size_t) f->height;

  if (c->frame == f && c->w == f->width && c->h == f->height)
    return 0;
  if (need > c->cap) {
    uint8_t *p = realloc (c->plane, need);
    if (!p)
      return -1;
    c->plane = p;
    c->cap = need;
  }
  if (rows > c->span_cap) {
    int *sp = realloc (c->span, rows * sizeof (int));
    if (!sp)
      return -1;
    c->span = sp;
    c->span_cap = rows;
  }
  memset (c->span, 0, rows * sizeof (int));
  c->frame = f;
  c->w = f->width;
  c->h = f->height;
  return 0;
}

/* Columns [@x0, @x1) of row @y into @row by @ops' kernel: the same
 * bytes as rgb_luma (). */
static void
luma_cache_fill (LspfLumaCache * c, const LspfDspOps * ops, int y,
    uint8_t * row, int x0, int x1)
{
  if (ops && ops->luma_row)
    ops->luma_row (ops, c->frame, y, x0, x1 - x0, row + x0);
  else
    lspf_luma_row_ref (c->frame, y, x0, x1 - x0, row + x0);
}

/* Row @y of the luma with at least columns [@x0, @x1) found. */
static const uint8_t *
luma_cache_row (LspfLumaCache * c, const LspfDspOps * ops, int y, int x0,
    int x1)
{
  uint8_t *row = c->plane + (size_t) y * c->w;
  int *sp = c->span + 2 * (size_t) y;

  if (sp[0] >= sp[1]) {
    luma_cache_fill (c, ops, y, row, x0, x1);
    sp[0] = x0;
    sp[1] = x1;
    return row;
  }
  /* One span a row: what lies between is found too. */
  if (x0 < sp[0]) {
    luma_cache_fill (c, ops, y, row, x0, sp[0]);
    sp[0] = x0;
  }
  if (x1 > sp[1]) {
    luma_cache_fill (c, ops, y, row, sp[1], x1);
    sp[1] = x1;
  }
  return row;
}

/* Columns of a patch whose cells are found at once, on the stack. */
#define PATCH_COLS 1024

static int
clampi (int v, int lo, int hi)
{
  return v < lo ? lo : (v > hi ? hi : v);
}

/* Regions are bounded: a patch reads at most this many cells, whatever
 * it was asked (a hostile box of 10^8 pixels is read coarser). */
#define MAX_REGION_CELLS (1 << 20)

int
lspf_sampler_prepare (LspfLumaSampler * s, const LspfDspOps * ops,
    const LspfFrame * f, double x0, double y0, double x1, double y1, int step)
{
  size_t need;
  int i, bpp = 1, off = 0;

  s->frame = NULL;
  if (step < 1)
    step = 1;
  if (!(x1 - x0 < 1e9) || !(y1 - y0 < 1e9))
    return LSPF_ERROR_INVALID;
  while ((x1 - x0) / step * ((y1 - y0) / step) > MAX_REGION_CELLS)
    step *= 2;
  s->step = step;
  s->x0 = (int) floor (x0) - 1;
  s->y0 = (int) floor (y0) - 1;
  s->w = (int) ceil ((x1 - x0) / step) + 3;
  s->h = (int) ceil ((y1 - y0) / step) + 3;
  need = (size_t) (s->w + 1) * (s->h + 1);
  if (need > s->cap) {
    uint32_t *m = realloc (s->sat, need * sizeof (uint32_t));
    if (!m)
      return LSPF_ERROR_NO_MEMORY;
    s->sat = m;
    s->cap = need;
  }
  if ((size_t) s->w > s->cols_cap) {
    int *c = realloc (s->cols, (size_t) s->w * sizeof (int));
    if (!c)
      return LSPF_ERROR_NO_MEMORY;
    s->cols = c;
    s->cols_cap = (size_t) s->w;
  }
  /* The pixel layout and the clamped columns, once per region rather
   * than per pixel. */
  s->rgb = lspf_format_rgb_layout (f->format, &bpp, &s->ro, &s->go, &s->bo);
  s->cached = 0;
  if (!s->rgb) {
    bpp = f->format == LSPF_FORMAT_YUY2
        || f->format == LSPF_FORMAT_UYVY ? 2 : 1;
    off = f->format == LSPF_FORMAT_UYVY ? 1 : 0;
  } else if (s->cache && luma_cache_take (s->cache, f) == 0) {
    /* The rows' luma from the cache, a byte a pixel. */
    s->cached = 1;
    s->rgb = 0;
    bpp = 1;
  }
  for (i = 0; i < s->w; i++) {
    int64_t xx = (int64_t) s->x0 + (int64_t) i * step;
    int x = (int) (xx < 0 ? 0 : (xx >= f->width ? f->width - 1 : xx));
    s->cols[i] = x * bpp + off;
  }
  s->frame = f;
  s->ops = ops;
  s->built = 0;
  return LSPF_OK;
}

/* The frame row of region row @j (its luma row, from the cache). */
static const uint8_t *
region_row (const LspfLumaSampler * s, int j)
{
  const LspfFrame *f = s->frame;
  int64_t yy = (int64_t) s->y0 + (int64_t) j * s->step;
  int y = (int) (yy < 0 ? 0 : (yy >= f->height ? f->height - 1 : yy));

  if (s->cached)
    return luma_cache_row (s->cache, s->ops, y, s->cols[0],
        s->cols[s->w - 1] + 1);
  return f->planes[0] + (size_t) y * f->strides[0];
}

/* The summed-area table of the region (a leading row and column of 0). */
static void
build_table (LspfLumaSampler * s)
{
  int i, j;

  memset (s->sat, 0, sizeof (uint32_t) * (s->w + 1));
  for (j = 0; j < s->h; j++) {
    uint32_t run = 0;
    uint32_t *up = s->sat + (size_t) j * (s->w + 1);
    uint32_t *row = up + (s->w + 1);
    const uint8_t *src = region_row (s, j);

    row[0] = 0;
    if (s->rgb) {
      for (i = 0; i < s->w; i++) {
        run += (uint32_t) rgb_luma (src + s->cols[i], s->ro, s->go, s->bo);
        row[i + 1] = up[i + 1] + run;
      }
    } else {
      for (i = 0; i < s->w; i++) {
        run += src[s->cols[i]];
        row[i + 1] = up[i + 1] + run;
      }
    }
  }
  s->built = 1;
}

/* Region cell of frame coordinate @v (x when @axis is 0). */
static int
cell_of (const LspfLumaSampler * s, double v, int axis)
{
  double c = (v - (axis ? s->y0 : s->x0)) / s->step;
  return c < -1e8 ? -100000000 : (c > 1e8 ? 100000000 : (int) floor (c));
}

/* The rounded mean of @n cells summing to @sum, in LSPF_LUMA_FRAC
 * fixed point: no division for one cell (a patch finer than the region),
 * else the integer quotient by a double division, several times faster
 * than a 64-bit one and exact here (numerator and n below 2^40: the
 * rounded quotient stays in [q, q + 1) and truncates to q). */
static inline int
cell_mean (int64_t sum, int64_t n)
{
  return n == 1 ? (int) (sum << LSPF_LUMA_FRAC)
      : (int) ((double) ((sum << LSPF_LUMA_FRAC) + n / 2) / (double) n);
}

/* @d[i] = @s1[i] - @s0[i] for @n columns. */
static void
diff_cols (uint32_t * LSPF_RESTRICT d, const uint32_t * LSPF_RESTRICT s0,
    const uint32_t * LSPF_RESTRICT s1, int n)
{
  int i = 0;

#if LSPF_HAVE_V2D
  {
    typedef uint32_t v4u __attribute__ ((vector_size (16)));
    for (; i + 4 <= n; i += 4) {
      v4u a0, a1;
      memcpy (&a0, s0 + i, sizeof (a0));
      memcpy (&a1, s1 + i, sizeof (a1));
      a1 -= a0;
      memcpy (d + i, &a1, sizeof (a1));
    }
  }
#endif
  for (; i < n; i++)
    d[i] = s1[i] - s0[i];
}

void
lspf_sampler_patch (LspfLumaSampler * s, double left, double top,
    double pw, double ph, int mw, int mh, int *out)
{
  int xa[PATCH_COLS], xb[PATCH_COLS], xo[PATCH_COLS];
  uint32_t d[PATCH_COLS + 1];
  size_t st = (size_t) s->w + 1;
  int i0, i, j;

  if (!s->frame) {              /* not prepared */
    memset (out, 0, sizeof (int) * mw * mh);
    return;
  }

  /* The columns' cells depend on the column only: found once (a block of
   * columns at a time), clamped to the region. */
  for (i0 = 0; i0 < mw; i0 += PATCH_COLS) {
    int nc = mw - i0 < PATCH_COLS ? mw - i0 : PATCH_COLS, unit = 1;
    int lo = s->w, hi = 0;

    for (i = 0; i < nc; i++) {
      int x0 = clampi (cell_of (s, left + pw * (i0 + i) / mw, 0), 0,
          s->w - 1);
      xa[i] = x0;
      xb[i] = clampi (cell_of (s, left + pw * (i0 + i + 1) / mw, 0), x0 + 1,
          s->w);
      unit &= xb[i] == x0 + 1;
      lo = x0 < lo ? x0 : lo;
      hi = xb[i] > hi ? xb[i] : hi;
    }
    /* Within the buffer's reach: columns counted from the first read. */
    if (hi - lo <= PATCH_COLS)
      for (i = 0; i < nc; i++) {
        xa[i] -= lo;
        xb[i] -= lo;
        /* the byte in a row of each column's one cell, for the rows
         * read from the frame */
        xo[i] = s->cols[lo + xa[i]];
      }
    for (j = 0; j < mh; j++) {
      int y0 = clampi (cell_of (s, top + ph * j / mh, 1), 0, s->h - 1);
      int y1 = clampi (cell_of (s, top + ph * (j + 1) / mh, 1), y0 + 1,
          s->h);
      const uint32_t *s0, *s1;
      int64_t rows = y1 - y0;
      int *o = out + (size_t) j * mw + i0;

      if (unit && rows == 1 && hi - lo <= PATCH_COLS) {
        /* A patch finer than the region: each pixel is one cell's, read
         * from the frame (what the table's differences give back). */
        const uint8_t *src = region_row (s, y0);
        if (s->rgb)
          for (i = 0; i < nc; i++)
            o[i] = rgb_luma (src + xo[i], s->ro, s->go, s->bo)
                << LSPF_LUMA_FRAC;
        else
          for (i = 0; i < nc; i++)
            o[i] = (int) src[xo[i]] << LSPF_LUMA_FRAC;
        continue;
      }
      if (!s->built)
        build_table (s);
      s0 = s->sat + (size_t) y0 * st;
      s1 = s->sat + (size_t) y1 * st;
      /* A block spanning more region columns than the buffer holds (a
       * patch much coarser than the region): the four corners each
       * time. */
      if (hi - lo > PATCH_COLS) {
        for (i = 0; i < nc; i++) {
          int a = xa[i], b = xb[i];
          o[i] = cell_mean ((int64_t) s1[b] + s0[a] - s0[b] - s1[a],
              (b - a) * rows);
        }
        continue;
      }
      /* The band's column sums once (differences of sums below 2^32: a
       * region holds at most MAX_REGION_CELLS cells of at most 255, so
       * exact modulo 2^32), then fewer reads a patch pixel. */
      diff_cols (d, s0 + lo, s1 + lo, hi - lo + 1);
      for (i = 0; i < nc; i++)
        o[i] = cell_mean (d[xb[i]] - d[xa[i]], (xb[i] - xa[i]) * rows);
    }
  }
}

/* The region cells [@u0, @u1) overlaps along one axis of @n cells
 * (clamped to it: edge cells repeat, as whole-cell sampling clamps), as
 * at most three runs @a[k] .. @b[k] of cells each counted by the share
 * @w[k] of a cell inside: a cut first cell, whole cells, a cut last
 * cell.  A span that does not reach into the region keeps the thinnest
 * sliver of its nearest cell, so that it reads that cell. */
static int
exact_runs (double u0, double u1, int n, int *a, int *b, double *w)
{
  const double sliver = 1e-3;
  int ia, ib, k = 0;

  /* written so that NaN lands on a bound */
  if (!(u0 > 0.0))
    u0 = 0.0;
  if (!(u0 < n - 1))
    u0 = n - 1;
  if (!(u1 < n))
    u1 = n;
  if (!(u1 > u0 + sliver))
    u1 = u0 + sliver;
  ia = (int) floor (u0);
  ib = (int) ceil (u1);
  if (ib - ia == 1) {
    a[0] = ia;
    b[0] = ib;
    w[0] = u1 - u0;
    return 1;
  }
  a[k] = ia;
  b[k] = ia + 1;
  w[k++] = ia + 1 - u0;
  if (ib - 1 > ia + 1) {
    a[k] = ia + 1;
    b[k] = ib - 1;
    w[k++] = 1.0;
  }
  a[k] = ib - 1;
  b[k] = ib;
  w[k++] = u1 - (ib - 1);
  return k;
}

/* Columns whose runs lspf_sampler_patch_exact() keeps at once. */
#define EXACT_COLS 128

void
lspf_sampler_patch_exact (LspfLumaSampler * s, double left, double top,
    double pw, double ph, int mw, int mh, int *out)
{
  const size_t st = (size_t) s->w + 1;
  int xa[EXACT_COLS][3], xb[EXACT_COLS][3], nx[EXACT_COLS];
  double wx[EXACT_COLS][3], lx[EXACT_COLS][3];
  int i0, i, j;

  if (!s->frame) {              /* not prepared */
    memset (out, 0, sizeof (int) * mw * mh);
    return;
  }
  if (!s->built)
    build_table (s);
  /* The columns' runs depend on the column only: found once a block of
   * columns, as the rows' once a row. */
  for (i0 = 0; i0 < mw; i0 += EXACT_COLS) {
    int nc = mw - i0 < EXACT_COLS ? mw - i0 : EXACT_COLS, p, q;

    for (i = 0; i < nc; i++) {
      nx[i] = exact_runs ((left + pw * (i0 + i) / mw - s->x0) / s->step,
          (left + pw * (i0 + i + 1) / mw - s->x0) / s->step, s->w, xa[i],
          xb[i], wx[i]);
      /* a run's length: its share (1 unless it is one cut cell) times
       * its cells, one rounding either way */
      for (p = 0; p < nx[i]; p++)
        lx[i][p] = wx[i][p] * (double) (xb[i][p] - xa[i][p]);
    }
    for (j = 0; j < mh; j++) {
      int ya[3], yb[3], ny;
      double wy[3], ly[3];

      ny = exact_runs ((top + ph * j / mh - s->y0) / s->step,
          (top + ph * (j + 1) / mh - s->y0) / s->step, s->h, ya, yb, wy);
      for (q = 0; q < ny; q++)
        ly[q] = wy[q] * (double) (yb[q] - ya[q]);
      for (i = 0; i < nc; i++) {
        double sum = 0.0, area = 0.0;

        /* Each run's cells summed by the table (below 2^32, so exact
         * modulo 2^32), each cell counted by the share of it inside. */
        for (q = 0; q < ny; q++) {
          const uint32_t *r0 = s->sat + (size_t) ya[q] * st;
          const uint32_t *r1 = s->sat + (size_t) yb[q] * st;
          for (p = 0; p < nx[i]; p++) {
            const int a = xa[i][p], b = xb[i][p];
            uint32_t run = r1[b] + r0[a] - r0[b] - r1[a];
            double share = wx[i][p] * wy[q];
            sum += share * (double) run;
            area += lx[i][p] * ly[q];
          }
        }
        /* rounded: the mean is not negative, so truncation floors */
        out[(size_t) j * mw + i0 + i] =
            (int) (sum / area * (1 << LSPF_LUMA_FRAC) + 0.5);
      }
    }
  }
}

void
lspf_sampler_clear (LspfLumaSampler * s)
{
  free (s->sat);
  free (s->cols);
  memset (s, 0, sizeof (*s));
}
