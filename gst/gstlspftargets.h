/* gst-lspf: the targets of lspftracker
 *
 * SPDX-License-Identifier: LGPL-2.1-or-later
 */
#ifndef __GST_LSPF_TARGETS_H__
#define __GST_LSPF_TARGETS_H__

#include <gst/gst.h>
#include <gst/video/video.h>

#include "lspf.h"
#include "gstlspfdsp.h"

G_BEGIN_DECLS

/**
 * GstLspfTrackerRoiMetaInput:
 * @GST_LSPF_TRACKER_ROI_META_INPUT_IGNORE: incoming ROI metas are not read
 * @GST_LSPF_TRACKER_ROI_META_INPUT_NEW: a box that overlaps no tracked
 *   target (IoU below 0.3) starts a target
 * @GST_LSPF_TRACKER_ROI_META_INPUT_UPDATE: as @new, and a box that overlaps
 *   a tracked target re-initialises that target's box and model, keeping
 *   its id (and finds it again when it was lost)
 *
 * What lspftracker does with the #GstVideoRegionOfInterestMeta of its
 * incoming buffers.
 *
 * Since: 0.2
 */
typedef enum
{
  GST_LSPF_TRACKER_ROI_META_INPUT_IGNORE = 0,
  GST_LSPF_TRACKER_ROI_META_INPUT_NEW,
  GST_LSPF_TRACKER_ROI_META_INPUT_UPDATE,
} GstLspfTrackerRoiMetaInput;

#define GST_TYPE_LSPF_TRACKER_ROI_META_INPUT \
  (gst_lspf_tracker_roi_meta_input_get_type ())
GType gst_lspf_tracker_roi_meta_input_get_type (void);

/* Two boxes overlapping at least this much are the same object. */
#define GST_LSPF_TARGETS_SAME_IOU 0.3
/* Most targets an element tracks. */
#define GST_LSPF_TARGETS_MAX 64

/* One tracked target: its own core tracker and kernels. */
typedef struct
{
  guint id;
  LspfTracker *tracker;
  LspfDspOps *ops;
  LspfResult res;               /* this frame's, when has_result */
  LspfRect seen;                /* the last box while tracking */
  gboolean has_result;
  gboolean just_set;            /* (re)initialised this frame */
  GQuark roi_type;              /* of the meta it came from, 0: "object" */
  guint lost_frames;            /* frames lost in a row */
  LspfState posted_state;
} GstLspfTarget;

/* What a command does at the frame boundary. */
typedef enum
{
  GST_LSPF_TARGET_COMMAND_SET,  /* replace every target by a new one */
  GST_LSPF_TARGET_COMMAND_FIRST,        /* re-target the first (or add) */
  GST_LSPF_TARGET_COMMAND_ADD,  /* add one while fewer than max */
  GST_LSPF_TARGET_COMMAND_REMOVE,       /* remove the target @id */
  GST_LSPF_TARGET_COMMAND_REMOVE_AT,    /* remove the target under (x, y) */
  GST_LSPF_TARGET_COMMAND_CLEAR,        /* remove every target */
} GstLspfTargetCommandType;

typedef struct
{
  GstLspfTargetCommandType type;
  LspfRect box;                 /* SET, FIRST, ADD; (x, y) for REMOVE_AT */
  guint id;                     /* SET, ADD: the new id; REMOVE */
} GstLspfTargetCommand;

/* Gives the next id of the stream (the element's counter, locked). */
typedef guint (*GstLspfTargetsIdFunc) (gpointer user_data);

/* The element's targets, first target first.  Streaming thread only. */
typedef struct
{
  GstObject *element;           /* for warnings and debug lines */
  GPtrArray *list;              /* of GstLspfTarget */
  GPtrArray *pool;              /* idle ones, for new targets */
  LspfConfig cfg;               /* what new targets are made with */
  GstLspfDsp dsp;
  gboolean changed;             /* a target was added or removed */
  gboolean warned_meta;         /* a refused meta was posted this stream */
} GstLspfTargets;

gboolean gst_lspf_targets_init (GstLspfTargets * t, GstObject * element,
    const LspfConfig * cfg, GstLspfDsp dsp);
const gchar *gst_lspf_targets_dsp_name (const GstLspfTargets * t);
void gst_lspf_targets_free_all (GstLspfTargets * t);
void gst_lspf_targets_clear (GstLspfTargets * t);

static inline guint
gst_lspf_targets_count (const GstLspfTargets * t)
{
  return t->list ? t->list->len : 0;
}

static inline GstLspfTarget *
gst_lspf_targets_get (const GstLspfTargets * t, guint i)
{
  return (GstLspfTarget *) g_ptr_array_index (t->list, i);
}

void gst_lspf_targets_configure (GstLspfTargets * t, const LspfConfig * cfg);
void gst_lspf_targets_set_dsp (GstLspfTargets * t, GstLspfDsp dsp);
void gst_lspf_targets_reacquire (GstLspfTargets * t);
void gst_lspf_targets_begin_frame (GstLspfTargets * t);

gint gst_lspf_targets_find_id (const GstLspfTargets * t, guint id);
void gst_lspf_targets_remove (GstLspfTargets * t, guint index);
void gst_lspf_targets_truncate (GstLspfTargets * t, guint n);

void gst_lspf_targets_apply (GstLspfTargets * t, const LspfFrame * view,
    const GstLspfTargetCommand * commands, guint n_commands,
    guint max_targets);

void gst_lspf_targets_read_metas (GstLspfTargets * t, GstBuffer * buf,
    const LspfFrame * view, GstLspfTrackerRoiMetaInput mode, GQuark type,
    guint max_targets, GstLspfTargetsIdFunc new_id, gpointer user_data);

gint gst_lspf_targets_update (GstLspfTargets * t, const LspfFrame * view,
    guint timeout);

gdouble gst_lspf_rect_iou (const LspfRect * a, const LspfRect * b);

const gchar *gst_lspf_state_name (LspfState state);

void gst_lspf_targets_set_message_list (const GstLspfTargets * t,
    GstStructure * s);
void gst_lspf_targets_add_metas (const GstLspfTargets * t, GstBuffer * buf);

G_END_DECLS

#endif /* __GST_LSPF_TARGETS_H__ */
