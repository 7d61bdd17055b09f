/* gst-lspf: the local-search particle filter
 *
 * One update (docs/algorithm.md):
 *  1. predict: move each particle by the random walk (plus a share of the
 *     last displacement), or spread them over the frame when (re)acquiring
 *  2. convert the region the particles cover to a map of HSV bins, once;
 *     in a global search, move half the spread particles near the places
 *     whose colours are most like the target's
 *  3. weigh each particle by the match of its box's histogram with the
 *     target's: w = exp (-lambda (1 - score)), normalised
 *  4. take the best particle and refine it by hill climbing over its 8
 *     neighbours (first improvement)
 *  5. report the estimate, its confidence and the state
 *  6. resample
 *
 * SPDX-License-Identifier: LGPL-2.1-or-later
 */
#include "lspf-tracker-priv.h"

/* ---- buffers ---- */

static void
free_buffers (LspfTracker * t)
{
  free (t->parts);
  free (t->prev);
  free (t->boxes);
  free (t->cells);
  free (t->mcells);
  free (t->cell_scores);
  free (t->hists);
  free (t->totals);
  free (t->scores);
  free (t->weights);
  free (t->work);
  free (t->dscores);
  free (t->idx);
  t->parts = t->prev = NULL;
  t->boxes = t->cells = t->mcells = NULL;
  t->cell_scores = NULL;
  t->hists = t->totals = NULL;
  t->scores = t->weights = t->work = t->dscores = NULL;
  t->idx = NULL;
  t->n_cap = 0;
  t->hist_bins = 0;
  t->cell_cap = 0;
}

/* Buffers for @n particles of @cells cells of @n_bins bins; the old ones
 * are kept when allocation fails.  One more particle than asked: the
 * last slot serves single-box scoring (local search, model). */
static int
ensure_buffers (LspfTracker * t, int n, int cells, int n_bins)
{
  LspfTracker tmp;
  size_t nc;
  int ok;

  n++;
  if (n <= t->n_cap && n_bins <= t->hist_bins && cells <= t->cell_cap)
    return LSPF_OK;
  /* Never shrink: what exists is copied over. */
  n = n > t->n_cap ? n : t->n_cap;
  cells = cells > t->cell_cap ? cells : t->cell_cap;
  n_bins = n_bins > t->hist_bins ? n_bins : t->hist_bins;
  nc = (size_t) n * cells;
  memset (&tmp, 0, sizeof (tmp));
  tmp.parts = calloc (n, sizeof (LspfParticle));
  tmp.prev = calloc (n, sizeof (LspfParticle));
  tmp.boxes = calloc (n, sizeof (LspfRect));
  tmp.cells = calloc (nc, sizeof (LspfRect));
  tmp.mcells = calloc (nc, sizeof (LspfRect));
  tmp.cell_scores = calloc (2 * nc, sizeof (double));
  tmp.hists = calloc (nc * (n_bins + LSPF_MAX_ORIENT + 1), sizeof (uint32_t));
  tmp.totals = calloc (2 * nc, sizeof (uint32_t));
  tmp.ref = calloc (cells, sizeof (LspfRefHist));
  tmp.gref = calloc (cells, sizeof (LspfRefHist));
  tmp.scores = calloc (n, sizeof (double));
  tmp.weights = calloc (n, sizeof (double));
  tmp.work = calloc (2 * (size_t) n, sizeof (double));
  tmp.dscores = calloc (n, sizeof (double));
  tmp.idx = calloc (n, sizeof (int));
  tmp.xref = calloc (LSPF_XREF_SETS * (size_t) cells, sizeof (LspfRefHist));
  ok = tmp.parts && tmp.prev && tmp.boxes && tmp.cells && tmp.mcells
      && tmp.cell_scores
      && tmp.hists && tmp.totals && tmp.ref && tmp.gref && tmp.xref
      && tmp.scores
      && tmp.weights && tmp.work && tmp.dscores && tmp.idx;
  if (!ok) {
    free_buffers (&tmp);
    free (tmp.ref);
    free (tmp.gref);
    free (tmp.xref);
    return LSPF_ERROR_NO_MEMORY;
  }
  /* Keep the particles and models that exist. */
  if (t->parts)
    memcpy (tmp.parts, t->parts, sizeof (LspfParticle) * t->n_cap);
  if (t->ref) {
    int k;
    memcpy (tmp.ref, t->ref, sizeof (LspfRefHist) * t->cell_cap);
    memcpy (tmp.gref, t->gref, sizeof (LspfRefHist) * t->cell_cap);
    for (k = 0; k < LSPF_XREF_SETS; k++)
      memcpy (tmp.xref + (size_t) k * cells, t->xref + (size_t) k *
          t->cell_cap, sizeof (LspfRefHist) * t->cell_cap);
  }
  free_buffers (t);
  free (t->ref);
  free (t->gref);
  free (t->xref);
  t->ref = tmp.ref;
  t->gref = tmp.gref;
  t->xref = tmp.xref;
  /* The distractors' models are laid out by the old cell count:
   * lspf_ensure_distractors() makes room again. */
  free (t->dref);
  t->dref = NULL;
  t->dis_cap = 0;
  t->n_dis = 0;
  t->parts = tmp.parts;
  t->prev = tmp.prev;
  t->boxes = tmp.boxes;
  t->cells = tmp.cells;
  t->mcells = tmp.mcells;
  t->cell_scores = tmp.cell_scores;
  t->hists = tmp.hists;
  t->totals = tmp.totals;
  t->scores = tmp.scores;
  t->weights = tmp.weights;
  t->work = tmp.work;
  t->dscores = tmp.dscores;
  t->idx = tmp.idx;
  t->n_cap = n;
  t->hist_bins = n_bins;
  t->cell_cap = cells;
  return LSPF_OK;
}

static void
fill_result (const LspfTracker * t, const LspfFrame * frame, double score,
    double colour, double conf, double spread, int iters, int global,
    LspfResult * res)
{
  LspfRect b = box_at (t, t->ex, t->ey, t->es);

  if (!res)
    return;
  memset (res, 0, sizeof (*res));
  res->state = t->state;
  if (!rect_clip (&b, frame->width, frame->height, &res->box)) {
    res->box.x = clampi (b.x, 0, frame->width - 1);
    res->box.y = clampi (b.y, 0, frame->height - 1);
    res->box.width = res->box.height = 1;
  }
  res->cx = t->ex;
  res->cy = t->ey;
  res->scale = t->es;
  res->score = score;
  res->confidence = clampd (conf, 0.0, 1.0);
  res->spread = spread;
  res->contrast = lspf_contrast (t);
  res->iterations = iters;
  res->evaluations = t->evals;
  res->global = global;
  res->colour_confidence = clampd (colour, 0.0, 1.0);
  res->judge_psr = t->tj_psr;
}

/* The threads cfg.threads asks for, with tables like the tracker's.  No
 * threads (when they cannot be had) only costs speed: results are the
 * same. */
static void
sync_workers (LspfTracker * t)
{
  if (t->workers_asked == t->cfg.threads && t->workers_like == t->ops)
    return;
  lspf_workers_free (t->workers);
  t->workers = lspf_workers_new (t->cfg.threads, t->ops);
  t->workers_asked = t->cfg.threads;
  t->workers_like = t->ops;
}

/* ---- public API ---- */

LspfTracker *
lspf_tracker_new (const LspfConfig * cfg, const LspfDspOps * ops)
{
  LspfTracker *t;

  if (lspf_config_validate (cfg, NULL) != LSPF_OK)
    return NULL;
  t = calloc (1, sizeof (LspfTracker));
  if (!t)
    return NULL;
  t->cfg = *cfg;
  t->ops = ops ? ops : lspf_dsp_ref_ops ();
  t->map_step = 1;
  t->n_bins = lspf_binning_n_bins (&cfg->binning);
  lspf_rng_seed (&t->rng, cfg->seed);
  t->gx = cfg->grid_cols;
  t->gy = cfg->grid_rows;
  t->n_cells = t->gx * t->gy;
  if (ensure_buffers (t, cfg->n_particles, t->n_cells, t->n_bins) != LSPF_OK
      || lspf_ensure_distractors (t, cfg->distractors) != LSPF_OK) {
    lspf_tracker_free (t);
    return NULL;
  }
  t->state = LSPF_STATE_IDLE;
  sync_workers (t);
  return t;
}

void
lspf_tracker_free (LspfTracker * t)
{
  if (!t)
    return;
  free_buffers (t);
  free (t->ref);
  free (t->gref);
  free (t->xref);
  free (t->dref);
  free (t->map);
  free (t->gmap);
  free (t->scratch);
  free (t->places);
  free (t->tiles);
  lspf_filters_free (t);
  lspf_workers_free (t->workers);
  free (t);
}

int
lspf_tracker_configure (LspfTracker * t, const LspfConfig * cfg)
{
  int n_bins, ret;

  if (!t || lspf_config_validate (cfg, NULL) != LSPF_OK)
    return LSPF_ERROR_INVALID;
  n_bins = lspf_binning_n_bins (&cfg->binning);
  ret = ensure_buffers (t, cfg->n_particles,
      cfg->grid_cols * cfg->grid_rows, n_bins);
  if (ret == LSPF_OK)
    ret = lspf_ensure_distractors (t, cfg->distractors);
  if (ret != LSPF_OK)
    return ret;
  if ((memcmp (&cfg->binning, &t->cfg.binning, sizeof (LspfBinning)) != 0
          || cfg->grid_cols != t->cfg.grid_cols
          || cfg->grid_rows != t->cfg.grid_rows
          || (cfg->grad_weight > 0.0) != (t->cfg.grad_weight > 0.0)
          || cfg->grad_bins != t->cfg.grad_bins
          || cfg->grad_min != t->cfg.grad_min)
      && t->state != LSPF_STATE_IDLE)
    t->need_remodel = 1;
  if (cfg->n_particles != t->cfg.n_particles && t->state != LSPF_STATE_IDLE) {
    /* A new count: start the set again around the estimate. */
    int i;
    for (i = 0; i < cfg->n_particles; i++) {
      t->parts[i].x = (float) t->ex;
      t->parts[i].y = (float) t->ey;
      t->parts[i].scale = (float) t->es;
      t->parts[i].weight = 1.0f / cfg->n_particles;
    }
  }
  if (cfg->seed != t->cfg.seed)
    lspf_rng_seed (&t->rng, cfg->seed);
  if (t->n_dis > cfg->distractors)
    t->n_dis = cfg->distractors;
  t->cfg = *cfg;
  t->n_bins = n_bins;
  sync_workers (t);
  return LSPF_OK;
}

void
lspf_tracker_get_config (const LspfTracker * t, LspfConfig * cfg)
{
  *cfg = t->cfg;
}

void
lspf_tracker_set_ops (LspfTracker * t, const LspfDspOps * ops)
{
  t->ops = ops ? ops : lspf_dsp_ref_ops ();
  t->workers_like = NULL;       /* a new table, if at the same address */
  sync_workers (t);
}

int
lspf_tracker_set_target (LspfTracker * t, const LspfFrame * frame,
    const LspfRect * box, LspfResult * res)
{
  LspfRect b;
  int i, ret;

  if (!t || !frame || !box)
    return LSPF_ERROR_INVALID;
  if (!lspf_frame_is_valid (frame))
    return LSPF_ERROR_BAD_FRAME;
  if (!rect_clip (box, frame->width, frame->height, &b))
    return LSPF_ERROR_EMPTY_BOX;
  t->evals = 0;
  ret = lspf_model_target (t, frame, &b);
  if (ret != LSPF_OK)
    return ret;

  t->tw = b.width;
  t->th = b.height;
  t->ex = b.x + b.width * 0.5;
  t->ey = b.y + b.height * 0.5;
  t->es = 1.0;
  t->vx = t->vy = 0.0;
  t->need_global = 0;
  t->need_remodel = 0;
  t->n_dis = 0;
  t->run = 0;
  t->lost_searched = 0;
  t->state = LSPF_STATE_TRACKING;
  /* The same seed gives the same run from each new target. */
  lspf_rng_seed (&t->rng, t->cfg.seed);
  for (i = 0; i < t->cfg.n_particles; i++) {
    t->parts[i].x = (float) t->ex;
    t->parts[i].y = (float) t->ey;
    t->parts[i].scale = 1.0f;
    t->parts[i].weight = 1.0f / t->cfg.n_particles;
  }
  t->n_prev = 0;
  ret = lspf_filters_init (t, frame);
  if (ret != LSPF_OK)
    return ret;
  t->tj_psr = -1.0;
  fill_result (t, frame, 1.0, 1.0, 1.0, 0.0, 0, 0, res);
  return LSPF_OK;
}

void
lspf_tracker_reset (LspfTracker * t)
{
  if (!t)
    return;
  t->state = LSPF_STATE_IDLE;
  t->need_global = 0;
  t->need_remodel = 0;
  t->n_dis = 0;
  t->n_prev = 0;
}

void
lspf_tracker_reacquire (LspfTracker * t)
{
  if (t && t->state != LSPF_STATE_IDLE)
    t->need_global = 1;
}

LspfState
lspf_tracker_get_state (const LspfTracker * t)
{
  return t ? t->state : LSPF_STATE_IDLE;
}

const LspfParticle *
lspf_tracker_get_particles (const LspfTracker * t, int *n)
{
  if (n)
    *n = t ? t->n_prev : 0;
  return t ? t->prev : NULL;
}

/* While lost, every other particle searches around the last place the
 * target was seen: a target lost for a moment is found there again. */
static inline int
near_last_place (int lost, int i)
{
  return lost && (i & 1);
}

/* Step 1: move the particles, or spread them over the frame (but those
 * near_last_place()). */
static void
predict (LspfTracker * t, const LspfFrame * frame, int global, int lost)
{
  const LspfConfig *c = &t->cfg;
  double W = frame->width, H = frame->height;
  int i, n = c->n_particles;

  for (i = 0; i < n; i++) {
    LspfParticle *p = &t->parts[i];
    double x, y, s = p->scale;

    if (near_last_place (lost, i)) {
      x = t->lx + 2.0 * c->sigma_pos * lspf_rng_gauss (&t->rng);
      y = t->ly + 2.0 * c->sigma_pos * lspf_rng_gauss (&t->rng);
      s = t->ls;
    } else if (global) {
      x = lspf_rng_uniform (&t->rng) * W;
      y = lspf_rng_uniform (&t->rng) * H;
      s = t->es;
    } else {
      x = p->x + c->velocity_gain * t->vx +
          c->sigma_pos * lspf_rng_gauss (&t->rng);
      y = p->y + c->velocity_gain * t->vy +
          c->sigma_pos * lspf_rng_gauss (&t->rng);
      if (c->sigma_scale > 0.0)
        s *= 1.0 + c->sigma_scale * lspf_rng_gauss (&t->rng);
    }
    /* NaN-safe: a particle that went astray returns to the estimate. */
    if (!(x == x) || !(y == y) || !(s == s)) {
      x = t->ex;
      y = t->ey;
      s = t->es;
    }
    p->x = (float) clampd (x, 0.0, W - 1.0);
    p->y = (float) clampd (y, 0.0, H - 1.0);
    p->scale = (float) clampd (s, c->scale_min, c->scale_max);
    t->boxes[i] = box_at (t, p->x, p->y, p->scale);
  }
}

/* @r grown by @margin on every side, clipped to the w x h frame. */
static void
widen (const LspfRect * r, int64_t margin, int w, int h, LspfRect * out)
{
  int64_t x0 = r->x - margin, y0 = r->y - margin;
  int64_t x1 = (int64_t) r->x + r->width + margin;
  int64_t y1 = (int64_t) r->y + r->height + margin;

  x0 = x0 < 0 ? 0 : x0;
  y0 = y0 < 0 ? 0 : y0;
  x1 = x1 > w ? w : x1;
  y1 = y1 > h ? h : y1;
  out->x = (int) x0;
  out->y = (int) y0;
  out->width = (int) (x1 - x0);
  out->height = (int) (y1 - y0);
}

/* The part of the frame the particles' boxes cover; the whole frame when
 * searching globally. */
static void
covered_region (LspfTracker * t, const LspfFrame * frame, int global,
    LspfRect * region)
{
  int64_t x0 = INT32_MAX, y0 = INT32_MAX, x1 = INT32_MIN, y1 = INT32_MIN;
  LspfRect u;
  int i;

  if (!global) {
    for (i = 0; i < t->cfg.n_particles; i++) {
      const LspfRect *b = &t->boxes[i];
      if (b->x < x0)
        x0 = b->x;
      if (b->y < y0)
        y0 = b->y;
      if ((int64_t) b->x + b->width > x1)
        x1 = (int64_t) b->x + b->width;
      if ((int64_t) b->y + b->height > y1)
        y1 = (int64_t) b->y + b->height;
    }
    x0 = x0 < 0 ? 0 : x0;
    y0 = y0 < 0 ? 0 : y0;
    x1 = x1 > frame->width ? frame->width : x1;
    y1 = y1 > frame->height ? frame->height : y1;
    if (x1 > x0 && y1 > y0) {
      u.x = (int) x0;
      u.y = (int) y0;
      u.width = (int) (x1 - x0);
      u.height = (int) (y1 - y0);
      *region = u;
      return;
    }
  }
  region->x = region->y = 0;
  region->width = frame->width;
  region->height = frame->height;
}

/* What one update carries from step to step. */
typedef struct
{
  const LspfFrame *frame;
  int global;                   /* the particles spread over the frame */
  double px, py;                /* the estimate before this frame */
  int best;                     /* the best particle */
  LspfRect best_box;            /* its box, refined */
  double best_score;
  int iters;                    /* local search moves */
  double score, conf, spread;   /* of the estimate */
  double colour_conf;           /* conf before the judge's word */
} LspfStep;

/* A new frame size keeps the estimate inside it. */
static void
keep_inside (LspfTracker * t, const LspfFrame * frame)
{
  t->ex = clampd (t->ex, 0.0, frame->width - 1.0);
  t->ey = clampd (t->ey, 0.0, frame->height - 1.0);
}

/* Before the steps: a new frame size keeps the estimate inside it, a new
 * binning models the target again. */
static void
begin_update (LspfTracker * t, const LspfFrame * frame, LspfStep * u)
{
  memset (u, 0, sizeof (*u));
  u->frame = frame;
  t->evals = 0;
  lspf_filters_frame (t);
  keep_inside (t, frame);

  if (t->need_remodel) {
    LspfRect b = box_at (t, t->ex, t->ey, t->es), bc;
    t->need_remodel = 0;
    t->n_dis = 0;               /* their models are in the old binning */
    if (rect_clip (&b, frame->width, frame->height, &bc))
      lspf_model_target (t, frame, &bc);
  }

  u->global = t->need_global || t->state == LSPF_STATE_LOST;
  u->px = t->ex;
  u->py = t->ey;
}

/* A global search's particles thrown over the frame by predict(): every
 * other one goes instead near one of the places whose colours are most
 * like the target's (lspf_likely_places()), by the random walk's step, so
 * that a small target in a large frame is looked at where it is likely
 * to be.  Where the work cannot be had the particles stay where thrown. */
static void
seed_places (LspfTracker * t, const LspfFrame * frame, int lost)
{
  const LspfConfig *c = &t->cfg;
  /* the colour map's rows are the frame's 1 in t->map_step */
  const LspfRect *r = &t->map_region;
  LspfRect b = box_at (t, t->ex, t->ey, t->es);
  int px[LSPF_MAX_PLACES], py[LSPF_MAX_PLACES], np, i, g = 0;
  int s = t->map_step, bh = b.height / s > 0 ? b.height / s : 1;
  uint8_t lik[256];
  size_t need;

  if (c->global_places <= 0)
    return;
  need = lspf_places_work_size (r->width, r->height, b.width, bh);
  if (need == 0)
    return;
  if (need > t->places_cap) {
    uint64_t *w = malloc (need * sizeof (uint64_t));
    if (!w)
      return;
    free (t->places);
    t->places = w;
    t->places_cap = need;
  }
  lspf_colour_likelihood (t, lik);
  np = lspf_likely_places_with (t->ops, t->map, r->width, r->height,
      r->width, lik, b.width, bh, c->global_places, px, py, t->places);
  for (i = 0; i < c->n_particles && np > 0; i++) {
    LspfParticle *p = &t->parts[i];
    int k;

    if (near_last_place (lost, i))
      continue;
    k = g++;
    if (!(k & 1))
      continue;                 /* left where thrown */
    k = (k / 2) % np;
    p->x = (float) clampd (r->x + px[k] + b.width * 0.5
        + c->sigma_pos * lspf_rng_gauss (&t->rng), 0.0, frame->width - 1.0);
    p->y = (float) clampd ((double) (r->y + py[k]) * s + b.height * 0.5
        + c->sigma_pos * lspf_rng_gauss (&t->rng), 0.0, frame->height - 1.0);
    p->scale = (float) t->es;
    t->boxes[i] = box_at (t, p->x, p->y, p->scale);
  }
}

/* Steps 1 and 2: moves the particles and maps the region they cover. */
static int
step_predict (LspfTracker * t, LspfStep * u)
{
  const LspfConfig *c = &t->cfg;
  const LspfFrame *frame = u->frame;
  LspfRect region;
  int ret;

  if (t->state == LSPF_STATE_TRACKING) {
    t->lx = t->ex;
    t->ly = t->ey;
    t->ls = t->es;
  }
  predict (t, frame, u->global, t->state == LSPF_STATE_LOST);
  lspf_filters_detect (t, frame, u->global);
  /* The maps cover the particles' boxes only; a local-search or mean box
   * that reaches beyond widens them once, to the farthest the search can
   * go (lspf_ensure_mapped).  Maps are per pixel, so every box scores as
   * if the wide maps had been made at once; most frames never need them. */
  covered_region (t, frame, u->global, &region);
  /* Only a whole-frame search, whose maps grow with the frame, not the
   * target, takes the frame's rows 1 in n (sample-rows). */
  lspf_set_map_step (t, u->global ? box_at (t, t->ex, t->ey, t->es).height : 0);
  /* Widening the clipped union is widening the union, then clipping:
   * the union always meets the frame (centres stay inside it). */
  widen (&region, c->local_search ? (int64_t) c->ls_step * c->ls_max_iter
      : 0, frame->width, frame->height, &t->wide);
  /* A global search's boxes cover part of the frame; its places need
   * all of the colour map, but no step the whole edge map. */
  ret = lspf_make_map (t, frame, &region, u->global);
  if (ret != LSPF_OK)
    return ret;
  t->frame = frame;
  if (u->global)
    seed_places (t, frame, t->state == LSPF_STATE_LOST);
  lspf_check_distractors (t);
  return LSPF_OK;
}

/* Step 3: the particles' match scores, and the best of them. */
static void
step_weigh (LspfTracker * t, LspfStep * u)
{
  int i, n = t->cfg.n_particles;

  lspf_score_boxes (t, t->boxes, n, 0, 0, t->scores);
  lspf_suppress_distractors (t, t->boxes, n, 0, t->scores);
  for (i = 0; i < n; i++)
    t->scores[i] = lspf_place_score (t, &t->boxes[i], t->scores[i]);
  for (i = 0; i < n; i++) {
    if (t->scores[i] > t->scores[u->best])
      u->best = i;
  }
  u->best_box = t->boxes[u->best];
  u->best_score = t->scores[u->best];
}

/* Step 4: hill climbing from the best particle. */
static void
step_refine (LspfTracker * t, LspfStep * u)
{
  const LspfConfig *c = &t->cfg;
  const LspfFrame *frame = u->frame;
  LspfRect *bb = &u->best_box;
  int bx = bb->x, by = bb->y;

  if (!c->local_search || c->ls_max_iter <= 0)
    return;
  t->ls_w = bb->width;
  t->ls_h = bb->height;
  u->iters = lspf_local_search (&bx, &by, &u->best_score, c->ls_step,
      c->ls_max_iter, lspf_ls_score, t, NULL);
  if (u->iters > 0) {
    /* The refined particle replaces the best one, so that resampling
     * carries it on. */
    bb->x = bx;
    bb->y = by;
    t->parts[u->best].x = (float) clampd (bx + bb->width * 0.5, 0.0,
        frame->width - 1.0);
    t->parts[u->best].y = (float) clampd (by + bb->height * 0.5, 0.0,
        frame->height - 1.0);
    t->boxes[u->best] = *bb;
    t->scores[u->best] = u->best_score;
  }
}

/* The weights from the scores: w = exp (-lambda (1 - score)), normalised. */
static void
set_weights (LspfTracker * t)
{
  double wsum = 0.0;
  int i, n = t->cfg.n_particles;

  for (i = 0; i < n; i++) {
    t->weights[i] = lspf_exp_neg (t->cfg.lambda * (1.0 - t->scores[i]));
    wsum += t->weights[i];
  }
  for (i = 0; i < n; i++) {
    t->weights[i] = wsum > 0.0 ? t->weights[i] / wsum : 1.0 / n;
    t->parts[i].weight = (float) t->weights[i];
  }
}

/* Step 5: the estimate, its score and its confidence. */
static void
step_estimate (LspfTracker * t, LspfStep * u)
{
  const LspfFrame *frame = u->frame;
  LspfRect est_box;
  int i, n = t->cfg.n_particles;

  if (t->cfg.estimate == LSPF_ESTIMATE_MEAN && !u->global) {
    double mx = 0.0, my = 0.0, ms = 0.0;
    for (i = 0; i < n; i++) {
      mx += t->weights[i] * t->parts[i].x;
      my += t->weights[i] * t->parts[i].y;
      ms += t->weights[i] * t->parts[i].scale;
    }
    t->ex = mx;
    t->ey = my;
    t->es = ms;
    est_box = box_at (t, mx, my, ms);
    u->score = lspf_weigh_box (t, &est_box);
  } else {
    t->ex = clampd (u->best_box.x + u->best_box.width * 0.5, 0.0,
        frame->width - 1.0);
    t->ey = clampd (u->best_box.y + u->best_box.height * 0.5, 0.0,
        frame->height - 1.0);
    t->es = t->parts[u->best].scale;
    u->score = u->best_score;
    est_box = u->best_box;
  }
  /* The template term placed the box; whether the target is there is
   * judged by colour and edges, as at selection. */
  if (t->use_tf && !t->adapted)
    u->score = lspf_weigh_box (t, &est_box);
  /* The boxes were placed by the scoring models; whether the target is
   * there is judged by the first one (lspf_judge_set()). */
  if (t->adapted) {
    u->score = lspf_score_box_in (t, &est_box, LSPF_SET_FIRST);
    lspf_suppress_distractors (t, &est_box, 1, t->n_cap - 1, &u->score);
  }
  u->conf = lspf_confidence_over (t, u->score, t->bg_score);
  /* A target in view gathers the weights within a fraction of its size;
   * background that matches about as well everywhere leaves them spread
   * out, however well it scores.  A global search's spread says where the
   * particles were thrown, not where the target is. */
  if (!u->global) {
    double sc;
    u->spread = lspf_particle_spread (t, &u->best_box);
    sc = lspf_spread_confidence (t, u->spread);
    if (sc < u->conf)
      u->conf = sc;
  }
  u->colour_conf = u->conf;
  u->conf = lspf_filters_judge (t, frame, u->global, u->conf);
}

/* The state machine: lost below lost_threshold; found again, while
 * searching, at reacquire_threshold (hysteresis against flicker). */
static void
step_state (LspfTracker * t, const LspfStep * u)
{
  const LspfConfig *c = &t->cfg;

  if (t->state == LSPF_STATE_LOST) {
    double th = c->reacquire_threshold > c->lost_threshold ?
        c->reacquire_threshold : c->lost_threshold;
    int found = u->conf >= th;
    if (found && u->global) {
      /* A candidate must also stand out from its surroundings now, as
       * the target did when selected: background that matches about as
       * well everywhere does not; nor one the template calls a failure
       * (lspf_filters_judge()). */
      double bg = lspf_background_score (t, &u->best_box, lspf_judge_set (t));
      found = lspf_confidence_over (t, u->score, bg) >= th
          && t->tf_cap >= th;
    }
    if (found)
      t->state = LSPF_STATE_TRACKING;
  } else if (u->conf < c->lost_threshold) {
    t->state = LSPF_STATE_LOST;
    /* Lost after a steady track, the box is on whatever drew it off the
     * target.  Losses soon after a (re)acquisition are the tracker's
     * doubt about a changing target, not a look-alike: not kept. */
    if (t->run >= LSPF_DISTRACTOR_RUN) {
      LspfRect eb = box_at (t, t->ex, t->ey, t->es);
      lspf_remember_distractor (t, u->frame, &eb);
    }
  }
  t->need_global = 0;
  t->run = t->state == LSPF_STATE_TRACKING ? t->run + 1 : 0;
  /* Tracked, so at least lost_threshold: the filters learn the box. */
  if (t->state == LSPF_STATE_TRACKING && !u->global)
    lspf_filters_learn (t, u->frame, u->conf);
  t->use_tf = 0;

  if (t->state == LSPF_STATE_TRACKING && !u->global) {
    t->vx = t->ex - u->px;
    t->vy = t->ey - u->py;
  } else {
    t->vx = t->vy = 0.0;
  }

  if (t->state == LSPF_STATE_TRACKING && c->model_update > 0.0
      && u->conf >= c->reacquire_threshold) {
    LspfRect eb = box_at (t, t->ex, t->ey, t->es);
    lspf_update_models (t, &eb);
  }
}

/* Step 6: resample, keeping this frame's weighted particles for drawing.
 * After a global search that found the target the set starts again
 * around it instead. */
static void
step_resample (LspfTracker * t, const LspfStep * u)
{
  int i, n = t->cfg.n_particles;

  memcpy (t->prev, t->parts, sizeof (LspfParticle) * n);
  t->n_prev = n;

  if (u->global && t->state == LSPF_STATE_TRACKING) {
    for (i = 0; i < n; i++) {
      t->parts[i].x = (float) t->ex;
      t->parts[i].y = (float) t->ey;
      t->parts[i].scale = (float) t->es;
      t->parts[i].weight = 1.0f / n;
    }
  } else {
    lspf_resample (t->cfg.resampling, t->weights, n, t->idx, n, &t->rng,
        t->work);
    for (i = 0; i < n; i++) {
      t->parts[i] = t->prev[t->idx[i]];
      t->parts[i].weight = 1.0f / n;
      /* The scale filter, not the particles, says the size. */
      if (t->sf && t->cfg.scale_rate > 0.0)
        t->parts[i].scale = (float) t->es;
    }
  }
}

int
lspf_tracker_update (LspfTracker * t, const LspfFrame * frame,
    LspfResult * res)
{
  LspfStep u;
  int ret;

  if (res)
    memset (res, 0, sizeof (*res));
  if (!t || !frame)
    return LSPF_ERROR_INVALID;
  if (t->state == LSPF_STATE_IDLE)
    return LSPF_ERROR_NO_TARGET;
  if (!lspf_frame_is_valid (frame))
    return LSPF_ERROR_BAD_FRAME;

  /* Lost, between whole-frame searches: the last search's word holds. */
  if (t->state == LSPF_STATE_LOST && t->lost_searched && !t->need_global
      && t->lost_held < t->cfg.lost_search_interval - 1) {
    t->lost_held++;
    keep_inside (t, frame);
    t->evals = 0;
    fill_result (t, frame, t->held[0], t->held[1], t->held[2], t->held[3],
        0, 0, res);
    return LSPF_OK;
  }
  begin_update (t, frame, &u);
  ret = step_predict (t, &u);
  if (ret != LSPF_OK)
    return ret;
  step_weigh (t, &u);
  step_refine (t, &u);
  set_weights (t);
  step_estimate (t, &u);
  step_state (t, &u);
  step_resample (t, &u);

  t->frame = NULL;
  t->edges_frame = NULL;
  /* Only a search that ends lost is waited on: a loss found by a tracked
   * frame is searched for on the next. */
  t->lost_held = 0;
  t->lost_searched = t->state == LSPF_STATE_LOST && u.global;
  if (t->lost_searched) {
    t->held[0] = u.score;
    t->held[1] = u.colour_conf;
    t->held[2] = u.conf;
    t->held[3] = u.spread;
  }
  fill_result (t, frame, u.score, u.colour_conf, u.conf, u.spread, u.iters,
      u.global, res);
  return LSPF_OK;
}
