/* gst-lspf: the dsp property of lspftracker
 *
 * The one place that maps the element's dsp setting to a kernel table, so
 * that a new implementation is a new enum value and a new case here.
 *
 * SPDX-License-Identifier: LGPL-2.1-or-later
 */
#ifdef HAVE_CONFIG_H
#include "config.h"
#endif

#include "gstlspfdsp.h"
#include "gstlspfparams.h"

GST_DEBUG_CATEGORY_EXTERN (gst_lspf_tracker_debug);
#define GST_CAT_DEFAULT gst_lspf_tracker_debug

/* The element's values, in their order, and the path each names. */
static const struct
{
  GstLspfDsp dsp;
  LspfDspPath path;
} dsp_paths[] = {
  {GST_LSPF_DSP_NONE, LSPF_DSP_PATH_NONE},
  {GST_LSPF_DSP_AUTO, LSPF_DSP_PATH_AUTO},
  {GST_LSPF_DSP_SIMD, LSPF_DSP_PATH_SIMD},
  {GST_LSPF_DSP_OPENCL, LSPF_DSP_PATH_OPENCL},
};

GType
gst_lspf_dsp_get_type (void)
{
  static GType type = 0;

  if (g_once_init_enter (&type)) {
    /* The names are the core's, in the element's order of values. */
    static LspfName names[G_N_ELEMENTS (dsp_paths) + 1];
    static gint values[G_N_ELEMENTS (dsp_paths)];
    GType t;
    guint i;

    for (i = 0; i < G_N_ELEMENTS (dsp_paths); i++) {
      names[i] = lspf_dsp_path_names[dsp_paths[i].path];
      values[i] = dsp_paths[i].dsp;
    }
    t = gst_lspf_enum_register ("GstLspfTrackerDsp", names, values);
    g_once_init_leave (&type, t);
  }
  return type;
}

static LspfDspPath
to_path (GstLspfDsp dsp)
{
  guint i;

  for (i = 0; i < G_N_ELEMENTS (dsp_paths); i++)
    if (dsp_paths[i].dsp == dsp)
      return dsp_paths[i].path;
  return LSPF_DSP_PATH_AUTO;
}

/**
 * gst_lspf_dsp_new:
 * @element: for the log
 * @dsp: the requested implementation
 *
 * A kernel table of its own for one tracker.  A path this machine lacks
 * falls back (simd, then none) with a warning, never an error.
 *
 * Returns: (transfer full): the table, to free with lspf_dsp_free(), or
 * %NULL when memory is short.
 */
LspfDspOps *
gst_lspf_dsp_new (GstObject * element, GstLspfDsp dsp)
{
  LspfDspPath want = to_path (dsp), got;
  const char *why = NULL;
  LspfDspOps *ops = lspf_dsp_new (want, &got, &why);

  if (!ops)
    return NULL;
  if (want != LSPF_DSP_PATH_AUTO && got != want)
    GST_WARNING_OBJECT (element, "dsp %s is not available (%s): using %s",
        lspf_dsp_path_name (want), why ? why : "unknown reason", ops->name);
  else if (why)
    GST_INFO_OBJECT (element, "dsp auto: %s; using %s", why, ops->name);
  else
    GST_DEBUG_OBJECT (element, "dsp %s", ops->name);
  return ops;
}

/**
 * gst_lspf_dsp_predict:
 * @dsp: the requested implementation
 *
 * Returns: the name of the path gst_lspf_dsp_new() would give now, for
 * #GstLspfTracker:dsp-in-use before a table exists.
 */
const gchar *
gst_lspf_dsp_predict (GstLspfDsp dsp)
{
  return lspf_dsp_path_name (lspf_dsp_path_resolve (to_path (dsp)));
}
