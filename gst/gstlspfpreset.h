/* gst-lspf: lspftracker's presets (GstPreset), private to the element
 *
 * SPDX-License-Identifier: LGPL-2.1-or-later
 */
#ifndef __GST_LSPF_PRESET_H__
#define __GST_LSPF_PRESET_H__

#include <gst/gst.h>

G_BEGIN_DECLS

/* The name of the built-in preset: the paper's tracker. */
#define GST_LSPF_PRESET_PAPER "paper"

/* The GInterfaceInitFunc of GstPreset for GstLspfTracker. */
void gst_lspf_tracker_preset_init (gpointer g_iface, gpointer iface_data);

G_END_DECLS
#endif /* __GST_LSPF_PRESET_H__ */
