/* gst-lspf: the local-search particle filter tracker
 *
 * A GStreamer-free tracker of one target in a stream of frames, after
 * Majumdar et al., "Implementation of Real Time Local Search Particle
 * Filter Based Tracking Algorithms on BeagleBoard-xM".  Per frame: spread
 * particles around the last estimate, weigh each by the match of its HSV
 * histogram with the target's, take the best, refine it by hill climbing
 * over its 8 neighbours, resample.  See docs/algorithm.md.
 *
 * No global state: trackers are independent and each may be driven from
 * its own thread.  One tracker must not be used from two threads at once.
 *
 * SPDX-License-Identifier: LGPL-2.1-or-later
 */
#ifndef LSPF_H
#define LSPF_H

#include <stddef.h>
#include <stdint.h>
#include "lspf-dsp.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Return codes.  0 is success; errors are negative. */
typedef enum
{
  LSPF_OK = 0,
  LSPF_ERROR_INVALID = -1,      /* a NULL pointer or out-of-range value */
  LSPF_ERROR_BAD_FRAME = -2,    /* the frame view is not usable */
  LSPF_ERROR_EMPTY_BOX = -3,    /* the box has no pixel inside the frame */
  LSPF_ERROR_NO_TARGET = -4,    /* the tracker has no target */
  LSPF_ERROR_NO_MEMORY = -5
} LspfError;

/* A short English description of @err. */
const char *lspf_error_string (int err);

/* Resampling schemes (paper step 7).  See docs/algorithm.md. */
typedef enum
{
  LSPF_RESAMPLE_RESIDUAL = 0,
  LSPF_RESAMPLE_SYSTEMATIC,
  LSPF_RESAMPLE_STRATIFIED,
  LSPF_RESAMPLE_MULTINOMIAL,
  LSPF_RESAMPLE_COUNT
} LspfResampling;

/* What the reported box is. */
typedef enum
{
  LSPF_ESTIMATE_BEST = 0,       /* the best particle after local search (paper) */
  LSPF_ESTIMATE_MEAN,           /* the weighted mean of the particles */
  LSPF_ESTIMATE_COUNT
} LspfEstimate;

typedef enum
{
  LSPF_STATE_IDLE = 0,          /* no target */
  LSPF_STATE_TRACKING,
  LSPF_STATE_LOST               /* searching the whole frame */
} LspfState;

/**
 * LspfConfig:
 *
 * The tracker's settings.  What each field means, its range and its
 * default are in the table of lspf-params.c (lspf_config_params()), under
 * the name the element gives it as a property.
 */
typedef struct
{
  int n_particles;
  LspfMeasure measure;
  LspfResampling resampling;
  LspfEstimate estimate;
  LspfBinning binning;
  double sigma_pos;
  double velocity_gain;
  double sigma_scale;
  double scale_min;
  double scale_max;
  int local_search;
  int ls_step;
  int ls_max_iter;
  double lambda;
  double lost_threshold;
  double reacquire_threshold;
  int global_places;
  int lost_search_interval;
  int grid_cols;
  int grid_rows;
  int sample_rows;
  double grad_weight;
  int grad_bins;
  int grad_min;
  double model_update;
  double background_weight;
  double background_level;
  double lost_spread;
  int distractors;
  double scale_rate;
  double template_weight;
  int template_signed;
  int threads;
  uint64_t seed;
} LspfConfig;

#define LSPF_MAX_PARTICLES 100000
#define LSPF_MAX_DISTRACTORS 8
#define LSPF_MAX_PLACES 64
/* See LspfResult.contrast; docs/element.md gives the contrast of the
 * shipped sequences' targets. */
#define LSPF_LOW_CONTRAST 0.15

/* Fills @cfg with the defaults of the parameter table. */
void lspf_config_init (LspfConfig * cfg);

/* The paper's tracker as settings (key=value, the element's property
 * names): one 8x8x8 HSV histogram of the whole box, no edges, no
 * template or scale filter; the rest at the defaults (250 particles,
 * Bhattacharyya, local search, residual resampling).  docs/element.md
 * gives it as a gst-launch line. */
#define LSPF_PAPER_SETTINGS "grid-cols=1 grid-rows=1 edge-weight=0 " \
    "h-bins=8 s-bins=8 v-bins=8 s-min=26 template-weight=0 scale-rate=0 " \
    "global-places=0 sample-rows=0"

/* Fills @cfg with the defaults, then LSPF_PAPER_SETTINGS. */
void lspf_config_paper (LspfConfig * cfg);

/* LSPF_OK when every field of @cfg is in range, else LSPF_ERROR_INVALID;
 * @why (may be NULL) receives a static description of the first problem. */
int lspf_config_validate (const LspfConfig * cfg, const char **why);

/* The names of the resampling schemes and estimates, by value. */
extern const LspfName lspf_resampling_names[LSPF_RESAMPLE_COUNT + 1];
extern const LspfName lspf_estimate_names[LSPF_ESTIMATE_COUNT + 1];

/* The index of @nick in @names (a list ending in {NULL, NULL}), or -1. */
int lspf_name_find (const LspfName * names, const char *nick);

typedef enum
{
  LSPF_PARAM_INT = 0,           /* int */
  LSPF_PARAM_DOUBLE,            /* double */
  LSPF_PARAM_BOOLEAN,           /* int, 0 or not; any value is valid */
  LSPF_PARAM_UINT64,            /* uint64_t, the whole range */
  LSPF_PARAM_ENUM               /* an enum, the values of @names */
} LspfParamType;

/**
 * LspfParam:
 * @name: the element's property name, also the tools' key
 * @type: the field's type
 * @offset: the field's offset in LspfConfig
 * @min, @max: the valid range (both included; unused for booleans and
 *   uint64)
 * @def: the default
 * @names: for enums, the values' names (the range is 0 to the last)
 * @nick: the property's nick
 * @blurb: one line: what it is
 * @doc: the longer description (the property's documentation)
 * @invalid: what lspf_config_validate() says when the field is out of
 *   range (NULL for booleans and uint64)
 * @since: the version that added it
 *
 * One row of the table of the tracker's parameters.
 */
typedef struct
{
  const char *name;
  LspfParamType type;
  size_t offset;
  double min;
  double max;
  double def;
  const LspfName *names;
  const char *nick;
  const char *blurb;
  const char *doc;
  const char *invalid;
  const char *since;
} LspfParam;

/* The rows of the table; @n receives their number. */
const LspfParam *lspf_config_params (int *n);

/* The row named @name, or NULL. */
const LspfParam *lspf_config_find_param (const char *name);

/* The field of @p in @cfg (an int, double, int, uint64_t or enum as
 * @p->type says). */
#define LSPF_PARAM_FIELD(cfg, p) ((void *) ((char *) (cfg) + (p)->offset))

/* Sets the field of @p in @cfg from @text: a number, for enums also a
 * value's name, for booleans also true or false.  LSPF_ERROR_INVALID (and
 * @cfg unchanged) when @text is none of these; the range is
 * lspf_config_validate()'s to check. */
int lspf_config_set (LspfConfig * cfg, const LspfParam * p, const char *text);

/* Applies @settings, "name=value" words separated by spaces, in order.
 * LSPF_ERROR_INVALID at the first unknown name or unreadable value, with
 * @why (may be NULL) set to a static description; the words before it
 * stay applied. */
int lspf_config_apply (LspfConfig * cfg, const char *settings,
    const char **why);

/**
 * LspfResult:
 * @state: tracker state after this frame
 * @box: the estimate, clamped to the frame (meaningful unless idle)
 * @cx, @cy: its centre, sub-pixel
 * @scale: its scale relative to the target's size
 * @score: match score of the refined best particle, in [0,1]
 * @confidence: in [0,1]; the target is lost below lost_threshold
 * @spread: weighted spread of the particle centres in target sizes (0 on
 *   frames searched globally)
 * @contrast: how much better the target matched its own model at
 *   selection than the 8 boxes around it did (0..1); below
 *   LSPF_LOW_CONTRAST it can hardly be told from its surroundings by
 *   colour: the box is placed roughly, and the confidence is the
 *   template's judge's alone once it has answered (lspf-filters.c)
 * @iterations: local search moves made this frame
 * @evaluations: box histograms compared this frame
 * @global: the particles were spread over the whole frame this frame
 * @colour_confidence: the confidence from the colour and edge match and
 *   the particles' spread, before the template's judge has its word
 *   (1 at selection)
 * @judge_psr: the judge's peak-to-sidelobe ratio at the estimate this
 *   frame, or -1 where it did not answer (no template, not yet armed)
 */
typedef struct
{
  LspfState state;
  LspfRect box;
  double cx;
  double cy;
  double scale;
  double score;
  double confidence;
  double spread;
  double contrast;
  int iterations;
  int evaluations;
  int global;
  double colour_confidence;
  double judge_psr;
} LspfResult;

/* One particle: centre, scale and weight. */
typedef struct
{
  float x;
  float y;
  float scale;
  float weight;
} LspfParticle;

typedef struct _LspfTracker LspfTracker;

/* A new idle tracker using @ops (NULL for the reference kernels), or NULL
 * when @cfg is invalid or memory is short. */
LspfTracker *lspf_tracker_new (const LspfConfig * cfg, const LspfDspOps * ops);

void lspf_tracker_free (LspfTracker * t);

/* Applies @cfg from the next update on, keeping the target.  A change of
 * binning re-models the target at the current estimate on the next frame.
 * Returns LSPF_ERROR_INVALID (and changes nothing) when @cfg is invalid. */
int lspf_tracker_configure (LspfTracker * t, const LspfConfig * cfg);

/* Copies the configuration in use to @cfg. */
void lspf_tracker_get_config (const LspfTracker * t, LspfConfig * cfg);

/* Switches kernels (NULL: reference).  Takes effect at the next frame. */
void lspf_tracker_set_ops (LspfTracker * t, const LspfDspOps * ops);

/* Takes the part of @box inside @frame as the target, models it and starts
 * tracking; @res (may be NULL) receives the box with confidence 1.
 * LSPF_ERROR_EMPTY_BOX when no pixel of @box lies in the frame. */
int lspf_tracker_set_target (LspfTracker * t, const LspfFrame * frame,
    const LspfRect * box, LspfResult * res);

/* Tracks the target in the next frame.  Frames may change size; the box
 * is then clamped to the new frame.  Returns LSPF_ERROR_NO_TARGET (with
 * @res->state idle) when there is no target. */
int lspf_tracker_update (LspfTracker * t, const LspfFrame * frame,
    LspfResult * res);

/* Forgets the target: back to idle. */
void lspf_tracker_reset (LspfTracker * t);

/* Keeps the target's model but searches the whole of the next frame, as
 * after a seek.  No effect when idle. */
void lspf_tracker_reacquire (LspfTracker * t);

LspfState lspf_tracker_get_state (const LspfTracker * t);

/* The particles after the last update (before resampling), for drawing:
 * valid until the next call on @t. */
const LspfParticle *lspf_tracker_get_particles (const LspfTracker * t,
    int *n);

/* ---- building blocks, exposed for tests and tools ---- */

/* xoshiro256** random numbers: the same sequence on every machine. */
typedef struct
{
  uint64_t s[4];
} LspfRng;

void lspf_rng_seed (LspfRng * rng, uint64_t seed);
uint64_t lspf_rng_next (LspfRng * rng);
/* Uniform in [0,1), 53 bits. */
double lspf_rng_uniform (LspfRng * rng);
/* Standard normal, approximated by the sum of 12 uniforms minus 6: only
 * exact arithmetic, so equal on every machine; bounded to [-6,6]. */
double lspf_rng_gauss (LspfRng * rng);

/* exp (-x) for x >= 0 with + and * only (equal on every machine);
 * relative error below 1e-15. */
double lspf_exp_neg (double x);

/**
 * lspf_resample:
 * @scheme: the scheme
 * @weights: @n weights, normalised to sum 1
 * @n: number of weights (>= 1)
 * @out: receives @n_out indices into @weights, in ascending order
 * @n_out: number of particles to draw (>= 1)
 * @rng: random source
 * @work: scratch space of @n + @n_out doubles
 */
void lspf_resample (LspfResampling scheme, const double *weights, int n,
    int *out, int n_out, LspfRng * rng, double *work);

/* Score of the candidate at (x, y): the landscape lspf_local_search climbs. */
typedef double (*LspfScoreFunc) (int x, int y, void *user_data);

/**
 * lspf_local_search:
 * @x, @y: in: start; out: the local maximum reached
 * @score: in: the score at the start; out: the score at the end
 * @step: distance to the neighbours in pixels (>= 1)
 * @max_iter: most moves (>= 0)
 * @func: the score landscape
 * @evaluations: out (may be NULL): calls of @func made
 *
 * First-improvement hill climbing (paper step 6).  The 8 neighbours at
 * @step are visited clockwise from the one above: N, NE, E, SE, S, SW, W,
 * NW (y grows downwards); the search moves to the first whose score is
 * strictly greater and starts again there, until no neighbour improves
 * or @max_iter moves were made.  Returns the number of moves.
 */
int lspf_local_search (int *x, int *y, double *score, int step,
    int max_iter, LspfScoreFunc func, void *user_data, int *evaluations);

#ifdef __cplusplus
}
#endif
#endif /* LSPF_H */
