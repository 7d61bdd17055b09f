/* gst-lspf: configuration defaults and validation
 *
 * SPDX-License-Identifier: LGPL-2.1-or-later
 */
#include <errno.h>
#include <limits.h>
#include <stdlib.h>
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

void
lspf_config_paper (LspfConfig * cfg)
{
  int ret;

  lspf_config_init (cfg);
  ret = lspf_config_apply (cfg, LSPF_PAPER_SETTINGS, NULL);
  /* The string is fixed and tested (test-building-blocks). */
  (void) ret;
}

int
lspf_config_set (LspfConfig * cfg, const LspfParam * p, const char *text)
{
  void *f;
  char *end;
  double v;
  int k;

  if (!cfg || !p || !text || !*text)
    return LSPF_ERROR_INVALID;
  f = LSPF_PARAM_FIELD (cfg, p);
  if (p->type == LSPF_PARAM_ENUM && (k = lspf_name_find (p->names,
              text)) >= 0) {
    *(int *) f = k;
    return LSPF_OK;
  }
  if (p->type == LSPF_PARAM_BOOLEAN && (!strcmp (text, "true")
          || !strcmp (text, "false"))) {
    *(int *) f = !strcmp (text, "true");
    return LSPF_OK;
  }
  if (p->type == LSPF_PARAM_UINT64) {
    unsigned long long u;
    if (*text == '-')
      return LSPF_ERROR_INVALID;
    errno = 0;
    u = strtoull (text, &end, 10);
    if (*end || errno)
      return LSPF_ERROR_INVALID;
    *(uint64_t *) f = (uint64_t) u;
    return LSPF_OK;
  }
  v = strtod (text, &end);
  if (*end || !(v == v))
    return LSPF_ERROR_INVALID;
  if (p->type == LSPF_PARAM_DOUBLE) {
    *(double *) f = v;
    return LSPF_OK;
  }
  /* Integers, enums and booleans: whole numbers in int's range only. */
  if (!(v >= INT_MIN && v <= INT_MAX) || v != (double) (int) v)
    return LSPF_ERROR_INVALID;
  *(int *) f = (int) v;
  return LSPF_OK;
}

int
lspf_config_apply (LspfConfig * cfg, const char *settings, const char **why)
{
  char word[128];
  const char *s = settings;

  if (why)
    *why = NULL;
  if (!cfg || !settings) {
    if (why)
      *why = "no settings";
    return LSPF_ERROR_INVALID;
  }
  while (*s) {
    size_t n = 0;
    char *eq;
    const LspfParam *p;

    while (*s == ' ')
      s++;
    if (!*s)
      break;
    while (s[n] && s[n] != ' ')
      n++;
    if (n >= sizeof (word)) {
      if (why)
        *why = "setting too long";
      return LSPF_ERROR_INVALID;
    }
    memcpy (word, s, n);
    word[n] = '\0';
    s += n;
    eq = strchr (word, '=');
    if (!eq) {
      if (why)
        *why = "a setting without '='";
      return LSPF_ERROR_INVALID;
    }
    *eq = '\0';
    if (!(p = lspf_config_find_param (word))) {
      if (why)
        *why = "unknown parameter";
      return LSPF_ERROR_INVALID;
    }
    if (lspf_config_set (cfg, p, eq + 1) != LSPF_OK) {
      if (why)
        *why = "unreadable value";
      return LSPF_ERROR_INVALID;
    }
  }
  return LSPF_OK;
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
