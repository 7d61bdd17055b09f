/* gst-lspf: the table of the tracker's parameters
 *
 * One row per field of LspfConfig: the name the element gives it as a
 * property, where the field is, its type, range and default, and the texts
 * of its property.  lspf_config_init() and the range checks of
 * lspf_config_validate() read it, and the element installs, sets and gets
 * its properties by it (gst/gstlspfparams.c), so that a new parameter is a
 * new row here and its use in the core (docs/hacking.md).
 *
 * SPDX-License-Identifier: LGPL-2.1-or-later
 */
#include <stddef.h>
#include <string.h>

#include "lspf.h"

const LspfName lspf_resampling_names[LSPF_RESAMPLE_COUNT + 1] = {
  {"residual", "Residual resampling"},
  {"systematic", "Systematic resampling"},
  {"stratified", "Stratified resampling"},
  {"multinomial", "Multinomial resampling"},
  {NULL, NULL}
};

const LspfName lspf_estimate_names[LSPF_ESTIMATE_COUNT + 1] = {
  {"best", "Best particle after local search"},
  {"mean", "Weighted mean of the particles"},
  {NULL, NULL}
};

/* The first fields of a row: name, type, field, range and default. */
#define ROW(n, t, f, lo, hi, d) .name = n, .type = LSPF_PARAM_##t, \
    .offset = offsetof (LspfConfig, f), .min = lo, .max = hi, .def = d
#define INT_ROW(n, f, lo, hi, d) ROW (n, INT, f, lo, hi, d)
#define DOUBLE_ROW(n, f, lo, hi, d) ROW (n, DOUBLE, f, lo, hi, d)
#define BOOLEAN_ROW(n, f, d) ROW (n, BOOLEAN, f, 0, 1, d)
#define UINT64_ROW(n, f, d) ROW (n, UINT64, f, 0, 0, d)
/* An enum's range is that of its list of names (less the end mark). */
#define ENUM_ROW(n, f, list, d) ROW (n, ENUM, f, 0, \
    sizeof (list) / sizeof (list[0]) - 2, d), .names = list

static const LspfParam params[] = {
  {
    INT_ROW ("num-particles", n_particles, 1, LSPF_MAX_PARTICLES, 250),
    .nick = "Particles",
    .blurb = "Particles per frame",
    .doc = "Particles spread per frame.  More are slower and steadier.",
    .invalid = "number of particles out of range",
    .since = "0.1",
  },
  {
    ENUM_ROW ("distance", measure, lspf_measure_names,
        LSPF_MEASURE_BHATTACHARYYA),
    .nick = "Distance",
    .blurb = "Histogram comparison",
    .doc = "How the colour histograms of particle and target are compared.",
    .invalid = "unknown measure",
    .since = "0.1",
  },
  {
    ENUM_ROW ("resampling", resampling, lspf_resampling_names,
        LSPF_RESAMPLE_RESIDUAL),
    .nick = "Resampling",
    .blurb = "Resampling scheme",
    .doc = "How the particles of the next frame are drawn from this frame's.",
    .invalid = "unknown resampling scheme",
    .since = "0.1",
  },
  {
    BOOLEAN_ROW ("local-search", local_search, 1),
    .nick = "Local search",
    .blurb = "Refine the best particle by hill climbing",
    .doc = "Refine the best particle by hill climbing over its neighbours "
        "(the \"local search\" of LSPF); off, it is a plain particle filter.",
    .since = "0.1",
  },
  {
    UINT64_ROW ("seed", seed, 0),
    .nick = "Seed",
    .blurb = "Random seed",
    .doc = "Random seed: the same frames, settings and seed give the same "
        "boxes.",
    .since = "0.1",
  },
  {
    DOUBLE_ROW ("spread", sigma_pos, 0.0, 10000.0, 8.0),
    .nick = "Spread",
    .blurb = "Standard deviation of the particles' random walk, pixels per "
        "frame",
    .doc = "Standard deviation of the particles' random walk, in pixels per "
        "frame.",
    .invalid = "position spread out of range",
    .since = "0.1",
  },
  {
    DOUBLE_ROW ("velocity-gain", velocity_gain, 0.0, 1.0, 0.0),
    .nick = "Velocity gain",
    .blurb = "Share of the last displacement added to the prediction (0: "
        "random walk)",
    .doc = "Share of the estimate's last displacement added to each "
        "particle's prediction; 0 is a pure random walk (the paper).",
    .invalid = "velocity gain out of range",
    .since = "0.1",
  },
  {
    DOUBLE_ROW ("scale-spread", sigma_scale, 0.0, 1.0, 0.0),
    .nick = "Scale spread",
    .blurb = "Standard deviation of the log scale's random walk (0: fixed "
        "size)",
    .doc = "Standard deviation of the random walk of the log of the box "
        "scale, per frame; 0 keeps the box at the target's size (the paper).",
    .invalid = "scale spread out of range",
    .since = "0.1",
  },
  {
    DOUBLE_ROW ("scale-min", scale_min, 0.01, 1.0, 0.25),
    .nick = "Scale min",
    .blurb = "Smallest scale relative to the target",
    .doc = "Smallest box scale, relative to the target's size.",
    .invalid = "scale bounds out of range",
    .since = "0.1",
  },
  {
    DOUBLE_ROW ("scale-max", scale_max, 1.0, 100.0, 4.0),
    .nick = "Scale max",
    .blurb = "Largest scale relative to the target",
    .doc = "Largest box scale, relative to the target's size.",
    .invalid = "scale bounds out of range",
    .since = "0.1",
  },
  {
    INT_ROW ("h-bins", binning.h_bins, 1, 32, LSPF_DEFAULT_H_BINS),
    .nick = "Hue bins",
    .blurb = "Hue bins (h-bins * s-bins + v-bins <= 256)",
    .doc = "Hue bins of the colour histogram.  h-bins * s-bins + v-bins may "
        "not exceed 256: a setting that would is refused with a warning.",
    .invalid = "histogram binning out of range",
    .since = "0.1",
  },
  {
    INT_ROW ("s-bins", binning.s_bins, 1, 16, LSPF_DEFAULT_S_BINS),
    .nick = "Saturation bins",
    .blurb = "Saturation bins (h-bins * s-bins + v-bins <= 256)",
    .doc = "Saturation bins of the colour histogram.",
    .invalid = "histogram binning out of range",
    .since = "0.1",
  },
  {
    INT_ROW ("v-bins", binning.v_bins, 1, 16, LSPF_DEFAULT_V_BINS),
    .nick = "Value bins",
    .blurb = "Value bins for grey and dark pixels",
    .doc = "Value bins, for grey and dark pixels.",
    .invalid = "histogram binning out of range",
    .since = "0.1",
  },
  {
    INT_ROW ("s-min", binning.s_min, 0, 255, LSPF_DEFAULT_S_MIN),
    .nick = "Saturation minimum",
    .blurb = "Below this saturation a pixel counts as grey",
    .doc = "Pixels with a saturation below this have no reliable hue and go "
        "to a value bin.",
    .invalid = "histogram binning out of range",
    .since = "0.1",
  },
  {
    INT_ROW ("v-min", binning.v_min, 0, 255, LSPF_DEFAULT_V_MIN),
    .nick = "Value minimum",
    .blurb = "Below this value a pixel counts as dark",
    .doc = "Pixels with a value below this have no reliable hue and go to a "
        "value bin.",
    .invalid = "histogram binning out of range",
    .since = "0.1",
  },
  {
    INT_ROW ("grid-cols", grid_cols, 1, 8, 2),
    .nick = "Grid columns",
    .blurb = "Columns of cells with their own histogram",
    .doc = "Columns of the grid of cells the box is split into, each cell "
        "with its own histogram; the score is the mean of the cells' scores, "
        "so that where the colours are counts too, not only their mix (1 x 1 "
        "is the paper).",
    .invalid = "grid out of range",
    .since = "0.1",
  },
  {
    INT_ROW ("grid-rows", grid_rows, 1, 8, 2),
    .nick = "Grid rows",
    .blurb = "Rows of cells with their own histogram",
    .doc = "Rows of the grid of cells the box is split into.",
    .invalid = "grid out of range",
    .since = "0.1",
  },
  {
    INT_ROW ("sample-rows", sample_rows, 0, 4096, 32),
    .nick = "Sample rows",
    .blurb = "Rows of the target's box a whole-frame search counts its "
        "colours and edges on, at least (0: every row)",
    .doc = "A whole-frame search (the target lost, or after a flush) for a "
        "target at least twice this tall converts and counts the colours "
        "and edges of 1 in s of the frame's rows only, s the box's height "
        "over this, so that its cost falls with the target's size in a "
        "large frame; every box takes the same rows of the frame.  Tracked "
        "frames and the target's models count every row.  0 counts every "
        "row, as the paper does (docs/benchmarks.md).",
    .invalid = "sample rows out of range",
    .since = "0.2",
  },
  {
    DOUBLE_ROW ("edge-weight", grad_weight, 0.0, 1.0, 0.5),
    .nick = "Edge weight",
    .blurb = "Share of the edge-orientation match in the score (0: colour "
        "only)",
    .doc = "Share of the edge-orientation histogram match in each cell's "
        "score, beside the colour match: edges tell a grey target from a grey "
        "background.  0 scores colour only, as the paper does.",
    .invalid = "edge feature out of range",
    .since = "0.1",
  },
  {
    INT_ROW ("edge-bins", grad_bins, 1, LSPF_MAX_ORIENT, 8),
    .nick = "Edge bins",
    .blurb = "Orientation bins of the edge histogram",
    .doc = "Orientation bins of the edge histogram (plus one bin for flat "
        "pixels).",
    .invalid = "edge feature out of range",
    .since = "0.1",
  },
  {
    INT_ROW ("edge-min", grad_min, 0, 1020, 16),
    .nick = "Edge minimum",
    .blurb = "Gradient below which a pixel is flat",
    .doc = "Luma gradient (|dx| + |dy| of central differences) below which a "
        "pixel counts as flat rather than as an edge.",
    .invalid = "edge feature out of range",
    .since = "0.1",
  },
  {
    INT_ROW ("search-step", ls_step, 1, 64, 2),
    .nick = "Search step",
    .blurb = "Local search step, in pixels",
    .doc = "Distance in pixels from a box to the neighbours the local search "
        "tries.",
    .invalid = "local search step out of range",
    .since = "0.1",
  },
  {
    INT_ROW ("search-max-iterations", ls_max_iter, 0, 1000, 10),
    .nick = "Search iterations",
    .blurb = "Most local search moves per frame",
    .doc = "Most moves of the local search per frame: the search seldom makes "
        "more than 2, and the cap bounds the region converted each frame.",
    .invalid = "local search iteration cap out of range",
    .since = "0.1",
  },
  {
    DOUBLE_ROW ("likelihood-lambda", lambda, 0.0, 1000.0, 20.0),
    .nick = "Likelihood lambda",
    .blurb = "Particle weight = exp (-lambda * (1 - score))",
    .doc = "Sharpness of the particle weights: weight = exp (-lambda * (1 - "
        "score)).",
    .invalid = "likelihood lambda out of range",
    .since = "0.1",
  },
  {
    DOUBLE_ROW ("lost-threshold", lost_threshold, 0.0, 1.0, 0.5),
    .nick = "Lost threshold",
    .blurb = "Confidence below which the target is lost",
    .doc = "Confidence below which the target counts as lost and is searched "
        "for in the whole frame.",
    .invalid = "thresholds out of range",
    .since = "0.1",
  },
  {
    DOUBLE_ROW ("reacquire-threshold", reacquire_threshold, 0.0, 1.0, 0.65),
    .nick = "Reacquire threshold",
    .blurb = "Confidence at which a lost target is found again",
    .doc = "Confidence at or above which a lost target is found again (values "
        "below lost-threshold act as it).  The candidate must also stand out "
        "that much from the 8 boxes around it, so that background matching as "
        "well everywhere is not taken.",
    .invalid = "thresholds out of range",
    .since = "0.1",
  },
  {
    INT_ROW ("global-places", global_places, 0, LSPF_MAX_PLACES, 16),
    .nick = "Global places",
    .blurb = "Places most like the target that a global search looks at "
        "(0: particles thrown uniformly)",
    .doc = "How many places a global search (the target lost, or after a "
        "flush) sends half of its particles to: the boxes of the target's "
        "size whose pixels' "
        "colours are most likely the target's against the whole frame's "
        "(DAT's object model), none overlapping another.  The other half are "
        "thrown uniformly over the frame, so that a target whose colours "
        "changed can still be found.  0 throws them all uniformly, as the "
        "paper's tracker does (docs/algorithm.md, step 2).",
    .invalid = "global places out of range",
    .since = "0.2",
  },
  {
    INT_ROW ("lost-search-interval", lost_search_interval, 1, 1000, 1),
    .nick = "Lost search interval",
    .blurb = "While lost, search the whole frame on one frame in this many "
        "(1: every frame)",
    .doc = "While the target is lost, a whole-frame search runs on one "
        "frame in this many; the frames between report the target lost "
        "at the last search's box without searching, so that a lost "
        "target costs that much less CPU in large frames "
        "(docs/benchmarks.md).  A flush or a re-acquire request searches "
        "at once.  1 searches every frame.",
    .invalid = "lost search interval out of range",
    .since = "0.2",
  },
  {
    DOUBLE_ROW ("lost-spread", lost_spread, 0.0, 100.0, 0.7),
    .nick = "Lost spread",
    .blurb = "Spread of the particle weights, in target sizes, at which the "
        "confidence is 0.5 (0: score only)",
    .doc = "Weighted spread of the particle centres, in target sizes (sqrt (w "
        "h), counted as 2 to 8 times spread), at which the confidence falls "
        "to 0.5: a target in view gathers the weights within a fraction of "
        "its size, while background that matches about as well everywhere "
        "leaves them spread out.  0 judges by the match score alone.",
    .invalid = "lost spread out of range",
    .since = "0.1",
  },
  {
    DOUBLE_ROW ("background-weight", background_weight, 0.0, 4.0, 0.5),
    .nick = "Background weight",
    .blurb = "Exponent by which colours of the target's surroundings count "
        "less in its model (0: off)",
    .doc = "Exponent of the weights of the colour bins in the target's model: "
        "a bin's weight is the least share of any bin in the ring around the "
        "target at selection over its own share there, so that colours the "
        "surroundings share count less (background-weighted histograms, "
        "Comaniciu et al. 2003).  0 weighs every bin alike.  Boxes follow a "
        "target that fills little of its box better; it applies only where "
        "the box holds much background (background-level), because elsewhere "
        "it makes a target's absence harder to tell (docs/accuracy.md).",
    .invalid = "background weight or level out of range",
    .since = "0.1",
  },
  {
    DOUBLE_ROW ("background-level", background_level, 0.0, 1.0, 0.7),
    .nick = "Background level",
    .blurb = "Background weighting only where the surroundings match the "
        "plain model at least this well (0: always)",
    .doc = "Background weighting applies only where the 8 boxes around the "
        "target match its plain colour model at least this well at selection: "
        "a box that holds much background (docs/accuracy.md gives the values "
        "on the shipped sequences).  0 weighs always.",
    .invalid = "background weight or level out of range",
    .since = "0.1",
  },
  {
    INT_ROW ("distractors", distractors, 0, LSPF_MAX_DISTRACTORS, 0),
    .nick = "Distractors",
    .blurb = "Look-alike places to remember where the target was lost (0: "
        "none)",
    .doc = "How many look-alikes to remember.  When the target is lost after "
        "a steady track, the box is on whatever drew it off the target; that "
        "place is remembered with its own model while it looks as it did, and "
        "a box there that matches it better than the target scores lower by "
        "the difference, so that the tracker neither stays on it nor takes it "
        "again.  0 remembers none.  A target that stops where it was wrongly "
        "lost is held down until it moves (docs/algorithm.md, step 7; "
        "docs/accuracy.md).",
    .invalid = "distractor count out of range",
    .since = "0.1",
  },
  {
    DOUBLE_ROW ("model-update", model_update, 0.0, 1.0, 0.0),
    .nick = "Model update",
    .blurb = "Rate at which the target model follows the box (0: fixed)",
    .doc = "Rate at which a running average of the boxes tracked confidently "
        "(by the first model) learns the target: the boxes are placed by half "
        "the first model and half this running average, while the confidence "
        "and the lost state stay the first model's, so that the model cannot "
        "drift onto background.  It follows a changing target better but says "
        "\"lost\" more often on a target that no longer looks as it did when "
        "selected (docs/accuracy.md); 0 keeps the first model.",
    .invalid = "model update rate out of range",
    .since = "0.1",
  },
  {
    DOUBLE_ROW ("template-weight", template_weight, 0.0, 1.0, 0.5),
    .nick = "Template weight",
    .blurb = "Share of the template term in the score that places the boxes "
        "(0: colour and edges only)",
    .doc = "Share of the template term, a correlation filter on gradient "
        "orientations and grey learnt on the target (MOSSE/DSST form), in "
        "the score that places the boxes: the particles' weights and the "
        "local search blend (1 - weight) colour-and-edge match with weight "
        "times the filter's answer, as Staple blends its two scores, and the "
        "filter's strongest place joins the particles.  It tells a look-alike "
        "of the same colours, and a grey target on grey, by the layout of "
        "its gradients.  Once the filter has answered this target with the "
        "peak-to-sidelobe ratio of a good track (Bolme et al. 2010: 20), the "
        "confidence blends, by the same weight, the colour and edge match's "
        "with the ratio of a long-term copy of the filter that learns only "
        "confident frames (LCT's), 7 (Bolme's failure cue) at "
        "lost-threshold and 20 at 1; under 7 it is capped under "
        "lost-threshold: the state says lost, nothing learns the box, and a "
        "place found again must pass the same test.  0 places boxes by "
        "colour and edges alone, the paper's tracker (docs/algorithm.md, "
        "\"Two filters past the paper\").",
    .invalid = "template weight out of range",
    .since = "0.2",
  },
  {
    BOOLEAN_ROW ("template-signed", template_signed, 1),
    .nick = "Signed template",
    .blurb = "The template's gradient orientations over 360 degrees "
        "(false: over 180)",
    .doc = "Whether the template term's cells sort gradients by their "
        "direction over 360 degrees, 16 sectors, so that a bright target on "
        "dark differs from a dark one on bright and the two sides of an edge "
        "differ (the contrast-sensitive orientations of HOG, Felzenszwalb "
        "et al. 2010, which DSST, Staple and CSRT read), or over 180 degrees, "
        "8 sectors, the template of earlier versions (docs/accuracy.md, "
        "\"Signed orientations in the template\").  Read when a target is "
        "set.",
    .since = "0.2",
  },
  {
    DOUBLE_ROW ("scale-rate", scale_rate, 0.0, 1.0, 0.025),
    .nick = "Scale rate",
    .blurb = "Learning rate of the scale filter (0: the box keeps its size)",
    .doc = "Learning rate of the scale filter, a one-dimensional correlation "
        "filter over 17 scales of the target (DSST): on each frame tracked "
        "without a global search it sets the box's scale where it answers "
        "most strongly, within scale-min and scale-max, then learns the box "
        "there at this rate (DSST uses 0.025).  Width and height then follow "
        "the target in the messages, metas and drawing.  0 keeps the box at "
        "the target's size unless scale-spread moves it (the paper).",
    .invalid = "scale filter rate out of range",
    .since = "0.2",
  },
  {
    INT_ROW ("threads", threads, 1, 64, 1),
    .nick = "Threads",
    .blurb = "Threads sharing each frame's work: the particles' histograms "
        "and scores, and the two filters' (1: the streaming thread alone)",
    .doc = "Threads sharing each frame's work: the batch of the particles' "
        "histograms and scores is cut into one part a thread, the "
        "streaming thread doing one; on a tracked frame the scale filter "
        "works on a second thread beside the template (the samples it "
        "learns beside the judge's window, or its update beside the "
        "template's).  "
        "Each thread has its own kernel table (none and simd paths; with "
        "opencl the device works alone).  The boxes are the same for any "
        "value: each box's counts and score, and each filter's answers, "
        "do not depend on who computes them.  2 saves time at the "
        "defaults, more with many particles (docs/benchmarks.md, "
        "\"Threads\"); particle batches under 1024 cell boxes stay on the "
        "streaming thread.",
    .invalid = "threads out of range",
    .since = "0.2",
  },
  {
    ENUM_ROW ("estimate", estimate, lspf_estimate_names,
        LSPF_ESTIMATE_BEST),
    .nick = "Estimate",
    .blurb = "What the reported box is",
    .doc = "What the reported box is.",
    .invalid = "unknown estimate",
    .since = "0.1",
  },
};

const LspfParam *
lspf_config_params (int *n)
{
  *n = (int) (sizeof (params) / sizeof (params[0]));
  return params;
}

const LspfParam *
lspf_config_find_param (const char *name)
{
  int i, n;
  const LspfParam *p = lspf_config_params (&n);

  for (i = 0; name && i < n; i++)
    if (strcmp (p[i].name, name) == 0)
      return &p[i];
  return NULL;
}

int
lspf_name_find (const LspfName * names, const char *nick)
{
  int i;

  for (i = 0; nick && names[i].nick; i++)
    if (strcmp (names[i].nick, nick) == 0)
      return i;
  return -1;
}
