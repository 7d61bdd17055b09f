/* gst-lspf: configuration defaults and validation
 *
 * SPDX-License-Identifier: LGPL-2.1-or-later
 */
#include <string.h>

#include "lspf.h"

void
lspf_config_init (LspfConfig * cfg)
{
  int i, n;
  const LspfParam *p = lspf_config_params (&n);

  memset (cfg, 0, sizeof (*cfg));
  for (i = 0; i < n; i++) {
    void *field = LSPF_PARAM_FIELD (cfg, &p[i]);

    switch (p[i].type) {
      case LSPF_PARAM_DOUBLE:
        *(double *) field = p[i].def;
        break;
      case LSPF_PARAM_UINT64:
        *(uint64_t *) field = (uint64_t) p[i].def;
        break;
      default:
        *(int *) field = (int) p[i].def;
        break;
    }
  }
}

/* isfinite() and range in one test; NaN fails every comparison. */
#define IN_RANGE(v, lo, hi) ((v) >= (lo) && (v) <= (hi))

/* Whether the field of @p in @cfg lies in the row's range. */
static int
param_in_range (const LspfConfig * cfg, const LspfParam * p)
{
  const void *field = LSPF_PARAM_FIELD (cfg, p);

  switch (p->type) {
    case LSPF_PARAM_INT:
    case LSPF_PARAM_ENUM:
      return IN_RANGE (*(const int *) field, p->min, p->max);
    case LSPF_PARAM_DOUBLE:
      return IN_RANGE (*(const double *) field, p->min, p->max);
    default:
      return 1;
  }
}

int
lspf_config_validate (const LspfConfig * cfg, const char **why)
{
  const char *w = NULL;
  int i, n;
  const LspfParam *p = lspf_config_params (&n);

  if (!cfg)
    w = "no configuration";
  for (i = 0; cfg && !w && i < n; i++)
    if (!param_in_range (cfg, &p[i]))
      w = p[i].invalid;
  /* What a range per field cannot say. */
  if (!w && lspf_binning_n_bins (&cfg->binning) == 0)
    w = "histogram binning out of range";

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
