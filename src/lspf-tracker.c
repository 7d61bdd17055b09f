/* gst-lspf: the local-search particle filter
 *
 * One update (docs/algorithm.md):
 *  1. predict: move each particle by the random walk (plus a share of the
 *     last displacement), or spread them over the frame when (re)acquiring
 *  2. convert the region the particles cover to a map of HSV bins, once
 *  3. weigh each particle by the match of its box's histogram with the
 *     target's: w = exp (-lambda (1 - score)), normalised
 *  4. take the best particle and refine it by hill climbing over its 8
 *     neighbours (first improvement)
 *  5. report the estimate, its confidence and the state
 *  6. resample
 *
 * SPDX-License-Identifier: LGPL-2.1-or-later
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "lspf.h"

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
  int n_bins;
  LspfRng rng;

  LspfState state;
  int gx, gy;                   /* the grid, no finer than the target */
  int n_cells;                  /* gx * gy */
  /* The models boxes are scored with, and (xref) the first ones, made at
   * selection, and the running average of the confidently tracked boxes
   * (see update_models()), cell_cap of each: model_set(). */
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
  /* Per cell box, colour first then edges: hists holds cell_cap * n_cap
   * colour histograms of hist_bins, then as many edge histograms of
   * LSPF_MAX_ORIENT + 1; totals and cell_scores two halves likewise. */
  uint32_t *hists, *totals;
  double *cell_scores;
  double *scores, *weights, *work, *dscores;
  int *idx;
  uint8_t *map, *gmap, *scratch;
  size_t map_cap, scratch_cap;
  LspfRect region;

  /* For the local search callback. */
  const LspfFrame *frame;       /* during an update, for ensure_mapped */
  LspfRect wide;                /* the maps' extent when widened */
  int ls_w, ls_h;
  int evals;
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
 * whose look changes but cannot drift away from it (0.3 and 0.7 measured
 * lower, docs/accuracy.md). */
#define LSPF_UPDATE_SHARE 0.5

/* ---- helpers ---- */

/* Model set @set of feature @g (0 colour, 1 edges). */
static LspfRefHist *
model_set (const LspfTracker * t, int g, int set)
{
  if (set == 0)
    return g ? t->gref : t->ref;
  return t->xref + (size_t) ((set - 1) * 2 + g) * t->cell_cap;
}

static int
clampi (int v, int lo, int hi)
{
  return v < lo ? lo : (v > hi ? hi : v);
}

static double
clampd (double v, double lo, double hi)
{
  return v < lo ? lo : (v > hi ? hi : v);
}

/* Intersection of @r with the w x h frame; FALSE when empty. */
static int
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
static int
box_side (int size, double scale)
{
  double v = floor (size * scale + 0.5);
  return v < 1.0 ? 1 : (v > 1e8 ? 100000000 : (int) v);
}

/* The box of a particle: size from the scale, centred on (cx, cy). */
static LspfRect
box_at (const LspfTracker * t, double cx, double cy, double scale)
{
  LspfRect r;

  r.width = box_side (t->tw, scale);
  r.height = box_side (t->th, scale);
  r.x = (int) floor (cx - r.width * 0.5 + 0.5);
  r.y = (int) floor (cy - r.height * 0.5 + 0.5);
  return r;
}

static void
free_buffers (LspfTracker * t)
{
  free (t->parts);
  free (t->prev);
  free (t->boxes);
  free (t->cells);
  free (t->cell_scores);
  free (t->hists);
  free (t->totals);
  free (t->scores);
  free (t->weights);
  free (t->work);
  free (t->dscores);
  free (t->idx);
  t->parts = t->prev = NULL;
  t->boxes = t->cells = NULL;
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
  ok = tmp.parts && tmp.prev && tmp.boxes && tmp.cells && tmp.cell_scores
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
   * ensure_distractors() makes room again. */
  free (t->dref);
  t->dref = NULL;
  t->dis_cap = 0;
  t->n_dis = 0;
  t->parts = tmp.parts;
  t->prev = tmp.prev;
  t->boxes = tmp.boxes;
  t->cells = tmp.cells;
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

/* Models for @count distractors (none for 0, the default), laid out by
 * cell_cap; those remembered stay where they are when it grows. */
static int
ensure_distractors (LspfTracker * t, int count)
{
  LspfRefHist *d;

  if (count <= t->dis_cap)
    return LSPF_OK;
  d = realloc (t->dref, sizeof (LspfRefHist) * 2 * (size_t) count *
      t->cell_cap);
  if (!d)
    return LSPF_ERROR_NO_MEMORY;
  t->dref = d;
  t->dis_cap = count;
  return LSPF_OK;
}

/* Maps of @bytes for colour and edges, and edge scratch for rows of
 * @width pixels. */
static int
ensure_map (LspfTracker * t, size_t bytes, int width)
{
  size_t sb = 3 * ((size_t) width + 2);

  if (bytes > t->map_cap) {
    uint8_t *m = malloc (bytes), *g = malloc (bytes);
    if (!m || !g) {
      free (m);
      free (g);
      return LSPF_ERROR_NO_MEMORY;
    }
    free (t->map);
    free (t->gmap);
    t->map = m;
    t->gmap = g;
    t->map_cap = bytes;
  }
  if (sb > t->scratch_cap) {
    uint8_t *sc = malloc (sb);
    if (!sc)
      return LSPF_ERROR_NO_MEMORY;
    free (t->scratch);
    t->scratch = sc;
    t->scratch_cap = sb;
  }
  return LSPF_OK;
}

/* Bins of @region of @frame into t->map. */
static int
make_map (LspfTracker * t, const LspfFrame * frame, const LspfRect * region)
{
  int ret = ensure_map (t, (size_t) region->width * region->height,
      region->width);

  if (ret != LSPF_OK)
    return ret;
  t->region = *region;
  t->ops->bin_map (t->ops, frame, region, &t->cfg.binning, t->map,
      region->width);
  if (t->g_bins && t->ops->grad_map)
    t->ops->grad_map (t->ops, frame, region, t->cfg.grad_bins,
        t->cfg.grad_min, t->gmap, region->width, t->scratch);
  else if (t->g_bins)
    lspf_grad_map_ref (frame, region, t->cfg.grad_bins, t->cfg.grad_min,
        t->gmap, region->width, t->scratch);
  return LSPF_OK;
}

/* Splits each of the @n @boxes into the grid's cells, cell-major. */
static void
split_cells (LspfTracker * t, const LspfRect * boxes, int n, LspfRect * cells)
{
  int gx = t->gx, gy = t->gy, i, cx, cy;

  for (cy = 0; cy < gy; cy++) {
    for (cx = 0; cx < gx; cx++) {
      LspfRect *out = cells + (size_t) (cy * gx + cx) * n;
      for (i = 0; i < n; i++) {
        const LspfRect *b = &boxes[i];
        int x0 = b->x + (int) ((int64_t) b->width * cx / gx);
        int x1 = b->x + (int) ((int64_t) b->width * (cx + 1) / gx);
        int y0 = b->y + (int) ((int64_t) b->height * cy / gy);
        int y1 = b->y + (int) ((int64_t) b->height * (cy + 1) / gy);
        out[i].x = x0;
        out[i].y = y0;
        out[i].width = x1 - x0;
        out[i].height = y1 - y0;
      }
    }
  }
}

/* Offsets of cell slot @base in the histogram, total and score buffers
 * for feature @g (0 colour, 1 edges). */
static uint32_t *
feat_hists (LspfTracker * t, int g, size_t slot)
{
  size_t nc = (size_t) t->n_cap * t->cell_cap;
  return g ? t->hists + nc * t->hist_bins + slot * (LSPF_MAX_ORIENT + 1)
      : t->hists + slot * t->hist_bins;
}

static size_t
feat_slot (LspfTracker * t, int g, size_t slot)
{
  return g ? (size_t) t->n_cap * t->cell_cap + slot : slot;
}

/* Histograms of feature @g of the cells of @n boxes on the current maps,
 * into the buffers at particle slot @base (0 for the particles, n_cap - 1
 * for a single box).  Feature g's histograms are bins(g) apart. */
static void
cell_histograms (LspfTracker * t, const LspfRect * boxes, int n, int base,
    int g)
{
  int k = t->n_cells, nb = g ? t->g_bins : t->n_bins;
  size_t off = (size_t) base * k;
  uint32_t *h = feat_hists (t, g, off);

  /* The edge call (g = 1) reuses the cells its colour call split. */
  if (g == 0)
    split_cells (t, boxes, n, t->cells + off);
  t->ops->histograms (t->ops, g ? t->gmap : t->map, t->region.width,
      &t->region, t->cells + off, n * k, nb, h,
      t->totals + feat_slot (t, g, off));
}

/* Scores of the @n boxes at slot @base, whose cell histograms are made,
 * against the cell models @ref (colour) and @gref (edges): the mean over
 * the grid's cells of each cell's colour match, blended with the mean of
 * the edge matches by grad_weight. */
static void
match_boxes (LspfTracker * t, const LspfRefHist * ref,
    const LspfRefHist * gref, int n, int base, double *scores)
{
  int k = t->n_cells, c, i, g, n_feat = t->g_bins ? 2 : 1;
  size_t off = (size_t) base * k;
  double wg = t->g_bins ? t->cfg.grad_weight : 0.0;

  for (g = 0; g < n_feat; g++) {
    int nb = g ? t->g_bins : t->n_bins;
    for (c = 0; c < k; c++) {
      size_t o = off + (size_t) c * n;
      t->ops->scores (t->ops, t->cfg.measure, g ? &gref[c] : &ref[c],
          feat_hists (t, g, off) + (size_t) c * n * nb,
          t->totals + feat_slot (t, g, o), n,
          t->cell_scores + feat_slot (t, g, o));
    }
  }
  for (i = 0; i < n; i++) {
    double sum = 0.0, gsum = 0.0;
    for (c = 0; c < k; c++) {
      sum += t->cell_scores[off + (size_t) c * n + i];
      if (wg > 0.0)
        gsum += t->cell_scores[feat_slot (t, 1, off + (size_t) c * n + i)];
    }
    scores[i] = (1.0 - wg) * (sum / k) + wg * (gsum / k);
  }
}

/* Cell histograms of feature 0 and, when used, 1 of @n boxes. */
static void
box_histograms (LspfTracker * t, const LspfRect * boxes, int n, int base)
{
  int g;

  for (g = 0; g < (t->g_bins ? 2 : 1); g++)
    cell_histograms (t, boxes, n, base, g);
}

/* Scores of @n boxes on the current maps against the target's model set
 * @set (see model_set()). */
static void
score_boxes (LspfTracker * t, const LspfRect * boxes, int n, int base,
    int set, double *scores)
{
  box_histograms (t, boxes, n, base);
  match_boxes (t, model_set (t, 0, set), model_set (t, 1, set), n, base,
      scores);
  t->evals += n;
}

/* Models of feature @g of distractor @d. */
static LspfRefHist *
dis_ref (LspfTracker * t, int d, int g)
{
  return t->dref + ((size_t) d * 2 + g) * t->cell_cap;
}

/* TRUE when the centre of @b lies within half a size of @d's centre:
 * the box is mostly on that place. */
static int
on_place (const LspfRect * b, const LspfRect * d)
{
  double dx = (b->x + b->width * 0.5) - (d->x + d->width * 0.5);
  double dy = (b->y + b->height * 0.5) - (d->y + d->height * 0.5);

  return fabs (dx) < d->width * 0.5 && fabs (dy) < d->height * 0.5;
}

/* Lowers the scores of those of the @n boxes at slot @base (histograms
 * made) that sit on a remembered distractor and match it better than
 * the target, by the difference: the same place, looking as it did when
 * the target was lost there, is not the target. */
static void
suppress_distractors (LspfTracker * t, const LspfRect * boxes, int n,
    int base, double *scores)
{
  int d, i, any;

  for (d = 0; d < t->n_dis; d++) {
    const LspfRect *db = &t->dis[d].box;
    for (i = 0, any = 0; i < n && !any; i++)
      any = on_place (&boxes[i], db);
    if (!any)
      continue;
    match_boxes (t, dis_ref (t, d, 0), dis_ref (t, d, 1), n, base,
        t->dscores);
    for (i = 0; i < n; i++) {
      double ds = t->dscores[i];
      if (ds > scores[i] && on_place (&boxes[i], db)) {
        scores[i] = scores[i] > ds - scores[i] ? 2.0 * scores[i] - ds : 0.0;
        t->dis[d].age = 0;
      }
    }
  }
}

/* Widens the maps to t->wide when the part of @box in the frame is not
 * all mapped (see lspf_tracker_update). */
static void
ensure_mapped (LspfTracker * t, const LspfRect * box)
{
  LspfRect in;
  const LspfRect *r = &t->region;

  if (!t->frame || !rect_clip (box, t->frame->width, t->frame->height, &in))
    return;
  if (in.x >= r->x && in.y >= r->y && in.x + in.width <= r->x + r->width
      && in.y + in.height <= r->y + r->height)
    return;
  if (t->wide.width > r->width || t->wide.height > r->height)
    make_map (t, t->frame, &t->wide);
}

/* The score of @box against model set @set. */
static double
score_box_in (LspfTracker * t, const LspfRect * box, int set)
{
  double s;

  ensure_mapped (t, box);
  score_boxes (t, box, 1, t->n_cap - 1, set, &s);
  return s;
}

static double
score_box (LspfTracker * t, const LspfRect * box)
{
  return score_box_in (t, box, 0);
}

/* The set that says whether the target is there: the first one.  A model
 * that followed the box could follow it onto background as well. */
static int
judge_set (const LspfTracker * t)
{
  return t->adapted ? LSPF_SET_FIRST : 0;
}

/* score_box() less what a distractor there takes away. */
static double
weigh_box (LspfTracker * t, const LspfRect * box)
{
  double s = score_box (t, box);

  suppress_distractors (t, box, 1, t->n_cap - 1, &s);
  return s;
}

/* Local search landscape: the score of the box with top-left (x, y). */
static double
ls_score (int x, int y, void *user_data)
{
  LspfTracker *t = user_data;
  LspfRect r = { x, y, t->ls_w, t->ls_h };

  return weigh_box (t, &r);
}

/* The mean score of the 8 boxes next to @box (those with pixels in the
 * map): how well background matches the model.  Scores of the same
 * target differ much between targets (a grey car on a grey road scores
 * background at 0.7, a red ball on green at 0.1); the confidence is the
 * score placed between this level and the target's score of itself (1,
 * less with background weighting), so that one lost threshold serves
 * every target. */
static double
background_score (LspfTracker * t, const LspfRect * box, int set)
{
  static const int dx[8] = { 0, 1, 1, 1, 0, -1, -1, -1 };
  static const int dy[8] = { -1, -1, 0, 1, 1, 1, 0, -1 };
  double sum = 0.0;
  int k, n = 0;

  for (k = 0; k < 8; k++) {
    LspfRect nb = *box, in;
    nb.x += dx[k] * box->width;
    nb.y += dy[k] * box->height;
    if (!rect_clip (&nb, t->region.x + t->region.width,
            t->region.y + t->region.height, &in)
        || in.x < t->region.x || in.y < t->region.y
        || (int64_t) in.width * in.height * 2 <
        (int64_t) box->width * box->height)
      continue;               /* less than half of it in the frame */
    sum += score_box_in (t, &in, set);
    n++;
  }
  return n ? sum / n : 0.0;
}

/* @score placed between a background level @bg and the target's own
 * score: see background_score(). */
static double
confidence_over (const LspfTracker * t, double score, double bg)
{
  double span = t->top_score - bg;

  if (span < LSPF_MIN_SPAN)
    span = LSPF_MIN_SPAN;
  return clampd ((score - bg) / span, 0.0, 1.0);
}

/* The weighted spread of the particle centres around their weighted
 * mean, in sizes of @box (the best one).  The floor of two steps of the
 * random walk keeps a target of a few pixels from reading as spread out
 * by the walk alone; the ceiling of eight keeps a big target's loss from
 * waiting on a cloud that diffuses only a step a frame. */
static double
particle_spread (const LspfTracker * t, const LspfRect * box)
{
  double mx = 0.0, my = 0.0, var = 0.0, size;
  int i, n = t->cfg.n_particles;

  for (i = 0; i < n; i++) {
    mx += t->weights[i] * t->parts[i].x;
    my += t->weights[i] * t->parts[i].y;
  }
  for (i = 0; i < n; i++) {
    double dx = t->parts[i].x - mx, dy = t->parts[i].y - my;
    var += t->weights[i] * (dx * dx + dy * dy);
  }
  size = sqrt ((double) box->width * box->height);
  if (size < 2.0 * t->cfg.sigma_pos)
    size = 2.0 * t->cfg.sigma_pos;
  if (size > 8.0 * t->cfg.sigma_pos)
    size = 8.0 * t->cfg.sigma_pos;
  return size > 0.0 ? sqrt (var) / size : 0.0;
}

/* Confidence of a spread: 1 up to half the limit, 0.5 at the limit, 0 at
 * one and a half. */
static double
spread_confidence (const LspfTracker * t, double spread)
{
  if (t->cfg.lost_spread <= 0.0)
    return 1.0;
  return clampd (1.5 - spread / t->cfg.lost_spread, 0.0, 1.0);
}

/* The sum of the cell histograms of feature @g of the box at slot @base:
 * the whole box's histogram. */
static void
box_total (LspfTracker * t, int g, int base, uint32_t * all)
{
  int nb = g ? t->g_bins : t->n_bins, b, c;
  const uint32_t *h0 = feat_hists (t, g, (size_t) base * t->n_cells);

  memset (all, 0, sizeof (uint32_t) * nb);
  for (c = 0; c < t->n_cells; c++)
    for (b = 0; b < nb; b++)
      all[b] += h0[(size_t) c * nb + b];
}

/* Sets the cell models @ref of feature @g from the box at slot @base
 * (histograms made), its bins weighted by @v unless NULL.  A cell too
 * small to hold a pixel (a box narrower than the grid) takes the whole
 * box's histogram. */
static int
set_models (LspfTracker * t, int g, int base, const double *v,
    LspfRefHist * ref)
{
  int nb = g ? t->g_bins : t->n_bins, b, c;
  size_t off = (size_t) base * t->n_cells;
  const uint32_t *h0 = feat_hists (t, g, off);
  uint32_t all[LSPF_MAX_BINS], wc[LSPF_MAX_BINS];

  box_total (t, g, base, all);
  for (c = 0; c < t->n_cells; c++) {
    const uint32_t *src = t->totals[feat_slot (t, g, off + c)] ?
        h0 + (size_t) c * nb : all;
    if (v) {
      uint64_t sum = 0;
      for (b = 0; b < nb; b++) {
        wc[b] = (uint32_t) (src[b] * v[b] * 4096.0 + 0.5);
        sum += wc[b];
      }
      if (sum)
        src = wc;
    }
    if (lspf_ref_hist_set (&ref[c], src, nb) != 0)
      return LSPF_ERROR_EMPTY_BOX;
  }
  return LSPF_OK;
}

/* Models the target as the cell histograms of @box (inside the frame). */
static int
model_target (LspfTracker * t, const LspfFrame * frame, const LspfRect * box)
{
  int ret, g, base;
  double bgw;
  uint32_t ring[LSPF_MAX_BINS];

  /* The map covers the box's 8 neighbours too, for bg_score. */
  LspfRect around = { box->x - box->width, box->y - box->height,
    3 * box->width, 3 * box->height
  }, region;

  t->g_bins = t->cfg.grad_weight > 0.0 ? t->cfg.grad_bins + 1 : 0;
  /* A target narrower than the grid gets fewer cells: every cell must
   * hold a pixel. */
  t->gx = t->cfg.grid_cols < box->width ? t->cfg.grid_cols : box->width;
  t->gy = t->cfg.grid_rows < box->height ? t->cfg.grid_rows : box->height;
  t->n_cells = t->gx * t->gy;
  if (!rect_clip (&around, frame->width, frame->height, &region))
    region = *box;
  ret = make_map (t, frame, &region);
  if (ret != LSPF_OK)
    return ret;
  base = t->n_cap - 1;
  for (g = 0; g < (t->g_bins ? 2 : 1); g++) {
    cell_histograms (t, box, 1, base, g);
    ret = set_models (t, g, base, NULL, g ? t->gref : t->ref);
    if (ret != LSPF_OK)
      return ret;
  }
  t->bg_score = background_score (t, box, 0);
  /* Background weighting (Comaniciu et al. 2003): bins common in the
   * ring around the target count less in its colour model, by (least
   * ring share / this bin's ring share) ^ background_weight; only where
   * the surroundings match the plain model at least background_level:
   * the box holds much background, whose colours then outweigh the
   * target's (a bag on the ground). */
  bgw = t->cfg.background_weight;
  if (bgw > 0.0 && t->bg_score >= t->cfg.background_level) {
    uint32_t all[LSPF_MAX_BINS], least = 0;
    uint64_t tot = 0;
    double v[LSPF_MAX_BINS];
    int b;

    cell_histograms (t, &region, 1, base, 0);
    box_total (t, 0, base, ring);
    /* The box's cells again: set_models() weighs them. */
    cell_histograms (t, box, 1, base, 0);
    box_total (t, 0, base, all);
    for (b = 0; b < t->n_bins; b++) {
      ring[b] -= all[b];
      tot += ring[b];
      if (ring[b] && (!least || ring[b] < least))
        least = ring[b];
    }
    if (tot) {
      for (b = 0; b < t->n_bins; b++)
        v[b] = ring[b] ? pow ((double) least / ring[b], bgw) : 1.0;
      ret = set_models (t, 0, base, v, t->ref);
      if (ret != LSPF_OK)
        return ret;
      t->bg_score = background_score (t, box, 0);
    }
  }
  t->top_score = score_box (t, box);
  for (g = 0; g < 2; g++) {
    memcpy (model_set (t, g, LSPF_SET_FIRST), model_set (t, g, 0),
        sizeof (LspfRefHist) * t->n_cells);
    memcpy (model_set (t, g, LSPF_SET_RUNNING), model_set (t, g, 0),
        sizeof (LspfRefHist) * t->n_cells);
  }
  t->adapted = 0;
  return LSPF_OK;
}

/* Sets @out to (1 - @share) @a + @share @b. */
static void
blend_model (LspfRefHist * out, const LspfRefHist * a, const LspfRefHist * b,
    double share, int n_bins)
{
  /* Rebuilt from scaled counts: lspf_ref_hist_set normalises, so counts
   * in units of 2^-20 of the histogram mass keep 6 digits. */
  uint32_t blended[LSPF_MAX_BINS];
  int i;

  for (i = 0; i < n_bins; i++)
    blended[i] = (uint32_t) (((1.0 - share) * a->p[i] + share * b->p[i]) *
        1048576.0 + 0.5);
  lspf_ref_hist_set (out, blended, n_bins);
}

/* The model update, on a confidently tracked box @box: its cell
 * histograms join the running average at model_update, and the scoring
 * models become the first ones blended with it (LSPF_UPDATE_SHARE). */
static void
update_models (LspfTracker * t, const LspfRect * box)
{
  int base = t->n_cap - 1, k, g;
  size_t off = (size_t) base * t->n_cells;

  for (g = 0; g < (t->g_bins ? 2 : 1); g++) {
    int nb = g ? t->g_bins : t->n_bins;
    LspfRefHist *run = model_set (t, g, LSPF_SET_RUNNING);
    const LspfRefHist *first = model_set (t, g, LSPF_SET_FIRST);
    cell_histograms (t, box, 1, base, g);
    for (k = 0; k < t->n_cells; k++) {
      const uint32_t *c = feat_hists (t, g, off) + (size_t) k * nb;
      uint32_t total = t->totals[feat_slot (t, g, off + k)];
      LspfRefHist now;

      if (total == 0 || lspf_ref_hist_set (&now, c, nb) != 0)
        continue;
      blend_model (&run[k], &run[k], &now, t->cfg.model_update, nb);
      blend_model (&model_set (t, g, 0)[k], &first[k], &run[k],
          LSPF_UPDATE_SHARE, nb);
    }
  }
  t->adapted = 1;
}

static void
fill_result (const LspfTracker * t, const LspfFrame * frame, double score,
    double conf, double spread, int iters, int global, LspfResult * res)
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
  res->contrast = clampd (t->top_score - t->bg_score, 0.0, 1.0);
  res->iterations = iters;
  res->evaluations = t->evals;
  res->global = global;
}

/* A distractor's own box matches its model at least this well while the
 * place looks as it did; below, it has changed (a wrongly lost target
 * has moved on) and is forgotten. */
#define LSPF_DISTRACTOR_KEEP 0.8

/* Frames of tracking before a loss that makes a distractor: 4 s at 25
 * frames a second.  After 30 frames, losses of a target that changes
 * (book, crossing, girl) make distractors of the target and cost them;
 * 100 and 200 measure the same (docs/accuracy.md). */
#define LSPF_DISTRACTOR_RUN 100

/* Forgets distractor @d: the last one, models and all, takes its place. */
static void
forget_distractor (LspfTracker * t, int d)
{
  int last = --t->n_dis, g;

  if (d == last)
    return;
  t->dis[d] = t->dis[last];
  for (g = 0; g < 2; g++)
    memcpy (dis_ref (t, d, g), dis_ref (t, last, g),
        sizeof (LspfRefHist) * t->n_cells);
}

/* Remembers @box, where the target was just lost, as a distractor. */
static void
remember_distractor (LspfTracker * t, const LspfFrame * frame,
    const LspfRect * box)
{
  LspfRect b;
  int d, slot = -1, g, base = t->n_cap - 1;

  if (t->cfg.distractors <= 0
      || !rect_clip (box, frame->width, frame->height, &b))
    return;
  /* A place is remembered once; a full memory forgets the one that has
   * gone longest without taking a score down. */
  for (d = 0; d < t->n_dis && slot < 0; d++)
    if (on_place (&b, &t->dis[d].box))
      slot = d;
  if (slot < 0 && t->n_dis < t->cfg.distractors)
    slot = t->n_dis++;
  if (slot < 0) {
    slot = 0;
    for (d = 1; d < t->n_dis; d++)
      if (t->dis[d].age > t->dis[slot].age)
        slot = d;
  }
  ensure_mapped (t, &b);
  box_histograms (t, &b, 1, base);
  for (g = 0; g < (t->g_bins ? 2 : 1); g++) {
    if (set_models (t, g, base, NULL, dis_ref (t, slot, g)) != LSPF_OK) {
      forget_distractor (t, slot);      /* no pixel: nothing to keep */
      return;
    }
  }
  t->dis[slot].box = b;
  t->dis[slot].age = 0;
}

/* Ages the distractors and forgets those that no longer look as they
 * did, where the maps show all of them. */
static void
check_distractors (LspfTracker * t)
{
  const LspfRect *r = &t->region;
  int d = 0, base = t->n_cap - 1;

  while (d < t->n_dis) {
    const LspfRect *b = &t->dis[d].box;
    double s;
    t->dis[d].age++;
    if (b->x < r->x || b->y < r->y || b->x + b->width > r->x + r->width
        || b->y + b->height > r->y + r->height) {
      d++;
      continue;
    }
    box_histograms (t, b, 1, base);
    match_boxes (t, dis_ref (t, d, 0), dis_ref (t, d, 1), 1, base, &s);
    if (s < LSPF_DISTRACTOR_KEEP)
      forget_distractor (t, d);
    else
      d++;
  }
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
  t->n_bins = lspf_binning_n_bins (&cfg->binning);
  lspf_rng_seed (&t->rng, cfg->seed);
  t->gx = cfg->grid_cols;
  t->gy = cfg->grid_rows;
  t->n_cells = t->gx * t->gy;
  if (ensure_buffers (t, cfg->n_particles, t->n_cells, t->n_bins) != LSPF_OK
      || ensure_distractors (t, cfg->distractors) != LSPF_OK) {
    lspf_tracker_free (t);
    return NULL;
  }
  t->state = LSPF_STATE_IDLE;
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
    ret = ensure_distractors (t, cfg->distractors);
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
  ret = model_target (t, frame, &b);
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
  fill_result (t, frame, 1.0, 1.0, 0.0, 0, 0, res);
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

/* Step 1: move the particles, or spread them over the frame.  While
 * lost, every other particle searches around the last place the target
 * was seen instead: a target lost for a moment is found there again. */
static void
predict (LspfTracker * t, const LspfFrame * frame, int global, int lost)
{
  const LspfConfig *c = &t->cfg;
  double W = frame->width, H = frame->height;
  int i, n = c->n_particles;

  for (i = 0; i < n; i++) {
    LspfParticle *p = &t->parts[i];
    double x, y, s = p->scale;

    if (lost && (i & 1)) {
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

int
lspf_tracker_update (LspfTracker * t, const LspfFrame * frame,
    LspfResult * res)
{
  const LspfConfig *c;
  LspfRect region, best_box, est_box;
  double wsum = 0.0, best_score, score, conf, px, py, spread = 0.0;
  int i, n, best = 0, global, iters = 0, ret, was_global;

  if (res)
    memset (res, 0, sizeof (*res));
  if (!t || !frame)
    return LSPF_ERROR_INVALID;
  if (t->state == LSPF_STATE_IDLE)
    return LSPF_ERROR_NO_TARGET;
  if (!lspf_frame_is_valid (frame))
    return LSPF_ERROR_BAD_FRAME;
  c = &t->cfg;
  n = c->n_particles;
  t->evals = 0;

  /* A new frame size: keep the estimate inside it. */
  t->ex = clampd (t->ex, 0.0, frame->width - 1.0);
  t->ey = clampd (t->ey, 0.0, frame->height - 1.0);

  if (t->need_remodel) {
    LspfRect b = box_at (t, t->ex, t->ey, t->es), bc;
    t->need_remodel = 0;
    t->n_dis = 0;               /* their models are in the old binning */
    if (rect_clip (&b, frame->width, frame->height, &bc))
      model_target (t, frame, &bc);
  }

  global = t->need_global || t->state == LSPF_STATE_LOST;
  was_global = global;
  px = t->ex;
  py = t->ey;

  if (t->state == LSPF_STATE_TRACKING) {
    t->lx = t->ex;
    t->ly = t->ey;
    t->ls = t->es;
  }
  predict (t, frame, global, t->state == LSPF_STATE_LOST);
  /* The maps cover the particles' boxes only; a local-search or mean box
   * that reaches beyond widens them once, to the farthest the search can
   * go (ensure_mapped).  Maps are per pixel, so every box scores as if
   * the wide maps had been made at once; most frames never need them. */
  covered_region (t, frame, global, &region);
  /* Widening the clipped union is widening the union, then clipping:
   * the union always meets the frame (centres stay inside it). */
  widen (&region, c->local_search ? (int64_t) c->ls_step * c->ls_max_iter
      : 0, frame->width, frame->height, &t->wide);
  ret = make_map (t, frame, &region);
  if (ret != LSPF_OK)
    return ret;
  t->frame = frame;
  check_distractors (t);

  /* Step 3: weights from the match scores. */
  score_boxes (t, t->boxes, n, 0, 0, t->scores);
  suppress_distractors (t, t->boxes, n, 0, t->scores);
  for (i = 0; i < n; i++) {
    if (t->scores[i] > t->scores[best])
      best = i;
  }

  /* Step 4: hill climbing from the best particle. */
  best_box = t->boxes[best];
  best_score = t->scores[best];
  if (c->local_search && c->ls_max_iter > 0) {
    int bx = best_box.x, by = best_box.y;

    t->ls_w = best_box.width;
    t->ls_h = best_box.height;
    iters = lspf_local_search (&bx, &by, &best_score, c->ls_step,
        c->ls_max_iter, ls_score, t, NULL);
    if (iters > 0) {
      /* The refined particle replaces the best one, so that resampling
       * carries it on. */
      best_box.x = bx;
      best_box.y = by;
      t->parts[best].x = (float) clampd (bx + best_box.width * 0.5, 0.0,
          frame->width - 1.0);
      t->parts[best].y = (float) clampd (by + best_box.height * 0.5, 0.0,
          frame->height - 1.0);
      t->boxes[best] = best_box;
      t->scores[best] = best_score;
    }
  }

  for (i = 0; i < n; i++) {
    t->weights[i] = lspf_exp_neg (c->lambda * (1.0 - t->scores[i]));
    wsum += t->weights[i];
  }
  for (i = 0; i < n; i++) {
    t->weights[i] = wsum > 0.0 ? t->weights[i] / wsum : 1.0 / n;
    t->parts[i].weight = (float) t->weights[i];
  }

  /* Step 5: the estimate. */
  if (c->estimate == LSPF_ESTIMATE_MEAN && !global) {
    double mx = 0.0, my = 0.0, ms = 0.0;
    LspfRect mb;
    for (i = 0; i < n; i++) {
      mx += t->weights[i] * t->parts[i].x;
      my += t->weights[i] * t->parts[i].y;
      ms += t->weights[i] * t->parts[i].scale;
    }
    t->ex = mx;
    t->ey = my;
    t->es = ms;
    mb = box_at (t, mx, my, ms);
    score = weigh_box (t, &mb);
    est_box = mb;
  } else {
    t->ex = clampd (best_box.x + best_box.width * 0.5, 0.0,
        frame->width - 1.0);
    t->ey = clampd (best_box.y + best_box.height * 0.5, 0.0,
        frame->height - 1.0);
    t->es = t->parts[best].scale;
    score = best_score;
    est_box = best_box;
  }
  /* The boxes were placed by the scoring models; whether the target is
   * there is judged by the first one (judge_set()). */
  if (t->adapted) {
    score = score_box_in (t, &est_box, LSPF_SET_FIRST);
    suppress_distractors (t, &est_box, 1, t->n_cap - 1, &score);
  }
  conf = confidence_over (t, score, t->bg_score);
  /* A target in view gathers the weights within a fraction of its size;
   * background that matches about as well everywhere leaves them spread
   * out, however well it scores.  A global search's spread says where the
   * particles were thrown, not where the target is. */
  if (!global) {
    double sc;
    spread = particle_spread (t, &best_box);
    sc = spread_confidence (t, spread);
    if (sc < conf)
      conf = sc;
  }

  /* The state machine: lost below lost_threshold; found again, while
   * searching, at reacquire_threshold (hysteresis against flicker). */
  if (t->state == LSPF_STATE_LOST) {
    double th = c->reacquire_threshold > c->lost_threshold ?
        c->reacquire_threshold : c->lost_threshold;
    int found = conf >= th;
    if (found && global) {
      /* A candidate must also stand out from its surroundings now, as
       * the target did when selected: background that matches about as
       * well everywhere does not. */
      found = confidence_over (t, score, background_score (t, &best_box,
              judge_set (t))) >= th;
    }
    if (found)
      t->state = LSPF_STATE_TRACKING;
  } else if (conf < c->lost_threshold) {
    t->state = LSPF_STATE_LOST;
    /* Lost after a steady track, the box is on whatever drew it off the
     * target.  Losses soon after a (re)acquisition are the tracker's
     * doubt about a changing target, not a look-alike: not kept. */
    if (t->run >= LSPF_DISTRACTOR_RUN) {
      LspfRect eb = box_at (t, t->ex, t->ey, t->es);
      remember_distractor (t, frame, &eb);
    }
  }
  t->need_global = 0;
  t->run = t->state == LSPF_STATE_TRACKING ? t->run + 1 : 0;

  if (t->state == LSPF_STATE_TRACKING && !was_global) {
    t->vx = t->ex - px;
    t->vy = t->ey - py;
  } else {
    t->vx = t->vy = 0.0;
  }

  if (t->state == LSPF_STATE_TRACKING && c->model_update > 0.0
      && conf >= c->reacquire_threshold) {
    LspfRect eb = box_at (t, t->ex, t->ey, t->es);
    update_models (t, &eb);
  }

  /* Keep this frame's weighted particles for drawing. */
  memcpy (t->prev, t->parts, sizeof (LspfParticle) * n);
  t->n_prev = n;

  /* Step 6: resample.  After a global search that found the target the
   * set starts again around it instead. */
  if (was_global && t->state == LSPF_STATE_TRACKING) {
    for (i = 0; i < n; i++) {
      t->parts[i].x = (float) t->ex;
      t->parts[i].y = (float) t->ey;
      t->parts[i].scale = (float) t->es;
      t->parts[i].weight = 1.0f / n;
    }
  } else {
    lspf_resample (c->resampling, t->weights, n, t->idx, n, &t->rng,
        t->work);
    for (i = 0; i < n; i++) {
      t->parts[i] = t->prev[t->idx[i]];
      t->parts[i].weight = 1.0f / n;
    }
  }

  t->frame = NULL;
  fill_result (t, frame, score, conf, spread, iters, was_global, res);
  return LSPF_OK;
}
