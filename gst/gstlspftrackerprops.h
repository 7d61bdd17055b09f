/* gst-lspf: the properties of lspftracker, private to the element's files
 *
 * SPDX-License-Identifier: LGPL-2.1-or-later
 */
#ifndef __GST_LSPF_TRACKER_PROPS_H__
#define __GST_LSPF_TRACKER_PROPS_H__

#include "gstlspftracker.h"

G_BEGIN_DECLS

#define DEFAULT_TEMPLATE_WIDTH 40
#define DEFAULT_TEMPLATE_HEIGHT 80
#define DEFAULT_DSP GST_LSPF_DSP_AUTO
#define DEFAULT_DRAW_RECT TRUE
#define DEFAULT_DRAW_PARTICLES FALSE
#define DEFAULT_BOX_COLOR 0xff00ff00
#define DEFAULT_LOST_COLOR 0xffff0000
#define DEFAULT_LINE_THICKNESS 2
#define DEFAULT_POST_MESSAGES TRUE
#define DEFAULT_MESSAGE_MODE GST_LSPF_TRACKER_MESSAGE_MODE_EVERY_FRAME
#define DEFAULT_MAX_TARGETS 1
#define DEFAULT_TARGET_TIMEOUT 0
#define DEFAULT_ROI_META_INPUT GST_LSPF_TRACKER_ROI_META_INPUT_IGNORE

void gst_lspf_tracker_install_properties (GObjectClass * gobject_class);

void gst_lspf_tracker_set_property (GObject * object, guint prop_id,
    const GValue * value, GParamSpec * pspec);

void gst_lspf_tracker_get_property (GObject * object, guint prop_id,
    GValue * value, GParamSpec * pspec);

/* Call with the object lock held: queues a command for the next frame
 * boundary; returns the id of the target it starts (0 for none). */
guint gst_lspf_tracker_queue_command (GstLspfTracker * self,
    GstLspfTargetCommandType type, const LspfRect * box, guint id);

G_END_DECLS

#endif /* __GST_LSPF_TRACKER_PROPS_H__ */
