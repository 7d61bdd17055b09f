/* gst-lspf: maps, histograms, scores and models of the tracker
 *
 * A box is scored on maps of bins made once per frame for the region the
 * particles cover: its grid cells' histograms against the target's cell
 * models, colour blended with edges (docs/algorithm.md, step 3).  The
 * models are made at selection (lspf_model_target) and may follow the
 * box (lspf_update_models).
 *
 * SPDX-License-Identifier: LGPL-2.1-or-later
 */
#include <limits.h>

#include "lspf-tracker-priv.h"

/* Maps of @bytes for colour and edges, and edge scratch for rows of
 * @width pixels.  The edge map starts as bins (zeros): tiles that a
 * frame does not make (defer_edges()) hold an earlier frame's. */
static int
ensure_map (LspfTracker * t, size_t bytes, int width)
{
  size_t sb = 3 * ((size_t) width + 2);

  if (bytes > t->map_cap) {
    uint8_t *m = malloc (bytes), *g = calloc (bytes, 1);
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
    t->gmap_top = 0;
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

/* The edge map of @rect of @frame into @out, rows @stride apart. */
static void
edge_map (LspfTracker * t, const LspfFrame * frame, const LspfRect * rect,
    uint8_t * out, int stride)
{
  if (t->cfg.grad_bins > t->gmap_top)
    t->gmap_top = t->cfg.grad_bins;
  if (t->ops->grad_map)
    t->ops->grad_map (t->ops, frame, rect, t->cfg.grad_bins,
        t->cfg.grad_min, out, stride, t->scratch);
  else
    lspf_grad_map_ref (frame, rect, t->cfg.grad_bins, t->cfg.grad_min,
        out, stride, t->scratch);
}

/* Row @k of @rows, a rectangle in the maps' rows (the frame's rows 1 in
 * @s), as the frame's one-row rectangle. */
static LspfRect
frame_row (const LspfRect * rows, int k, int s)
{
  LspfRect row = { rows->x, (rows->y + k) * s, rows->width, 1 };
  return row;
}

/* The edge map of @rows, a rectangle in the maps' rows (the frame's rows
 * y / s with y % s == 0, s = t->map_step), into @out, rows @stride
 * apart: a row at a time where s > 1, each row's gradients from its own
 * frame neighbours, so that the map holds what every row's map holds on
 * those rows. */
static void
edge_rows (LspfTracker * t, const LspfFrame * frame, const LspfRect * rows,
    uint8_t * out, int stride)
{
  int s = t->map_step, k;

  if (s == 1) {
    edge_map (t, frame, rows, out, stride);
    return;
  }
  for (k = 0; k < rows->height; k++) {
    LspfRect row = frame_row (rows, k, s);
    edge_map (t, frame, &row, out + (size_t) k * stride, stride);
  }
}

/* Side of the edge map's tiles made on demand. */
#define EDGE_TILE 16

/* Owes the edge map of the current region by tiles (edges_under()), in
 * the maps' rows. */
static int
defer_edges (LspfTracker * t, const LspfFrame * frame)
{
  const LspfRect *r = &t->map_region;
  int tx = (r->width + EDGE_TILE - 1) / EDGE_TILE;
  int ty = (r->height + EDGE_TILE - 1) / EDGE_TILE;
  size_t n = (size_t) tx * ty;

  if (n > t->tiles_cap) {
    uint8_t *m = malloc (n);
    if (!m)
      return LSPF_ERROR_NO_MEMORY;
    free (t->tiles);
    t->tiles = m;
    t->tiles_cap = n;
  }
  memset (t->tiles, 0, n);
  /* The tiles not made keep bins of an earlier frame: no box reads
   * them, and where the simd histograms pass over them they count each
   * as often out as in, in its own column's counts, if it is one of
   * this binning's bins (a larger one would land in the next column's). */
  if (t->gmap_top > t->cfg.grad_bins) {
    memset (t->gmap, 0, t->map_cap);
    t->gmap_top = 0;
  }
  t->tiles_x = tx;
  t->tiles_y = ty;
  t->edges_frame = frame;
  return LSPF_OK;
}

/* Makes the owed edge map's tiles under the @n boxes @cells (in the
 * maps' rows): those marked, then each row's runs of them at once. */
static void
edges_under (LspfTracker * t, const LspfRect * cells, int n)
{
  const LspfRect *r = &t->map_region;
  int i, tx, ty;

  if (!t->edges_frame)
    return;
  for (i = 0; i < n; i++) {
    /* the cell in map coordinates (cells are the particles' boxes',
     * centred in the frame), clipped to the map */
    LspfRect c = { cells[i].x - r->x, cells[i].y - r->y, cells[i].width,
      cells[i].height
    }, in;

    if (!rect_clip (&c, r->width, r->height, &in))
      continue;
    for (ty = in.y / EDGE_TILE; ty <= (in.y + in.height - 1) / EDGE_TILE;
        ty++)
      for (tx = in.x / EDGE_TILE; tx <= (in.x + in.width - 1) / EDGE_TILE;
          tx++)
        if (!t->tiles[(size_t) ty * t->tiles_x + tx])
          t->tiles[(size_t) ty * t->tiles_x + tx] = 2;
  }
  for (ty = 0; ty < t->tiles_y; ty++) {
    uint8_t *row = t->tiles + (size_t) ty * t->tiles_x;
    for (tx = 0; tx < t->tiles_x; tx++) {
      int end = tx, y = ty * EDGE_TILE, x = tx * EDGE_TILE;
      LspfRect run;

      if (row[tx] != 2)
        continue;
      while (end < t->tiles_x && row[end] == 2)
        row[end++] = 1;
      run.x = r->x + x;
      run.y = r->y + y;
      run.width = (end * EDGE_TILE < r->width ? end * EDGE_TILE : r->width)
          - x;
      run.height = y + EDGE_TILE < r->height ? EDGE_TILE : r->height - y;
      edge_rows (t, t->edges_frame, &run,
          t->gmap + (size_t) y * r->width + x, r->width);
      tx = end - 1;
    }
  }
}

/* ceil (@a / @s) for any sign of @a, @s >= 1. */
static int
ceil_div (int64_t a, int s)
{
  return (int) (a >= 0 ? (a + s - 1) / s : -((-a) / s));
}

void
lspf_set_map_step (LspfTracker * t, int height)
{
  int r = t->cfg.sample_rows;

  t->map_step = r > 0 && height >= 2 * r ? height / r : 1;
}

/* Whether a frame's rows can be taken 1 in n by a view with n times its
 * strides: no chroma row shared by two luma rows. */
static int
rows_apart (LspfFormat f)
{
  return f != LSPF_FORMAT_I420 && f != LSPF_FORMAT_YV12
      && f != LSPF_FORMAT_NV12 && f != LSPF_FORMAT_NV21;
}

/* The colour bins of t->map_region's rows of @frame into t->map: in one
 * call on a view of every map_step-th row where the format allows, a row
 * at a time otherwise (the same bins either way: the map is per pixel). */
static void
colour_map (LspfTracker * t, const LspfFrame * frame)
{
  const LspfRect *m = &t->map_region;
  int s = t->map_step, k, p;

  if (s == 1) {
    t->ops->bin_map (t->ops, frame, &t->region, &t->cfg.binning, t->map,
        m->width);
    return;
  }
  if (rows_apart (frame->format)) {
    for (p = 0; p < 3; p++)
      if ((int64_t) frame->strides[p] * s > INT_MAX)
        break;
    if (p == 3) {
      LspfFrame view = *frame;
      view.height = ceil_div (frame->height, s);
      for (p = 0; p < 3; p++)
        view.strides[p] *= s;
      t->ops->bin_map (t->ops, &view, m, &t->cfg.binning, t->map, m->width);
      return;
    }
  }
  for (k = 0; k < m->height; k++) {
    LspfRect row = frame_row (m, k, s);
    t->ops->bin_map (t->ops, frame, &row, &t->cfg.binning,
        t->map + (size_t) k * m->width, m->width);
  }
}

/* Bins of @region of @frame into t->map and edges into t->gmap, both on
 * its rows 1 in t->map_step: the edges with @edges_later only as boxes
 * come to be read (the map is per pixel, so a tile made late is what the
 * whole map would hold there). */
int
lspf_make_map (LspfTracker * t, const LspfFrame * frame,
    const LspfRect * region, int edges_later)
{
  int ret = ensure_map (t, (size_t) region->width * region->height,
      region->width);
  int s = t->map_step, r0;

  if (ret != LSPF_OK)
    return ret;
  t->region = *region;
  r0 = ceil_div (region->y, s);
  t->map_region.x = region->x;
  t->map_region.y = r0;
  t->map_region.width = region->width;
  t->map_region.height = ceil_div ((int64_t) region->y + region->height, s)
      - r0;
  t->edges_frame = NULL;
  colour_map (t, frame);
  if (!t->g_bins || (edges_later && defer_edges (t, frame) == LSPF_OK))
    return LSPF_OK;
  edge_rows (t, frame, &t->map_region, t->gmap, region->width);
  return LSPF_OK;
}

/* Each bin value's likelihood of being the target's in the mapped region
 * (the whole frame in a global search), 0-255 into @lik[256]: the target's
 * share of the bin over the sum of its share and the region's, DAT's
 * object model P(target | bin) with the region as the surroundings and
 * equal priors.  The target's shares are the first model's, the cells'
 * averaged. */
void
lspf_colour_likelihood (LspfTracker * t, uint8_t * lik)
{
  const LspfRefHist *m = model_set (t, 0, LSPF_SET_FIRST);
  const LspfRect *r = &t->map_region;
  double area = (double) r->width * r->height;
  uint32_t counts[256];
  int b, k;

  lspf_map_counts (t->map, r->width, r->height, r->width, counts);
  for (b = 0; b < 256; b++) {
    double pt = 0.0, pf = area > 0.0 ? counts[b] / area : 0.0;
    for (k = 0; b < t->n_bins && k < t->n_cells; k++)
      pt += m[k].p[b];
    pt /= t->n_cells > 0 ? t->n_cells : 1;
    lik[b] = pt + pf > 0.0 ? (uint8_t) (255.0 * pt / (pt + pf) + 0.5) : 0;
  }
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

/* Batches of fewer cell boxes than this are not worth waking threads
 * for (the local search's single boxes, small particle sets). */
#define PARALLEL_MIN_BOXES 1024

/* The boxes [n * part / parts, n * (part + 1) / parts) of a batch. */
static void
part_range (int n, int part, int parts, int *a, int *b)
{
  *a = (int) ((long long) n * part / parts);
  *b = (int) ((long long) n * (part + 1) / parts);
}

typedef struct
{
  LspfTracker *t;
  const uint8_t *map;
  const LspfRect *region;       /* the map's, in its rows' numbers */
  const LspfRect *cells;
  int n, nb;
  uint32_t *hists, *totals;
} HistJob;

static void
hist_part (void *data, int part, int parts, const LspfDspOps * ops)
{
  HistJob *j = data;
  int a, b;

  part_range (j->n, part, parts, &a, &b);
  if (b > a)
    ops->histograms (ops, j->map, j->region->width, j->region,
        j->cells + a, b - a, j->nb, j->hists + (size_t) a * j->nb,
        j->totals + a);
}

/* Histograms of feature @g of the cells of @n boxes on the current maps,
 * into the buffers at particle slot @base (0 for the particles, n_cap - 1
 * for a single box).  Feature g's histograms are bins(g) apart. */
static void
cell_histograms (LspfTracker * t, const LspfRect * boxes, int n, int base,
    int g)
{
  int k = t->n_cells, nb = g ? t->g_bins : t->n_bins, s = t->map_step, i;
  size_t off = (size_t) base * k;
  HistJob j = { t, g ? t->gmap : t->map, &t->map_region,
    (s > 1 ? t->mcells : t->cells) + off, n * k, nb,
    feat_hists (t, g, off), t->totals + feat_slot (t, g, off)
  };

  /* The edge call (g = 1) reuses the cells its colour call split and
   * put in the maps' rows. */
  if (g == 1) {
    edges_under (t, j.cells, j.n);
  } else {
    split_cells (t, boxes, n, t->cells + off);
    /* The maps' rows a cell holds: those of the frame's rows 1 in s
     * that fall in it. */
    for (i = 0; s > 1 && i < j.n; i++) {
      const LspfRect *c = &t->cells[off + i];
      LspfRect *o = &t->mcells[off + i];
      o->x = c->x;
      o->width = c->width;
      o->y = ceil_div (c->y, s);
      o->height = ceil_div ((int64_t) c->y + c->height, s) - o->y;
    }
  }
  if (t->workers && j.n >= PARALLEL_MIN_BOXES)
    lspf_workers_run (t->workers, t->ops, hist_part, &j);
  else
    hist_part (&j, 0, 1, t->ops);
}

typedef struct
{
  LspfTracker *t;
  const LspfRefHist *ref, *gref;
  int n, base;
} ScoreJob;

/* The scores of part of the boxes, every cell and feature. */
static void
score_part (void *data, int part, int parts, const LspfDspOps * ops)
{
  ScoreJob *j = data;
  LspfTracker *t = j->t;
  int k = t->n_cells, c, g, a, b;
  size_t off = (size_t) j->base * k;

  part_range (j->n, part, parts, &a, &b);
  if (b <= a)
    return;
  for (g = 0; g < (t->g_bins ? 2 : 1); g++) {
    int nb = g ? t->g_bins : t->n_bins;
    for (c = 0; c < k; c++) {
      size_t o = off + (size_t) c * j->n + a;
      ops->scores (ops, t->cfg.measure, g ? &j->gref[c] : &j->ref[c],
          feat_hists (t, g, off) + ((size_t) c * j->n + a) * nb,
          t->totals + feat_slot (t, g, o), b - a,
          t->cell_scores + feat_slot (t, g, o));
    }
  }
}

/* Scores of the @n boxes at slot @base, whose cell histograms are made,
 * against the cell models @ref (colour) and @gref (edges): the mean over
 * the grid's cells of each cell's colour match, blended with the mean of
 * the edge matches by grad_weight. */
void
lspf_match_boxes (LspfTracker * t, const LspfRefHist * ref,
    const LspfRefHist * gref, int n, int base, double *scores)
{
  int k = t->n_cells, c, i;
  size_t off = (size_t) base * k;
  double wg = t->g_bins ? t->cfg.grad_weight : 0.0;
  ScoreJob j = { t, ref, gref, n, base };

  if (t->workers && n * k >= PARALLEL_MIN_BOXES)
    lspf_workers_run (t->workers, t->ops, score_part, &j);
  else
    score_part (&j, 0, 1, t->ops);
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
void
lspf_box_histograms (LspfTracker * t, const LspfRect * boxes, int n, int base)
{
  int g;

  for (g = 0; g < (t->g_bins ? 2 : 1); g++)
    cell_histograms (t, boxes, n, base, g);
}

/* Scores of @n boxes on the current maps against the target's model set
 * @set (see model_set()). */
void
lspf_score_boxes (LspfTracker * t, const LspfRect * boxes, int n, int base,
    int set, double *scores)
{
  lspf_box_histograms (t, boxes, n, base);
  lspf_match_boxes (t, model_set (t, 0, set), model_set (t, 1, set), n, base,
      scores);
  t->evals += n;
}

/* Widens the maps to t->wide when the part of @box in the frame is not
 * all mapped (see step_predict in lspf-tracker.c). */
void
lspf_ensure_mapped (LspfTracker * t, const LspfRect * box)
{
  LspfRect in;
  const LspfRect *r = &t->region;

  if (!t->frame || !rect_clip (box, t->frame->width, t->frame->height, &in))
    return;
  if (in.x >= r->x && in.y >= r->y && in.x + in.width <= r->x + r->width
      && in.y + in.height <= r->y + r->height)
    return;
  if (t->wide.width > r->width || t->wide.height > r->height)
    lspf_make_map (t, t->frame, &t->wide, 0);
}

/* The score of @box against model set @set. */
double
lspf_score_box_in (LspfTracker * t, const LspfRect * box, int set)
{
  double s;

  lspf_ensure_mapped (t, box);
  lspf_score_boxes (t, box, 1, t->n_cap - 1, set, &s);
  return s;
}

static double
score_box (LspfTracker * t, const LspfRect * box)
{
  return lspf_score_box_in (t, box, 0);
}

/* The set that says whether the target is there: the first one.  A model
 * that followed the box could follow it onto background as well. */
int
lspf_judge_set (const LspfTracker * t)
{
  return t->adapted ? LSPF_SET_FIRST : 0;
}

/* score_box() less what a distractor there takes away. */
double
lspf_weigh_box (LspfTracker * t, const LspfRect * box)
{
  double s = score_box (t, box);

  lspf_suppress_distractors (t, box, 1, t->n_cap - 1, &s);
  return s;
}

/* Local search landscape: the score of the box with top-left (x, y). */
double
lspf_ls_score (int x, int y, void *user_data)
{
  LspfTracker *t = user_data;
  LspfRect r = { x, y, t->ls_w, t->ls_h };

  return lspf_place_score (t, &r, lspf_weigh_box (t, &r));
}

/* The mean score of the 8 boxes next to @box (those with pixels in the
 * map): how well background matches the model.  Scores of the same
 * target differ much between targets (a grey car on a grey road scores
 * background at 0.7, a red ball on green at 0.1); the confidence is the
 * score placed between this level and the target's score of itself (1,
 * less with background weighting), so that one lost threshold serves
 * every target. */
double
lspf_background_score (LspfTracker * t, const LspfRect * box, int set)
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
      continue;                 /* less than half of it in the frame */
    sum += lspf_score_box_in (t, &in, set);
    n++;
  }
  return n ? sum / n : 0.0;
}

/* @score placed between a background level @bg and the target's own
 * score: see lspf_background_score(). */
double
lspf_confidence_over (const LspfTracker * t, double score, double bg)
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
double
lspf_particle_spread (const LspfTracker * t, const LspfRect * box)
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
double
lspf_spread_confidence (const LspfTracker * t, double spread)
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
int
lspf_set_models (LspfTracker * t, int g, int base, const double *v,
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
int
lspf_model_target (LspfTracker * t, const LspfFrame * frame,
    const LspfRect * box)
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
  t->map_step = 1;               /* the models count every row */
  ret = lspf_make_map (t, frame, &region, 0);
  if (ret != LSPF_OK)
    return ret;
  base = t->n_cap - 1;
  for (g = 0; g < (t->g_bins ? 2 : 1); g++) {
    cell_histograms (t, box, 1, base, g);
    ret = lspf_set_models (t, g, base, NULL, g ? t->gref : t->ref);
    if (ret != LSPF_OK)
      return ret;
  }
  t->bg_score = lspf_background_score (t, box, 0);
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
    /* The box's cells again: lspf_set_models() weighs them. */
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
      ret = lspf_set_models (t, 0, base, v, t->ref);
      if (ret != LSPF_OK)
        return ret;
      t->bg_score = lspf_background_score (t, box, 0);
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
void
lspf_update_models (LspfTracker * t, const LspfRect * box)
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
