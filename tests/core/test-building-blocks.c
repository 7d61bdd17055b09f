/* gst-lspf tests: random numbers, exp, resampling, local search, config
 *
 * SPDX-License-Identifier: LGPL-2.1-or-later
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "lspf.h"
#include "test-util.h"

static void
test_rng (void)
{
  LspfRng a, b;
  double sum = 0, sum2 = 0, lo = 1, hi = -1;
  int i, same = 1, n = 200000;

  lspf_rng_seed (&a, 42);
  lspf_rng_seed (&b, 42);
  for (i = 0; i < 1000; i++)
    same &= lspf_rng_next (&a) == lspf_rng_next (&b);
  CHECK (same, "same seed, different sequence");
  lspf_rng_seed (&b, 43);
  CHECK (lspf_rng_next (&a) != lspf_rng_next (&b), "seeds 42 and 43 agree");

  /* The first output for seed 0 pins the generator: a changed sequence
   * would change every recorded box. */
  lspf_rng_seed (&a, 0);
  CHECK (lspf_rng_next (&a) == 0x99ec5f36cb75f2b4ULL, "seed 0 starts with %llx",
      (unsigned long long) (lspf_rng_seed (&a, 0), lspf_rng_next (&a)));

  for (i = 0; i < n; i++) {
    double u = lspf_rng_uniform (&a);
    if (u < lo)
      lo = u;
    if (u > hi)
      hi = u;
  }
  CHECK (lo >= 0.0 && hi < 1.0 && lo < 0.001 && hi > 0.999,
      "uniform range [%g, %g]", lo, hi);

  for (i = 0; i < n; i++) {
    double g = lspf_rng_gauss (&a);
    sum += g;
    sum2 += g * g;
    if (fabs (g) > 6.0)
      CHECK (0, "gauss %g outside [-6,6]", g);
  }
  CHECK (fabs (sum / n) < 0.01, "gauss mean %g", sum / n);
  CHECK (fabs (sum2 / n - 1.0) < 0.02, "gauss variance %g", sum2 / n);
}

static void
test_exp (void)
{
  double x, worst = 0;

  for (x = 0.0; x < 700.0; x += 0.0137) {
    double e = exp (-x), r = lspf_exp_neg (x);
    double rel = fabs (r - e) / e;
    if (rel > worst)
      worst = rel;
  }
  CHECK (worst < 1e-14, "exp_neg worst relative error %g", worst);
  CHECK (lspf_exp_neg (0.0) == 1.0, "exp(0)");
  CHECK (lspf_exp_neg (800.0) == 0.0, "exp(-800)");
  CHECK (lspf_exp_neg (NAN) == 0.0, "exp(NaN)");
}

/* The schemes' names, from the core's one list. */
#define scheme_names(s) (lspf_resampling_names[s].nick)

static void
test_resample (void)
{
  enum { N = 50, M = 50, RUNS = 4000 };
  double w[N], work[N + 200], counts[N];
  int out[200], s, i, r;
  LspfRng rng;

  /* Uneven weights, normalised. */
  double sum = 0;
  for (i = 0; i < N; i++) {
    w[i] = (i % 7 == 0) ? 5.0 + i : 0.3 + (i % 3);
    sum += w[i];
  }
  for (i = 0; i < N; i++)
    w[i] /= sum;

  for (s = 0; s < LSPF_RESAMPLE_COUNT; s++) {
    int sorted = 1, in_range = 1, worst_i = -1;
    double worst = 0;

    memset (counts, 0, sizeof (counts));
    for (r = 0; r < RUNS; r++) {
      lspf_rng_seed (&rng, (uint64_t) r * 7 + 1);
      for (i = 0; i < M; i++)
        out[i] = -1;
      lspf_resample (s, w, N, out, M, &rng, work);
      for (i = 0; i < M; i++) {
        in_range &= out[i] >= 0 && out[i] < N;
        if (i > 0)
          sorted &= out[i] >= out[i - 1];
        if (out[i] >= 0 && out[i] < N)
          counts[out[i]] += 1;
      }
      if (s == LSPF_RESAMPLE_RESIDUAL) {
        /* Each particle keeps at least its deterministic copies. */
        int c[N] = { 0 };
        for (i = 0; i < M; i++)
          if (out[i] >= 0 && out[i] < N)
            c[out[i]]++;
        for (i = 0; i < N; i++)
          if (c[i] < (int) (M * w[i]))
            CHECK (0, "residual: particle %d has %d copies < floor %d", i,
                c[i], (int) (M * w[i]));
      }
    }
    CHECK (in_range, "%s: index out of range", scheme_names (s));
    CHECK (sorted, "%s: indices not ascending", scheme_names (s));
    /* Unbiased: the mean count of particle i is M w_i.  The standard
     * error over RUNS draws is below sqrt(M w_i / RUNS); 5 of them. */
    for (i = 0; i < N; i++) {
      double mean = counts[i] / RUNS, expect = M * w[i];
      double tol = 5.0 * sqrt (expect / RUNS) + 1e-9;
      if (fabs (mean - expect) / tol > worst) {
        worst = fabs (mean - expect) / tol;
        worst_i = i;
      }
    }
    CHECK (worst <= 1.0, "%s biased at particle %d: mean %g, expected %g",
        scheme_names (s), worst_i, counts[worst_i] / RUNS, M * w[worst_i]);
  }

  /* Residual copies are exact when every N w_i is an integer: no
   * randomness is left. */
  {
    double ew[4] = { 0.5, 0.25, 0.25, 0.0 };
    int eo[8], expect[8] = { 0, 0, 0, 0, 1, 1, 2, 2 };
    lspf_rng_seed (&rng, 3);
    lspf_resample (LSPF_RESAMPLE_RESIDUAL, ew, 4, eo, 8, &rng, work);
    CHECK (memcmp (eo, expect, sizeof (eo)) == 0,
        "residual exact copies: %d %d %d %d %d %d %d %d", eo[0], eo[1],
        eo[2], eo[3], eo[4], eo[5], eo[6], eo[7]);
  }

  /* Count preserved when drawing more or fewer than there are. */
  for (s = 0; s < LSPF_RESAMPLE_COUNT; s++) {
    int big[200], k, ok = 1;
    for (k = 0; k < 200; k++)
      big[k] = -1;
    lspf_rng_seed (&rng, 9);
    lspf_resample (s, w, N, big, 200, &rng, work);
    for (k = 0; k < 200; k++)
      ok &= big[k] >= 0 && big[k] < N;
    CHECK (ok, "%s: 200 draws from 50 left a slot unset", scheme_names (s));
    lspf_resample (s, w, N, big, 1, &rng, work);
    CHECK (big[0] >= 0 && big[0] < N, "%s: one draw", scheme_names (s));
  }

  /* One particle with all the weight gets every copy. */
  for (s = 0; s < LSPF_RESAMPLE_COUNT; s++) {
    double dw[5] = { 0, 0, 1, 0, 0 };
    int o[5], k, ok = 1;
    lspf_rng_seed (&rng, 11);
    lspf_resample (s, dw, 5, o, 5, &rng, work);
    for (k = 0; k < 5; k++)
      ok &= o[k] == 2;
    CHECK (ok, "%s: degenerate weights", scheme_names (s));
  }
}

/* A single peak at (px, py). */
typedef struct
{
  int px, py, calls;
} Peak;

static double
peak_score (int x, int y, void *ud)
{
  Peak *p = ud;
  double dx = x - p->px, dy = y - p->py;
  p->calls++;
  return 1.0 / (1.0 + 0.01 * (dx * dx + dy * dy));
}

static double
plateau_score (int x, int y, void *ud)
{
  (void) x;
  (void) y;
  ((Peak *) ud)->calls++;
  return 0.5;
}

static void
test_local_search (void)
{
  Peak p = { 100, 60, 0 };
  int dx, dy;

  /* From every side (and the diagonals), step 1, it reaches the peak. */
  for (dy = -1; dy <= 1; dy++) {
    for (dx = -1; dx <= 1; dx++) {
      int x = p.px + 15 * dx, y = p.py + 15 * dy, it, ev;
      double s = peak_score (x, y, &p);
      if (dx == 0 && dy == 0)
        continue;
      it = lspf_local_search (&x, &y, &s, 1, 1000, peak_score, &p, &ev);
      CHECK (x == p.px && y == p.py, "from (%d,%d): ended at (%d,%d)", dx,
          dy, x, y);
      /* First improvement zig-zags: at least the Chebyshev distance. */
      CHECK (it >= 15 && it <= 60, "from (%d,%d): %d moves", dx, dy, it);
      CHECK (s == 1.0, "score at the peak %g", s);
      CHECK (ev >= it, "evaluations %d < moves %d", ev, it);
    }
  }

  /* Step 4 from an offset that is not a multiple: ends within a step. */
  {
    int x = p.px - 21, y = p.py + 10;
    double s = peak_score (x, y, &p);
    lspf_local_search (&x, &y, &s, 4, 1000, peak_score, &p, NULL);
    CHECK (abs (x - p.px) <= 2 && abs (y - p.py) <= 2,
        "step 4 ended at (%d,%d)", x - p.px, y - p.py);
  }

  /* First improvement in the documented order: from directly below the
   * peak, N (the first neighbour) improves, so the first move is up. */
  {
    int x = p.px, y = p.py + 5, it;
    double s = peak_score (x, y, &p);
    p.calls = 0;
    it = lspf_local_search (&x, &y, &s, 1, 1, peak_score, &p, NULL);
    CHECK (it == 1 && x == p.px && y == p.py + 4 && p.calls == 1,
        "first move from below: (%d,%d) after %d calls", x - p.px,
        y - p.py, p.calls);
  }

  /* A plateau: no neighbour is strictly better; 8 looks, no move. */
  {
    int x = 5, y = 5, it, ev;
    double s = 0.5;
    p.calls = 0;
    it = lspf_local_search (&x, &y, &s, 2, 100, plateau_score, &p, &ev);
    CHECK (it == 0 && x == 5 && y == 5 && ev == 8 && p.calls == 8,
        "plateau: %d moves, %d evaluations", it, ev);
  }

  /* The cap. */
  {
    int x = p.px + 40, y = p.py, it;
    double s = peak_score (x, y, &p);
    it = lspf_local_search (&x, &y, &s, 1, 3, peak_score, &p, NULL);
    /* From (+40, 0), in the documented order: N..S are worse, SW
     * (39, 1) improves; then N (39, 0); then N..SE worse, SW (38, 1). */
    CHECK (it == 3 && x == p.px + 38 && y == p.py + 1,
        "cap 3: %d moves, at (%d,%d)", it, x - p.px, y - p.py);
    x = p.px + 40;
    it = lspf_local_search (&x, &y, &s, 1, 0, peak_score, &p, NULL);
    CHECK (it == 0 && x == p.px + 40, "cap 0 moved");
  }
}

static void
test_config (void)
{
  LspfConfig c;
  const char *why = NULL;

  lspf_config_init (&c);
  CHECK (lspf_config_validate (&c, &why) == LSPF_OK, "defaults: %s", why);
  CHECK (c.n_particles == 250 && c.local_search
      && c.resampling == LSPF_RESAMPLE_RESIDUAL, "paper defaults");

#define BAD(field, value) do {                                  \
    LspfConfig b = c;                                           \
    b.field = value;                                            \
    CHECK (lspf_config_validate (&b, &why) == LSPF_ERROR_INVALID \
        && why != NULL, #field " = " #value " accepted");       \
  } while (0)
  BAD (n_particles, 0);
  BAD (n_particles, -5);
  BAD (n_particles, LSPF_MAX_PARTICLES + 1);
  BAD (measure, (LspfMeasure) 17);
  BAD (resampling, (LspfResampling) - 1);
  BAD (sigma_pos, NAN);
  BAD (sigma_pos, -1.0);
  BAD (sigma_pos, INFINITY);
  BAD (velocity_gain, 1.5);
  BAD (lambda, NAN);
  BAD (ls_step, 0);
  BAD (ls_max_iter, -1);
  BAD (lost_threshold, 2.0);
  BAD (binning.h_bins, 0);
  BAD (binning.h_bins, 1000);
  BAD (scale_min, 0.0);
  BAD (model_update, NAN);
  BAD (lost_spread, -0.1);
  BAD (lost_spread, NAN);
  BAD (lost_spread, 101.0);
  BAD (background_weight, -1.0);
  BAD (background_weight, NAN);
  BAD (background_level, -0.1);
  BAD (background_level, 1.5);
  BAD (distractors, -1);
  BAD (distractors, LSPF_MAX_DISTRACTORS + 1);
  CHECK (lspf_config_validate (NULL, &why) == LSPF_ERROR_INVALID, "NULL");
  CHECK (lspf_tracker_new (NULL, NULL) == NULL, "tracker from NULL config");
  CHECK (strcmp (lspf_error_string (LSPF_ERROR_EMPTY_BOX), "unknown error"),
      "error strings");
}

/* Sets the field of @p in @c to @v. */
static void
param_set (LspfConfig * c, const LspfParam * p, double v)
{
  void *f = LSPF_PARAM_FIELD (c, p);

  if (p->type == LSPF_PARAM_DOUBLE)
    *(double *) f = v;
  else
    *(int *) f = (int) v;
}

/* Every row: its default is lspf_config_init's, its ends are valid and
 * just past them is refused with the row's message. */
static void
test_param_table (void)
{
  int i, n;
  const LspfParam *p = lspf_config_params (&n);
  LspfConfig d;

  lspf_config_init (&d);
  for (i = 0; i < n; i++) {
    LspfConfig c = d;
    const char *why = NULL;
    double step = p[i].type == LSPF_PARAM_DOUBLE ? 1e-9 : 1.0;

    CHECK (lspf_config_find_param (p[i].name) == &p[i], "%s: find",
        p[i].name);
    if (p[i].type == LSPF_PARAM_UINT64) {
      CHECK (*(uint64_t *) LSPF_PARAM_FIELD (&d, &p[i]) ==
          (uint64_t) p[i].def, "%s: default", p[i].name);
      continue;
    }
    if (p[i].type == LSPF_PARAM_DOUBLE)
      CHECK (*(double *) LSPF_PARAM_FIELD (&d, &p[i]) == p[i].def,
          "%s: default", p[i].name);
    else
      CHECK (*(int *) LSPF_PARAM_FIELD (&d, &p[i]) == (int) p[i].def,
          "%s: default", p[i].name);
    if (p[i].type == LSPF_PARAM_BOOLEAN)
      continue;
    param_set (&c, &p[i], p[i].min);
    CHECK (lspf_config_validate (&c, &why) == LSPF_OK, "%s = min: %s",
        p[i].name, why);
    param_set (&c, &p[i], p[i].max);
    CHECK (lspf_config_validate (&c, &why) == LSPF_OK, "%s = max: %s",
        p[i].name, why);
    param_set (&c, &p[i], p[i].min - step);
    CHECK (lspf_config_validate (&c, &why) == LSPF_ERROR_INVALID
        && why == p[i].invalid, "%s below its range", p[i].name);
    param_set (&c, &p[i], p[i].max + step);
    CHECK (lspf_config_validate (&c, &why) == LSPF_ERROR_INVALID
        && why == p[i].invalid, "%s above its range", p[i].name);
    if (p[i].type == LSPF_PARAM_ENUM) {
      int k = 0;
      while (p[i].names[k].nick)
        k++;
      CHECK (k == (int) p[i].max + 1, "%s: %d names for %g values",
          p[i].name, k, p[i].max + 1);
    }
  }
  CHECK (lspf_config_find_param ("no-such-parameter") == NULL, "unknown");
}

/* Settings from text: every kind of value, the errors, and the paper's
 * tracker as the paper describes it. */
static void
test_settings (void)
{
  LspfConfig c, d;
  const char *why = NULL;

  lspf_config_init (&d);
  c = d;
  CHECK (lspf_config_apply (&c, "  num-particles=500 distance=chi-square "
          "local-search=false seed=18446744073709551615 spread=2.5 ", &why)
      == LSPF_OK && why == NULL, "apply: %s", why);
  CHECK (c.n_particles == 500 && c.measure == LSPF_MEASURE_CHI_SQUARE
      && !c.local_search && c.seed == UINT64_MAX && c.sigma_pos == 2.5,
      "applied values");
  CHECK (lspf_config_apply (&c, "", &why) == LSPF_OK, "empty settings");
  CHECK (lspf_config_apply (&c, "distance=1", &why) == LSPF_OK
      && c.measure == 1, "an enum by number");
  CHECK (lspf_config_apply (&c, "local-search=1", &why) == LSPF_OK
      && c.local_search, "a boolean by number");
  /* Each bad word: an error, a reason, and the field left as it was. */
  {
    static const char *bad[] = { "no-such-parameter=1", "num-particles",
      "num-particles=", "num-particles=2.5", "num-particles=1e12",
      "num-particles=abc", "spread=nan", "spread=1x", "seed=-1",
      "seed=99999999999999999999", "distance=euclid", "local-search=yes",
      "=3"
    };
    unsigned i;
    for (i = 0; i < sizeof (bad) / sizeof (bad[0]); i++) {
      LspfConfig e;
      memcpy (&e, &c, sizeof (e));
      why = NULL;
      CHECK (lspf_config_apply (&e, bad[i], &why) == LSPF_ERROR_INVALID
          && why != NULL && memcmp (&e, &c, sizeof (e)) == 0, "'%s'",
          bad[i]);
    }
  }
  CHECK (lspf_config_apply (NULL, "spread=1", &why) == LSPF_ERROR_INVALID
      && why, "no config");
  CHECK (lspf_config_apply (&c, NULL, NULL) == LSPF_ERROR_INVALID,
      "no settings");
  CHECK (lspf_config_set (&c, lspf_config_find_param ("spread"), NULL)
      == LSPF_ERROR_INVALID, "no text");
  CHECK (lspf_config_set (&c, NULL, "1") == LSPF_ERROR_INVALID, "no row");
  {
    char longer[300];
    memset (longer, 'a', sizeof (longer) - 1);
    longer[sizeof (longer) - 1] = '\0';
    CHECK (lspf_config_apply (&c, longer, &why) == LSPF_ERROR_INVALID
        && why, "a word longer than any setting");
  }

  /* The paper's tracker: one 8x8x8 HSV histogram (saturation threshold
   * 0.1 of 255: 26), no edges, no filters, a uniform global search on
   * every row;
   * everything else the defaults. */
  lspf_config_paper (&c);
  CHECK (lspf_config_validate (&c, &why) == LSPF_OK, "paper: %s", why);
  CHECK (c.grid_cols == 1 && c.grid_rows == 1 && c.grad_weight == 0.0
      && c.binning.h_bins == 8 && c.binning.s_bins == 8
      && c.binning.v_bins == 8 && c.binning.s_min == 26
      && c.template_weight == 0.0 && c.scale_rate == 0.0
      && c.global_places == 0 && c.sample_rows == 0, "paper's model");
  c.grid_cols = d.grid_cols;
  c.grid_rows = d.grid_rows;
  c.grad_weight = d.grad_weight;
  c.binning = d.binning;
  c.template_weight = d.template_weight;
  c.scale_rate = d.scale_rate;
  c.global_places = d.global_places;
  c.sample_rows = d.sample_rows;
  CHECK (memcmp (&c, &d, sizeof (c)) == 0, "paper: the rest at defaults");
  CHECK (d.n_particles == 250 && d.measure == LSPF_MEASURE_BHATTACHARYYA
      && d.local_search && d.resampling == LSPF_RESAMPLE_RESIDUAL,
      "the paper's particles, measure, search and resampling by default");
}

/* Each list names every value of its enum, once, and ends there. */
static void
check_names (const char *what, const LspfName * names, int count)
{
  int i, j;

  for (i = 0; i < count; i++) {
    CHECK (names[i].nick && names[i].desc, "%s %d has no name", what, i);
    if (!names[i].nick)
      return;
    CHECK (lspf_name_find (names, names[i].nick) == i, "%s %s twice", what,
        names[i].nick);
    for (j = 0; j < i; j++)
      CHECK (strcmp (names[i].desc, names[j].desc) != 0, "%s: %s twice",
          what, names[i].desc);
  }
  CHECK (names[count].nick == NULL, "%s: more names than values", what);
  CHECK (lspf_name_find (names, "no-such-name") == -1, "%s: unknown", what);
}

static void
test_names (void)
{
  check_names ("measure", lspf_measure_names, LSPF_MEASURE_COUNT);
  check_names ("resampling", lspf_resampling_names, LSPF_RESAMPLE_COUNT);
  check_names ("estimate", lspf_estimate_names, LSPF_ESTIMATE_COUNT);
  check_names ("dsp path", lspf_dsp_path_names, LSPF_DSP_PATH_COUNT);
}

int
main (void)
{
  test_rng ();
  test_exp ();
  test_resample ();
  test_local_search ();
  test_config ();
  test_param_table ();
  test_settings ();
  test_names ();
  return test_summary ("building-blocks");
}
