/* gst-lspf: the tracker's use of the template term and the scale filter
 *
 * Both are on by default (template_weight 0.5, scale_rate 0.025; 0 turns
 * each off, as the paper's tracker has them): docs/algorithm.md, "Two
 * filters past the paper".
 *
 * SPDX-License-Identifier: LGPL-2.1-or-later
 */
#include "lspf-tracker-priv.h"
#include "lspf-scale.h"
#include "lspf-template.h"

/* Bolme et al. 2010 (MOSSE), sec. 3.5: the peak-to-sidelobe ratio is 20
 * to 60 on a target tracked well and drops to about 7 when it is occluded
 * or the track fails. */
#define PSR_TRACKING 20.0
#define PSR_FAILURE 7.0

/* Two pieces of a frame's work on different filters, at once where the
 * tracker has threads (lspf-workers.h: part 0 in the calling thread),
 * one after the other otherwise.  Neither reads what the other writes,
 * and each filter gives the same bits on any thread's kernel table, so
 * the results do not depend on the threads. */
typedef void (*FilterWork) (LspfTracker * t, const LspfDspOps * ops,
    void *arg);

typedef struct
{
  LspfTracker *t;
  FilterWork fn[2];
  void *arg[2];
} PairJob;

static void
pair_part (void *job, int part, int n_parts, const LspfDspOps * ops)
{
  PairJob *j = job;

  if (n_parts == 1) {
    j->fn[0] (j->t, ops, j->arg[0]);
    j->fn[1] (j->t, ops, j->arg[1]);
  } else if (part < 2) {
    j->fn[part] (j->t, ops, j->arg[part]);
  }
}

static int
have_threads (const LspfTracker * t)
{
  return t->workers && lspf_workers_parts (t->workers) >= 2;
}

static void
run_pair (LspfTracker * t, FilterWork a, void *a_arg, FilterWork b,
    void *b_arg)
{
  PairJob j = { t, {a, b}, {a_arg, b_arg} };

  if (have_threads (t))
    lspf_workers_run (t->workers, t->ops, pair_part, &j);
  else
    pair_part (&j, 0, 1, t->ops);
}

/* Makes *@f if needed and learns the estimate's box on @frame. */
static int
start_template (LspfTracker * t, const LspfFrame * frame,
    LspfTemplate ** f)
{
  if (!*f && !(*f = lspf_template_new ()))
    return LSPF_ERROR_NO_MEMORY;
  lspf_template_share_luma (*f, &t->luma_tf);
  return lspf_template_init (*f, t->ops, frame, t->ex, t->ey, t->tw * t->es,
      t->th * t->es, t->cfg.template_signed);
}

/* The cache the scale filter reads the frame's luma through.  Without
 * threads, the template's: their windows overlap, so most of the rows it
 * reads are found already.  With threads it samples beside the judge
 * (run_pair) and needs its own. */
static LspfLumaCache *
scale_luma (LspfTracker * t)
{
  return have_threads (t) ? &t->luma_sf : &t->luma_tf;
}

void
lspf_filters_frame (LspfTracker * t)
{
  lspf_luma_cache_forget (&t->luma_tf);
  lspf_luma_cache_forget (&t->luma_sf);
  if (t->sf)
    lspf_scale_share_luma (t->sf, scale_luma (t));
}

int
lspf_filters_init (LspfTracker * t, const LspfFrame * frame)
{
  int ret;

  lspf_filters_frame (t);
  t->use_tf = 0;
  t->tf_cap = 1.0;
  t->tf_armed = 0;
  t->sf_next = 0.0;
  if (t->cfg.template_weight > 0.0) {
    /* The template and its judge start from the same box. */
    if ((ret = start_template (t, frame, &t->tf)) != LSPF_OK ||
        (ret = start_template (t, frame, &t->tj)) != LSPF_OK)
      return ret;
  }
  if (t->cfg.scale_rate > 0.0) {
    if (!t->sf && !(t->sf = lspf_scale_new ()))
      return LSPF_ERROR_NO_MEMORY;
    lspf_scale_share_luma (t->sf, scale_luma (t));
    ret = lspf_scale_init (t->sf, t->ops, frame, t->ex, t->ey, t->tw, t->th,
        t->es);
    if (ret != LSPF_OK)
      return ret;
  }
  return LSPF_OK;
}

void
lspf_filters_free (LspfTracker * t)
{
  lspf_template_free (t->tf);
  lspf_template_free (t->tj);
  lspf_scale_free (t->sf);
  lspf_luma_cache_clear (&t->luma_tf);
  lspf_luma_cache_clear (&t->luma_sf);
  t->tf = NULL;
  t->tj = NULL;
  t->sf = NULL;
}

void
lspf_filters_detect (LspfTracker * t, const LspfFrame * frame, int global)
{
  double px, py;
  int last = t->cfg.n_particles - 1;

  t->use_tf = 0;
  /* Not while searching the whole frame: the window is where the target
   * was.  Nor for a target selected while the option was off. */
  if (t->cfg.template_weight <= 0.0 || !t->tf || global)
    return;
  if (lspf_template_detect (t->tf, t->ops, frame, t->ex, t->ey, t->tw * t->es,
          t->th * t->es) != LSPF_OK)
    return;
  t->use_tf = 1;
  /* The strongest place as a particle: a target that moved further than
   * the particles spread is still found. */
  if (last > 0) {
    lspf_template_peak (t->tf, &px, &py);
    t->parts[last].x = (float) clampd (px, 0.0, frame->width - 1.0);
    t->parts[last].y = (float) clampd (py, 0.0, frame->height - 1.0);
    t->parts[last].scale = (float) t->es;
    t->boxes[last] = box_at (t, t->parts[last].x, t->parts[last].y,
        t->parts[last].scale);
  }
}

double
lspf_place_score (const LspfTracker * t, const LspfRect * box, double s)
{
  double w = t->cfg.template_weight;

  if (!t->use_tf)
    return s;
  return (1.0 - w) * s + w * lspf_template_at (t->tf, box->x +
      box->width * 0.5, box->y + box->height * 0.5);
}

/* The scale filter's answer at the estimate, within the scale limits. */
static double
next_scale (LspfTracker * t, const LspfDspOps * ops, const LspfFrame * frame)
{
  const LspfConfig *c = &t->cfg;

  return clampd (lspf_scale_detect (t->sf, ops, frame, t->ex, t->ey, t->es),
      c->scale_min, c->scale_max);
}

typedef struct
{
  const LspfFrame *frame;
  double scale;
  int ret;
} JudgeSampling;

static void
judge_sample (LspfTracker * t, const LspfDspOps * ops, void *arg)
{
  JudgeSampling *a = arg;

  a->ret = lspf_template_detect (t->tj, ops, a->frame, t->ex, t->ey,
      t->tw * a->scale, t->th * a->scale);
}

static void
scale_ahead (LspfTracker * t, const LspfDspOps * ops, void *arg)
{
  lspf_scale_sample (t->sf, ops, arg, t->ex, t->ey, t->sf_next);
}

/* The template's word on the estimate (t->ex, t->ey, t->es) and its
 * confidence @conf.  The judge, a copy of the template that learns only
 * frames confident enough to be taken back after a loss (LCT's long-term
 * filter, Ma et al. 2015: the template itself learns every tracked frame
 * and, once drawn onto background, would vouch for it), answers in a
 * window on the estimate.  Its peak-to-sidelobe ratio becomes a confidence
 * by Bolme et al.'s (2010) two levels, 7 (a failure) at lost_threshold
 * and 20 (a good track) at 1, linear between and in proportion under 7;
 * the confidence is the colour and edge match's and this one blended by
 * template_weight, as the score that placed the box blends them, or this
 * one alone for a target of low contrast (below).  Under
 * 7 it also caps the confidence (t->tf_cap): the state says lost, nothing
 * learns the box, and a global search's candidate, answered in its own
 * window, must pass the same test to be taken back.  Only once the
 * template has answered in Bolme's tracking range on this target: one
 * whose template never does (too thin, too plain for its cells) is judged
 * by its colours alone.  Sets t->tf_cap (1: no cap). */
double
lspf_filters_judge (LspfTracker * t, const LspfFrame * frame, int global,
    double conf)
{
  const double lt = t->cfg.lost_threshold, w = t->cfg.template_weight;
  double psr, tc, scale;

  t->tf_cap = 1.0;
  t->tj_conf = -1.0;
  t->tj_psr = -1.0;
  t->tj_scale = 0.0;
  t->tj_src = NULL;
  t->sf_next = 0.0;
  if (w <= 0.0 || !t->tf || !t->tj)
    return conf;
  if (!global && !t->use_tf)
    return conf;
  /* The template's own answer in this frame's window says whether it has
   * reached a good track on this target yet. */
  if (!global && lspf_template_psr (t->tf) >= PSR_TRACKING)
    t->tf_armed = 1;
  if (!t->tf_armed)
    return conf;
  /* On a tracked frame the judge answers in the window the frame will
   * be learnt in, at the scale the scale filter finds there (found now,
   * and discarded if the frame is not learnt): the template then learns
   * from the judge's very sampling (lspf_filters_learn()), as DSST and
   * Staple learn the new scale's window. */
  scale = t->es;
  if (!global && t->state == LSPF_STATE_TRACKING && t->cfg.scale_rate > 0.0
      && t->sf)
    scale = t->sf_next = next_scale (t, t->ops, frame);
  if (t->use_tf && lspf_template_sampled (t->tf, t->ex, t->ey,
          t->tw * scale, t->th * scale)) {
    /* The estimate stayed where the template sampled this frame (a still
     * target, a third of the shipped sequences' frames): the judge
     * answers that very sampling. */
    lspf_template_detect_from (t->tj, t->tf);
    t->tj_src = t->tf;
  } else {
    JudgeSampling js = { frame, scale, LSPF_OK };
    /* With threads, the samples the scale filter will learn at its new
     * scale are taken beside the judge's (discarded if the frame is not
     * learnt): the same samples lspf_filters_learn() would take. */
    if (have_threads (t) && t->sf_next > 0.0
        && !lspf_scale_sampled (t->sf, t->ex, t->ey, t->sf_next))
      run_pair (t, judge_sample, &js, scale_ahead, (void *) frame);
    else
      judge_sample (t, t->ops, &js);
    if (js.ret != LSPF_OK)
      return conf;
    t->tj_src = t->tj;
  }
  t->tj_scale = scale;
  psr = t->tj_psr = lspf_template_psr (t->tj);
  if (psr < PSR_FAILURE) {
    tc = lt * psr / PSR_FAILURE;
    t->tf_cap = tc;
  } else {
    tc = lt + (1.0 - lt) * (psr - PSR_FAILURE) / (PSR_TRACKING - PSR_FAILURE);
    if (tc > 1.0)
      tc = 1.0;
  }
  t->tj_conf = tc;
  /* A target its surroundings matched almost as well as itself at
   * selection (LspfResult.contrast under LSPF_LOW_CONTRAST): its colour
   * confidence, the match placed between the background's level and its
   * own over that narrow span, swings across the whole range on a small
   * change of light (david's face, 0.99 to 0.08 in ten frames as the
   * light on it changes, while the judge's PSR stays near 18).  The judge
   * alone says whether it is there. */
  if (lspf_contrast (t) < LSPF_LOW_CONTRAST)
    conf = tc;
  else
    conf = (1.0 - w) * conf + w * tc;
  if (conf > t->tf_cap)
    conf = t->tf_cap;
  return conf;
}

typedef struct
{
  const LspfFrame *frame;
  double conf;
} LearnArgs;

/* Whether the scale filter holds samples at the new scale: its
 * detection's, where the scale did not move, or those a worker took
 * beside the judge; of this frame either way, since the detection ran on
 * it before any learning. */
static int
scale_sampled (const LspfTracker * t)
{
  return lspf_scale_sampled (t->sf, t->ex, t->ey, t->es);
}

/* Whether the judge sampled the estimate's window at the new scale. */
static int
window_sampled (const LspfTracker * t)
{
  return t->tj_src && t->tj_scale > 0.0 && t->tj_scale == t->es;
}

static void
learn_scale (LspfTracker * t, const LspfDspOps * ops, void *arg)
{
  const LearnArgs *a = arg;

  /* Where the scale moved (between the steps too, so on most frames),
   * the update samples afresh there, as DSST does: learning the
   * detection's samples would teach the model the old scale as the new
   * one.  Where it did not, they are the very samples; where a worker
   * took them beside the judge, they are those. */
  lspf_scale_update (t->sf, ops, scale_sampled (t) ? NULL : a->frame,
      t->ex, t->ey, t->es, t->cfg.scale_rate);
}

static void
learn_template (LspfTracker * t, const LspfDspOps * ops, void *arg)
{
  const LearnArgs *a = arg;
  const LspfConfig *c = &t->cfg;
  /* The judge sampled the estimate's window at this scale (on a frame
   * it answered): then both learn it from that one sampling. */
  const LspfTemplate *src = t->tf;

  if (window_sampled (t)) {
    src = t->tj_src;
    lspf_template_update_from (t->tf, src, LSPF_TEMPLATE_RATE);
  } else {
    lspf_template_update (t->tf, ops, a->frame, t->ex, t->ey, t->tw * t->es,
        t->th * t->es, LSPF_TEMPLATE_RATE);
  }
  /* The judge learns only what would be found again after a loss, and
   * where it answered, only what it is itself that sure of (LCT's
   * long-term filter learns on its own confident answers): colours that
   * match an occluder of the target's colour do not teach it the
   * occluder. */
  if (t->tj && a->conf >= c->reacquire_threshold
      && (t->tj_conf < 0.0 || t->tj_conf >= c->reacquire_threshold))
    lspf_template_update_from (t->tj, src, LSPF_TEMPLATE_RATE);
}

void
lspf_filters_learn (LspfTracker * t, const LspfFrame * frame, double conf)
{
  const LspfConfig *c = &t->cfg;
  LearnArgs a = { frame, conf };
  int scale = c->scale_rate > 0.0 && t->sf;
  double ahead = t->sf_next;

  t->sf_next = 0.0;
  /* Conservative update (Bolme; Ma et al. 2015, LCT): a frame the
   * template calls a failure is not learnt. */
  if (t->tf_cap < 1.0)
    return;

  if (scale)
    t->es = ahead > 0.0 ? ahead : next_scale (t, t->ops, frame);
  /* The two filters' updates, at the new scale: beside each other where
   * both sample the frame. */
  if (scale && t->use_tf && !window_sampled (t) && !scale_sampled (t)) {
    run_pair (t, learn_template, &a, learn_scale, &a);
  } else {
    if (t->use_tf)
      learn_template (t, t->ops, &a);
    if (scale)
      learn_scale (t, t->ops, &a);
  }
}
