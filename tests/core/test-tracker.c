/* gst-lspf tests: the tracker on synthetic video
 *
 * A textured red-orange-yellow target moves over a blue-green mosaic:
 * the tracker must stay on it, report it lost when it leaves the frame,
 * find it again when it returns, tell it from a wall of its colour, and
 * repeat itself exactly for a seed.  A grey target in a mosaic of its own
 * greys, lit by a lamp, must stay tracked, and confidently.
 *
 * SPDX-License-Identifier: LGPL-2.1-or-later
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "lspf.h"
#include "lspf-synth.h"
#include "lspf-tracker-priv.h"
#include "test-util.h"

#define W 320
#define H 240
#define TW 30
#define TH 42

static uint8_t bg[W * H * 3];

/* The target's top-left at frame i: a slow loop (3-4 px a frame). */
static void
path (int i, int *x, int *y)
{
  double a = i * 0.06;
  *x = (int) (145 + 100 * cos (a));
  *y = (int) (100 + 60 * sin (1.5 * a));
}

static void
make_frame (uint8_t * rgb, int tx, int ty)
{
  memcpy (rgb, bg, sizeof (bg));
  synth_target (rgb, W, H, W * 3, tx, ty, TW, TH);
}

static LspfFrame
rgb_frame (const uint8_t * rgb, int w, int h)
{
  LspfFrame f;
  memset (&f, 0, sizeof (f));
  f.format = LSPF_FORMAT_RGB;
  f.width = w;
  f.height = h;
  f.planes[0] = rgb;
  f.strides[0] = w * 3;
  return f;
}

/* Runs @n frames of the loop; returns the largest centre error and
 * stores the boxes in @boxes (may be NULL). */
static double
run_loop (const LspfConfig * cfg, int n, LspfRect * boxes, int *n_lost)
{
  static uint8_t rgb[W * H * 3];
  LspfTracker *t = lspf_tracker_new (cfg, NULL);
  LspfFrame f = rgb_frame (rgb, W, H);
  LspfResult r;
  LspfRect init;
  double worst = 0;
  int i, tx, ty;

  path (0, &tx, &ty);
  make_frame (rgb, tx, ty);
  init.x = tx;
  init.y = ty;
  init.width = TW;
  init.height = TH;
  CHECK (lspf_tracker_set_target (t, &f, &init, &r) == LSPF_OK, "set target");
  CHECK (r.confidence == 1.0 && r.box.x == tx && r.box.width == TW,
      "set_target result");
  *n_lost = 0;
  for (i = 1; i < n; i++) {
    double ex, ey, err;
    path (i, &tx, &ty);
    make_frame (rgb, tx, ty);
    CHECK (lspf_tracker_update (t, &f, &r) == LSPF_OK, "update %d", i);
    ex = tx + TW / 2.0;
    ey = ty + TH / 2.0;
    err = hypot (r.box.x + r.box.width / 2.0 - ex,
        r.box.y + r.box.height / 2.0 - ey);
    if (err > worst)
      worst = err;
    if (r.state != LSPF_STATE_TRACKING)
      (*n_lost)++;
    if (boxes)
      boxes[i] = r.box;
  }
  lspf_tracker_free (t);
  return worst;
}

static void
test_follow (void)
{
  LspfConfig c;
  int m, lost;

  /* The defaults: the template and the scale filter on a plain synthetic
   * target place the box less finely than colour alone (its cells see
   * little but the target's outline), but never lose it. */
  lspf_config_init (&c);
  c.seed = 1;
  {
    double worst = run_loop (&c, 150, NULL, &lost);
    CHECK (worst <= 12.0 && lost == 0, "defaults: error %.1f, lost %d",
        worst, lost);
  }
  /* The paper's parts on the colour model alone, each finer. */
  c.template_weight = 0.0;
  c.scale_rate = 0.0;
  for (m = 0; m < LSPF_MEASURE_COUNT; m++) {
    double worst;
    c.measure = m;
    c.local_search = 1;
    worst = run_loop (&c, 150, NULL, &lost);
    CHECK (worst <= 4.0, "%s: centre error up to %.1f px",
        lspf_measure_names[m].nick, worst);
    CHECK (lost == 0, "%s: lost on %d frames",
        lspf_measure_names[m].nick, lost);
  }
  /* Without local search, the paper's Table 2: still on target, coarser. */
  c.measure = LSPF_MEASURE_BHATTACHARYYA;
  c.local_search = 0;
  {
    double worst = run_loop (&c, 150, NULL, &lost);
    CHECK (worst <= 10.0 && lost == 0, "no local search: error %.1f, lost %d",
        worst, lost);
  }
  /* Every resampling scheme and the mean estimate. */
  c.local_search = 1;
  for (m = 0; m < LSPF_RESAMPLE_COUNT; m++) {
    double worst;
    c.resampling = m;
    worst = run_loop (&c, 100, NULL, &lost);
    CHECK (worst <= 4.0 && lost == 0, "resampling %d: error %.1f, lost %d",
        m, worst, lost);
  }
  c.resampling = LSPF_RESAMPLE_RESIDUAL;
  c.estimate = LSPF_ESTIMATE_MEAN;
  {
    double worst = run_loop (&c, 100, NULL, &lost);
    CHECK (worst <= 6.0 && lost == 0, "mean estimate: error %.1f, lost %d",
        worst, lost);
  }
}

static void
test_determinism (void)
{
  static LspfRect a[120], b[120], d[120];
  LspfConfig c;
  int lost;

  lspf_config_init (&c);
  c.seed = 1234;
  run_loop (&c, 120, a, &lost);
  run_loop (&c, 120, b, &lost);
  CHECK (memcmp (a + 1, b + 1, sizeof (LspfRect) * 119) == 0,
      "same seed, different boxes");
  /* A different seed takes other random paths: the particles differ even
   * where the boxes agree, so compare the particle clouds instead. */
  c.seed = 99;
  run_loop (&c, 120, d, &lost);
  {
    uint8_t rgb[W * H * 3];
    LspfFrame f = rgb_frame (rgb, W, H);
    LspfRect init = { 100, 100, TW, TH };
    LspfTracker *t1, *t2;
    const LspfParticle *p1, *p2;
    int n1, n2;
    LspfConfig c1 = c;
    c1.seed = 1;
    make_frame (rgb, 100, 100);
    t1 = lspf_tracker_new (&c1, NULL);
    t2 = lspf_tracker_new (&c, NULL);
    lspf_tracker_set_target (t1, &f, &init, NULL);
    lspf_tracker_set_target (t2, &f, &init, NULL);
    lspf_tracker_update (t1, &f, NULL);
    lspf_tracker_update (t2, &f, NULL);
    p1 = lspf_tracker_get_particles (t1, &n1);
    p2 = lspf_tracker_get_particles (t2, &n2);
    CHECK (n1 == 250 && n2 == 250, "particle counts %d %d", n1, n2);
    CHECK (memcmp (p1, p2, sizeof (LspfParticle) * n1) != 0,
        "seeds 1 and 99 gave identical particles");
    lspf_tracker_free (t1);
    lspf_tracker_free (t2);
  }
}

/* @n frames of the loop with @ops and @threads (changed to @threads2 at
 * frame @switch_at); each frame's result and particles into @res, @parts. */
static void
run_threads (const LspfDspOps * ops, int n_particles, int threads,
    int threads2, int switch_at, int n, LspfResult * res, LspfParticle * parts)
{
  static uint8_t rgb[W * H * 3];
  LspfFrame f = rgb_frame (rgb, W, H);
  LspfConfig c;
  LspfTracker *t;
  LspfRect init;
  const LspfParticle *p;
  int i, x, y, np;

  lspf_config_init (&c);
  c.n_particles = n_particles;
  c.threads = threads;
  t = lspf_tracker_new (&c, ops);
  path (0, &x, &y);
  make_frame (rgb, x, y);
  init = (LspfRect) { x, y, TW, TH };
  lspf_tracker_set_target (t, &f, &init, NULL);
  for (i = 0; i < n; i++) {
    if (i == switch_at) {
      c.threads = threads2;
      CHECK (lspf_tracker_configure (t, &c) == LSPF_OK, "threads %d",
          threads2);
    }
    /* frames 15..22 the target is gone: the whole-frame search too */
    path (i + 1, &x, &y);
    make_frame (rgb, i >= 15 && i < 23 ? -1000 : x, y);
    lspf_tracker_update (t, &f, &res[i]);
    p = lspf_tracker_get_particles (t, &np);
    CHECK (np == n_particles, "%d particles", np);
    memcpy (parts + (size_t) i * n_particles, p, sizeof (LspfParticle) * np);
  }
  lspf_tracker_free (t);
}

/* Threads change nothing but the time: every result and particle the
 * same for 1, 2 and 3 threads, also when the count changes mid-stream,
 * on the reference and simd tables; with few particles the batch stays
 * on the calling thread (also the same), while the scale filter still
 * samples beside the judge on tracked frames. */
static void
test_threads (void)
{
  /* 400 particles of 4 cells: batches of 1600 cell boxes, shared; 100
   * particles (400) stay on the calling thread */
  enum { N = 30, P = 400 };
  static LspfResult r1[N], r2[N];
  static LspfParticle p1[N * P], p2[N * P];
  LspfDspOps *simd = lspf_dsp_new (LSPF_DSP_PATH_SIMD, NULL, NULL);
  const LspfDspOps *tables[2] = { NULL, simd };
  static const int cases[][4] = {
    /* particles, threads, then threads from frame 10 */
    {P, 2, 2}, {P, 3, 3}, {P, 1, 3}, {P, 3, 1}, {100, 3, 3}
  };

  for (int o = 0; o < 2; o++)
    for (size_t k = 0; k < sizeof (cases) / sizeof (cases[0]); k++) {
      int np = cases[k][0];

      run_threads (tables[o], np, 1, 1, -1, N, r1, p1);
      run_threads (tables[o], np, cases[k][1], cases[k][2], 10, N, r2, p2);
      CHECK (memcmp (r1, r2, sizeof (r1)) == 0, "%s, %d particles, threads "
          "%d then %d: results differ", o ? "simd" : "none", np,
          cases[k][1], cases[k][2]);
      CHECK (memcmp (p1, p2, sizeof (LspfParticle) * N * np) == 0,
          "%s, %d particles, threads %d then %d: particles differ",
          o ? "simd" : "none", np, cases[k][1], cases[k][2]);
    }
  lspf_dsp_free (simd);
}

/* The target walks out to the right, stays out, comes back. */
static void
test_lost_and_found (void)
{
  static uint8_t rgb[W * H * 3];
  LspfConfig c;
  LspfTracker *t;
  LspfFrame f = rgb_frame (rgb, W, H);
  LspfRect init = { 200, 90, TW, TH };
  LspfResult r;
  int i, x = 200, out_frames = 0, lost_when_out = 0, found_at = -1;
  int back_from = -1;

  lspf_config_init (&c);
  c.seed = 5;
  t = lspf_tracker_new (&c, NULL);
  make_frame (rgb, x, 90);
  lspf_tracker_set_target (t, &f, &init, NULL);
  for (i = 1; i < 160; i++) {
    int fully_out, fully_in;
    if (i < 50)
      x += 4;                   /* leaves: fully out from x >= 320 */
    else if (i >= 90 && x > 200)
      x -= 4;                   /* returns */
    make_frame (rgb, x, 90);
    lspf_tracker_update (t, &f, &r);
    fully_out = x >= W;
    fully_in = x + TW <= W;
    if (fully_out) {
      out_frames++;
      if (r.state == LSPF_STATE_LOST)
        lost_when_out++;
      else
        CHECK (0, "frame %d: target absent, state %d conf %.2f", i, r.state,
            r.confidence);
      CHECK (r.global || r.state == LSPF_STATE_LOST, "not searching");
    }
    if (i > 90 && fully_in && back_from < 0)
      back_from = i;
    if (back_from >= 0 && found_at < 0 && r.state == LSPF_STATE_TRACKING) {
      found_at = i;
    }
    if (found_at >= 0 && i > found_at + 3) {
      double err = hypot (r.box.x - x, r.box.y - 90);
      CHECK (r.state == LSPF_STATE_TRACKING && err <= 4.0,
          "frame %d after re-acquisition: state %d error %.1f", i, r.state,
          err);
    }
  }
  CHECK (out_frames > 20 && lost_when_out == out_frames,
      "lost on %d of %d absent frames", lost_when_out, out_frames);
  CHECK (found_at >= 0 && found_at - back_from <= 5,
      "re-acquired at frame %d, fully back at %d", found_at, back_from);
  lspf_tracker_free (t);
}

/* lost-search-interval 3: lost, one frame in three searches the whole
 * frame and the two between hold its box without a box scored; a
 * re-acquire request searches at once; the target is found again within
 * the interval of its return, as with every frame searched. */
static void
test_lost_search_interval (void)
{
  static uint8_t rgb[W * H * 3];
  LspfConfig c;
  LspfTracker *t;
  LspfFrame f = rgb_frame (rgb, W, H);
  LspfRect init = { 200, 90, TW, TH };
  LspfResult r, last;
  int i, searches = 0, held = 0, wrong = 0, since = -1, found_at = -1;

  lspf_config_init (&c);
  c.seed = 5;
  c.lost_search_interval = 3;
  t = lspf_tracker_new (&c, NULL);
  make_frame (rgb, init.x, init.y);
  lspf_tracker_set_target (t, &f, &init, NULL);
  memset (&last, 0, sizeof (last));
  for (i = 1; i < 120; i++) {
    int gone = i >= 10 && i < 80;
    if (gone)
      memcpy (rgb, bg, sizeof (bg));
    else
      make_frame (rgb, init.x, init.y);
    if (i == 40)
      lspf_tracker_reacquire (t);
    lspf_tracker_update (t, &f, &r);
    if (last.state == LSPF_STATE_LOST && gone) {
      CHECK (i != 40 || r.global, "frame 40: the request waited");
      if (r.global) {
        searches++;
        /* two held frames between searches, but for the request */
        if (since >= 0 && since != 2 && i != 40)
          wrong++;
        since = 0;
      } else {
        held++;
        since++;
        CHECK (r.state == LSPF_STATE_LOST && r.evaluations == 0
            && memcmp (&r.box, &last.box, sizeof (r.box)) == 0,
            "frame %d: a held frame changed state %d, box or scored %d",
            i, r.state, r.evaluations);
      }
    }
    if (i >= 80 && found_at < 0 && r.state == LSPF_STATE_TRACKING)
      found_at = i;
    last = r;
  }
  CHECK (wrong == 0, "%d searches not one frame in three", wrong);
  CHECK (searches >= 20 && held >= 40, "%d searches, %d held frames",
      searches, held);
  CHECK (found_at >= 80 && found_at <= 83, "found again at frame %d",
      found_at);

  /* lost with a long interval, then a shorter one: no longer wait */
  memcpy (rgb, bg, sizeof (bg));
  c.lost_search_interval = 1000;
  lspf_tracker_configure (t, &c);
  for (i = 0; i < 4; i++)
    lspf_tracker_update (t, &f, &r);
  CHECK (r.state == LSPF_STATE_LOST && !r.global, "not held: state %d",
      r.state);
  c.lost_search_interval = 2;
  lspf_tracker_configure (t, &c);
  lspf_tracker_update (t, &f, &r);
  CHECK (r.global, "a shorter interval waited longer");
  lspf_tracker_free (t);
}

/* A small target that vanishes and comes back far away in a large frame,
 * at 8 seeds: the global search's places (global-places) find it within a
 * frame of its return, where particles thrown uniformly find it later
 * (39 frames late over the 8 when written); while it is away, no place on
 * background is taken for it.  far_return() gives the frame it was found
 * at, 40 for never. */
#define BW 960
#define BH 540
#define BTW 16
#define BTH 20

static int
far_return (int places, int seed, int *lost_absent, int *absent)
{
  static uint8_t back[BW * BH * 3], rgb[BW * BH * 3];
  LspfConfig c;
  LspfTracker *t;
  LspfFrame f = rgb_frame (rgb, BW, BH);
  LspfRect init = { 100, 100, BTW, BTH };
  LspfResult r;
  int i, found = 40;

  synth_background (back, BW, BH, BW * 3, 11);
  lspf_config_init (&c);
  c.seed = seed;
  c.global_places = places;
  t = lspf_tracker_new (&c, NULL);
  memcpy (rgb, back, sizeof (back));
  synth_target (rgb, BW, BH, BW * 3, 100, 100, BTW, BTH);
  CHECK (lspf_tracker_set_target (t, &f, &init, NULL) == LSPF_OK, "set");
  *lost_absent = *absent = 0;
  for (i = 1; i < 40; i++) {
    memcpy (rgb, back, sizeof (back));
    if (i >= 20)
      synth_target (rgb, BW, BH, BW * 3, 800, 420, BTW, BTH);
    CHECK (lspf_tracker_update (t, &f, &r) == LSPF_OK, "update %d", i);
    if (i < 20) {
      (*absent)++;
      *lost_absent += r.state == LSPF_STATE_LOST;
    } else if (found == 40 && r.state == LSPF_STATE_TRACKING
        && hypot (r.box.x - 800, r.box.y - 420) <= 6.0) {
      found = i;
    }
  }
  lspf_tracker_free (t);
  return found;
}

static void
test_global_places (void)
{
  int lost, absent, seed, late = 0, late_uniform = 0;

  for (seed = 1; seed <= 8; seed++) {
    int a = far_return (16, seed, &lost, &absent);
    CHECK (lost == absent, "seed %d, absent: lost on %d of %d frames", seed,
        lost, absent);
    CHECK (a <= 21, "seed %d: found at frame %d, back at 20", seed, a);
    late += a - 20;
    a = far_return (0, seed, &lost, &absent);
    CHECK (lost == absent, "seed %d, uniformly, absent: lost on %d of %d "
        "frames", seed, lost, absent);
    late_uniform += a - 20;
  }
  printf ("global places: found %d frames late over 8 seeds, uniformly %d\n",
      late, late_uniform);
  CHECK (late < late_uniform, "places %d frames late, uniformly %d", late,
      late_uniform);
}

/* Packed RGB to I420 (BT.601 limited range, chroma of each 2x2 block's
 * top-left pixel): the frame a camera would give. */
static void
rgb_to_i420 (const uint8_t * rgb, int w, int h, uint8_t * yuv, LspfFrame * f)
{
  uint8_t *yp = yuv, *up = yuv + (size_t) w * h;
  uint8_t *vp = up + (size_t) (w / 2) * (h / 2);
  int x, y;

  for (y = 0; y < h; y++)
    for (x = 0; x < w; x++) {
      const uint8_t *p = rgb + ((size_t) y * w + x) * 3;
      yp[(size_t) y * w + x] = (uint8_t) (((66 * p[0] + 129 * p[1] + 25
                  * p[2] + 128) >> 8) + 16);
      if (!(x & 1) && !(y & 1)) {
        size_t c = (size_t) (y / 2) * (w / 2) + x / 2;
        up[c] = (uint8_t) (((-38 * p[0] - 74 * p[1] + 112 * p[2] + 128)
                >> 8) + 128);
        vp[c] = (uint8_t) (((112 * p[0] - 94 * p[1] - 18 * p[2] + 128)
                >> 8) + 128);
      }
    }
  memset (f, 0, sizeof (*f));
  f->format = LSPF_FORMAT_I420;
  f->width = w;
  f->height = h;
  f->planes[0] = yp;
  f->planes[1] = up;
  f->planes[2] = vp;
  f->strides[0] = w;
  f->strides[1] = f->strides[2] = w / 2;
}

/* sample-rows: a tall target (about 100 rows, so 1 in 3 or 2 of the
 * frame's rows at 32) that vanishes and comes back far away, in packed
 * RGB (a view of the rows) and I420 (a row at a time), against every row
 * counted.  Up to the first whole-frame search the two track bit for
 * bit; the searches count 1 in 2 or 3 rows, say lost where every row
 * does while the target is away, and find it no later than a frame
 * after. */
static void
test_sample_rows (void)
{
  static uint8_t back[BW * BH * 3], rgb[BW * BH * 3];
  static uint8_t yuv[BW * BH * 3 / 2];
  int fmt, seed, n_absent = 0;

  synth_background (back, BW, BH, BW * 3, 7);
  for (fmt = 0; fmt < 2; fmt++)
    for (seed = 1; seed <= 3; seed++) {
      LspfConfig c;
      LspfTracker *t[2];
      LspfRect init = { 100, 100, 24, 100 };
      LspfResult r[2];
      LspfFrame f;
      int i, k, found[2] = { -1, -1 }, lost = 0, absent = 0;

      lspf_config_init (&c);
      c.seed = seed;
      for (k = 0; k < 2; k++) {
        c.sample_rows = k ? 32 : 0;
        t[k] = lspf_tracker_new (&c, NULL);
      }
      for (i = 0; i < 40; i++) {
        memcpy (rgb, back, sizeof (back));
        if (i < 10)
          synth_target (rgb, BW, BH, BW * 3, 100 + 4 * i, 100 + 2 * i, 24, 100);
        else if (i >= 20)
          synth_target (rgb, BW, BH, BW * 3, 700, 300, 24, 100);
        if (fmt)
          rgb_to_i420 (rgb, BW, BH, yuv, &f);
        else
          f = rgb_frame (rgb, BW, BH);
        for (k = 0; k < 2; k++) {
          if (i == 0)
            CHECK (lspf_tracker_set_target (t[k], &f, &init, &r[k])
                == LSPF_OK, "set");
          else
            CHECK (lspf_tracker_update (t[k], &f, &r[k]) == LSPF_OK,
                "update %d", i);
        }
        if (i < 10)
          CHECK (!r[0].global && !r[1].global && r[0].state == r[1].state
              && r[0].confidence == r[1].confidence
              && !memcmp (&r[0].box, &r[1].box, sizeof (LspfRect)),
              "format %d seed %d frame %d: tracked frames differ", fmt, seed,
              i);
        if (r[1].global)
          CHECK (t[1]->map_step >= 2 && t[1]->map_step <= 3
              && t[1]->map_region.height == (BH + t[1]->map_step - 1)
              / t[1]->map_step, "format %d seed %d frame %d: rows 1 in %d, "
              "%d of them", fmt, seed, i, t[1]->map_step,
              t[1]->map_region.height);
        else
          CHECK (t[1]->map_step == 1, "frame %d tracked: rows 1 in %d", i,
              t[1]->map_step);
        if (i >= 10 && i < 20 && r[0].state == LSPF_STATE_LOST) {
          absent++;
          lost += r[1].state == LSPF_STATE_LOST;
        }
        for (k = 0; k < 2; k++)
          if (i >= 20 && found[k] < 0 && r[k].state == LSPF_STATE_TRACKING
              && hypot (r[k].box.x - 700, r[k].box.y - 300) <= 6.0)
            found[k] = i;
      }
      CHECK (lost == absent, "format %d seed %d: lost on %d of %d absent "
          "frames", fmt, seed, lost, absent);
      CHECK (found[0] >= 20 && found[1] >= 20 && found[1] <= found[0] + 1,
          "format %d seed %d: found at frame %d, every row at %d", fmt, seed,
          found[1], found[0]);
      n_absent += absent;
      for (k = 0; k < 2; k++)
        lspf_tracker_free (t[k]);
    }
  /* the searches ran: most absent frames are lost with every row */
  CHECK (n_absent >= 30, "lost with every row on %d of 60 absent frames",
      n_absent);
}

/* The confidence's parts in LspfResult, as the target leaves and comes
 * back: the colour confidence in [0,1], the judge's PSR where it
 * answered, and under Bolme's failure level 7 the state lost (its cap);
 * without the template, no PSR and the colour confidence is the
 * confidence. */
static void
test_confidence_parts (void)
{
  static uint8_t rgb[W * H * 3];
  LspfConfig c;
  int pass;

  lspf_config_init (&c);
  c.seed = 5;
  for (pass = 0; pass < 2; pass++) {
    LspfTracker *t;
    LspfFrame f = rgb_frame (rgb, W, H);
    LspfRect init = { 200, 90, TW, TH };
    LspfResult r;
    int i, x = 200, judged = 0, failed = 0;

    if (pass == 1)
      c.template_weight = 0.0;
    t = lspf_tracker_new (&c, NULL);
    make_frame (rgb, x, 90);
    CHECK (lspf_tracker_set_target (t, &f, &init, &r) == LSPF_OK, "target");
    CHECK (r.colour_confidence == 1.0 && r.judge_psr == -1.0,
        "at selection: colour %.2f, psr %.2f", r.colour_confidence,
        r.judge_psr);
    for (i = 1; i < 140; i++) {
      if (i < 50)
        x += 4;
      else if (i >= 90 && x > 200)
        x -= 4;
      make_frame (rgb, x, 90);
      CHECK (lspf_tracker_update (t, &f, &r) == LSPF_OK, "update %d", i);
      CHECK (r.colour_confidence >= 0.0 && r.colour_confidence <= 1.0,
          "frame %d: colour confidence %g", i, r.colour_confidence);
      if (pass == 1) {
        CHECK (r.judge_psr == -1.0 && r.confidence == r.colour_confidence,
            "no template, frame %d: psr %g, confidence %g of %g", i,
            r.judge_psr, r.confidence, r.colour_confidence);
        continue;
      }
      if (r.judge_psr >= 0.0)
        judged++;
      if (r.judge_psr >= 0.0 && r.judge_psr < 7.0) {
        failed++;
        CHECK (r.confidence < c.lost_threshold
            && r.state == LSPF_STATE_LOST, "frame %d: psr %.1f, "
            "confidence %.2f, state %d", i, r.judge_psr, r.confidence,
            r.state);
      }
    }
    if (pass == 0)
      CHECK (judged > 100 && failed > 0, "judged %d frames, %d failures",
          judged, failed);
    lspf_tracker_free (t);
  }
}

/* Fills the frame with noisy orange, or draws a @tw x @th patch of it. */
static void
orange (uint8_t * rgb, int x0, int y0, int tw, int th)
{
  uint32_t s = 77;
  int x, y;
  for (y = y0; y < y0 + th; y++)
    for (x = x0; x < x0 + tw; x++) {
      uint8_t *p = rgb + ((size_t) y * W + x) * 3;
      p[0] = (uint8_t) (230 + synth_rand (&s) % 21);
      p[1] = (uint8_t) (130 + synth_rand (&s) % 21);
      p[2] = (uint8_t) (10 + synth_rand (&s) % 21);
    }
}

/* A plain orange target, then frames that are orange all over (a wall of
 * its colour in front of the camera): every box matches as well, so the
 * weights spread out and the target is lost, though the score stays
 * high; the search does not take the wall for it; it is found again when
 * it is back.  Without the spread the tracker stays on the wall.  A big
 * target is lost as soon. */
static void
test_look_alike (void)
{
  static uint8_t rgb[W * H * 3];
  LspfFrame f = rgb_frame (rgb, W, H);
  int k;

  /* plain spread off; on; on, with a target of 120 x 100 */
  for (k = 0; k < 3; k++) {
    LspfRect init = { 140, 100, TW, TH };
    int limit = k > 0;
    LspfConfig c;
    LspfTracker *t;
    LspfResult r;
    int i, wall = 0, lost = 0, first_lost = -1, found_at = -1;

    if (k == 2) {
      init.x = 100;
      init.y = 70;
      init.width = 120;
      init.height = 100;
    }
    lspf_config_init (&c);
    if (!limit) {
      /* The colour model alone: the template would see the wall (next
       * test) */
      c.lost_spread = 0.0;
      c.template_weight = 0.0;
      c.scale_rate = 0.0;
    }
    t = lspf_tracker_new (&c, NULL);
    memcpy (rgb, bg, sizeof (bg));
    orange (rgb, init.x, init.y, init.width, init.height);
    lspf_tracker_set_target (t, &f, &init, NULL);
    for (i = 1; i < 120; i++) {
      memcpy (rgb, bg, sizeof (bg));
      if (i >= 20 && i < 80)
        orange (rgb, 0, 0, W, H);
      else
        orange (rgb, init.x, init.y, init.width, init.height);
      lspf_tracker_update (t, &f, &r);
      if (i >= 20 && i < 80) {
        wall++;
        lost += r.state == LSPF_STATE_LOST;
        if (r.state == LSPF_STATE_LOST && first_lost < 0)
          first_lost = i;
        if (first_lost >= 0)
          CHECK (r.state == LSPF_STATE_LOST, "frame %d: the wall was taken"
              " for the target (confidence %.2f)", i, r.confidence);
      } else if (i >= 80 && found_at < 0 && r.state == LSPF_STATE_TRACKING
          && abs (r.box.x - init.x) <= 4 && abs (r.box.y - init.y) <= 4) {
        found_at = i;
      }
    }
    if (limit) {
      /* the cloud must diffuse over the wall first: a step a frame, and
       * the yardstick is at most 8 steps however big the target */
      CHECK (first_lost >= 20 && first_lost < (k == 2 ? 40 : 30),
          "%dx%d: lost at frame %d, the wall from 20", init.width,
          init.height, first_lost);
      CHECK (found_at >= 80 && found_at <= 85, "%dx%d: found again at frame"
          " %d", init.width, init.height, found_at);
    } else {
      CHECK (lost == 0, "without the spread: lost on %d of %d frames", lost,
          wall);
    }
    lspf_tracker_free (t);
  }
}

/* The same wall with the spread off but the template on (the defaults):
 * a plain wall gives the template's answer no peak (PSR under Bolme's 7),
 * so the template says lost where the colours cannot; and the target
 * back in its place is taken again. */
static void
test_wall_template (void)
{
  static uint8_t rgb[W * H * 3];
  LspfFrame f = rgb_frame (rgb, W, H);
  LspfRect init = { 140, 100, TW, TH };
  LspfConfig c;
  LspfTracker *t;
  LspfResult r;
  int i, lost = 0, back = -1;

  lspf_config_init (&c);
  c.lost_spread = 0.0;
  CHECK (c.template_weight > 0.0, "the template is on by default");
  t = lspf_tracker_new (&c, NULL);
  memcpy (rgb, bg, sizeof (bg));
  orange (rgb, init.x, init.y, init.width, init.height);
  lspf_tracker_set_target (t, &f, &init, NULL);
  for (i = 1; i < 120; i++) {
    int wall = i >= 20 && i < 80;
    memcpy (rgb, bg, sizeof (bg));
    if (wall)
      orange (rgb, 0, 0, W, H);
    else
      orange (rgb, init.x, init.y, init.width, init.height);
    lspf_tracker_update (t, &f, &r);
    if (wall)
      lost += r.state == LSPF_STATE_LOST;
    else if (i >= 80 && back < 0 && r.state == LSPF_STATE_TRACKING
        && abs (r.box.x - init.x) <= 4 && abs (r.box.y - init.y) <= 4)
      back = i;
  }
  CHECK (lost >= 54, "template on, spread off: lost on %d of 60 wall "
      "frames", lost);
  CHECK (back >= 80 && back <= 90, "found again at frame %d", back);
  lspf_tracker_free (t);
}

/* Grey blocks of two levels, 4 pixels square, each block's level from
 * its position: the same two levels the target is made of, so that its
 * colours are its surroundings'. */
static void
grey_scene (uint8_t * rgb, int tx, int ty, int lamp)
{
  int x, y;

  for (y = 0; y < H; y++)
    for (x = 0; x < W; x++) {
      int in = x >= tx && x < tx + TW && y >= ty && y < ty + TH;
      /* the target: diagonal stripes; around it: a hashed mosaic */
      int hi = in ? ((x - tx + y - ty) / 6) & 1
          : (int) (((unsigned) (x / 4) * 2654435761u
              ^ (unsigned) (y / 4) * 40503u) >> 7) & 1;
      int v = (hi ? 70 : 30) + (in ? lamp : 0);
      uint8_t *p = rgb + ((size_t) y * W + x) * 3;
      p[0] = p[1] = p[2] = (uint8_t) v;
    }
}

/* A target of low contrast (its colours those of its surroundings) lit
 * by a lamp that its surroundings do not get: its colour match falls
 * while its stripes stay, and the template's judge alone says it is
 * there (lspf_filters_judge()). */
static void
test_low_contrast (void)
{
  static uint8_t rgb[W * H * 3];
  LspfFrame f = rgb_frame (rgb, W, H);
  LspfRect init = { 140, 100, TW, TH };
  LspfConfig c;
  LspfTracker *t;
  LspfResult r;
  int i, lost = 0, off = 0, doubt = 0;

  lspf_config_init (&c);
  t = lspf_tracker_new (&c, NULL);
  grey_scene (rgb, init.x, init.y, 0);
  CHECK (lspf_tracker_set_target (t, &f, &init, &r) == LSPF_OK
      && r.contrast < LSPF_LOW_CONTRAST, "low contrast: %.3f", r.contrast);
  for (i = 1; i < 80; i++) {
    int lamp = i < 30 ? 0 : (i < 40 ? (i - 30) * 4 : 40);
    grey_scene (rgb, init.x, init.y, lamp);
    lspf_tracker_update (t, &f, &r);
    if (i >= 30) {
      lost += r.state != LSPF_STATE_TRACKING;
      off += abs (r.box.x - init.x) > 4 || abs (r.box.y - init.y) > 4;
      doubt += r.confidence < c.reacquire_threshold;
    }
    if (getenv ("TEST_VERBOSE"))
      printf ("low contrast %d: state %d box %d,%d c %.3f s %.3f\n", i,
          r.state, r.box.x, r.box.y, r.confidence, r.score);
  }
  CHECK (lost <= 2, "lit: lost on %d of 50 frames", lost);
  CHECK (off <= 2, "lit: box off the target on %d of 50 frames", off);
  /* Blended with the colours, the confidence would fall to about
   * lost_threshold: a confidence the judge would no longer learn from. */
  CHECK (doubt <= 2, "lit: confidence under reacquire_threshold on %d of 50 "
      "frames", doubt);
  lspf_tracker_free (t);
}

/* Background weighting: a small orange target in a box that is mostly
 * the green around it.  When the target goes, the green left in the box
 * still matches three quarters of a plain model; with the green bins
 * weighted down it matches much less, and the tracker follows the
 * target alike while it is there.  Above the background level of the
 * scene the model stays plain. */
static void
test_background_weight (void)
{
  static uint8_t rgb[W * H * 3];
  LspfFrame f = rgb_frame (rgb, W, H);
  LspfRect init = { 140, 100, 40, 40 };
  double gone[3];
  int k;

  /* plain; weighted; weighted only above a level this scene is under */
  for (k = 0; k < 3; k++) {
    LspfConfig c;
    LspfTracker *t;
    LspfResult r;
    int i, x, y;

    lspf_config_init (&c);
    c.background_weight = k ? 1.0 : 0.0;
    c.background_level = k == 2 ? 1.0 : 0.0;
    c.grad_weight = 0.0;        /* colour alone: the weights are colour's */
    t = lspf_tracker_new (&c, NULL);
    for (i = 0; i < 12; i++) {
      for (y = 0; y < H; y++)
        for (x = 0; x < W; x++) {
          uint8_t *p = rgb + ((size_t) y * W + x) * 3;
          /* green, with a blue column in ten: the weights go by how
           * much of the ring a colour takes against the rarest one */
          p[0] = 30;
          p[1] = (uint8_t) (x % 10 ? 150 + (x * 7 + y * 13) % 11 : 40);
          p[2] = (uint8_t) (x % 10 ? 40 : 200);
        }
      if (i < 11)
        orange (rgb, init.x + 10 + i, init.y + 10, 20, 20);
      if (i == 0) {
        CHECK (lspf_tracker_set_target (t, &f, &init, &r) == LSPF_OK &&
            r.confidence == 1.0, "weight %d: set target", k);
        continue;
      }
      CHECK (lspf_tracker_update (t, &f, &r) == LSPF_OK, "update");
      if (i < 11)
        CHECK (abs (r.box.x - (init.x + i)) <= 4
            && abs (r.box.y - init.y) <= 4, "weight %d frame %d: box at "
            "%d,%d", k, i, r.box.x, r.box.y);
    }
    gone[k] = r.score;
    lspf_tracker_free (t);
  }
  CHECK (gone[1] < gone[0] - 0.2, "score of the green without the target: "
      "%.3f weighted, %.3f plain", gone[1], gone[0]);
  CHECK (gone[2] == gone[0], "under the background level: %.3f, plain "
      "%.3f", gone[2], gone[0]);
}

/* The target at (x0, y0), its bands turned from red, orange and yellow
 * towards magenta, rose and violet by @a (0..1). */
static void
changed_target (uint8_t * rgb, int x0, int y0, double a)
{
  static const int from[3][3] = { {220, 30, 30}, {240, 140, 20},
  {230, 220, 40}
  };
  static const int to[3][3] = { {210, 40, 190}, {240, 60, 120},
  {150, 60, 230}
  };
  int x, y, k;

  for (y = y0; y < y0 + TH; y++)
    for (x = x0; x < x0 + TW; x++) {
      uint8_t *p;
      int u = x - x0, v = y - y0, band = v * 3 / TH;
      if (x < 0 || x >= W || y < 0 || y >= H)
        continue;
      p = rgb + ((size_t) y * W + x) * 3;
      for (k = 0; k < 3; k++)
        p[k] = (uint8_t) ((1.0 - a) * from[band][k] + a * to[band][k]);
      if (((u / 4) + (v / 4)) & 1)
        p[0] = (uint8_t) (p[0] - 40);
    }
}

/* The model update: over 120 frames of a target whose colours waver a
 * little, in a box twice its size, the running model learns it and the
 * boxes stay on it (and differ from those of the first model alone: the
 * update acts).  Then it is gone, and the updated tracker reports it lost
 * on every frame, as the first model alone does.  Half of each box was
 * background, which the running model learned too: judged by that model
 * instead of the first, the tracker takes background for the target. */
static void
test_model_update (void)
{
  static uint8_t rgb[W * H * 3];
  static LspfRect boxes[2][120];
  LspfFrame f = rgb_frame (rgb, W, H);
  int k, i, differ = 0;

  for (k = 0; k < 2; k++) {
    LspfConfig c;
    LspfTracker *t;
    LspfResult r;
    LspfRect init;
    int tx, ty, far = 0, tracked_absent = 0;

    lspf_config_init (&c);
    c.seed = 3;
    c.model_update = k ? 0.05 : 0.0;
    /* The colour models' update alone, in a box half background: the
     * template would learn that background with the target. */
    c.template_weight = 0.0;
    c.scale_rate = 0.0;
    t = lspf_tracker_new (&c, NULL);
    for (i = 0; i < 160; i++) {
      path (i, &tx, &ty);
      memcpy (rgb, bg, sizeof (bg));
      if (i < 120)
        changed_target (rgb, tx, ty, 0.03 * (1.0 + sin (i * 0.4)));
      if (i == 0) {
        init.x = tx - TW / 2;
        init.y = ty - TH / 2;
        init.width = 2 * TW;
        init.height = 2 * TH;
        CHECK (lspf_tracker_set_target (t, &f, &init, NULL) == LSPF_OK,
            "set target");
        continue;
      }
      CHECK (lspf_tracker_update (t, &f, &r) == LSPF_OK, "update %d", i);
      if (i < 120) {
        boxes[k][i] = r.box;
        far += hypot (r.box.x + TW / 2 - tx, r.box.y + TH / 2 - ty) > 10.0;
      } else if (i >= 125) {
        tracked_absent += r.state == LSPF_STATE_TRACKING;
      }
    }
    CHECK (far == 0, "update %.2f: %d of 119 frames more than 10 px off",
        c.model_update, far);
    CHECK (tracked_absent == 0, "update %.2f: %d absent frames reported "
        "tracking", c.model_update, tracked_absent);
    lspf_tracker_free (t);
  }
  for (i = 1; i < 120; i++)
    differ += memcmp (&boxes[0][i], &boxes[1][i], sizeof (LspfRect)) != 0;
  CHECK (differ > 0, "the update changed no box");
}

/* Distractors: after a steady track the target vanishes, and the place
 * where it is lost (background) is remembered.  A box there that looks
 * more like that background than like the target (a quarter of the
 * target showing) then scores lower than it would without the memory;
 * the whole target coming back there matches it better than the
 * remembered background, and is found.  A loss after a short track is
 * not remembered: the run is the same as without the memory. */
static void
test_distractors (void)
{
  static uint8_t rgb[W * H * 3];
  LspfFrame f = rgb_frame (rgb, W, H);
  LspfRect init = { 140, 100, TW, TH };
  double part[2][2];
  int found[2][2], k, steady;

  for (steady = 0; steady < 2; steady++) {
    int track = steady ? 110 : 20;
    for (k = 0; k < 2; k++) {
      LspfConfig c;
      LspfTracker *t;
      LspfResult r;
      int i;

      lspf_config_init (&c);
      c.distractors = k ? 4 : 0;
      t = lspf_tracker_new (&c, NULL);
      memcpy (rgb, bg, sizeof (bg));
      orange (rgb, init.x, init.y, init.width, init.height);
      lspf_tracker_set_target (t, &f, &init, NULL);
      part[steady][k] = 0.0;
      found[steady][k] = -1;
      for (i = 1; i < track + 80; i++) {
        int j = i - track;      /* frames since the target went */
        memcpy (rgb, bg, sizeof (bg));
        if (j < 0 || j >= 50)
          orange (rgb, init.x, init.y, init.width, init.height);
        else if (j >= 30)
          orange (rgb, init.x, init.y, init.width / 4, init.height);
        lspf_tracker_update (t, &f, &r);
        if (j == -1)
          CHECK (r.state == LSPF_STATE_TRACKING, "track %d memory %d: "
              "lost before the target went", track, k);
        if (j >= 30 && j < 50) {
          CHECK (r.state == LSPF_STATE_LOST, "track %d memory %d frame %d:"
              " a quarter of the target taken for it", track, k, i);
          part[steady][k] += r.score / 20;
        }
        if (j >= 50 && found[steady][k] < 0 && r.state == LSPF_STATE_TRACKING
            && abs (r.box.x - init.x) <= 4 && abs (r.box.y - init.y) <= 4)
          found[steady][k] = j - 50;
      }
      CHECK (found[steady][k] >= 0 && found[steady][k] <= 5, "track %d "
          "memory %d: found again %d frames after its return", track, k,
          found[steady][k]);
      lspf_tracker_free (t);
    }
  }
  CHECK (part[1][1] < part[1][0] - 0.03, "steady track: best score with a "
      "quarter of the target %.3f with the memory, %.3f without",
      part[1][1], part[1][0]);
  CHECK (part[0][1] == part[0][0], "short track: %.3f with the memory, "
      "%.3f without", part[0][1], part[0][0]);
}

/* Other formats: the same video through I420 and BGRx views. */
static void
test_formats (void)
{
  static uint8_t rgb[W * H * 3], bgrx[W * H * 4 + 64 * H],
      yuv[W * H * 3 / 2];
  LspfConfig c;
  int fmt;

  lspf_config_init (&c);
  c.seed = 3;
  for (fmt = 0; fmt < 2; fmt++) {
    LspfTracker *t = lspf_tracker_new (&c, NULL);
    LspfFrame f;
    LspfResult r;
    double worst = 0;
    int i, tx, ty, stride = W * 4 + 64;

    memset (&f, 0, sizeof (f));
    f.width = W;
    f.height = H;
    if (fmt == 0) {
      f.format = LSPF_FORMAT_BGRX;
      f.planes[0] = bgrx;
      f.strides[0] = stride;      /* padded rows */
    } else {
      f.format = LSPF_FORMAT_I420;
      f.planes[0] = yuv;
      f.planes[1] = yuv + W * H;
      f.planes[2] = yuv + W * H + W * H / 4;
      f.strides[0] = W;
      f.strides[1] = f.strides[2] = W / 2;
    }
    for (i = 0; i < 80; i++) {
      int x, y;
      path (i, &tx, &ty);
      make_frame (rgb, tx, ty);
      for (y = 0; y < H; y++) {
        for (x = 0; x < W; x++) {
          const uint8_t *p = rgb + (y * W + x) * 3;
          if (fmt == 0) {
            uint8_t *q = bgrx + y * stride + x * 4;
            q[0] = p[2];
            q[1] = p[1];
            q[2] = p[0];
            q[3] = 0xff;
          } else {
            /* BT.601 limited range, chroma from the top-left pixel. */
            double R = p[0], G = p[1], B = p[2];
            yuv[y * W + x] = (uint8_t) (16 + 0.257 * R + 0.504 * G +
                0.098 * B + 0.5);
            if (!(x & 1) && !(y & 1)) {
              int ci = (y / 2) * (W / 2) + x / 2;
              yuv[W * H + ci] = (uint8_t) (128 - 0.148 * R - 0.291 * G +
                  0.439 * B + 0.5);
              yuv[W * H + W * H / 4 + ci] = (uint8_t) (128 + 0.439 * R -
                  0.368 * G - 0.071 * B + 0.5);
            }
          }
        }
      }
      if (i == 0) {
        LspfRect init = { tx, ty, TW, TH };
        CHECK (lspf_tracker_set_target (t, &f, &init, &r) == LSPF_OK,
            "format %d: set target", fmt);
      } else {
        double err;
        lspf_tracker_update (t, &f, &r);
        /* centres: the scale filter may resize the box */
        err = hypot (r.box.x + r.box.width / 2.0 - (tx + TW / 2.0),
            r.box.y + r.box.height / 2.0 - (ty + TH / 2.0));
        if (err > worst)
          worst = err;
      }
    }
    CHECK (worst <= 5.0, "format %s: error up to %.1f px",
        fmt ? "I420" : "BGRx", worst);
    lspf_tracker_free (t);
  }
}

/* A global search's edge map, made by tiles under the boxes read
 * (lspf_make_map()'s edges_later), equals the whole map under them, on
 * both paths, for boxes across tile and frame edges, in a region at the
 * frame's origin and in one off it, on every row and on 1 in 3 rows (a
 * search for boxes of 100 rows, sample-rows 32: the map's rows are those
 * frame rows); and it is not made whole. */
static void
test_edges_later (void)
{
  enum { FW = 333, FH = 211, N = 40 };
  static uint8_t rgb[FW * FH * 3], lazy[FW * FH];
  LspfFrame f = rgb_frame (rgb, FW, FH);
  const LspfRect regions[2] = { {0, 0, FW, FH}, {17, 9, 290, 181} };
  const LspfRect sel = { 150, 90, TW, TH };
  LspfDspOps *simd = lspf_dsp_new (LSPF_DSP_PATH_SIMD, NULL, NULL);
  const LspfDspOps *tables[2] = { NULL, simd };
  LspfRect boxes[N];
  uint32_t seed = 7;

  synth_background (rgb, FW, FH, FW * 3, 99);
  synth_target (rgb, FW, FH, FW * 3, sel.x, sel.y, TW, TH);
  for (int o = 0; o < 2; o++)
    for (int k = 0; k < 2; k++)
      for (int h = 0; h <= 100; h += 100) {
        const LspfRect *r = &regions[k], *m;
        LspfConfig c;
        LspfTracker *t;
        long bad = 0, unmade = 0;
        int s;

        lspf_config_init (&c);
        t = lspf_tracker_new (&c, tables[o]);
        CHECK (lspf_tracker_set_target (t, &f, &sel, NULL) == LSPF_OK,
            "no target");
        for (int i = 0; i < N; i++) {
          boxes[i].x = r->x - 20 + (int) (synth_rand (&seed)
              % (r->width + 20));
          boxes[i].y = r->y - 20 + (int) (synth_rand (&seed)
              % (r->height + 20));
          boxes[i].width = 1 + (int) (synth_rand (&seed) % 40);
          boxes[i].height = 1 + (int) (synth_rand (&seed) % 40);
        }
        /* over the region's last, partial tiles and past the frame */
        boxes[0].x = r->x + r->width - 5;
        boxes[0].y = r->y + r->height - 7;
        lspf_set_map_step (t, h);
        s = t->map_step;
        CHECK (s == (h ? 3 : 1), "boxes of %d rows: rows 1 in %d", h, s);
        CHECK (lspf_make_map (t, &f, r, 1) == LSPF_OK, "no map");
        lspf_box_histograms (t, boxes, N, 0);
        m = &t->map_region;
        memcpy (lazy, t->gmap, (size_t) m->width * m->height);
        CHECK (lspf_make_map (t, &f, r, 0) == LSPF_OK, "no map");
        for (int y = 0; y < m->height; y++)
          for (int x = 0; x < m->width; x++) {
            int fx = m->x + x, fy = (m->y + y) * s, under = 0;
            size_t at = (size_t) y * m->width + x;
            for (int i = 0; i < N && !under; i++)
              under = fx >= boxes[i].x && fx < boxes[i].x + boxes[i].width
                  && fy >= boxes[i].y && fy < boxes[i].y + boxes[i].height;
            if (under)
              bad += lazy[at] != t->gmap[at];
            else
              unmade += lazy[at] != t->gmap[at];
          }
        CHECK (bad == 0, "%s, region %d, rows 1 in %d: %ld edge pixels "
            "under boxes differ", o ? "simd" : "none", k, s, bad);
        CHECK (unmade > 0, "%s, region %d, rows 1 in %d: the edge map was "
            "made whole", o ? "simd" : "none", k, s);
        if (s > 1) {
          /* its rows are the every-row map's rows y % s == 0 */
          LspfRect mr = *m;
          memcpy (lazy, t->gmap, (size_t) mr.width * mr.height);
          lspf_set_map_step (t, 0);
          CHECK (lspf_make_map (t, &f, r, 0) == LSPF_OK, "no map");
          bad = 0;
          for (int y = 0; y < mr.height; y++)
            bad += memcmp (lazy + (size_t) y * mr.width, t->gmap
                + (size_t) ((mr.y + y) * s - r->y) * r->width, mr.width)
                != 0;
          CHECK (bad == 0, "%s, region %d: %ld of the map's rows 1 in %d "
              "differ from the frame's", o ? "simd" : "none", k, bad, s);
        }
        lspf_tracker_free (t);
      }
  lspf_dsp_free (simd);
}

/* Fewer edge bins after a whole edge map of more: the tiles a global
 * search leaves unmade hold the former bins, and the simd histograms'
 * column counts, which pass over them, still give the reference's
 * scores for boxes close together (a former bin past this binning's
 * would count in the next column's). */
static void
test_edges_later_rebinned (void)
{
  enum { N = 60 };
  static uint8_t rgb[W * H * 3];
  static double scores[2][N];
  LspfFrame f = rgb_frame (rgb, W, H);
  const LspfRect full = { 0, 0, W, H }, sel = { 150, 90, TW, TH };
  LspfDspOps *simd = lspf_dsp_new (LSPF_DSP_PATH_SIMD, NULL, NULL);
  const LspfDspOps *tables[2] = { NULL, simd };
  LspfRect boxes[N];
  uint32_t seed = 11;

  make_frame (rgb, sel.x, sel.y);
  for (int i = 0; i < N; i++) {
    boxes[i] = sel;
    boxes[i].x += (int) (synth_rand (&seed) % 11) - 5;
    boxes[i].y += (int) (synth_rand (&seed) % 11) - 5;
  }
  /* one box above the others and to their left: the columns between
   * are counted over the others' rows, outside every box */
  boxes[0].x = 40;
  boxes[0].y = 10;
  for (int o = 0; o < 2; o++) {
    LspfConfig c;
    LspfTracker *t;

    lspf_config_init (&c);
    c.grad_bins = 16;
    t = lspf_tracker_new (&c, tables[o]);
    CHECK (lspf_tracker_set_target (t, &f, &sel, NULL) == LSPF_OK,
        "no target");
    CHECK (lspf_make_map (t, &f, &full, 0) == LSPF_OK, "no map");
    c.grad_bins = 4;
    CHECK (lspf_tracker_configure (t, &c) == LSPF_OK, "configure");
    CHECK (lspf_tracker_set_target (t, &f, &sel, NULL) == LSPF_OK,
        "no target");
    CHECK (lspf_make_map (t, &f, &full, 1) == LSPF_OK, "no map");
    lspf_score_boxes (t, boxes, N, 0, 0, scores[o]);
    lspf_tracker_free (t);
  }
  CHECK (memcmp (scores[0], scores[1], sizeof (scores[0])) == 0,
      "none and simd differ on a global search after fewer edge bins");
  lspf_dsp_free (simd);
}

/* Edges: tiny frames, boxes outside or larger than the frame, size
 * changes, misuse. */
static void
test_edges (void)
{
  uint8_t px[3] = { 200, 20, 20 }, big[64 * 48 * 3] = { 0 };
  LspfConfig c;
  LspfTracker *t;
  LspfFrame f1 = rgb_frame (px, 1, 1), f2 = rgb_frame (big, 64, 48);
  LspfResult r;
  LspfRect b;
  int i;

  lspf_config_init (&c);
  t = lspf_tracker_new (&c, NULL);
  CHECK (t != NULL, "new");
  CHECK (lspf_tracker_update (t, &f1, &r) == LSPF_ERROR_NO_TARGET
      && r.state == LSPF_STATE_IDLE, "update without target");

  b = (LspfRect) { 5, 5, 10, 10 };
  CHECK (lspf_tracker_set_target (t, &f1, &b, &r) == LSPF_ERROR_EMPTY_BOX,
      "box outside a 1x1 frame");
  b = (LspfRect) { 0, 0, 0, 10 };
  CHECK (lspf_tracker_set_target (t, &f1, &b, &r) == LSPF_ERROR_EMPTY_BOX,
      "zero width");
  b = (LspfRect) { -3, -3, -10, 10 };
  CHECK (lspf_tracker_set_target (t, &f1, &b, &r) == LSPF_ERROR_EMPTY_BOX,
      "negative width");
  b = (LspfRect) { 2147483000, 0, 2147483000, 10 };
  CHECK (lspf_tracker_set_target (t, &f1, &b, &r) == LSPF_ERROR_EMPTY_BOX,
      "overflowing box");
  b = (LspfRect) { -100, -100, 1000, 1000 };
  CHECK (lspf_tracker_set_target (t, &f1, &b, &r) == LSPF_OK
      && r.box.x == 0 && r.box.y == 0 && r.box.width == 1
      && r.box.height == 1, "box over a 1x1 frame clamps to it");
  for (i = 0; i < 5; i++)
    CHECK (lspf_tracker_update (t, &f1, &r) == LSPF_OK
        && r.box.width == 1 && r.score == 1.0, "1x1 update %d", i);

  /* The frame grows, then shrinks back: the box stays inside. */
  synth_background (big, 64, 48, 64 * 3, 7);
  for (i = 0; i < 5; i++) {
    CHECK (lspf_tracker_update (t, &f2, &r) == LSPF_OK, "grown frame");
    CHECK (r.box.x >= 0 && r.box.y >= 0 && r.box.x + r.box.width <= 64
        && r.box.y + r.box.height <= 48, "box inside grown frame");
  }
  CHECK (lspf_tracker_update (t, &f1, &r) == LSPF_OK
      && r.box.x == 0 && r.box.y == 0 && r.box.width == 1,
      "box clamped to the shrunk frame");

  /* A bad frame view is refused, and the tracker goes on. */
  {
    LspfFrame bad = f2;
    bad.strides[0] = 10;
    CHECK (lspf_tracker_update (t, &bad, &r) == LSPF_ERROR_BAD_FRAME,
        "short stride");
    bad = f2;
    bad.planes[0] = NULL;
    CHECK (lspf_tracker_update (t, &bad, &r) == LSPF_ERROR_BAD_FRAME,
        "no plane");
    bad = f2;
    bad.width = 0;
    CHECK (lspf_tracker_update (t, &bad, &r) == LSPF_ERROR_BAD_FRAME,
        "zero width frame");
    CHECK (lspf_tracker_update (t, &f2, &r) == LSPF_OK, "after bad frames");
  }

  /* Reconfigure while tracking: more particles, other bins, invalid. */
  c.n_particles = 1000;
  c.binning.h_bins = 12;
  CHECK (lspf_tracker_configure (t, &c) == LSPF_OK, "configure");
  CHECK (lspf_tracker_update (t, &f2, &r) == LSPF_OK, "update after");
  {
    int n;
    lspf_tracker_get_particles (t, &n);
    CHECK (n == 1000, "particles after configure: %d", n);
  }
  c.n_particles = 0;
  CHECK (lspf_tracker_configure (t, &c) == LSPF_ERROR_INVALID, "invalid");
  {
    LspfConfig now;
    lspf_tracker_get_config (t, &now);
    CHECK (now.n_particles == 1000, "invalid configure changed config");
  }
  c.n_particles = 3;
  CHECK (lspf_tracker_configure (t, &c) == LSPF_OK, "fewer particles");
  CHECK (lspf_tracker_update (t, &f2, &r) == LSPF_OK, "3 particles");

  lspf_tracker_reacquire (t);
  CHECK (lspf_tracker_update (t, &f2, &r) == LSPF_OK && r.global,
      "reacquire searches globally");
  lspf_tracker_reset (t);
  CHECK (lspf_tracker_get_state (t) == LSPF_STATE_IDLE, "reset");
  CHECK (lspf_tracker_update (t, &f2, &r) == LSPF_ERROR_NO_TARGET, "idle");
  lspf_tracker_free (t);
  lspf_tracker_free (NULL);
}

int
main (void)
{
  synth_background (bg, W, H, W * 3, 2024);
  test_follow ();
  test_determinism ();
  test_lost_and_found ();
  test_lost_search_interval ();
  test_global_places ();
  test_sample_rows ();
  test_confidence_parts ();
  test_look_alike ();
  test_wall_template ();
  test_low_contrast ();
  test_background_weight ();
  test_distractors ();
  test_model_update ();
  test_formats ();
  test_edges ();
  test_edges_later ();
  test_edges_later_rebinned ();
  test_threads ();
  return test_summary ("tracker");
}
