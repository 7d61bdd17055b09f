/* gst-lspf: distractors, the look-alikes of the target
 *
 * Where the target is lost after a steady track, the box is on
 * background that matched it; that place is remembered with its own
 * model while it looks as it did, and a box there that matches it better
 * than the target scores lower (docs/algorithm.md, step 7).
 *
 * SPDX-License-Identifier: LGPL-2.1-or-later
 */
#include "lspf-tracker-priv.h"

/* Models for @count distractors (none for 0, the default), laid out by
 * cell_cap; those remembered stay where they are when it grows. */
int
lspf_ensure_distractors (LspfTracker * t, int count)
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

/* Models of feature @g of distractor @d. */
LspfRefHist *
lspf_dis_ref (LspfTracker * t, int d, int g)
{
  return t->dref + ((size_t) d * 2 + g) * t->cell_cap;
}

/* TRUE when the centre of @b lies within half a size of @d's centre:
 * the box is mostly on that place. */
int
lspf_on_place (const LspfRect * b, const LspfRect * d)
{
  double dx = (b->x + b->width * 0.5) - (d->x + d->width * 0.5);
  double dy = (b->y + b->height * 0.5) - (d->y + d->height * 0.5);

  return fabs (dx) < d->width * 0.5 && fabs (dy) < d->height * 0.5;
}

/* Lowers the scores of those of the @n boxes at slot @base (histograms
 * made) that sit on a remembered distractor and match it better than
 * the target, by the difference: the same place, looking as it did when
 * the target was lost there, is not the target. */
void
lspf_suppress_distractors (LspfTracker * t, const LspfRect * boxes, int n,
    int base, double *scores)
{
  int d, i, any;

  for (d = 0; d < t->n_dis; d++) {
    const LspfRect *db = &t->dis[d].box;
    for (i = 0, any = 0; i < n && !any; i++)
      any = lspf_on_place (&boxes[i], db);
    if (!any)
      continue;
    lspf_match_boxes (t, lspf_dis_ref (t, d, 0), lspf_dis_ref (t, d, 1), n,
        base, t->dscores);
    for (i = 0; i < n; i++) {
      double ds = t->dscores[i];
      if (ds > scores[i] && lspf_on_place (&boxes[i], db)) {
        scores[i] = scores[i] > ds - scores[i] ? 2.0 * scores[i] - ds : 0.0;
        t->dis[d].age = 0;
      }
    }
  }
}

/* Forgets distractor @d: the last one, models and all, takes its place. */
static void
forget_distractor (LspfTracker * t, int d)
{
  int last = --t->n_dis, g;

  if (d == last)
    return;
  t->dis[d] = t->dis[last];
  for (g = 0; g < 2; g++)
    memcpy (lspf_dis_ref (t, d, g), lspf_dis_ref (t, last, g),
        sizeof (LspfRefHist) * t->n_cells);
}

/* Remembers @box, where the target was just lost, as a distractor. */
void
lspf_remember_distractor (LspfTracker * t, const LspfFrame * frame,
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
    if (lspf_on_place (&b, &t->dis[d].box))
      slot = d;
  if (slot < 0 && t->n_dis < t->cfg.distractors)
    slot = t->n_dis++;
  if (slot < 0) {
    slot = 0;
    for (d = 1; d < t->n_dis; d++)
      if (t->dis[d].age > t->dis[slot].age)
        slot = d;
  }
  lspf_ensure_mapped (t, &b);
  lspf_box_histograms (t, &b, 1, base);
  for (g = 0; g < (t->g_bins ? 2 : 1); g++) {
    LspfRefHist *ref = lspf_dis_ref (t, slot, g);

    if (lspf_set_models (t, g, base, NULL, ref) != LSPF_OK) {
      forget_distractor (t, slot);      /* no pixel: nothing to keep */
      return;
    }
  }
  t->dis[slot].box = b;
  t->dis[slot].age = 0;
}

/* Ages the distractors and forgets those that no longer look as they
 * did, where the maps show all of them. */
void
lspf_check_distractors (LspfTracker * t)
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
    lspf_box_histograms (t, b, 1, base);
    lspf_match_boxes (t, lspf_dis_ref (t, d, 0), lspf_dis_ref (t, d, 1), 1,
        base, &s);
    if (s < LSPF_DISTRACTOR_KEEP)
      forget_distractor (t, d);
    else
      d++;
  }
}
