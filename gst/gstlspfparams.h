/* gst-lspf: the tracker's parameters as properties of lspftracker
 *
 * SPDX-License-Identifier: LGPL-2.1-or-later
 */
#ifndef __GST_LSPF_PARAMS_H__
#define __GST_LSPF_PARAMS_H__

#include <gst/gst.h>
#include "lspf.h"

G_BEGIN_DECLS

#define GST_TYPE_LSPF_DISTANCE (gst_lspf_distance_get_type ())
GType gst_lspf_distance_get_type (void);

#define GST_TYPE_LSPF_RESAMPLING (gst_lspf_resampling_get_type ())
GType gst_lspf_resampling_get_type (void);

#define GST_TYPE_LSPF_ESTIMATE (gst_lspf_estimate_get_type ())
GType gst_lspf_estimate_get_type (void);

GType gst_lspf_enum_register (const gchar * type_name,
    const LspfName * names, const gint * values);

void gst_lspf_params_install (GObjectClass * klass, guint first_prop_id);

gboolean gst_lspf_params_set (LspfConfig * cfg, guint index,
    const GValue * value);

gboolean gst_lspf_params_get (const LspfConfig * cfg, guint index,
    GValue * value);

G_END_DECLS

#endif /* __GST_LSPF_PARAMS_H__ */
