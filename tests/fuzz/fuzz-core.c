/* gst-lspf: libFuzzer target for the tracker core and the kernels
 *
 * From the input bytes: a frame (any format, 1x1..4096x4096 with at most
 * FUZZ_MAX_PIXELS pixels, random row padding or strides too small), a
 * configuration (in range or hostile: NaN, infinite, negative, enormous),
 * boxes anywhere, and a few updates with new frames, re-targets, resets
 * and re-configurations.  Each plane is its own allocation of exactly the
 * bytes the view covers, so that ASan sees any read past a row or plane.
 *
 * Checks: invalid configurations and frames are refused, results stay
 * inside the frame with a finite confidence in [0,1], and the kernels of
 * every other built path equal the reference.
 *
 * SPDX-License-Identifier: LGPL-2.1-or-later
 */
#include <stdio.h>
#include <stdlib.h>

#include "lspf.h"
#include "fuzz-reader.h"

/* 4096x512 or 1448x1448: big enough for every path through the kernels,
 * small enough for thousands of runs per minute under ASan. */
#define FUZZ_MAX_PIXELS (1 << 21)
#define FUZZ_MAX_SIDE 4096
/* With big frames: boxes up to this size, and few particles and local
 * search moves, so that one input costs milliseconds, not seconds. */
#define BIG_BOX 128
#define BIG_PARTICLES 8
#define BIG_LS_ITER 4

int LLVMFuzzerTestOneInput (const uint8_t * data, size_t size);
int LLVMFuzzerInitialize (int *argc, char ***argv);

#define CHECK(cond) do { \
    if (!(cond)) { \
      fprintf (stderr, "%s:%d: check failed: %s\n", __FILE__, __LINE__, \
          #cond); \
      abort (); \
    } \
  } while (0)

typedef struct
{
  LspfFrame view;
  uint8_t *mem[3];
} FuzzFrame;

/* Bytes of one row and number of rows of plane @p of @format. */
static int
plane_geometry (LspfFormat format, int w, int h, int p, size_t * row,
    int *rows)
{
  size_t cw = ((size_t) w + 1) / 2;
  int ch = (h + 1) / 2;

  if (format <= LSPF_FORMAT_ABGR) {
    *row = (size_t) w * (format <= LSPF_FORMAT_BGR ? 3 : 4);
    *rows = h;
    return p == 0;
  }
  switch (format) {
    case LSPF_FORMAT_I420:
    case LSPF_FORMAT_YV12:
      *row = p == 0 ? (size_t) w : cw;
      *rows = p == 0 ? h : ch;
      return p < 3;
    case LSPF_FORMAT_NV12:
    case LSPF_FORMAT_NV21:
      *row = p == 0 ? (size_t) w : 2 * cw;
      *rows = p == 0 ? h : ch;
      return p < 2;
    default:
      *row = 4 * cw;
      *rows = h;
      return p == 0;
  }
}

static void
frame_free (FuzzFrame * f)
{
  int p;

  for (p = 0; p < 3; p++) {
    free (f->mem[p]);
    f->mem[p] = NULL;
  }
}

/* A new frame from @r.  Returns whether the view should be valid. */
static int
frame_make (FuzzFrame * f, FuzzReader * r, int big, int tiny)
{
  int w = 1 + fuzz_u16 (r) % FUZZ_MAX_SIDE;
  int h = 1 + fuzz_u16 (r) % FUZZ_MAX_SIDE;
  int p, valid = 1;
  uint32_t seed = fuzz_u32 (r);

  memset (f, 0, sizeof (*f));
  /* Small frames run fast and reach the edge cases; big ones (up to
   * 4096 wide or high) come with few particles and small boxes. */
  if (tiny) {
    w = 1 + w % 8;
    h = 1 + h % 8;
  } else if (!big) {
    w = 1 + w % 96;
    h = 1 + h % 96;
  }
  while ((size_t) w * h > FUZZ_MAX_PIXELS)
    h = (h + 1) / 2;
  f->view.format = (LspfFormat) (fuzz_u8 (r) % (LSPF_FORMAT_COUNT + 1));
  f->view.width = w;
  f->view.height = h;
  if (f->view.format == LSPF_FORMAT_COUNT)
    valid = 0;

  for (p = 0; p < 3 && valid; p++) {
    size_t row, bytes, i;
    int rows, pad = fuzz_u8 (r);
    long long stride;

    if (!plane_geometry (f->view.format, w, h, p, &row, &rows))
      break;
    stride = (long long) row + (pad & 0x7f);
    if (pad == 0xff)
      stride = (long long) row - 1;     /* too small: must be refused */
    if (stride < (long long) row)
      valid = 0;
    f->view.strides[p] = (int) stride;
    bytes = stride >= (long long) row ? (size_t) stride * (rows - 1) + row
        : row * rows;
    f->mem[p] = malloc (bytes);
    CHECK (f->mem[p] != NULL);
    /* Noise with a few flat areas, from the seed. */
    for (i = 0; i < bytes; i++) {
      seed = seed * 1664525u + 1013904223u;
      f->mem[p][i] = (seed >> 24) & ((seed & 0x10000) ? 0xff : 0xe0);
    }
    f->view.planes[p] = f->mem[p];
  }
  return valid;
}

static void
config_make (LspfConfig * cfg, FuzzReader * r, int big, int tiny)
{
  uint32_t which = fuzz_u32 (r);

  lspf_config_init (cfg);
  /* Each bit changes one field; most inputs leave most at defaults. */
  if (which & (1u << 0))
    cfg->n_particles = fuzz_int (r, 1, 300);
  if (which & (1u << 1))
    cfg->measure = (LspfMeasure) fuzz_int (r, 0, LSPF_MEASURE_COUNT - 1);
  if (which & (1u << 2))
    cfg->resampling = (LspfResampling) fuzz_int (r, 0,
        LSPF_RESAMPLE_COUNT - 1);
  if (which & (1u << 3))
    cfg->estimate = (LspfEstimate) fuzz_int (r, 0, LSPF_ESTIMATE_COUNT - 1);
  if (which & (1u << 4))
    cfg->binning.h_bins = fuzz_int (r, 1, 32);
  if (which & (1u << 5))
    cfg->binning.s_bins = fuzz_int (r, 1, 16);
  if (which & (1u << 6))
    cfg->binning.v_bins = fuzz_int (r, 1, 16);
  if (which & (1u << 7))
    cfg->binning.s_min = fuzz_int (r, 0, 255);
  if (which & (1u << 8))
    cfg->binning.v_min = fuzz_int (r, 0, 255);
  if (which & (1u << 9))
    cfg->sigma_pos = fuzz_double (r, 0.0, 10000.0);
  if (which & (1u << 10))
    cfg->velocity_gain = fuzz_double (r, 0.0, 1.0);
  if (which & (1u << 11))
    cfg->sigma_scale = fuzz_double (r, 0.0, 1.0);
  if (which & (1u << 12))
    cfg->scale_min = fuzz_double (r, 0.01, 1.0);
  if (which & (1u << 13))
    cfg->scale_max = fuzz_double (r, 1.0, 100.0);
  if (which & (1u << 14))
    cfg->local_search = fuzz_u8 (r) & 1;
  if (which & (1u << 15))
    cfg->ls_step = fuzz_int (r, 1, 64);
  if (which & (1u << 16))
    cfg->ls_max_iter = fuzz_int (r, 0, 1000);
  if (which & (1u << 17))
    cfg->lambda = fuzz_double (r, 0.0, 1000.0);
  if (which & (1u << 18))
    cfg->lost_threshold = fuzz_double (r, 0.0, 1.0);
  if (which & (1u << 19))
    cfg->reacquire_threshold = fuzz_double (r, 0.0, 1.0);
  if (which & (1u << 20))
    cfg->grid_cols = fuzz_int (r, 1, 8);
  if (which & (1u << 21))
    cfg->grid_rows = fuzz_int (r, 1, 8);
  if (which & (1u << 22))
    cfg->grad_weight = fuzz_double (r, 0.0, 1.0);
  if (which & (1u << 23))
    cfg->grad_bins = fuzz_int (r, 1, LSPF_MAX_ORIENT);
  if (which & (1u << 24))
    cfg->grad_min = fuzz_int (r, 0, 1020);
  if (which & (1u << 25))
    cfg->model_update = fuzz_double (r, 0.0, 1.0);
  if (which & (1u << 26))
    cfg->seed = fuzz_u64 (r);
  /* Out of bits: one more byte says which of these are set. */
  {
    uint8_t more = fuzz_u8 (r);
    if (more & 1)
      cfg->lost_spread = fuzz_double (r, 0.0, 100.0);
    if (more & 2)
      cfg->background_weight = fuzz_double (r, 0.0, 4.0);
    if (more & 4)
      cfg->distractors = fuzz_int (r, 0, LSPF_MAX_DISTRACTORS);
    if (more & 8)
      cfg->background_level = fuzz_double (r, 0.0, 1.0);
    if (more & 16)
      cfg->template_weight = fuzz_double (r, 0.0, 1.0);
    if (more & 32)
      cfg->scale_rate = fuzz_double (r, 0.0, 1.0);
    if (more & 64)
      cfg->template_signed = !cfg->template_signed;
    if (more & 128)
      cfg->global_places = fuzz_int (r, 0, LSPF_MAX_PLACES);
    more = fuzz_u8 (r);
    if (more & 1)
      cfg->lost_search_interval = fuzz_int (r, 1, 8);
    if (more & 2)
      cfg->sample_rows = fuzz_int (r, 0, 40);
  }
  /* Rarely the most particles there may be (then with tiny frames). */
  if ((which >> 27) == 0x1f)
    cfg->n_particles = LSPF_MAX_PARTICLES;
  if (!tiny && cfg->n_particles > 300)
    cfg->n_particles = 300;
  if (big) {
    if (cfg->n_particles > BIG_PARTICLES)
      cfg->n_particles = BIG_PARTICLES;
    if (cfg->ls_max_iter > BIG_LS_ITER)
      cfg->ls_max_iter = BIG_LS_ITER;
    /* big boxes come from the scale too */
    if (cfg->scale_max > 2.0)
      cfg->scale_max = 2.0;
  }
}

static void
rect_make (LspfRect * b, FuzzReader * r, const LspfFrame * f, int big)
{
  if (big) {
    /* Anywhere, at most BIG_BOX a side. */
    b->x = fuzz_int (r, -BIG_BOX, f->width + BIG_BOX);
    b->y = fuzz_int (r, -BIG_BOX, f->height + BIG_BOX);
    b->width = fuzz_u16 (r) % (BIG_BOX + 1);
    b->height = fuzz_u16 (r) % (BIG_BOX + 1);
  } else if (fuzz_u8 (r) & 1) {
    /* Anywhere, any size. */
    b->x = fuzz_int (r, -f->width, 2 * f->width);
    b->y = fuzz_int (r, -f->height, 2 * f->height);
    b->width = fuzz_int (r, -4, 2 * f->width + 4);
    b->height = fuzz_int (r, -4, 2 * f->height + 4);
  } else {
    /* Inside the frame. */
    b->x = fuzz_u16 (r) % f->width;
    b->y = fuzz_u16 (r) % f->height;
    b->width = 1 + fuzz_u16 (r) % (f->width - b->x);
    b->height = 1 + fuzz_u16 (r) % (f->height - b->y);
  }
}

static void
check_result (const LspfResult * res, const LspfFrame * f)
{
  CHECK (res->state == LSPF_STATE_TRACKING || res->state == LSPF_STATE_LOST);
  CHECK (res->box.x >= 0 && res->box.y >= 0);
  CHECK (res->box.width >= 0 && res->box.height >= 0);
  CHECK ((long long) res->box.x + res->box.width <= f->width);
  CHECK ((long long) res->box.y + res->box.height <= f->height);
  CHECK (res->confidence >= 0.0 && res->confidence <= 1.0);
  CHECK (res->score >= 0.0 && res->score <= 1.0);
  CHECK (res->colour_confidence >= 0.0 && res->colour_confidence <= 1.0);
  CHECK (res->judge_psr == -1.0 || (res->judge_psr >= 0.0
          && isfinite (res->judge_psr)));
}

/* Other kernel tables than the reference, created once. */
static LspfDspOps *other_ops[LSPF_DSP_PATH_COUNT];

int
LLVMFuzzerInitialize (int *argc, char ***argv)
{
  /* OpenCL is left out: its start-up is seconds, not microseconds. */
  if (lspf_dsp_path_available (LSPF_DSP_PATH_SIMD, NULL)
      && !getenv ("LSPF_FUZZ_REF_ONLY")) {
    LspfDspPath resolved;
    LspfDspOps *ops = lspf_dsp_new (LSPF_DSP_PATH_SIMD, &resolved, NULL);

    if (ops && resolved == LSPF_DSP_PATH_SIMD)
      other_ops[LSPF_DSP_PATH_SIMD] = ops;
    else
      lspf_dsp_free (ops);
  }
  return 0;
}

/* The kernels alone, on a region (inside the frame, as their contract
 * says) and boxes anywhere: every table against the reference. */
static void
fuzz_kernels (const LspfFrame * f, FuzzReader * r)
{
  const LspfDspOps *ref = lspf_dsp_ref_ops ();
  LspfBinning b;
  LspfRect region, boxes[8];
  LspfRefHist rh;
  uint8_t *map, *map2;
  uint32_t hists[8 * LSPF_MAX_BINS], hists2[8 * LSPF_MAX_BINS];
  uint32_t totals[8], totals2[8];
  double scores[8], scores2[8];
  int n_bins, n = 1 + fuzz_u8 (r) % 8, i, p, stride;
  LspfMeasure m = (LspfMeasure) (fuzz_u8 (r) % LSPF_MEASURE_COUNT);
  size_t bytes;

  lspf_binning_init_default (&b);
  b.h_bins = 1 + fuzz_u8 (r) % 32;
  b.s_bins = 1 + fuzz_u8 (r) % 16;
  b.v_bins = 1 + fuzz_u8 (r) % 16;
  b.s_min = fuzz_u8 (r);
  b.v_min = fuzz_u8 (r);
  n_bins = lspf_binning_n_bins (&b);
  if (n_bins == 0) {
    lspf_binning_init_default (&b);
    n_bins = lspf_binning_n_bins (&b);
  }

  region.x = fuzz_u16 (r) % f->width;
  region.y = fuzz_u16 (r) % f->height;
  region.width = 1 + fuzz_u16 (r) % (f->width - region.x);
  region.height = 1 + fuzz_u16 (r) % (f->height - region.y);
  /* Big regions cost time, not coverage. */
  if ((size_t) region.width * region.height > (1 << 18))
    region.height = 1 + (1 << 18) / region.width;
  stride = region.width + fuzz_u8 (r) % 16;
  bytes = (size_t) stride * (region.height - 1) + region.width;
  map = malloc (bytes);
  map2 = malloc (bytes);
  CHECK (map && map2);

  ref->bin_map (ref, f, &region, &b, map, stride);
  for (i = 0; i < region.height; i++) {
    int x;
    for (x = 0; x < region.width; x++)
      CHECK (map[(size_t) i * stride + x] < n_bins);
  }
  for (i = 0; i < n; i++)
    rect_make (&boxes[i], r, f, 0);
  ref->histograms (ref, map, stride, &region, boxes, n, n_bins, hists,
      totals);
  for (i = 0; i < n; i++)
    CHECK (totals[i] <= (uint32_t) region.width * region.height);

  if (lspf_ref_hist_set (&rh, hists, n_bins) == 0) {
    ref->scores (ref, m, &rh, hists, totals, n, scores);
    for (i = 0; i < n; i++)
      CHECK (scores[i] >= 0.0 && scores[i] <= 1.0);
  }

  for (p = 0; p < LSPF_DSP_PATH_COUNT; p++) {
    const LspfDspOps *o = other_ops[p];

    if (!o)
      continue;
    memset (map2, 0xee, bytes);
    o->bin_map (o, f, &region, &b, map2, stride);
    for (i = 0; i < region.height; i++)
      CHECK (memcmp (map + (size_t) i * stride, map2 + (size_t) i * stride,
              region.width) == 0);
    o->histograms (o, map, stride, &region, boxes, n, n_bins, hists2,
        totals2);
    CHECK (memcmp (totals, totals2, n * sizeof (uint32_t)) == 0);
    CHECK (memcmp (hists, hists2, (size_t) n * n_bins * 4) == 0);
    if (lspf_ref_hist_set (&rh, hists, n_bins) == 0) {
      o->scores (o, m, &rh, hists, totals, n, scores2);
      CHECK (memcmp (scores, scores2, n * sizeof (double)) == 0);
    }
  }

  {
    /* The edge-orientation map of the same region. */
    uint8_t *scratch = malloc (3 * ((size_t) region.width + 2));
    int n_orient = 1 + fuzz_u8 (r) % LSPF_MAX_ORIENT;

    CHECK (scratch != NULL);
    lspf_grad_map_ref (f, &region, n_orient, fuzz_u16 (r) % 1021, map,
        stride, scratch);
    for (i = 0; i < region.height; i++) {
      int x;
      for (x = 0; x < region.width; x++)
        CHECK (map[(size_t) i * stride + x] <= n_orient);
    }
    free (scratch);
  }

  {
    /* The filters' cell features of a patch made of the fuzzer's bytes
     * (the resampler's 12-bit values, or raw 16-bit ones), any size and
     * cell: every table bit for bit as the reference. */
    int mw = fuzz_u8 (r) % 140, mh = fuzz_u8 (r) % 140;
    int cell = fuzz_u8 (r) % 10, flags = fuzz_u8 (r) & 3, wide = fuzz_u8 (r);
    int orient = lspf_cell_channels (flags & LSPF_CELL_SIGNED);
    size_t np = (size_t) (mw ? mw : 1) * (mh ? mh : 1);
    size_t nf = (size_t) (cell ? (mw / cell) * (mh / cell) : 0) *
        lspf_cell_channels (flags) + 1;
    int *patch = malloc (np * sizeof (int));
    double *fa = malloc (nf * sizeof (double));
    double *fb = malloc (nf * sizeof (double));
    size_t k;

    CHECK (patch && fa && fb);
    for (k = 0; k < np; k++)
      patch[k] = wide & 1 ? fuzz_u16 (r) : fuzz_u16 (r) % 4081;
    memset (fa, 0, nf * sizeof (double));
    lspf_cell_features_ref (patch, mw, mh, cell, flags, fa);
    /* unit-length orientation sums, a finite mean */
    for (k = 0; k + 1 < nf; k++)
      CHECK (k < (nf - 1) / lspf_cell_channels (flags) * orient
          ? fa[k] >= 0.0 && fa[k] <= 1.0 : isfinite (fa[k]));
    for (p = 0; p < LSPF_DSP_PATH_COUNT; p++) {
      const LspfDspOps *o = other_ops[p];

      if (!o || !o->cell_features)
        continue;
      memset (fb, 0, nf * sizeof (double));
      o->cell_features (o, patch, mw, mh, cell, flags, fb);
      CHECK (memcmp (fa, fb, nf * sizeof (double)) == 0);
    }
    free (patch);
    free (fa);
    free (fb);
  }

  {
    /* One row's luma across the region: every table as the reference,
     * nothing written past it. */
    int y = region.y + fuzz_u16 (r) % region.height;
    uint8_t *la = malloc ((size_t) region.width + 1);
    uint8_t *lb = malloc ((size_t) region.width + 1);

    CHECK (la && lb);
    lspf_luma_row_ref (f, y, region.x, region.width, la);
    for (p = 0; p < LSPF_DSP_PATH_COUNT; p++) {
      const LspfDspOps *o = other_ops[p];

      if (!o || !o->luma_row)
        continue;
      lb[region.width] = 0xee;
      o->luma_row (o, f, y, region.x, region.width, lb);
      CHECK (memcmp (la, lb, region.width) == 0 && lb[region.width] == 0xee);
    }
    free (la);
    free (lb);
  }

  free (map);
  free (map2);
}

int
LLVMFuzzerTestOneInput (const uint8_t * data, size_t size)
{
  FuzzReader r;
  FuzzFrame f;
  LspfConfig cfg;
  LspfTracker *t;
  LspfResult res;
  LspfRect box;
  const LspfDspOps *ops = NULL;
  int valid, ret, i, steps, big, tiny;
  uint8_t k;
  uint8_t path;

  fuzz_reader_init (&r, data, size);
  k = fuzz_u8 (&r);
  big = (k & 7) == 7;
  tiny = !big && (k & 0x38) == 0x38;
  config_make (&cfg, &r, big, tiny);
  path = fuzz_u8 (&r) % LSPF_DSP_PATH_COUNT;
  if (other_ops[path])
    ops = other_ops[path];

  t = lspf_tracker_new (&cfg, ops);
  if (lspf_config_validate (&cfg, NULL) != LSPF_OK) {
    CHECK (t == NULL);
    lspf_config_init (&cfg);
    if (big) {
      cfg.n_particles = BIG_PARTICLES;
      cfg.ls_max_iter = BIG_LS_ITER;
    }
    t = lspf_tracker_new (&cfg, ops);
  }
  CHECK (t != NULL);

  valid = frame_make (&f, &r, big, tiny);
  CHECK (lspf_frame_is_valid (&f.view) == valid);
  if (valid && (fuzz_u8 (&r) & 3) == 0)
    fuzz_kernels (&f.view, &r);

  rect_make (&box, &r, &f.view, big);
  ret = lspf_tracker_set_target (t, &f.view, &box, &res);
  if (!valid)
    CHECK (ret != LSPF_OK);
  if (ret == LSPF_OK)
    check_result (&res, &f.view);

  steps = 1 + fuzz_u8 (&r) % 6;
  for (i = 0; i < steps; i++) {
    uint8_t op = fuzz_u8 (&r);
    LspfConfig c2;

    switch (op % 8) {
      case 0:                  /* a new frame: other size, format, strides */
        frame_free (&f);
        valid = frame_make (&f, &r, big, tiny);
        break;
      case 1:
        rect_make (&box, &r, &f.view, big);
        ret = lspf_tracker_set_target (t, &f.view, &box, &res);
        if (ret == LSPF_OK)
          check_result (&res, &f.view);
        break;
      case 2:
        config_make (&c2, &r, big, tiny);
        ret = lspf_tracker_configure (t, &c2);
        CHECK ((ret == LSPF_OK) == (lspf_config_validate (&c2,
                    NULL) == LSPF_OK));
        break;
      case 3:
        lspf_tracker_reacquire (t);
        break;
      case 4:
        if ((op >> 3) == 0)
          lspf_tracker_reset (t);
        break;
      case 5:{                 /* settings as text, from the bytes */
        char text[80];
        const char *why = NULL;
        int n = fuzz_u8 (&r) % (int) sizeof (text), j;
        for (j = 0; j < n; j++)
          text[j] = (char) fuzz_u8 (&r);
        text[n] = '\0';
        lspf_config_init (&c2);
        ret = lspf_config_apply (&c2, text, &why);
        CHECK ((ret == LSPF_OK) == (why == NULL));
        break;
      }
      default:
        break;
    }
    ret = lspf_tracker_update (t, &f.view, &res);
    if (ret == LSPF_OK) {
      const LspfParticle *parts;
      int np = -1, j;

      CHECK (valid);
      check_result (&res, &f.view);
      parts = lspf_tracker_get_particles (t, &np);
      CHECK (np >= 0 && (np == 0 || parts != NULL));
      for (j = 0; j < np; j++)
        CHECK (isfinite (parts[j].x) && isfinite (parts[j].y)
            && isfinite (parts[j].weight));
    } else if (!valid) {
      CHECK (ret == LSPF_ERROR_BAD_FRAME || ret == LSPF_ERROR_NO_TARGET
          || ret == LSPF_ERROR_INVALID);
    } else {
      CHECK (ret == LSPF_ERROR_NO_TARGET);
      CHECK (res.state == LSPF_STATE_IDLE);
    }
  }

  lspf_tracker_free (t);
  frame_free (&f);
  return 0;
}
