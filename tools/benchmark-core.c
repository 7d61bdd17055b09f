/* gst-lspf: core-level benchmark of the DSP paths
 *
 * Decodes a sequence once into memory (and an upscaled copy), then times
 * lspf_tracker_update with each kernel table on the same frames: each
 * measure x each path x local search on/off (the layout of the paper's
 * Tables 1-3), with the defaults at the paper's sizes (320x240, 40x80
 * template, 250 particles) and at 1920x1080.  Prints a Markdown table.
 *
 * Usage: benchmark-core [--seq DIR] [--frames N] [--repeat R] [--big WxH]
 *                       [--paths LIST] [--no-tables]
 *   DIR is a TLD sequence folder (NAME.mpg + init.txt), default
 *   ../shared/data/sequences/david from the source root; --big 0x0
 *   leaves the upscaled run out; LIST is a comma-separated list of
 *   paths (none,simd,opencl; default all); --no-tables prints only the
 *   feature-cost and per-kernel tables.
 *
 * After the tables: the cost of the features (the defaults against the
 * paper's tracker, LSPF_PAPER_SETTINGS) and where the
 * time goes, per kernel, through a table that forwards to each path
 * and times every call.
 *
 * SPDX-License-Identifier: LGPL-2.1-or-later
 */
#include "lspf.h"
#include "benchmark-frames.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

static double
now_ms (void)
{
  struct timespec ts;

  clock_gettime (CLOCK_MONOTONIC, &ts);
  return ts.tv_sec * 1e3 + ts.tv_nsec / 1e6;
}

static double
cpu_ms (void)
{
  struct timespec ts;

  clock_gettime (CLOCK_PROCESS_CPUTIME_ID, &ts);
  return ts.tv_sec * 1e3 + ts.tv_nsec / 1e6;
}

static int
cmp_double (const void *a, const void *b)
{
  double x = *(const double *) a, y = *(const double *) b;
  return x < y ? -1 : x > y;
}

typedef struct
{
  double ms, cpu_ms;            /* per frame, median over repeats */
  double evals;                 /* histograms compared per frame */
  int lost;                     /* frames lost in the last run */
} Timing;

/* Times the tracker with @ops on all frames of @clip, @repeat times. */
static Timing
time_run (const LspfClip * clip, const LspfRect * box, const LspfConfig * cfg,
    const LspfDspOps * ops, int repeat)
{
  double wall[16], cpu[16];
  Timing t = { 0, 0, 0, 0 };

  if (repeat > 16)
    repeat = 16;
  for (int r = 0; r < repeat; r++) {
    LspfTracker *tr = lspf_tracker_new (cfg, ops);
    LspfFrame f0 = lspf_clip_frame (clip, 0);
    LspfResult res;
    double t0, c0;
    long evals = 0;
    int lost = 0;

    lspf_tracker_set_target (tr, &f0, box, &res);
    t0 = now_ms ();
    c0 = cpu_ms ();
    for (int i = 1; i < clip->n; i++) {
      LspfFrame f = lspf_clip_frame (clip, i);
      lspf_tracker_update (tr, &f, &res);
      evals += res.evaluations;
      lost += res.state == LSPF_STATE_LOST;
    }
    wall[r] = (now_ms () - t0) / (clip->n - 1);
    cpu[r] = (cpu_ms () - c0) / (clip->n - 1);
    t.evals = (double) evals / (clip->n - 1);
    t.lost = lost;
    lspf_tracker_free (tr);
  }
  qsort (wall, repeat, sizeof (double), cmp_double);
  qsort (cpu, repeat, sizeof (double), cmp_double);
  t.ms = wall[repeat / 2];
  t.cpu_ms = cpu[repeat / 2];
  return t;
}

/* A kernel table that forwards to @inner and adds up the time of each
 * kind of call, and the area of the regions mapped. */
typedef struct
{
  LspfDspOps ops;
  const LspfDspOps *inner;
  double ms[5];                 /* bin_map, grad_map, histograms, scores,
                                 * histograms of calls of < 64 boxes */
  long calls[5];
  double region_px;
} TimedOps;

#define TIMED(o) ((TimedOps *) (o))

static void
timed_bin_map (const LspfDspOps * ops, const LspfFrame * f,
    const LspfRect * r, const LspfBinning * b, uint8_t * map, int stride)
{
  TimedOps *t = TIMED (ops);
  double t0 = now_ms ();
  t->inner->bin_map (t->inner, f, r, b, map, stride);
  t->ms[0] += now_ms () - t0;
  t->calls[0]++;
  t->region_px += (double) r->width * r->height;
}

static void
timed_grad_map (const LspfDspOps * ops, const LspfFrame * f,
    const LspfRect * r, int n_orient, int g_min, uint8_t * map, int stride,
    uint8_t * scratch)
{
  TimedOps *t = TIMED (ops);
  double t0 = now_ms ();
  if (t->inner->grad_map)
    t->inner->grad_map (t->inner, f, r, n_orient, g_min, map, stride,
        scratch);
  else
    lspf_grad_map_ref (f, r, n_orient, g_min, map, stride, scratch);
  t->ms[1] += now_ms () - t0;
  t->calls[1]++;
}

static void
timed_histograms (const LspfDspOps * ops, const uint8_t * map, int stride,
    const LspfRect * region, const LspfRect * boxes, int n, int n_bins,
    uint32_t * hists, uint32_t * totals)
{
  TimedOps *t = TIMED (ops);
  double t0 = now_ms ();
  t->inner->histograms (t->inner, map, stride, region, boxes, n, n_bins,
      hists, totals);
  t->ms[n < 64 ? 4 : 2] += now_ms () - t0;
  t->calls[n < 64 ? 4 : 2]++;
}

static void
timed_scores (const LspfDspOps * ops, LspfMeasure m, const LspfRefHist * ref,
    const uint32_t * hists, const uint32_t * totals, int n, double *scores)
{
  TimedOps *t = TIMED (ops);
  double t0 = now_ms ();
  t->inner->scores (t->inner, m, ref, hists, totals, n, scores);
  t->ms[3] += now_ms () - t0;
  t->calls[3]++;
}

static void
timed_init (TimedOps * t, const LspfDspOps * inner)
{
  memset (t, 0, sizeof (*t));
  t->inner = inner;
  t->ops.name = inner->name;
  t->ops.bin_map = timed_bin_map;
  t->ops.grad_map = timed_grad_map;
  t->ops.histograms = timed_histograms;
  t->ops.scores = timed_scores;
}

static int want_path[LSPF_DSP_PATH_COUNT] = { 1, 1, 1, 0 };
static int tables = 1;

/* The default configuration at @scale (the same search in frame pixels
 * as at 320x240); @paper: the paper's tracker (LSPF_PAPER_SETTINGS). */
static void
config_at (LspfConfig * cfg, double scale, int paper)
{
  if (paper)
    lspf_config_paper (cfg);
  else
    lspf_config_init (cfg);
  cfg->sigma_pos *= scale;
  cfg->ls_step = (int) (cfg->ls_step * scale + 0.5);
}

/* The features' cost: each path, the defaults against the paper's
 * tracker (Bhattacharyya, local search on); then the time
 * of each kernel, for the default model. */
static void
features_and_kernels (const LspfClip * clip, const LspfRect * box,
    double scale, int repeat, LspfDspOps ** ops, const int *have)
{
  double base[2] = { 0, 0 };

  printf ("\n#### cost of the features (Bhattacharyya, local search on)\n\n");
  printf ("| path | model | ms/frame | CPU ms/frame | speed-up vs none "
      "| cost vs the paper's |\n|---|---|---:|---:|---:|---:|\n");
  for (int p = 0; p < LSPF_DSP_PATH_AUTO; p++) {
    double ms[2];
    if (!have[p])
      continue;
    for (int paper = 1; paper >= 0; paper--) {
      LspfConfig cfg;
      Timing t;
      config_at (&cfg, scale, paper);
      t = time_run (clip, box, &cfg, ops[p], repeat);
      ms[paper] = t.ms;
      if (p == LSPF_DSP_PATH_NONE)
        base[paper] = t.ms;
      printf ("| %s | %s | %.3f | %.3f | %.2fx | %s%.2fx |\n",
          lspf_dsp_path_name (p), paper ? "the paper's (1x1 colour)"
          : "defaults (2x2 colour + edges, filters)", t.ms, t.cpu_ms,
          base[paper] > 0 ? base[paper] / t.ms : 0.0, paper ? "" : "",
          paper ? 1.0 : ms[0] / ms[1]);
      fflush (stdout);
    }
  }

  printf ("\n#### where the time goes (default model, Bhattacharyya, local "
      "search on; ms per frame, one run, timing every call)\n\n");
  printf ("| path | total | bin map | edge map | histograms (particles) "
      "| histograms (single boxes) | scores | rest of the core "
      "| region pixels |\n|---|---:|---:|---:|---:|---:|---:|---:|---:|\n");
  for (int p = 0; p < LSPF_DSP_PATH_AUTO; p++) {
    LspfConfig cfg;
    TimedOps to;
    Timing t;
    double n, sum;
    if (!have[p])
      continue;
    config_at (&cfg, scale, 0);
    timed_init (&to, ops[p]);
    t = time_run (clip, box, &cfg, &to.ops, 1);
    /* the first frame's model is in the counts too: per update */
    n = clip->n - 1;
    sum = to.ms[0] + to.ms[1] + to.ms[2] + to.ms[3] + to.ms[4];
    printf ("| %s | %.3f | %.3f | %.3f | %.3f | %.3f | %.3f | %.3f | %.0f "
        "|\n", lspf_dsp_path_name (p), t.ms, to.ms[0] / n, to.ms[1] / n,
        to.ms[2] / n, to.ms[4] / n, to.ms[3] / n, t.ms - sum / n,
        to.region_px / to.calls[0]);
    fflush (stdout);
  }
}

static void
run_size (const char *label, const LspfClip * clip, const LspfRect * box,
    double scale, int repeat)
{
  LspfDspOps *ops[LSPF_DSP_PATH_COUNT] = { NULL };
  int have[LSPF_DSP_PATH_COUNT] = { 0 };

  for (int p = 0; p < LSPF_DSP_PATH_AUTO; p++) {
    const char *why = NULL;
    LspfDspPath got;
    if (!want_path[p])
      continue;
    ops[p] = lspf_dsp_new (p, &got, &why);
    have[p] = got == (LspfDspPath) p;
    if (!have[p])
      printf ("(%s not available: %s)\n", lspf_dsp_path_name (p), why);
  }

  printf ("\n### %s: %dx%d, %d frames, template %dx%d, 250 particles\n\n",
      label, clip->width, clip->height, clip->n, box->width, box->height);
  printf ("| measure | local search | path | ms/frame | fps | CPU ms/frame "
      "| evaluations/frame | speed-up vs none |\n");
  printf ("|---|---|---|---:|---:|---:|---:|---:|\n");
  for (int m = 0; m < LSPF_MEASURE_COUNT && tables; m++)
    for (int ls = 0; ls <= 1; ls++) {
      LspfConfig cfg;
      double base = 0.0;

      config_at (&cfg, scale, 0);
      cfg.measure = m;
      cfg.local_search = ls;
      for (int p = 0; p < LSPF_DSP_PATH_AUTO; p++) {
        Timing t;
        if (!have[p])
          continue;
        t = time_run (clip, box, &cfg, ops[p], repeat);
        if (p == LSPF_DSP_PATH_NONE)
          base = t.ms;
        printf ("| %s | %s | %s | %.3f | %.0f | %.3f | %.0f | %.2fx |\n",
            lspf_measure_names[m].nick, ls ? "on" : "off",
            lspf_dsp_path_name (p), t.ms, 1000.0 / t.ms, t.cpu_ms, t.evals, base / t.ms);
        fflush (stdout);
      }
    }
  features_and_kernels (clip, box, scale, repeat, ops, have);
  for (int p = 0; p < LSPF_DSP_PATH_AUTO; p++)
    lspf_dsp_free (ops[p]);
}

int
main (int argc, char **argv)
{
  const char *seq = LSPF_SOURCE_ROOT "/../shared/data/sequences/david";
  int frames = 0, repeat = 3, bw = 1920, bh = 1080;
  char path[2048], init[2048], *name;
  LspfClip small, big;
  LspfRect box0, box, bbox;
  double sx, sy;

  for (int i = 1; i < argc; i++) {
    if (!strcmp (argv[i], "--seq") && i + 1 < argc)
      seq = argv[++i];
    else if (!strcmp (argv[i], "--frames") && i + 1 < argc)
      frames = atoi (argv[++i]);
    else if (!strcmp (argv[i], "--repeat") && i + 1 < argc)
      repeat = atoi (argv[++i]);
    else if (!strcmp (argv[i], "--big") && i + 1 < argc)
      sscanf (argv[++i], "%dx%d", &bw, &bh);
    else if (!strcmp (argv[i], "--no-tables"))
      tables = 0;
    else if (!strcmp (argv[i], "--paths") && i + 1 < argc) {
      char list[256], *tok, *save = NULL;
      snprintf (list, sizeof (list), "%s", argv[++i]);
      memset (want_path, 0, sizeof (want_path));
      for (tok = strtok_r (list, ",", &save); tok;
          tok = strtok_r (NULL, ",", &save)) {
        int p = lspf_dsp_path_from_name (tok);
        if (p < 0 || p == LSPF_DSP_PATH_AUTO) {
          fprintf (stderr, "unknown path %s\n", tok);
          return 2;
        }
        want_path[p] = 1;
      }
    } else {
      fprintf (stderr, "usage: %s [--seq DIR] [--frames N] [--repeat R] "
          "[--big WxH] [--paths none,simd,opencl] [--no-tables]\n",
          argv[0]);
      return 2;
    }
  }
  name = strrchr (seq, '/');
  name = name ? name + 1 : (char *) seq;
  snprintf (path, sizeof (path), "%s/%s.mpg", seq, name);
  snprintf (init, sizeof (init), "%s/init.txt", seq);
  if (lspf_read_init_box (init, 1, 1, &box0) != 0) {
    fprintf (stderr, "no sequence at %s\n", seq);
    return 77;
  }
  if (lspf_clip_decode (&small, path, "I420", LSPF_FORMAT_I420, 0, 0,
          frames) != 0
      || (bw > 0 && lspf_clip_decode (&big, path, "I420", LSPF_FORMAT_I420,
              bw, bh, frames) != 0))
    return 1;

  /* the paper's 40x80 template, centred on the sequence's first box */
  box.width = 40;
  box.height = 80;
  box.x = box0.x + box0.width / 2 - 20;
  box.y = box0.y + box0.height / 2 - 40;
  sx = (double) bw / small.width;
  sy = (double) bh / small.height;
  bbox.x = (int) (box.x * sx + 0.5);
  bbox.y = (int) (box.y * sy + 0.5);
  bbox.width = (int) (box.width * sx + 0.5);
  bbox.height = (int) (box.height * sy + 0.5);

  printf ("# lspf core benchmark: %s, I420, median of %d runs\n", path,
      repeat);
  run_size ("defaults at the paper's sizes", &small, &box, 1.0, repeat);
  if (bw > 0)
    run_size ("upscaled", &big, &bbox, sqrt (sx * sy), repeat);
  lspf_clip_clear (&small);
  if (bw > 0)
    lspf_clip_clear (&big);
  return 0;
}
