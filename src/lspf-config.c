/* gst-lspf: configuration defaults and validation
 *
 * SPDX-License-Identifier: LGPL-2.1-or-later
 */
#include "lspf.h"

void
lspf_config_init (LspfConfig * cfg)
{
  cfg->n_particles = 250;
  cfg->measure = LSPF_MEASURE_BHATTACHARYYA;
  cfg->resampling = LSPF_RESAMPLE_RESIDUAL;
  cfg->estimate = LSPF_ESTIMATE_BEST;
  lspf_binning_init_default (&cfg->binning);
  cfg->sigma_pos = 8.0;
  cfg->velocity_gain = 0.0;
  cfg->sigma_scale = 0.0;
  cfg->scale_min = 0.25;
  cfg->scale_max = 4.0;
  cfg->local_search = 1;
  cfg->ls_step = 2;
  cfg->ls_max_iter = 10;
  cfg->lambda = 20.0;
  cfg->lost_threshold = 0.5;
  cfg->reacquire_threshold = 0.65;
  cfg->grid_cols = 2;
  cfg->grid_rows = 2;
  cfg->grad_weight = 0.5;
  cfg->grad_bins = 8;
  cfg->grad_min = 16;
  cfg->model_update = 0.0;
  cfg->background_weight = 0.5;
  cfg->background_level = 0.7;
  cfg->lost_spread = 0.7;
  cfg->distractors = 0;
  cfg->seed = 0;
}

/* isfinite() and range in one test; NaN fails every comparison. */
#define IN_RANGE(v, lo, hi) ((v) >= (lo) && (v) <= (hi))

int
lspf_config_validate (const LspfConfig * cfg, const char **why)
{
  const char *w = NULL;

  if (!cfg)
    w = "no configuration";
  else if (!IN_RANGE (cfg->n_particles, 1, LSPF_MAX_PARTICLES))
    w = "number of particles out of range";
  else if ((unsigned) cfg->measure >= LSPF_MEASURE_COUNT)
    w = "unknown measure";
  else if ((unsigned) cfg->resampling >= LSPF_RESAMPLE_COUNT)
    w = "unknown resampling scheme";
  else if ((unsigned) cfg->estimate >= LSPF_ESTIMATE_COUNT)
    w = "unknown estimate";
  else if (lspf_binning_n_bins (&cfg->binning) == 0)
    w = "histogram binning out of range";
  else if (!IN_RANGE (cfg->sigma_pos, 0.0, 10000.0))
    w = "position spread out of range";
  else if (!IN_RANGE (cfg->velocity_gain, 0.0, 1.0))
    w = "velocity gain out of range";
  else if (!IN_RANGE (cfg->sigma_scale, 0.0, 1.0))
    w = "scale spread out of range";
  else if (!IN_RANGE (cfg->scale_min, 0.01, 1.0)
      || !IN_RANGE (cfg->scale_max, 1.0, 100.0))
    w = "scale bounds out of range";
  else if (!IN_RANGE (cfg->ls_step, 1, 64))
    w = "local search step out of range";
  else if (!IN_RANGE (cfg->ls_max_iter, 0, 1000))
    w = "local search iteration cap out of range";
  else if (!IN_RANGE (cfg->lambda, 0.0, 1000.0))
    w = "likelihood lambda out of range";
  else if (!IN_RANGE (cfg->lost_threshold, 0.0, 1.0)
      || !IN_RANGE (cfg->reacquire_threshold, 0.0, 1.0))
    w = "thresholds out of range";
  else if (!IN_RANGE (cfg->grid_cols, 1, 8)
      || !IN_RANGE (cfg->grid_rows, 1, 8))
    w = "grid out of range";
  else if (!IN_RANGE (cfg->grad_weight, 0.0, 1.0)
      || !IN_RANGE (cfg->grad_bins, 1, LSPF_MAX_ORIENT)
      || !IN_RANGE (cfg->grad_min, 0, 1020))
    w = "edge feature out of range";
  else if (!IN_RANGE (cfg->model_update, 0.0, 1.0))
    w = "model update rate out of range";
  else if (!IN_RANGE (cfg->background_weight, 0.0, 4.0)
      || !IN_RANGE (cfg->background_level, 0.0, 1.0))
    w = "background weight or level out of range";
  else if (!IN_RANGE (cfg->lost_spread, 0.0, 100.0))
    w = "lost spread out of range";
  else if (!IN_RANGE (cfg->distractors, 0, LSPF_MAX_DISTRACTORS))
    w = "distractor count out of range";

  if (why)
    *why = w;
  return w ? LSPF_ERROR_INVALID : LSPF_OK;
}

const char *
lspf_error_string (int err)
{
  switch (err) {
    case LSPF_OK:
      return "success";
    case LSPF_ERROR_INVALID:
      return "invalid argument";
    case LSPF_ERROR_BAD_FRAME:
      return "unusable frame";
    case LSPF_ERROR_EMPTY_BOX:
      return "the box has no pixel inside the frame";
    case LSPF_ERROR_NO_TARGET:
      return "no target";
    case LSPF_ERROR_NO_MEMORY:
      return "out of memory";
    default:
      return "unknown error";
  }
}
