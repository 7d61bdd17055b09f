/* gst-lspf: choosing a kernel implementation
 *
 * Turns a requested LspfDspPath into a table of its own, falling back to
 * the best path that works when the requested one is not built or has no
 * device.  Which paths are built is fixed by meson (LSPF_HAVE_SIMD,
 * LSPF_HAVE_OPENCL).
 *
 * SPDX-License-Identifier: LGPL-2.1-or-later
 */
#include "lspf-dsp-impl.h"

#include <stdlib.h>
#include <string.h>

#ifndef LSPF_HAVE_SIMD
#define LSPF_HAVE_SIMD 0
#endif
#ifndef LSPF_HAVE_OPENCL
#define LSPF_HAVE_OPENCL 0
#endif

/* The table handed out; ops first, so that a LspfDspOps pointer from
 * lspf_dsp_new() is also one to this. */
typedef struct
{
  LspfDspOps ops;
  LspfDspPath path;
} LspfDspInstance;

const LspfName lspf_dsp_path_names[LSPF_DSP_PATH_COUNT + 1] = {
  {"none", "Portable C reference kernels"},
  {"simd", "Optimised CPU kernels (OpenCV, vector code)"},
  {"opencl", "OpenCL 1.2 offload"},
  {"auto", "Fastest implementation available"},
  {NULL, NULL}
};

const char *
lspf_dsp_path_name (LspfDspPath path)
{
  if ((int) path < 0 || path >= LSPF_DSP_PATH_COUNT)
    return NULL;
  return lspf_dsp_path_names[path].nick;
}

int
lspf_dsp_path_from_name (const char *name)
{
  int i;

  if (name == NULL)
    return -1;
  for (i = 0; i < LSPF_DSP_PATH_COUNT; i++)
    if (strcmp (name, lspf_dsp_path_names[i].nick) == 0)
      return i;
  return -1;
}

/* The one place of the fallback order: what lspf_dsp_new() tries for
 * @path, best first, into @order; returns how many.  AUTO prefers simd
 * to OpenCL: on the CPUs measured (docs/benchmarks.md) the per-call
 * latency of an OpenCL queue costs more than it saves at the region
 * sizes a tracker converts.  A requested path falls back to simd, then
 * to none. */
static int
candidates (LspfDspPath path, LspfDspPath order[3])
{
  int n = 0;

  if (path == LSPF_DSP_PATH_AUTO) {
    order[n++] = LSPF_DSP_PATH_SIMD;
    order[n++] = LSPF_DSP_PATH_OPENCL;
    order[n++] = LSPF_DSP_PATH_NONE;
    return n;
  }
  order[n++] = path;
  if (path != LSPF_DSP_PATH_SIMD)
    order[n++] = LSPF_DSP_PATH_SIMD;
  if (path != LSPF_DSP_PATH_NONE)
    order[n++] = LSPF_DSP_PATH_NONE;
  return n;
}

static int
available (LspfDspPath path, const char **why)
{
  switch (path) {
    case LSPF_DSP_PATH_NONE:
    case LSPF_DSP_PATH_AUTO:
      return 1;
    case LSPF_DSP_PATH_SIMD:
      if (!LSPF_HAVE_SIMD) {
        *why = "simd: not built (meson option simd disabled or OpenCV "
            "missing)";
        return 0;
      }
      return 1;
    case LSPF_DSP_PATH_OPENCL:
#if LSPF_HAVE_OPENCL
      return lspf_dsp_opencl_probe (why);
#else
      *why = "opencl: not built (meson option opencl disabled or no "
          "OpenCL headers/loader)";
      return 0;
#endif
    default:
      *why = "unknown dsp path";
      return 0;
  }
}

int
lspf_dsp_path_available (LspfDspPath path, const char **why)
{
  const char *dummy = NULL;
  int ok = available (path, why ? why : &dummy);

  if (ok && why)
    *why = NULL;
  return ok;
}

LspfDspPath
lspf_dsp_path_resolve (LspfDspPath path)
{
  LspfDspPath order[3];
  int i, n = candidates (path, order);

  for (i = 0; i < n - 1; i++)
    if (lspf_dsp_path_available (order[i], NULL))
      return order[i];
  return order[n - 1];
}

/* Fills @inst for @path; 0, or -1 with a reason. */
static int
init_path (LspfDspInstance * inst, LspfDspPath path, const char **why)
{
  memset (&inst->ops, 0, sizeof (inst->ops));
  inst->path = path;
  switch (path) {
    case LSPF_DSP_PATH_NONE:
      inst->ops = *lspf_dsp_ref_ops ();
      return 0;
#if LSPF_HAVE_SIMD
    case LSPF_DSP_PATH_SIMD:
      return lspf_dsp_simd_init (&inst->ops, why);
#endif
#if LSPF_HAVE_OPENCL
    case LSPF_DSP_PATH_OPENCL:
      return lspf_dsp_opencl_init (&inst->ops, why);
#endif
    default:
      available (path, why);
      return -1;
  }
}

LspfDspOps *
lspf_dsp_new (LspfDspPath path, LspfDspPath * resolved,
    const char **why_fallback)
{
  LspfDspInstance *inst = calloc (1, sizeof (LspfDspInstance));
  LspfDspPath order[3];
  const char *why = NULL, *first_why = NULL;
  int i, n = candidates (path, order);

  if (!inst)
    return NULL;
  for (i = 0; i < n; i++) {
    why = NULL;
    if (init_path (inst, order[i], &why) == 0)
      break;
    if (!first_why)
      first_why = why ? why : "unknown dsp path";
  }

  if (resolved)
    *resolved = inst->path;
  if (why_fallback)
    *why_fallback = first_why;
  return &inst->ops;
}

void
lspf_dsp_free (LspfDspOps * ops)
{
  LspfDspInstance *inst = (LspfDspInstance *) ops;

  if (!inst)
    return;
#if LSPF_HAVE_SIMD
  if (inst->path == LSPF_DSP_PATH_SIMD)
    lspf_dsp_simd_fini (ops);
#endif
#if LSPF_HAVE_OPENCL
  if (inst->path == LSPF_DSP_PATH_OPENCL)
    lspf_dsp_opencl_fini (ops);
#endif
  free (inst);
}
