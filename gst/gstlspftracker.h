/* gst-lspf: the lspftracker element
 *
 * SPDX-License-Identifier: LGPL-2.1-or-later
 */
#ifndef __GST_LSPF_TRACKER_H__
#define __GST_LSPF_TRACKER_H__

#include <gst/gst.h>
#include <gst/video/video.h>
#include <gst/video/gstvideofilter.h>

#include "lspf.h"
#include "gstlspfdsp.h"
#include "gstlspftargets.h"
#include "gstlspfparams.h"

G_BEGIN_DECLS

#define GST_TYPE_LSPF_TRACKER (gst_lspf_tracker_get_type ())
G_DECLARE_FINAL_TYPE (GstLspfTracker, gst_lspf_tracker, GST, LSPF_TRACKER,
    GstVideoFilter);

/**
 * GstLspfDistance:
 * @GST_LSPF_DISTANCE_BHATTACHARYYA: Bhattacharyya coefficient
 * @GST_LSPF_DISTANCE_CHI_SQUARE: chi-square distance
 * @GST_LSPF_DISTANCE_CORRELATION: correlation
 * @GST_LSPF_DISTANCE_INTERSECTION: histogram intersection
 *
 * How two colour histograms are compared (equal to #LspfMeasure).
 *
 * Since: 0.1
 */
typedef enum
{
  GST_LSPF_DISTANCE_BHATTACHARYYA = LSPF_MEASURE_BHATTACHARYYA,
  GST_LSPF_DISTANCE_CHI_SQUARE = LSPF_MEASURE_CHI_SQUARE,
  GST_LSPF_DISTANCE_CORRELATION = LSPF_MEASURE_CORRELATION,
  GST_LSPF_DISTANCE_INTERSECTION = LSPF_MEASURE_INTERSECTION,
} GstLspfDistance;

/**
 * GstLspfResampling:
 * @GST_LSPF_RESAMPLING_RESIDUAL: residual resampling
 * @GST_LSPF_RESAMPLING_SYSTEMATIC: systematic resampling
 * @GST_LSPF_RESAMPLING_STRATIFIED: stratified resampling
 * @GST_LSPF_RESAMPLING_MULTINOMIAL: multinomial resampling
 *
 * How particles are drawn for the next frame (equal to #LspfResampling).
 *
 * Since: 0.1
 */
typedef enum
{
  GST_LSPF_RESAMPLING_RESIDUAL = LSPF_RESAMPLE_RESIDUAL,
  GST_LSPF_RESAMPLING_SYSTEMATIC = LSPF_RESAMPLE_SYSTEMATIC,
  GST_LSPF_RESAMPLING_STRATIFIED = LSPF_RESAMPLE_STRATIFIED,
  GST_LSPF_RESAMPLING_MULTINOMIAL = LSPF_RESAMPLE_MULTINOMIAL,
} GstLspfResampling;

/**
 * GstLspfEstimate:
 * @GST_LSPF_ESTIMATE_BEST: the best particle after the local search
 * @GST_LSPF_ESTIMATE_MEAN: the weighted mean of the particles
 *
 * What the reported box is (equal to #LspfEstimate).
 *
 * Since: 0.1
 */
typedef enum
{
  GST_LSPF_ESTIMATE_BEST = LSPF_ESTIMATE_BEST,
  GST_LSPF_ESTIMATE_MEAN = LSPF_ESTIMATE_MEAN,
} GstLspfEstimate;

/**
 * GstLspfTrackerMessageMode:
 * @GST_LSPF_TRACKER_MESSAGE_MODE_EVERY_FRAME: one message per frame with a
 *   target
 * @GST_LSPF_TRACKER_MESSAGE_MODE_STATE_CHANGE: a message when a target is
 *   set, lost, found again or removed
 *
 * When lspftracker posts its element messages, while
 * #GstLspfTracker:post-messages is %TRUE.
 *
 * Since: 0.2
 */
typedef enum
{
  GST_LSPF_TRACKER_MESSAGE_MODE_EVERY_FRAME = 0,
  GST_LSPF_TRACKER_MESSAGE_MODE_STATE_CHANGE,
} GstLspfTrackerMessageMode;

/* The properties that act on frames: a frame takes them all at once,
 * under the object lock, at its boundary. */
typedef struct
{
  LspfConfig config;
  GstLspfDsp dsp;
  gboolean draw_rect;
  gboolean draw_particles;
  guint box_color;
  guint lost_color;
  gint line_thickness;
  gboolean post_messages;
  GstLspfTrackerMessageMode message_mode;
  guint max_targets;
  guint target_timeout;
  GstLspfTrackerRoiMetaInput roi_meta_input;
  GQuark roi_meta_type;         /* 0: any */
} GstLspfSettings;

/* What a frame takes at its boundary: the settings, what changed since
 * the last frame and the queued commands (GstLspfTargetCommand, in
 * order; the element's array, to empty once applied). */
typedef struct
{
  GstLspfSettings settings;
  gboolean config_changed;
  gboolean dsp_changed;
  GArray *commands;
  gboolean reacquire;
} GstLspfFrameSettings;

struct _GstLspfTracker
{
  GstVideoFilter parent;

  /* Properties and queued commands, under GST_OBJECT_LOCK. */
  GstLspfSettings settings;
  gboolean config_changed;
  gboolean dsp_changed;
  const gchar *dsp_name;
  LspfRect initial;
  gint template_width;
  gint template_height;

  gchar *roi_meta_type;

  /* Commands (GstLspfTargetCommand) queued for the next frame, in order;
   * the next id of the stream; the ids tracked after the last frame. */
  GArray *commands;
  guint next_id;
  GArray *live_ids;
  gboolean reacquire;

  /* A press of button 1 waiting for its release. */
  gboolean pressed;
  gboolean press_shift;
  gdouble press_x;
  gdouble press_y;

  /* Streaming thread only. */
  LspfFormat format;            /* of the caps, from set_info */
  LspfYuvMatrix yuv_matrix;     /* how the caps' YUV is read, likewise */
  LspfYuvRange yuv_range;
  GstLspfTargets targets;
  gboolean started;
  gboolean active;
  GArray *commands_spare;       /* the last frame's, emptied */
};

GST_ELEMENT_REGISTER_DECLARE (lspftracker);

G_END_DECLS

#endif /* __GST_LSPF_TRACKER_H__ */
