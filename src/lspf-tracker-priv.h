/* gst-lspf: the tracker's state, private to the files of the tracker
 *
 * lspf-tracker.c: the public API and the steps of an update;
 * lspf-score.c: maps, histograms, scores, confidence and the target's
 * models; lspf-distractor.c: the look-alikes remembered where the target
 * was lost.
 *
 * SPDX-License-Identifier: LGPL-2.1-or-later
 */
#ifndef LSPF_TRACKER_PRIV_H
#define LSPF_TRACKER_PRIV_H

#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "lspf.h"
#include "lspf-workers.h"
#include "lspf-patch.h"

/* A place where the target was lost: background that matched it. */
typedef struct
{
  LspfRect box;
  int age;                      /* frames since it last took a score down */
} LspfDistractor;

struct _LspfTracker
{
  LspfConfig cfg;
  const LspfDspOps *ops;
  /* cfg.threads - 1 threads with tables like ops, or NULL (lspf-workers.h);
   * made for workers_asked threads like workers_like */
  LspfWorkers *workers;
  int workers_asked;
  const LspfDspOps *workers_like;
  int n_bins;
  LspfRng rng;

  LspfState state;
  int gx, gy;                   /* the grid, no finer than the target */
  int n_cells;                  /* gx * gy */
  /* The models boxes are scored with, and (xref) the first ones, made at
   * selection, and the running average of the confidently tracked boxes
   * (see lspf_update_models()), cell_cap of each: model_set(). */
  LspfRefHist *ref;             /* colour: one model per cell of the grid */
  LspfRefHist *gref;            /* edges: one model per cell */
  LspfRefHist *xref;
  int adapted;                  /* the scoring models differ from the first */
  int g_bins;                   /* edge bins, 0 when edges are not used */
  double bg_score;              /* how well the surroundings matched at first */
  double top_score;             /* how well the target matched itself */
  int tw, th;                   /* target size at scale 1 */
  double ex, ey, es;            /* estimate: centre and scale */
  double vx, vy;                /* last displacement of the estimate */
  double lx, ly, ls;            /* the estimate when last tracking */
  int need_global;              /* spread particles over the next frame */
  int need_remodel;             /* model the target again (binning changed) */
  LspfDistractor dis[LSPF_MAX_DISTRACTORS];
  int n_dis;
  int run;                      /* frames tracked since last lost */
  int lost_searched;            /* the last update searched and ended lost */
  int lost_held;                /* frames held since (lost-search-interval) */
  double held[4];               /* the last search's score, colour
                                 * confidence, confidence and spread */
  LspfRefHist *dref;            /* their models: see dis_ref() */
  int dis_cap;                  /* distractors dref has room for */

  /* Buffers, sized for n_cap particles of n_bins bins, and a map of
   * map_cap bytes; they grow in configure or on a larger frame only. */
  int n_cap;
  int hist_bins;
  LspfParticle *parts, *prev;   /* prev: the last frame's, for drawing */
  int n_prev;
  int cell_cap;
  LspfRect *boxes;
  LspfRect *cells;              /* cell c of box i at c * n + i */
  LspfRect *mcells;             /* the cells in the maps' rows */
  /* Per cell box, colour first then edges: hists holds cell_cap * n_cap
   * colour histograms of hist_bins, then as many edge histograms of
   * LSPF_MAX_ORIENT + 1; totals and cell_scores two halves likewise. */
  uint32_t *hists, *totals;
  double *cell_scores;
  double *scores, *weights, *work, *dscores;
  int *idx;
  uint8_t *map, *gmap, *scratch;
  size_t map_cap, scratch_cap;
  uint64_t *places;              /* lspf_likely_places()'s work */
  size_t places_cap;
  LspfRect region;
  /* The maps hold the frame's rows y with y % map_step == 0 in region
   * (sample-rows): map_region is region in those rows' numbers
   * (y / map_step), map_region.height the maps' rows. */
  int map_step;
  LspfRect map_region;
  /* An edge map made by tiles under the boxes read (lspf_make_map()'s
   * edges_later): edges_frame is the frame while tiles are owed, and
   * tiles[] says which are made.  gmap_top: the highest bin gmap may
   * hold anywhere. */
  const LspfFrame *edges_frame;
  uint8_t *tiles;
  size_t tiles_cap;
  int tiles_x, tiles_y;
  int gmap_top;

  /* For the local search callback. */
  const LspfFrame *frame;       /* during an update, for lspf_ensure_mapped */
  LspfRect wide;                /* the maps' extent when widened */
  int ls_w, ls_h;
  int evals;

  /* The options of lspf-filters.c, made when first asked for. */
  struct _LspfScaleFilter *sf;  /* the scale filter */
  struct _LspfTemplate *tf;     /* the template term */
  struct _LspfTemplate *tj;     /* its long-term copy, the judge */
  int use_tf;                   /* it answered this frame */
  double tj_scale;              /* the judge sampled the estimate's window
                                 * at this scale this frame (0: not) */
  const struct _LspfTemplate *tj_src;   /* which of the two holds that
                                         * sampling */
  double tf_cap;                /* its cap on this frame's confidence */
  double tj_conf;               /* its own confidence this frame, or -1
                                 * where it did not answer */
  double tj_psr;                /* its peak-to-sidelobe ratio, or -1 */
  int tf_armed;                 /* it has answered as on a tracked target */
  double sf_next;               /* the scale filter's answer at the
                                 * estimate, found for the judge's
                                 * sampling (0: not found) */
  /* An RGB frame's luma as the filters read it: one for the two
   * templates, one for the scale filter, which a worker may run beside
   * the judge or the template's learning (lspf_filters_frame() forgets
   * both for each frame). */
  LspfLumaCache luma_tf, luma_sf;
};

/* Least span between the background score and the target's own score
 * for the confidence. */
#define LSPF_MIN_SPAN 0.05

/* Model sets: scoring (ref, gref), first and running (xref). */
#define LSPF_SET_FIRST 1
#define LSPF_SET_RUNNING 2
#define LSPF_XREF_SETS 4        /* first and running, colour and edges */

/* The running average's share in the scoring model when it is updated:
 * the rest stays the first model, so that the model follows a target
 * whose look changes but cannot drift away from it (chosen by
 * measurement: docs/accuracy.md, the model update). */
#define LSPF_UPDATE_SHARE 0.5

/* A distractor's own box matches its model at least this well while the
 * place looks as it did; below, it has changed (a wrongly lost target
 * has moved on) and is forgotten. */
#define LSPF_DISTRACTOR_KEEP 0.8

/* Frames of tracking before a loss that makes a distractor: 4 s at 25
 * frames a second.  Sooner, the losses of a target that changes make
 * distractors of the target itself (docs/accuracy.md, distractors). */
#define LSPF_DISTRACTOR_RUN 100

/* ---- helpers ---- */

/* Model set @set of feature @g (0 colour, 1 edges). */
static inline LspfRefHist *
model_set (const LspfTracker * t, int g, int set)
{
  if (set == 0)
    return g ? t->gref : t->ref;
  return t->xref + (size_t) ((set - 1) * 2 + g) * t->cell_cap;
}

static inline int
clampi (int v, int lo, int hi)
{
  return v < lo ? lo : (v > hi ? hi : v);
}

static inline double
clampd (double v, double lo, double hi)
{
  return v < lo ? lo : (v > hi ? hi : v);
}

/* LspfResult.contrast: how much better the target matched its model at
 * selection than its 8 neighbouring boxes did. */
static inline double
lspf_contrast (const LspfTracker * t)
{
  return clampd (t->top_score - t->bg_score, 0.0, 1.0);
}

/* Intersection of @r with the w x h frame; FALSE when empty. */
static inline int
rect_clip (const LspfRect * r, int w, int h, LspfRect * out)
{
  /* 64-bit: x + width may overflow int for hostile boxes. */
  int64_t x0 = r->x, y0 = r->y;
  int64_t x1 = x0 + (int64_t) r->width, y1 = y0 + (int64_t) r->height;

  if (r->width <= 0 || r->height <= 0)
    return 0;
  x0 = x0 < 0 ? 0 : x0;
  y0 = y0 < 0 ? 0 : y0;
  x1 = x1 > w ? w : x1;
  y1 = y1 > h ? h : y1;
  if (x1 <= x0 || y1 <= y0)
    return 0;
  out->x = (int) x0;
  out->y = (int) y0;
  out->width = (int) (x1 - x0);
  out->height = (int) (y1 - y0);
  return 1;
}

/* A side of a box: @size pixels at scale 1, scaled, at least 1. */
static inline int
box_side (int size, double scale)
{
  double v = floor (size * scale + 0.5);
  return v < 1.0 ? 1 : (v > 1e8 ? 100000000 : (int) v);
}

/* The box of a particle: size from the scale, centred on (cx, cy). */
static inline LspfRect
box_at (const LspfTracker * t, double cx, double cy, double scale)
{
  LspfRect r;

  r.width = box_side (t->tw, scale);
  r.height = box_side (t->th, scale);
  r.x = (int) floor (cx - r.width * 0.5 + 0.5);
  r.y = (int) floor (cy - r.height * 0.5 + 0.5);
  return r;
}

/* lspf-score.c */
/* Sets t->map_step, the colour map's rows' step, for boxes @height tall
 * (sample-rows): the maps a frame makes all take the same rows. */
void lspf_set_map_step (LspfTracker * t, int height);

int lspf_make_map (LspfTracker * t, const LspfFrame * frame,
    const LspfRect * region, int edges_later);
void lspf_colour_likelihood (LspfTracker * t, uint8_t * lik);
void lspf_box_histograms (LspfTracker * t, const LspfRect * boxes, int n,
    int base);
void lspf_match_boxes (LspfTracker * t, const LspfRefHist * ref,
    const LspfRefHist * gref, int n, int base, double *scores);
void lspf_score_boxes (LspfTracker * t, const LspfRect * boxes, int n,
    int base,
    int set, double *scores);
void lspf_ensure_mapped (LspfTracker * t, const LspfRect * box);
double lspf_score_box_in (LspfTracker * t, const LspfRect * box, int set);
int lspf_judge_set (const LspfTracker * t);
double lspf_weigh_box (LspfTracker * t, const LspfRect * box);
double lspf_ls_score (int x, int y, void *user_data);
double lspf_background_score (LspfTracker * t, const LspfRect * box, int set);
double lspf_confidence_over (const LspfTracker * t, double score, double bg);
double lspf_particle_spread (const LspfTracker * t, const LspfRect * box);
double lspf_spread_confidence (const LspfTracker * t, double spread);
int lspf_set_models (LspfTracker * t, int g, int base, const double *v,
    LspfRefHist * ref);
int lspf_model_target (LspfTracker * t, const LspfFrame * frame,
    const LspfRect * box);
void lspf_update_models (LspfTracker * t, const LspfRect * box);

/* lspf-distractor.c */
int lspf_ensure_distractors (LspfTracker * t, int count);
void lspf_suppress_distractors (LspfTracker * t, const LspfRect * boxes, int n,
    int base, double *scores);
void lspf_remember_distractor (LspfTracker * t, const LspfFrame * frame,
    const LspfRect * box);
void lspf_check_distractors (LspfTracker * t);
int lspf_on_place (const LspfRect * b, const LspfRect * d);
LspfRefHist *lspf_dis_ref (LspfTracker * t, int d, int g);

/* lspf-filters.c: the template term and the scale filter. */
int lspf_filters_init (LspfTracker * t, const LspfFrame * frame);
/* The frame the filters read next is new (its pixels, at any address). */
void lspf_filters_frame (LspfTracker * t);
void lspf_filters_free (LspfTracker * t);
void lspf_filters_detect (LspfTracker * t, const LspfFrame * frame,
    int global);
double lspf_place_score (const LspfTracker * t, const LspfRect * box,
    double s);
double lspf_filters_judge (LspfTracker * t, const LspfFrame * frame,
    int global, double conf);
void lspf_filters_learn (LspfTracker * t, const LspfFrame * frame,
    double conf);

#endif /* LSPF_TRACKER_PRIV_H */
