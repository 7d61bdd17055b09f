/* gst-lspf: the lspftracker element
 *
 * SPDX-License-Identifier: LGPL-2.1-or-later
 */
/**
 * SECTION:element-lspftracker
 * @title: lspftracker
 *
 * Tracks one target through a video stream with the local-search particle
 * filter (LSPF): particles spread around the last estimate are weighed by
 * how well their HSV colour histogram matches the target's, the best one
 * is refined by hill climbing, and the particles are resampled.
 *
 * The target is chosen by the object-initial-x, -y, -width and -height
 * properties (at any time: setting them while playing re-targets), by the
 * #GstLspfTracker::set-target action signal, or with the mouse in a video
 * sink window: a left click selects a box of template-width x
 * template-height pixels centred on the point, a left press, drag and
 * release selects the dragged rectangle, a right click stops tracking.
 * Navigation events are always passed on upstream.
 *
 * For every frame while a target is set the element attaches a
 * #GstVideoRegionOfInterestMeta of type "lspftracker" (with a "lspftracker"
 * parameter structure holding `confidence` and `state`) and, as
 * #GstLspfTracker:post-messages chooses, posts an element message named
 * `lspftracker`:
 *
 * - `timestamp`, `stream-time`, `running-time`, `duration` (#guint64):
 *   the frame's times, as facedetect posts them
 * - `x`, `y`, `width`, `height` (#gint): the box, in frame pixels
 * - `confidence` (#gdouble, 0..1)
 * - `state` (#gchararray): "tracking" or "lost"
 *
 * With draw-rect the box is drawn into the frame (dashed in lost-color
 * when the target is lost).  When nothing is drawn the element runs in
 * passthrough and only reads the frame.
 *
 * ## Example launch lines
 * |[
 * gst-launch-1.0 v4l2src ! lspftracker ! videoconvert ! autovideosink
 * ]| Live camera: click the object to track in the window, drag to select a
 * box, right click to stop.  The camera's YUY2, NV12 or I420 is read
 * directly: no videoconvert is needed before the tracker.
 * |[
 * gst-launch-1.0 filesrc location=video.mp4 ! decodebin ! videoconvert ! \
 *     lspftracker object-initial-x=160 object-initial-y=90 \
 *     object-initial-width=50 object-initial-height=60 ! videoconvert ! \
 *     autovideosink
 * ]| Tracks a box given on the command line in a file.
 * |[
 * gst-launch-1.0 -m filesrc location=video.mp4 ! decodebin ! videoconvert ! \
 *     lspftracker draw-rect=false object-initial-x=160 object-initial-y=90 \
 *     object-initial-width=50 object-initial-height=60 ! fakesink
 * ]| Headless: prints one `lspftracker` message per frame.
 *
 * Since: 0.1
 */
#ifdef HAVE_CONFIG_H
#include "config.h"
#endif

#include <math.h>
#include <string.h>

#include <gst/video/navigation.h>
#include <gst/video/gstvideometa.h>

#include "gstlspftracker.h"
#include "gstlspfdraw.h"

GST_DEBUG_CATEGORY (gst_lspf_tracker_debug);
#define GST_CAT_DEFAULT gst_lspf_tracker_debug

/* A press and release closer than this are a click, not a drag. */
#define CLICK_DISTANCE 4.0
/* Navigation coordinates are clamped to this, so that boxes built from
 * them fit a gint. */
#define NAV_COORD_MAX (G_MAXINT / 4.0)

#define DEFAULT_TEMPLATE_WIDTH 40
#define DEFAULT_TEMPLATE_HEIGHT 80
#define DEFAULT_DSP GST_LSPF_DSP_AUTO
#define DEFAULT_DRAW_RECT TRUE
#define DEFAULT_DRAW_PARTICLES FALSE
#define DEFAULT_BOX_COLOR 0xff00ff00
#define DEFAULT_LOST_COLOR 0xffff0000
#define DEFAULT_LINE_THICKNESS 2
#define DEFAULT_POST_MESSAGES GST_LSPF_POST_MESSAGES_EVERY_FRAME

enum
{
  PROP_0,
  PROP_OBJECT_INITIAL_X,
  PROP_OBJECT_INITIAL_Y,
  PROP_OBJECT_INITIAL_WIDTH,
  PROP_OBJECT_INITIAL_HEIGHT,
  PROP_TEMPLATE_WIDTH,
  PROP_TEMPLATE_HEIGHT,
  PROP_NUM_PARTICLES,
  PROP_DISTANCE,
  PROP_RESAMPLING,
  PROP_LOCAL_SEARCH,
  PROP_DSP,
  PROP_DSP_IN_USE,
  PROP_DRAW_RECT,
  PROP_DRAW_PARTICLES,
  PROP_SEED,
  PROP_SPREAD,
  PROP_VELOCITY_GAIN,
  PROP_SCALE_SPREAD,
  PROP_SCALE_MIN,
  PROP_SCALE_MAX,
  PROP_H_BINS,
  PROP_S_BINS,
  PROP_V_BINS,
  PROP_S_MIN,
  PROP_V_MIN,
  PROP_GRID_COLS,
  PROP_GRID_ROWS,
  PROP_EDGE_WEIGHT,
  PROP_EDGE_BINS,
  PROP_EDGE_MIN,
  PROP_SEARCH_STEP,
  PROP_SEARCH_MAX_ITERATIONS,
  PROP_LIKELIHOOD_LAMBDA,
  PROP_LOST_THRESHOLD,
  PROP_REACQUIRE_THRESHOLD,
  PROP_LOST_SPREAD,
  PROP_BACKGROUND_WEIGHT,
  PROP_BACKGROUND_LEVEL,
  PROP_DISTRACTORS,
  PROP_MODEL_UPDATE,
  PROP_ESTIMATE,
  PROP_POST_MESSAGES,
  PROP_BOX_COLOR,
  PROP_LOST_COLOR,
  PROP_LINE_THICKNESS,
};

enum
{
  SIGNAL_SET_TARGET,
  SIGNAL_CLEAR_TARGET,
  LAST_SIGNAL
};

static guint gst_lspf_tracker_signals[LAST_SIGNAL];

#define FORMATS "{ RGB, BGR, RGBx, BGRx, xRGB, xBGR, RGBA, BGRA, ARGB, " \
    "ABGR, I420, YV12, NV12, NV21, YUY2, UYVY }"

static GstStaticPadTemplate sink_template = GST_STATIC_PAD_TEMPLATE ("sink",
    GST_PAD_SINK,
    GST_PAD_ALWAYS,
    GST_STATIC_CAPS (GST_VIDEO_CAPS_MAKE (FORMATS)));

static GstStaticPadTemplate src_template = GST_STATIC_PAD_TEMPLATE ("src",
    GST_PAD_SRC,
    GST_PAD_ALWAYS,
    GST_STATIC_CAPS (GST_VIDEO_CAPS_MAKE (FORMATS)));

#define gst_lspf_tracker_parent_class parent_class
G_DEFINE_TYPE (GstLspfTracker, gst_lspf_tracker, GST_TYPE_VIDEO_FILTER);
GST_ELEMENT_REGISTER_DEFINE (lspftracker, "lspftracker", GST_RANK_NONE,
    GST_TYPE_LSPF_TRACKER);

/* ---- enum types ---- */

#define GST_TYPE_LSPF_DISTANCE (gst_lspf_distance_get_type ())
static GType
gst_lspf_distance_get_type (void)
{
  static GType type = 0;
  static const GEnumValue values[] = {
    {GST_LSPF_DISTANCE_BHATTACHARYYA, "Bhattacharyya coefficient",
        "bhattacharyya"},
    {GST_LSPF_DISTANCE_CHI_SQUARE, "Chi-square distance", "chi-square"},
    {GST_LSPF_DISTANCE_CORRELATION, "Correlation", "correlation"},
    {GST_LSPF_DISTANCE_INTERSECTION, "Histogram intersection",
        "intersection"},
    {0, NULL, NULL},
  };

  if (g_once_init_enter (&type)) {
    GType t = g_enum_register_static ("GstLspfDistance", values);
    g_once_init_leave (&type, t);
  }
  return type;
}

#define GST_TYPE_LSPF_RESAMPLING (gst_lspf_resampling_get_type ())
static GType
gst_lspf_resampling_get_type (void)
{
  static GType type = 0;
  static const GEnumValue values[] = {
    {GST_LSPF_RESAMPLING_RESIDUAL, "Residual resampling", "residual"},
    {GST_LSPF_RESAMPLING_SYSTEMATIC, "Systematic resampling", "systematic"},
    {GST_LSPF_RESAMPLING_STRATIFIED, "Stratified resampling", "stratified"},
    {GST_LSPF_RESAMPLING_MULTINOMIAL, "Multinomial resampling",
        "multinomial"},
    {0, NULL, NULL},
  };

  if (g_once_init_enter (&type)) {
    GType t = g_enum_register_static ("GstLspfResampling", values);
    g_once_init_leave (&type, t);
  }
  return type;
}

#define GST_TYPE_LSPF_ESTIMATE (gst_lspf_estimate_get_type ())
static GType
gst_lspf_estimate_get_type (void)
{
  static GType type = 0;
  static const GEnumValue values[] = {
    {GST_LSPF_ESTIMATE_BEST, "Best particle after local search", "best"},
    {GST_LSPF_ESTIMATE_MEAN, "Weighted mean of the particles", "mean"},
    {0, NULL, NULL},
  };

  if (g_once_init_enter (&type)) {
    GType t = g_enum_register_static ("GstLspfEstimate", values);
    g_once_init_leave (&type, t);
  }
  return type;
}

#define GST_TYPE_LSPF_POST_MESSAGES (gst_lspf_post_messages_get_type ())
static GType
gst_lspf_post_messages_get_type (void)
{
  static GType type = 0;
  static const GEnumValue values[] = {
    {GST_LSPF_POST_MESSAGES_EVERY_FRAME, "Every frame with a target",
        "every-frame"},
    {GST_LSPF_POST_MESSAGES_STATE_CHANGE,
        "When a target is set, lost or found again", "state-change"},
    {GST_LSPF_POST_MESSAGES_NEVER, "Never", "never"},
    {0, NULL, NULL},
  };

  if (g_once_init_enter (&type)) {
    GType t = g_enum_register_static ("GstLspfPostMessages", values);
    g_once_init_leave (&type, t);
  }
  return type;
}

/* ---- commands ---- */

/* Call with the object lock held.  The last command before a frame wins:
 * a later set replaces an earlier one, a clear cancels it. */
static void
queue_command (GstLspfTracker * self, GstLspfCommand command,
    const LspfRect * box)
{
  self->command = command;
  if (box)
    self->command_box = *box;
  GST_DEBUG_OBJECT (self, "queued %s %d,%d %dx%d",
      command == GST_LSPF_COMMAND_SET ? "set" : "clear",
      box ? box->x : 0, box ? box->y : 0, box ? box->width : 0,
      box ? box->height : 0);
}

/* Call with the object lock held. */
static void
queue_template_box (GstLspfTracker * self, gdouble cx, gdouble cy)
{
  LspfRect box;

  box.width = self->template_width;
  box.height = self->template_height;
  /* In double and clamped: a template as wide as G_MAXINT centred on
   * G_MININT must not wrap around. */
  box.x = (gint) CLAMP (round (cx - box.width / 2.0), G_MININT,
      G_MAXINT);
  box.y = (gint) CLAMP (round (cy - box.height / 2.0), G_MININT,
      G_MAXINT);
  queue_command (self, GST_LSPF_COMMAND_SET, &box);
}

static void
gst_lspf_tracker_set_target_action (GstLspfTracker * self, gint x, gint y,
    gint width, gint height)
{
  GST_OBJECT_LOCK (self);
  if (width <= 0 || height <= 0) {
    queue_template_box (self, x, y);
  } else {
    LspfRect box = { x, y, width, height };
    queue_command (self, GST_LSPF_COMMAND_SET, &box);
  }
  GST_OBJECT_UNLOCK (self);
}

static void
gst_lspf_tracker_clear_target_action (GstLspfTracker * self)
{
  GST_OBJECT_LOCK (self);
  queue_command (self, GST_LSPF_COMMAND_CLEAR, NULL);
  GST_OBJECT_UNLOCK (self);
}

static void
handle_navigation (GstLspfTracker * self, GstEvent * event)
{
  GstNavigationEventType type = gst_navigation_event_get_type (event);
  gint button;
  gdouble x, y;

  if (type != GST_NAVIGATION_EVENT_MOUSE_BUTTON_PRESS &&
      type != GST_NAVIGATION_EVENT_MOUSE_BUTTON_RELEASE)
    return;
  if (!gst_navigation_event_parse_mouse_button_event (event, &button, &x, &y))
    return;
  /* Any double may come from upstream: converting NaN or a huge value to
   * gint is undefined.  Far outside any frame is as good as infinite. */
  if (!isfinite (x) || !isfinite (y)) {
    GST_DEBUG_OBJECT (self, "ignoring a click at %f,%f", x, y);
    return;
  }
  x = CLAMP (x, -NAV_COORD_MAX, NAV_COORD_MAX);
  y = CLAMP (y, -NAV_COORD_MAX, NAV_COORD_MAX);

  GST_OBJECT_LOCK (self);
  if (type == GST_NAVIGATION_EVENT_MOUSE_BUTTON_PRESS) {
    if (button == 1) {
      self->pressed = TRUE;
      self->press_x = x;
      self->press_y = y;
    }
  } else if (button == 3) {
    self->pressed = FALSE;
    queue_command (self, GST_LSPF_COMMAND_CLEAR, NULL);
  } else if (button == 1 && self->pressed) {
    self->pressed = FALSE;
    if (hypot (x - self->press_x, y - self->press_y) < CLICK_DISTANCE) {
      queue_template_box (self, self->press_x, self->press_y);
    } else {
      LspfRect box;
      gint x0 = (gint) floor (MIN (x, self->press_x));
      gint y0 = (gint) floor (MIN (y, self->press_y));

      box.x = x0;
      box.y = y0;
      box.width = (gint) ceil (MAX (x, self->press_x)) - x0;
      box.height = (gint) ceil (MAX (y, self->press_y)) - y0;
      queue_command (self, GST_LSPF_COMMAND_SET, &box);
    }
  }
  GST_OBJECT_UNLOCK (self);
}

static gboolean
gst_lspf_tracker_src_event (GstBaseTransform * trans, GstEvent * event)
{
  if (GST_EVENT_TYPE (event) == GST_EVENT_NAVIGATION)
    handle_navigation (GST_LSPF_TRACKER (trans), event);

  /* Whatever we did with it, the event goes on upstream. */
  return GST_BASE_TRANSFORM_CLASS (parent_class)->src_event (trans, event);
}

static gboolean
gst_lspf_tracker_sink_event (GstBaseTransform * trans, GstEvent * event)
{
  GstLspfTracker *self = GST_LSPF_TRACKER (trans);

  if (GST_EVENT_TYPE (event) == GST_EVENT_FLUSH_STOP) {
    /* After a seek the target is probably elsewhere: keep its model and
     * look for it in the whole of the next frame. */
    GST_OBJECT_LOCK (self);
    self->reacquire = TRUE;
    self->pressed = FALSE;
    GST_OBJECT_UNLOCK (self);
  }

  return GST_BASE_TRANSFORM_CLASS (parent_class)->sink_event (trans, event);
}

/* ---- lifecycle ---- */

static gboolean
gst_lspf_tracker_start (GstBaseTransform * trans)
{
  GstLspfTracker *self = GST_LSPF_TRACKER (trans);
  LspfConfig cfg;
  GstLspfDsp dsp;

  GST_OBJECT_LOCK (self);
  cfg = self->config;
  dsp = self->dsp;
  self->config_changed = FALSE;
  self->dsp_changed = FALSE;
  /* Each run starts on the box of the properties, unless a command
   * queued before the start says otherwise. */
  if (self->command == GST_LSPF_COMMAND_NONE && self->initial.width > 0
      && self->initial.height > 0)
    queue_command (self, GST_LSPF_COMMAND_SET, &self->initial);
  GST_OBJECT_UNLOCK (self);

  self->ops = gst_lspf_dsp_new (GST_OBJECT (self), dsp);
  if (self->ops) {
    GST_OBJECT_LOCK (self);
    self->dsp_name = self->ops->name;
    GST_OBJECT_UNLOCK (self);
  }
  self->tracker = self->ops ? lspf_tracker_new (&cfg, self->ops) : NULL;
  if (!self->tracker) {
    GST_ELEMENT_ERROR (self, RESOURCE, FAILED, (NULL),
        ("could not create the tracker"));
    return FALSE;
  }
  self->active = FALSE;
  self->posted_state = LSPF_STATE_IDLE;
  return TRUE;
}

static gboolean
gst_lspf_tracker_stop (GstBaseTransform * trans)
{
  GstLspfTracker *self = GST_LSPF_TRACKER (trans);

  /* The tracker uses the table: free it first. */
  g_clear_pointer (&self->tracker, lspf_tracker_free);
  g_clear_pointer (&self->ops, lspf_dsp_free);

  GST_OBJECT_LOCK (self);
  self->command = GST_LSPF_COMMAND_NONE;
  self->reacquire = FALSE;
  self->pressed = FALSE;
  GST_OBJECT_UNLOCK (self);
  return TRUE;
}

static gboolean
gst_lspf_tracker_set_info (GstVideoFilter * filter, GstCaps * incaps,
    GstVideoInfo * in_info, GstCaps * outcaps, GstVideoInfo * out_info)
{
  /* Nothing to do: the tracker keeps its model over a change of size or
   * format and clamps its box to the new frames. */
  GST_DEBUG_OBJECT (filter, "caps %" GST_PTR_FORMAT, incaps);
  return TRUE;
}

/* ---- per frame ---- */

static void
gst_lspf_tracker_before_transform (GstBaseTransform * trans, GstBuffer * buf)
{
  GstLspfTracker *self = GST_LSPF_TRACKER (trans);
  gboolean draws, set_queued, clear_queued, passthrough;

  GST_OBJECT_LOCK (self);
  draws = self->draw_rect || self->draw_particles;
  set_queued = self->command == GST_LSPF_COMMAND_SET;
  clear_queued = self->command == GST_LSPF_COMMAND_CLEAR;
  GST_OBJECT_UNLOCK (self);

  self->active = set_queued || (!clear_queued && self->tracker
      && lspf_tracker_get_state (self->tracker) != LSPF_STATE_IDLE);

  /* Decided per buffer, before the base class maps it: a frame with
   * nothing to draw on it is only read. */
  passthrough = !(draws && self->active);
  if (passthrough != gst_base_transform_is_passthrough (trans))
    gst_base_transform_set_passthrough (trans, passthrough);
}

static GstFlowReturn
gst_lspf_tracker_prepare_output_buffer (GstBaseTransform * trans,
    GstBuffer * inbuf, GstBuffer ** outbuf)
{
  GstLspfTracker *self = GST_LSPF_TRACKER (trans);

  if (gst_base_transform_is_passthrough (trans)) {
    /* The ROI meta needs a writable buffer.  gst_buffer_copy() is shallow:
     * the new buffer shares the memory of @inbuf (pixels are not copied,
     * and they are mapped read-only); only the GstBuffer and its metas are
     * new.  Without a target nothing is added, so nothing is copied. */
    if (self->active && !gst_buffer_is_writable (inbuf))
      *outbuf = gst_buffer_copy (inbuf);
    else
      *outbuf = inbuf;
    return GST_FLOW_OK;
  }

  return GST_BASE_TRANSFORM_CLASS (parent_class)->prepare_output_buffer (trans,
      inbuf, outbuf);
}

static LspfFormat
lspf_format_from_video (GstVideoFormat format)
{
  switch (format) {
    case GST_VIDEO_FORMAT_RGB:
      return LSPF_FORMAT_RGB;
    case GST_VIDEO_FORMAT_BGR:
      return LSPF_FORMAT_BGR;
    case GST_VIDEO_FORMAT_RGBx:
      return LSPF_FORMAT_RGBX;
    case GST_VIDEO_FORMAT_BGRx:
      return LSPF_FORMAT_BGRX;
    case GST_VIDEO_FORMAT_xRGB:
      return LSPF_FORMAT_XRGB;
    case GST_VIDEO_FORMAT_xBGR:
      return LSPF_FORMAT_XBGR;
    case GST_VIDEO_FORMAT_RGBA:
      return LSPF_FORMAT_RGBA;
    case GST_VIDEO_FORMAT_BGRA:
      return LSPF_FORMAT_BGRA;
    case GST_VIDEO_FORMAT_ARGB:
      return LSPF_FORMAT_ARGB;
    case GST_VIDEO_FORMAT_ABGR:
      return LSPF_FORMAT_ABGR;
    case GST_VIDEO_FORMAT_I420:
      return LSPF_FORMAT_I420;
    case GST_VIDEO_FORMAT_YV12:
      return LSPF_FORMAT_YV12;
    case GST_VIDEO_FORMAT_NV12:
      return LSPF_FORMAT_NV12;
    case GST_VIDEO_FORMAT_NV21:
      return LSPF_FORMAT_NV21;
    case GST_VIDEO_FORMAT_YUY2:
      return LSPF_FORMAT_YUY2;
    case GST_VIDEO_FORMAT_UYVY:
      return LSPF_FORMAT_UYVY;
    default:
      return LSPF_FORMAT_COUNT;
  }
}

/* A view of @frame: the mapped planes with their strides, no copy.  The
 * plane order of GStreamer and LspfFormat agree (YV12: Y, V, U). */
static gboolean
lspf_frame_from_video (LspfFrame * view, const GstVideoFrame * frame)
{
  guint i;

  memset (view, 0, sizeof (*view));
  view->format = lspf_format_from_video (GST_VIDEO_FRAME_FORMAT (frame));
  view->width = GST_VIDEO_FRAME_WIDTH (frame);
  view->height = GST_VIDEO_FRAME_HEIGHT (frame);
  for (i = 0; i < GST_VIDEO_FRAME_N_PLANES (frame) && i < 3; i++) {
    view->planes[i] = GST_VIDEO_FRAME_PLANE_DATA (frame, i);
    view->strides[i] = GST_VIDEO_FRAME_PLANE_STRIDE (frame, i);
  }
  return lspf_frame_is_valid (view);
}

/* Whether every row the core reads and the box drawing writes lies in
 * the memory mapped for its plane.  gst_video_frame_map() checks the size
 * of a buffer against its caps, but not the strides and offsets of a
 * GstVideoMeta against the memory holding them. */
static gboolean
planes_fit (const GstVideoFrame * frame)
{
  const GstVideoFormatInfo *finfo = frame->info.finfo;
  guint p, c;

  for (p = 0; p < GST_VIDEO_FRAME_N_PLANES (frame); p++) {
    const GstMapInfo *map = frame->meta ? &frame->map[p] : &frame->map[0];
    const guint8 *data = GST_VIDEO_FRAME_PLANE_DATA (frame, p);
    gint stride = GST_VIDEO_FRAME_PLANE_STRIDE (frame, p);
    gint rows = GST_VIDEO_FORMAT_INFO_SCALE_HEIGHT (finfo, p,
        GST_VIDEO_FRAME_HEIGHT (frame));
    guint64 row = 0, end;

    for (c = 0; c < GST_VIDEO_FRAME_N_COMPONENTS (frame); c++) {
      guint64 cw = GST_VIDEO_FRAME_COMP_WIDTH (frame, c);
      guint64 ps = GST_VIDEO_FRAME_COMP_PSTRIDE (frame, c);

      if (GST_VIDEO_FORMAT_INFO_PLANE (finfo, c) != p || cw == 0)
        continue;
      row = MAX (row, GST_VIDEO_FORMAT_INFO_POFFSET (finfo, c) +
          (cw - 1) * ps + 1);
      row = MAX (row, cw * ps);
    }
    if (stride <= 0 || rows <= 0 || !map->data || data < map->data)
      return FALSE;
    end = (guint64) (data - map->data) + (guint64) stride * (rows - 1) + row;
    if (end > map->size)
      return FALSE;
  }
  return TRUE;
}

static const gchar *
state_name (LspfState state)
{
  return state == LSPF_STATE_LOST ? "lost" : "tracking";
}

static void
post_result (GstLspfTracker * self, GstBuffer * buf, const LspfResult * res)
{
  GstBaseTransform *trans = GST_BASE_TRANSFORM (self);
  GstClockTime ts = GST_BUFFER_PTS (buf);
  GstClockTime stream_time = GST_CLOCK_TIME_NONE;
  GstClockTime running_time = GST_CLOCK_TIME_NONE;
  GstStructure *s;

  /* Data may come without a time segment (after a flush, before the next
   * segment event): then the times are unknown, not a critical. */
  if (trans->segment.format == GST_FORMAT_TIME) {
    stream_time = gst_segment_to_stream_time (&trans->segment,
        GST_FORMAT_TIME, ts);
    running_time = gst_segment_to_running_time (&trans->segment,
        GST_FORMAT_TIME, ts);
  }

  s = gst_structure_new ("lspftracker",
      "timestamp", G_TYPE_UINT64, ts,
      "stream-time", G_TYPE_UINT64, stream_time,
      "running-time", G_TYPE_UINT64, running_time,
      "duration", G_TYPE_UINT64, GST_BUFFER_DURATION (buf),
      "x", G_TYPE_INT, res->box.x,
      "y", G_TYPE_INT, res->box.y,
      "width", G_TYPE_INT, res->box.width,
      "height", G_TYPE_INT, res->box.height,
      "confidence", G_TYPE_DOUBLE, res->confidence,
      "state", G_TYPE_STRING, state_name (res->state), NULL);

  gst_element_post_message (GST_ELEMENT (self),
      gst_message_new_element (GST_OBJECT (self), s));
}

static void
add_meta (GstLspfTracker * self, GstBuffer * buf, const LspfResult * res)
{
  GstVideoRegionOfInterestMeta *meta;

  /* Writable but for a race with a command queued between
   * before_transform and now: then this one frame goes without meta. */
  if (!gst_buffer_is_writable (buf)) {
    GST_DEBUG_OBJECT (self, "buffer not writable, no ROI meta");
    return;
  }

  meta = gst_buffer_add_video_region_of_interest_meta (buf, "lspftracker",
      MAX (res->box.x, 0), MAX (res->box.y, 0), MAX (res->box.width, 0),
      MAX (res->box.height, 0));
  gst_video_region_of_interest_meta_add_param (meta,
      gst_structure_new ("lspftracker",
          "confidence", G_TYPE_DOUBLE, res->confidence,
          "state", G_TYPE_STRING, state_name (res->state), NULL));
}

static void
draw_result (GstLspfTracker * self, GstVideoFrame * frame,
    const LspfResult * res, gboolean draw_rect, gboolean draw_particles,
    guint argb, gint thickness)
{
  GstLspfDrawColor color;
  gboolean lost = res->state == LSPF_STATE_LOST;

  gst_lspf_draw_color_init (&color, &frame->info, argb);

  if (draw_particles) {
    const LspfParticle *p;
    gint i, n = 0;

    p = lspf_tracker_get_particles (self->tracker, &n);
    for (i = 0; p && i < n; i++) {
      gst_lspf_draw_fill_rect (frame, &color, (gint) floorf (p[i].x) - 1,
          (gint) floorf (p[i].y) - 1, 2, 2);
    }
  }

  if (draw_rect) {
    gst_lspf_draw_box (frame, &color, res->box.x, res->box.y, res->box.width,
        res->box.height, thickness, lost);
  }
}

static GstFlowReturn
gst_lspf_tracker_transform_frame_ip (GstVideoFilter * filter,
    GstVideoFrame * frame)
{
  GstLspfTracker *self = GST_LSPF_TRACKER (filter);
  GstLspfCommand command;
  LspfRect box;
  LspfConfig cfg;
  LspfResult res;
  LspfFrame view;
  gboolean have_cfg = FALSE, new_dsp = FALSE, reacquire, draw_rect;
  gboolean draw_particles;
  GstLspfDsp dsp;
  gboolean just_set = FALSE, post;
  GstLspfPostMessages post_messages;
  guint box_color, lost_color;
  gint thickness, ret;

  if (G_UNLIKELY (!self->tracker))
    return GST_FLOW_OK;

  /* The frame boundary: take what properties, signals and clicks queued. */
  GST_OBJECT_LOCK (self);
  command = self->command;
  box = self->command_box;
  self->command = GST_LSPF_COMMAND_NONE;
  reacquire = self->reacquire;
  self->reacquire = FALSE;
  if (self->config_changed) {
    cfg = self->config;
    have_cfg = TRUE;
    self->config_changed = FALSE;
  }
  if (self->dsp_changed) {
    new_dsp = TRUE;
    self->dsp_changed = FALSE;
  }
  dsp = self->dsp;
  draw_rect = self->draw_rect;
  draw_particles = self->draw_particles;
  box_color = self->box_color;
  lost_color = self->lost_color;
  thickness = self->line_thickness;
  post_messages = self->post_messages;
  GST_OBJECT_UNLOCK (self);

  if (have_cfg && lspf_tracker_configure (self->tracker, &cfg) != LSPF_OK)
    GST_WARNING_OBJECT (self, "configuration refused by the tracker");
  if (new_dsp) {
    /* A table per instance (OpenCL state, caches): make the new one, hand
     * it over, then free the old. */
    LspfDspOps *ops = gst_lspf_dsp_new (GST_OBJECT (self), dsp);
    if (ops) {
      lspf_tracker_set_ops (self->tracker, ops);
      lspf_dsp_free (self->ops);
      self->ops = ops;
      GST_OBJECT_LOCK (self);
      self->dsp_name = ops->name;
      GST_OBJECT_UNLOCK (self);
    }
  }
  if (reacquire)
    lspf_tracker_reacquire (self->tracker);

  if (command == GST_LSPF_COMMAND_CLEAR) {
    GST_DEBUG_OBJECT (self, "target cleared");
    lspf_tracker_reset (self->tracker);
  }

  if (command != GST_LSPF_COMMAND_SET
      && lspf_tracker_get_state (self->tracker) == LSPF_STATE_IDLE) {
    self->posted_state = LSPF_STATE_IDLE;
    return GST_FLOW_OK;
  }

  if (!planes_fit (frame)) {
    /* As the base class does with a buffer too small for its caps: say
     * so, and pass the frame on untouched. */
    GST_ELEMENT_WARNING (self, STREAM, FORMAT, (NULL),
        ("frame %" GST_TIME_FORMAT " has planes outside its memory, "
            "skipping it", GST_TIME_ARGS (GST_BUFFER_PTS (frame->buffer))));
    return GST_FLOW_OK;
  }

  if (!lspf_frame_from_video (&view, frame)) {
    GST_ELEMENT_ERROR (self, STREAM, FORMAT, (NULL),
        ("unusable frame %dx%d %s", GST_VIDEO_FRAME_WIDTH (frame),
            GST_VIDEO_FRAME_HEIGHT (frame),
            gst_video_format_to_string (GST_VIDEO_FRAME_FORMAT (frame))));
    return GST_FLOW_ERROR;
  }

  if (command == GST_LSPF_COMMAND_SET) {
    ret = lspf_tracker_set_target (self->tracker, &view, &box, &res);
    if (ret == LSPF_OK) {
      GST_DEBUG_OBJECT (self, "target %d,%d %dx%d, contrast %.3f",
          res.box.x, res.box.y, res.box.width, res.box.height, res.contrast);
      just_set = TRUE;
      /* Tracked all the same: the scene may brighten, and a user may
       * select again. */
      if (res.contrast < LSPF_LOW_CONTRAST)
        GST_ELEMENT_WARNING (self, STREAM, FAILED,
            ("The selected target can hardly be told from its surroundings"),
            ("target %d,%d %dx%d: its 8 neighbouring boxes match its model "
                "within %.3f of itself (a uniform or dark region; %.2f at "
                "least is good); tracking and the lost state will be "
                "unreliable", res.box.x,
                res.box.y, res.box.width, res.box.height, res.contrast,
                LSPF_LOW_CONTRAST));
    } else {
      GST_WARNING_OBJECT (self, "target %d,%d %dx%d refused: %s", box.x,
          box.y, box.width, box.height, lspf_error_string (ret));
    }
  }

  if (!just_set) {
    ret = lspf_tracker_update (self->tracker, &view, &res);
    if (ret == LSPF_ERROR_NO_TARGET) {
      self->posted_state = LSPF_STATE_IDLE;
      return GST_FLOW_OK;
    } else if (ret != LSPF_OK) {
      GST_ELEMENT_ERROR (self, STREAM, FAILED, (NULL),
          ("tracker update failed: %s", lspf_error_string (ret)));
      return GST_FLOW_ERROR;
    }
  }

  GST_LOG_OBJECT (self, "%s %d,%d %dx%d confidence %.3f",
      state_name (res.state), res.box.x, res.box.y, res.box.width,
      res.box.height, res.confidence);

  post = post_messages == GST_LSPF_POST_MESSAGES_EVERY_FRAME ||
      (post_messages == GST_LSPF_POST_MESSAGES_STATE_CHANGE &&
      (just_set || res.state != self->posted_state));
  if (post)
    post_result (self, frame->buffer, &res);
  self->posted_state = res.state;

  add_meta (self, frame->buffer, &res);

  /* Mapped read-only in passthrough: then nothing is drawn. */
  if ((draw_rect || draw_particles) && (frame->map[0].flags & GST_MAP_WRITE))
    draw_result (self, frame, &res, draw_rect, draw_particles,
        res.state == LSPF_STATE_LOST ? lost_color : box_color, thickness);

  return GST_FLOW_OK;
}

/* ---- properties ---- */

/* Call with the object lock held.  Takes @cfg when the core accepts it;
 * else warns and keeps the previous value. */
static void
try_config (GstLspfTracker * self, const LspfConfig * cfg, GParamSpec * pspec)
{
  const char *why = NULL;

  if (lspf_config_validate (cfg, &why) != LSPF_OK) {
    GST_WARNING_OBJECT (self, "%s: invalid setting (%s), keeping the "
        "previous value", pspec->name, why ? why : "out of range");
    return;
  }
  self->config = *cfg;
  self->config_changed = TRUE;
}

static void
gst_lspf_tracker_set_property (GObject * object, guint prop_id,
    const GValue * value, GParamSpec * pspec)
{
  GstLspfTracker *self = GST_LSPF_TRACKER (object);
  LspfConfig cfg;
  gboolean is_config = TRUE;

  GST_OBJECT_LOCK (self);
  cfg = self->config;

  switch (prop_id) {
    case PROP_NUM_PARTICLES:
      cfg.n_particles = g_value_get_int (value);
      break;
    case PROP_DISTANCE:
      cfg.measure = (LspfMeasure) g_value_get_enum (value);
      break;
    case PROP_RESAMPLING:
      cfg.resampling = (LspfResampling) g_value_get_enum (value);
      break;
    case PROP_LOCAL_SEARCH:
      cfg.local_search = g_value_get_boolean (value);
      break;
    case PROP_SEED:
      cfg.seed = g_value_get_uint64 (value);
      break;
    case PROP_SPREAD:
      cfg.sigma_pos = g_value_get_double (value);
      break;
    case PROP_VELOCITY_GAIN:
      cfg.velocity_gain = g_value_get_double (value);
      break;
    case PROP_SCALE_SPREAD:
      cfg.sigma_scale = g_value_get_double (value);
      break;
    case PROP_SCALE_MIN:
      cfg.scale_min = g_value_get_double (value);
      break;
    case PROP_SCALE_MAX:
      cfg.scale_max = g_value_get_double (value);
      break;
    case PROP_H_BINS:
      cfg.binning.h_bins = g_value_get_int (value);
      break;
    case PROP_S_BINS:
      cfg.binning.s_bins = g_value_get_int (value);
      break;
    case PROP_V_BINS:
      cfg.binning.v_bins = g_value_get_int (value);
      break;
    case PROP_S_MIN:
      cfg.binning.s_min = g_value_get_int (value);
      break;
    case PROP_V_MIN:
      cfg.binning.v_min = g_value_get_int (value);
      break;
    case PROP_GRID_COLS:
      cfg.grid_cols = g_value_get_int (value);
      break;
    case PROP_GRID_ROWS:
      cfg.grid_rows = g_value_get_int (value);
      break;
    case PROP_EDGE_WEIGHT:
      cfg.grad_weight = g_value_get_double (value);
      break;
    case PROP_EDGE_BINS:
      cfg.grad_bins = g_value_get_int (value);
      break;
    case PROP_EDGE_MIN:
      cfg.grad_min = g_value_get_int (value);
      break;
    case PROP_SEARCH_STEP:
      cfg.ls_step = g_value_get_int (value);
      break;
    case PROP_SEARCH_MAX_ITERATIONS:
      cfg.ls_max_iter = g_value_get_int (value);
      break;
    case PROP_LIKELIHOOD_LAMBDA:
      cfg.lambda = g_value_get_double (value);
      break;
    case PROP_LOST_THRESHOLD:
      cfg.lost_threshold = g_value_get_double (value);
      break;
    case PROP_REACQUIRE_THRESHOLD:
      cfg.reacquire_threshold = g_value_get_double (value);
      break;
    case PROP_LOST_SPREAD:
      cfg.lost_spread = g_value_get_double (value);
      break;
    case PROP_BACKGROUND_WEIGHT:
      cfg.background_weight = g_value_get_double (value);
      break;
    case PROP_BACKGROUND_LEVEL:
      cfg.background_level = g_value_get_double (value);
      break;
    case PROP_DISTRACTORS:
      cfg.distractors = g_value_get_int (value);
      break;
    case PROP_MODEL_UPDATE:
      cfg.model_update = g_value_get_double (value);
      break;
    case PROP_ESTIMATE:
      cfg.estimate = (LspfEstimate) g_value_get_enum (value);
      break;
    default:
      is_config = FALSE;
      break;
  }

  if (is_config) {
    try_config (self, &cfg, pspec);
    GST_OBJECT_UNLOCK (self);
    return;
  }

  switch (prop_id) {
    case PROP_OBJECT_INITIAL_X:
      self->initial.x = g_value_get_int (value);
      break;
    case PROP_OBJECT_INITIAL_Y:
      self->initial.y = g_value_get_int (value);
      break;
    case PROP_OBJECT_INITIAL_WIDTH:
      self->initial.width = g_value_get_int (value);
      break;
    case PROP_OBJECT_INITIAL_HEIGHT:
      self->initial.height = g_value_get_int (value);
      break;
    case PROP_TEMPLATE_WIDTH:
      self->template_width = g_value_get_int (value);
      break;
    case PROP_TEMPLATE_HEIGHT:
      self->template_height = g_value_get_int (value);
      break;
    case PROP_DSP:
      self->dsp = g_value_get_enum (value);
      /* What it will be until the streaming thread makes the table. */
      self->dsp_name = gst_lspf_dsp_predict (self->dsp);
      self->dsp_changed = TRUE;
      break;
    case PROP_DRAW_RECT:
      self->draw_rect = g_value_get_boolean (value);
      break;
    case PROP_DRAW_PARTICLES:
      self->draw_particles = g_value_get_boolean (value);
      break;
    case PROP_POST_MESSAGES:
      self->post_messages = g_value_get_enum (value);
      break;
    case PROP_BOX_COLOR:
      self->box_color = g_value_get_uint (value);
      break;
    case PROP_LOST_COLOR:
      self->lost_color = g_value_get_uint (value);
      break;
    case PROP_LINE_THICKNESS:
      self->line_thickness = g_value_get_int (value);
      break;
    default:
      G_OBJECT_WARN_INVALID_PROPERTY_ID (object, prop_id, pspec);
      break;
  }

  /* A complete box (re)targets from the next frame. */
  if (prop_id >= PROP_OBJECT_INITIAL_X && prop_id <= PROP_OBJECT_INITIAL_HEIGHT
      && self->initial.width > 0 && self->initial.height > 0)
    queue_command (self, GST_LSPF_COMMAND_SET, &self->initial);

  GST_OBJECT_UNLOCK (self);
}

static void
gst_lspf_tracker_get_property (GObject * object, guint prop_id,
    GValue * value, GParamSpec * pspec)
{
  GstLspfTracker *self = GST_LSPF_TRACKER (object);
  const LspfConfig *cfg = &self->config;

  GST_OBJECT_LOCK (self);
  switch (prop_id) {
    case PROP_OBJECT_INITIAL_X:
      g_value_set_int (value, self->initial.x);
      break;
    case PROP_OBJECT_INITIAL_Y:
      g_value_set_int (value, self->initial.y);
      break;
    case PROP_OBJECT_INITIAL_WIDTH:
      g_value_set_int (value, self->initial.width);
      break;
    case PROP_OBJECT_INITIAL_HEIGHT:
      g_value_set_int (value, self->initial.height);
      break;
    case PROP_TEMPLATE_WIDTH:
      g_value_set_int (value, self->template_width);
      break;
    case PROP_TEMPLATE_HEIGHT:
      g_value_set_int (value, self->template_height);
      break;
    case PROP_NUM_PARTICLES:
      g_value_set_int (value, cfg->n_particles);
      break;
    case PROP_DISTANCE:
      g_value_set_enum (value, cfg->measure);
      break;
    case PROP_RESAMPLING:
      g_value_set_enum (value, cfg->resampling);
      break;
    case PROP_LOCAL_SEARCH:
      g_value_set_boolean (value, cfg->local_search);
      break;
    case PROP_DSP:
      g_value_set_enum (value, self->dsp);
      break;
    case PROP_DSP_IN_USE:
      g_value_set_string (value, self->dsp_name);
      break;
    case PROP_DRAW_RECT:
      g_value_set_boolean (value, self->draw_rect);
      break;
    case PROP_DRAW_PARTICLES:
      g_value_set_boolean (value, self->draw_particles);
      break;
    case PROP_SEED:
      g_value_set_uint64 (value, cfg->seed);
      break;
    case PROP_SPREAD:
      g_value_set_double (value, cfg->sigma_pos);
      break;
    case PROP_VELOCITY_GAIN:
      g_value_set_double (value, cfg->velocity_gain);
      break;
    case PROP_SCALE_SPREAD:
      g_value_set_double (value, cfg->sigma_scale);
      break;
    case PROP_SCALE_MIN:
      g_value_set_double (value, cfg->scale_min);
      break;
    case PROP_SCALE_MAX:
      g_value_set_double (value, cfg->scale_max);
      break;
    case PROP_H_BINS:
      g_value_set_int (value, cfg->binning.h_bins);
      break;
    case PROP_S_BINS:
      g_value_set_int (value, cfg->binning.s_bins);
      break;
    case PROP_V_BINS:
      g_value_set_int (value, cfg->binning.v_bins);
      break;
    case PROP_S_MIN:
      g_value_set_int (value, cfg->binning.s_min);
      break;
    case PROP_V_MIN:
      g_value_set_int (value, cfg->binning.v_min);
      break;
    case PROP_GRID_COLS:
      g_value_set_int (value, cfg->grid_cols);
      break;
    case PROP_GRID_ROWS:
      g_value_set_int (value, cfg->grid_rows);
      break;
    case PROP_EDGE_WEIGHT:
      g_value_set_double (value, cfg->grad_weight);
      break;
    case PROP_EDGE_BINS:
      g_value_set_int (value, cfg->grad_bins);
      break;
    case PROP_EDGE_MIN:
      g_value_set_int (value, cfg->grad_min);
      break;
    case PROP_SEARCH_STEP:
      g_value_set_int (value, cfg->ls_step);
      break;
    case PROP_SEARCH_MAX_ITERATIONS:
      g_value_set_int (value, cfg->ls_max_iter);
      break;
    case PROP_LIKELIHOOD_LAMBDA:
      g_value_set_double (value, cfg->lambda);
      break;
    case PROP_LOST_THRESHOLD:
      g_value_set_double (value, cfg->lost_threshold);
      break;
    case PROP_REACQUIRE_THRESHOLD:
      g_value_set_double (value, cfg->reacquire_threshold);
      break;
    case PROP_LOST_SPREAD:
      g_value_set_double (value, cfg->lost_spread);
      break;
    case PROP_BACKGROUND_WEIGHT:
      g_value_set_double (value, cfg->background_weight);
      break;
    case PROP_BACKGROUND_LEVEL:
      g_value_set_double (value, cfg->background_level);
      break;
    case PROP_DISTRACTORS:
      g_value_set_int (value, cfg->distractors);
      break;
    case PROP_MODEL_UPDATE:
      g_value_set_double (value, cfg->model_update);
      break;
    case PROP_ESTIMATE:
      g_value_set_enum (value, cfg->estimate);
      break;
    case PROP_POST_MESSAGES:
      g_value_set_enum (value, self->post_messages);
      break;
    case PROP_BOX_COLOR:
      g_value_set_uint (value, self->box_color);
      break;
    case PROP_LOST_COLOR:
      g_value_set_uint (value, self->lost_color);
      break;
    case PROP_LINE_THICKNESS:
      g_value_set_int (value, self->line_thickness);
      break;
    default:
      G_OBJECT_WARN_INVALID_PROPERTY_ID (object, prop_id, pspec);
      break;
  }
  GST_OBJECT_UNLOCK (self);
}

/* ---- class ---- */

#define PROP_FLAGS (G_PARAM_READWRITE | GST_PARAM_MUTABLE_PLAYING | \
    G_PARAM_STATIC_STRINGS)

static void
install_int (GObjectClass * klass, guint id, const gchar * name,
    const gchar * nick, const gchar * blurb, gint min, gint max, gint def)
{
  g_object_class_install_property (klass, id, g_param_spec_int (name, nick,
          blurb, min, max, def, PROP_FLAGS));
}

static void
install_double (GObjectClass * klass, guint id, const gchar * name,
    const gchar * nick, const gchar * blurb, gdouble min, gdouble max,
    gdouble def)
{
  g_object_class_install_property (klass, id, g_param_spec_double (name, nick,
          blurb, min, max, def, PROP_FLAGS));
}

static void
gst_lspf_tracker_finalize (GObject * object)
{
  GstLspfTracker *self = GST_LSPF_TRACKER (object);

  g_clear_pointer (&self->tracker, lspf_tracker_free);
  g_clear_pointer (&self->ops, lspf_dsp_free);
  G_OBJECT_CLASS (parent_class)->finalize (object);
}

static void
gst_lspf_tracker_class_init (GstLspfTrackerClass * klass)
{
  GObjectClass *gobject_class = G_OBJECT_CLASS (klass);
  GstElementClass *element_class = GST_ELEMENT_CLASS (klass);
  GstBaseTransformClass *trans_class = GST_BASE_TRANSFORM_CLASS (klass);
  GstVideoFilterClass *filter_class = GST_VIDEO_FILTER_CLASS (klass);
  LspfConfig d;

  GST_DEBUG_CATEGORY_INIT (gst_lspf_tracker_debug, "lspftracker", 0,
      "Local-search particle filter tracker");

  /* The core's defaults are the element's. */
  lspf_config_init (&d);

  gobject_class->set_property = gst_lspf_tracker_set_property;
  gobject_class->get_property = gst_lspf_tracker_get_property;
  gobject_class->finalize = gst_lspf_tracker_finalize;

  /**
   * GstLspfTracker:object-initial-x:
   *
   * Left edge of the box to track, in frame pixels.  The box is tracked
   * from the next frame once object-initial-width and
   * object-initial-height are both greater than 0; setting any of the four
   * while playing re-targets, and every start tracks it anew.
   */
  install_int (gobject_class, PROP_OBJECT_INITIAL_X, "object-initial-x",
      "Initial X", "Left edge of the box to track, in pixels",
      0, G_MAXINT, 0);
  /**
   * GstLspfTracker:object-initial-y:
   *
   * Top edge of the box to track, in frame pixels.
   */
  install_int (gobject_class, PROP_OBJECT_INITIAL_Y, "object-initial-y",
      "Initial Y", "Top edge of the box to track, in pixels",
      0, G_MAXINT, 0);
  /**
   * GstLspfTracker:object-initial-width:
   *
   * Width of the box to track; 0 for no box.
   */
  install_int (gobject_class, PROP_OBJECT_INITIAL_WIDTH,
      "object-initial-width", "Initial width",
      "Width of the box to track, in pixels (0: none)", 0, G_MAXINT, 0);
  /**
   * GstLspfTracker:object-initial-height:
   *
   * Height of the box to track; 0 for no box.
   */
  install_int (gobject_class, PROP_OBJECT_INITIAL_HEIGHT,
      "object-initial-height", "Initial height",
      "Height of the box to track, in pixels (0: none)", 0, G_MAXINT, 0);
  /**
   * GstLspfTracker:template-width:
   *
   * Width of the box that a click selects, centred on the click.
   */
  install_int (gobject_class, PROP_TEMPLATE_WIDTH, "template-width",
      "Template width", "Width of the box a click selects, in pixels",
      1, G_MAXINT, DEFAULT_TEMPLATE_WIDTH);
  /**
   * GstLspfTracker:template-height:
   *
   * Height of the box that a click selects, centred on the click.
   */
  install_int (gobject_class, PROP_TEMPLATE_HEIGHT, "template-height",
      "Template height", "Height of the box a click selects, in pixels",
      1, G_MAXINT, DEFAULT_TEMPLATE_HEIGHT);
  /**
   * GstLspfTracker:num-particles:
   *
   * Particles spread per frame.  More are slower and steadier.
   */
  install_int (gobject_class, PROP_NUM_PARTICLES, "num-particles",
      "Particles", "Particles per frame", 1, LSPF_MAX_PARTICLES,
      d.n_particles);
  /**
   * GstLspfTracker:distance:
   *
   * How the colour histograms of particle and target are compared.
   */
  g_object_class_install_property (gobject_class, PROP_DISTANCE,
      g_param_spec_enum ("distance", "Distance",
          "Histogram comparison", GST_TYPE_LSPF_DISTANCE, d.measure,
          PROP_FLAGS));
  /**
   * GstLspfTracker:resampling:
   *
   * How the particles of the next frame are drawn from this frame's.
   */
  g_object_class_install_property (gobject_class, PROP_RESAMPLING,
      g_param_spec_enum ("resampling", "Resampling",
          "Resampling scheme", GST_TYPE_LSPF_RESAMPLING, d.resampling,
          PROP_FLAGS));
  /**
   * GstLspfTracker:local-search:
   *
   * Refine the best particle by hill climbing over its neighbours (the
   * "local search" of LSPF); off, it is a plain particle filter.
   */
  g_object_class_install_property (gobject_class, PROP_LOCAL_SEARCH,
      g_param_spec_boolean ("local-search", "Local search",
          "Refine the best particle by hill climbing", d.local_search,
          PROP_FLAGS));
  /**
   * GstLspfTracker:dsp:
   *
   * Which kernel implementation converts to HSV, counts the histograms
   * and compares them (what the paper put on the DSP): none (the
   * reference), simd, opencl, or auto, the best available.  A path this
   * machine lacks falls back with a warning; #GstLspfTracker:dsp-in-use
   * says what is used.  Every path gives the same boxes.
   */
  g_object_class_install_property (gobject_class, PROP_DSP,
      g_param_spec_enum ("dsp", "DSP", "Kernel implementation",
          GST_TYPE_LSPF_DSP, DEFAULT_DSP, PROP_FLAGS));
  /**
   * GstLspfTracker:dsp-in-use:
   *
   * The name of the kernel implementation that #GstLspfTracker:dsp
   * resolves to on this machine after any fallback: "none", "simd",
   * "opencl" (or "opencl-float" on a device without double precision).
   */
  g_object_class_install_property (gobject_class, PROP_DSP_IN_USE,
      g_param_spec_string ("dsp-in-use", "DSP in use",
          "Kernel implementation in use", "none",
          G_PARAM_READABLE | G_PARAM_STATIC_STRINGS));
  /**
   * GstLspfTracker:draw-rect:
   *
   * Draw the box into the frames.
   */
  g_object_class_install_property (gobject_class, PROP_DRAW_RECT,
      g_param_spec_boolean ("draw-rect", "Draw rectangle",
          "Draw the tracked box into the frames", DEFAULT_DRAW_RECT,
          PROP_FLAGS));
  /**
   * GstLspfTracker:draw-particles:
   *
   * Draw each particle's centre as a dot.
   */
  g_object_class_install_property (gobject_class, PROP_DRAW_PARTICLES,
      g_param_spec_boolean ("draw-particles", "Draw particles",
          "Draw the particles' centres as dots", DEFAULT_DRAW_PARTICLES,
          PROP_FLAGS));
  /**
   * GstLspfTracker:seed:
   *
   * Random seed: the same frames, settings and seed give the same boxes.
   */
  g_object_class_install_property (gobject_class, PROP_SEED,
      g_param_spec_uint64 ("seed", "Seed", "Random seed", 0, G_MAXUINT64,
          d.seed, PROP_FLAGS));
  /**
   * GstLspfTracker:spread:
   *
   * Standard deviation of the particles' random walk, in pixels per frame.
   */
  install_double (gobject_class, PROP_SPREAD, "spread", "Spread",
      "Standard deviation of the particles' random walk, pixels per frame",
      0.0, 10000.0, d.sigma_pos);
  /**
   * GstLspfTracker:velocity-gain:
   *
   * Share of the estimate's last displacement added to each particle's
   * prediction; 0 is a pure random walk.
   */
  install_double (gobject_class, PROP_VELOCITY_GAIN, "velocity-gain",
      "Velocity gain", "Share of the last displacement added to the "
      "prediction (0: random walk)", 0.0, 1.0, d.velocity_gain);
  /**
   * GstLspfTracker:scale-spread:
   *
   * Standard deviation of the random walk of the log of the box scale, per
   * frame; 0 keeps the box at the target's size.
   */
  install_double (gobject_class, PROP_SCALE_SPREAD, "scale-spread",
      "Scale spread", "Standard deviation of the log scale's random walk "
      "(0: fixed size)", 0.0, 1.0, d.sigma_scale);
  /**
   * GstLspfTracker:scale-min:
   *
   * Smallest box scale, relative to the target's size.
   */
  install_double (gobject_class, PROP_SCALE_MIN, "scale-min", "Scale min",
      "Smallest scale relative to the target", 0.01, 1.0, d.scale_min);
  /**
   * GstLspfTracker:scale-max:
   *
   * Largest box scale, relative to the target's size.
   */
  install_double (gobject_class, PROP_SCALE_MAX, "scale-max", "Scale max",
      "Largest scale relative to the target", 1.0, 100.0, d.scale_max);
  /**
   * GstLspfTracker:h-bins:
   *
   * Hue bins of the colour histogram.  h-bins * s-bins + v-bins may not
   * exceed 256: a setting that would is refused with a warning.
   */
  install_int (gobject_class, PROP_H_BINS, "h-bins", "Hue bins",
      "Hue bins (h-bins * s-bins + v-bins <= 256)", 1, 32,
      d.binning.h_bins);
  /**
   * GstLspfTracker:s-bins:
   *
   * Saturation bins of the colour histogram.
   */
  install_int (gobject_class, PROP_S_BINS, "s-bins", "Saturation bins",
      "Saturation bins (h-bins * s-bins + v-bins <= 256)", 1, 16,
      d.binning.s_bins);
  /**
   * GstLspfTracker:v-bins:
   *
   * Value bins, for grey and dark pixels.
   */
  install_int (gobject_class, PROP_V_BINS, "v-bins", "Value bins",
      "Value bins for grey and dark pixels", 1, 16, d.binning.v_bins);
  /**
   * GstLspfTracker:s-min:
   *
   * Pixels with a saturation below this have no reliable hue and go to a
   * value bin.
   */
  install_int (gobject_class, PROP_S_MIN, "s-min", "Saturation minimum",
      "Below this saturation a pixel counts as grey", 0, 255,
      d.binning.s_min);
  /**
   * GstLspfTracker:v-min:
   *
   * Pixels with a value below this have no reliable hue and go to a value
   * bin.
   */
  install_int (gobject_class, PROP_V_MIN, "v-min", "Value minimum",
      "Below this value a pixel counts as dark", 0, 255, d.binning.v_min);
  /**
   * GstLspfTracker:grid-cols:
   *
   * Columns of the grid of cells the box is split into, each cell with its
   * own histogram, so that where the colours are counts too.
   */
  install_int (gobject_class, PROP_GRID_COLS, "grid-cols", "Grid columns",
      "Columns of cells with their own histogram", 1, 8, d.grid_cols);
  /**
   * GstLspfTracker:grid-rows:
   *
   * Rows of the grid of cells the box is split into.
   */
  install_int (gobject_class, PROP_GRID_ROWS, "grid-rows", "Grid rows",
      "Rows of cells with their own histogram", 1, 8, d.grid_rows);
  /**
   * GstLspfTracker:edge-weight:
   *
   * Share of the edge-orientation histogram match in each cell's score,
   * beside the colour match: edges tell a grey target from a grey
   * background.  0 scores colour only, as the paper does.
   *
   * Since: 0.1
   */
  install_double (gobject_class, PROP_EDGE_WEIGHT, "edge-weight",
      "Edge weight", "Share of the edge-orientation match in the score "
      "(0: colour only)", 0.0, 1.0, d.grad_weight);
  /**
   * GstLspfTracker:edge-bins:
   *
   * Orientation bins of the edge histogram (plus one bin for flat pixels).
   */
  install_int (gobject_class, PROP_EDGE_BINS, "edge-bins", "Edge bins",
      "Orientation bins of the edge histogram", 1, LSPF_MAX_ORIENT,
      d.grad_bins);
  /**
   * GstLspfTracker:edge-min:
   *
   * Luma gradient (|dx| + |dy| of central differences) below which a pixel
   * counts as flat rather than as an edge.
   */
  install_int (gobject_class, PROP_EDGE_MIN, "edge-min", "Edge minimum",
      "Gradient below which a pixel is flat", 0, 1020, d.grad_min);
  /**
   * GstLspfTracker:search-step:
   *
   * Distance in pixels from a box to the neighbours the local search tries.
   */
  install_int (gobject_class, PROP_SEARCH_STEP, "search-step",
      "Search step", "Local search step, in pixels", 1, 64, d.ls_step);
  /**
   * GstLspfTracker:search-max-iterations:
   *
   * Most moves of the local search per frame.
   */
  install_int (gobject_class, PROP_SEARCH_MAX_ITERATIONS,
      "search-max-iterations", "Search iterations",
      "Most local search moves per frame", 0, 1000, d.ls_max_iter);
  /**
   * GstLspfTracker:likelihood-lambda:
   *
   * Sharpness of the particle weights: weight = exp (-lambda * (1 - score)).
   */
  install_double (gobject_class, PROP_LIKELIHOOD_LAMBDA,
      "likelihood-lambda", "Likelihood lambda",
      "Particle weight = exp (-lambda * (1 - score))", 0.0, 1000.0,
      d.lambda);
  /**
   * GstLspfTracker:lost-threshold:
   *
   * Confidence below which the target counts as lost and is searched for
   * in the whole frame.
   */
  install_double (gobject_class, PROP_LOST_THRESHOLD, "lost-threshold",
      "Lost threshold", "Confidence below which the target is lost",
      0.0, 1.0, d.lost_threshold);
  /**
   * GstLspfTracker:reacquire-threshold:
   *
   * Confidence at or above which a lost target is found again (values
   * below lost-threshold act as it).  The candidate must also stand out
   * that much from the boxes around it.
   */
  install_double (gobject_class, PROP_REACQUIRE_THRESHOLD,
      "reacquire-threshold", "Reacquire threshold",
      "Confidence at which a lost target is found again", 0.0, 1.0,
      d.reacquire_threshold);
  /**
   * GstLspfTracker:lost-spread:
   *
   * Weighted spread of the particles, in target sizes, at which the
   * confidence falls to 0.5: a target in view gathers the weights within
   * a fraction of its size, while background that matches about as well
   * everywhere (a grey car's road) leaves them spread out.  0 judges by
   * the match score alone.
   */
  install_double (gobject_class, PROP_LOST_SPREAD, "lost-spread",
      "Lost spread", "Spread of the particle weights, in target sizes, at "
      "which the confidence is 0.5 (0: score only)", 0.0, 100.0,
      d.lost_spread);
  /**
   * GstLspfTracker:background-weight:
   *
   * Exponent of the weights of the colour bins in the target's model:
   * colours that the ring around the target shares at selection count
   * less (background-weighted histograms).  0 weighs every bin alike.
   * Boxes follow a target that fills little of its box better (a bag on
   * the ground); it applies only where the box holds much background
   * (#GstLspfTracker:background-level), because elsewhere it makes a
   * target's absence harder to tell (docs/accuracy.md).
   */
  install_double (gobject_class, PROP_BACKGROUND_WEIGHT, "background-weight",
      "Background weight", "Exponent by which colours of the target's "
      "surroundings count less in its model (0: off)", 0.0, 4.0,
      d.background_weight);
  /**
   * GstLspfTracker:background-level:
   *
   * Background weighting applies only where the 8 boxes around the
   * target match its plain colour model at least this well at selection:
   * a box that holds much background (0.73 on a bag on the ground, 0.56
   * to 0.60 on targets that fill their box).  0 weighs always.
   */
  install_double (gobject_class, PROP_BACKGROUND_LEVEL, "background-level",
      "Background level", "Background weighting only where the "
      "surroundings match the plain model at least this well (0: always)",
      0.0, 1.0, d.background_level);
  /**
   * GstLspfTracker:distractors:
   *
   * How many look-alikes to remember.  When the target is lost after a
   * steady track, the box is on whatever drew it off the target (a dark
   * stump beside a panda); that place is remembered with its own model
   * while it looks as it did, and a box there that matches it better than
   * the target scores lower by the difference, so that the tracker neither
   * stays on it nor takes it again.  0 remembers none.  It finds panda
   * again past a stump that looks like it, but a target that stops where
   * it was wrongly lost is held down until it moves (docs/accuracy.md).
   */
  install_int (gobject_class, PROP_DISTRACTORS, "distractors",
      "Distractors", "Look-alike places to remember where the target was "
      "lost (0: none)", 0, LSPF_MAX_DISTRACTORS, d.distractors);
  /**
   * GstLspfTracker:model-update:
   *
   * Rate at which the target's model learns the boxes tracked
   * confidently: the boxes are placed by half the first model and half
   * this running average, while the confidence and the lost state stay
   * the first model's, so that the model cannot drift onto background.
   * It follows a changing target better (mean success AUC 0.447 -> 0.463
   * at 0.05 on docs/accuracy.md's sequences) but says "lost" more often
   * on a target that no longer looks as it did when selected; 0 keeps
   * the first model.
   */
  install_double (gobject_class, PROP_MODEL_UPDATE, "model-update",
      "Model update", "Rate at which the target model follows the box "
      "(0: fixed)", 0.0, 1.0, d.model_update);
  /**
   * GstLspfTracker:estimate:
   *
   * What the reported box is.
   */
  g_object_class_install_property (gobject_class, PROP_ESTIMATE,
      g_param_spec_enum ("estimate", "Estimate", "What the reported box is",
          GST_TYPE_LSPF_ESTIMATE, d.estimate, PROP_FLAGS));
  /**
   * GstLspfTracker:post-messages:
   *
   * When to post the `lspftracker` element message.
   */
  g_object_class_install_property (gobject_class, PROP_POST_MESSAGES,
      g_param_spec_enum ("post-messages", "Post messages",
          "When to post lspftracker element messages",
          GST_TYPE_LSPF_POST_MESSAGES, DEFAULT_POST_MESSAGES, PROP_FLAGS));
  /**
   * GstLspfTracker:box-color:
   *
   * Colour of the box while tracking, as 0xAARRGGBB.  Alpha is written to
   * formats that have an alpha channel, not blended.
   */
  g_object_class_install_property (gobject_class, PROP_BOX_COLOR,
      g_param_spec_uint ("box-color", "Box color",
          "Colour of the box while tracking (0xAARRGGBB)", 0, G_MAXUINT32,
          DEFAULT_BOX_COLOR, PROP_FLAGS));
  /**
   * GstLspfTracker:lost-color:
   *
   * Colour of the box, drawn dashed, while the target is lost
   * (0xAARRGGBB).
   */
  g_object_class_install_property (gobject_class, PROP_LOST_COLOR,
      g_param_spec_uint ("lost-color", "Lost color",
          "Colour of the dashed box while the target is lost (0xAARRGGBB)",
          0, G_MAXUINT32, DEFAULT_LOST_COLOR, PROP_FLAGS));
  /**
   * GstLspfTracker:line-thickness:
   *
   * Width of the box's lines in pixels, drawn inside the box.
   */
  install_int (gobject_class, PROP_LINE_THICKNESS, "line-thickness",
      "Line thickness", "Width of the box's lines, in pixels", 1, 100,
      DEFAULT_LINE_THICKNESS);

  /**
   * GstLspfTracker::set-target:
   * @tracker: the element
   * @x: left edge, in frame pixels
   * @y: top edge, in frame pixels
   * @width: width; 0 or less: the template box centred on (@x, @y)
   * @height: height; 0 or less: the template box centred on (@x, @y)
   *
   * Tracks the box from the next frame.
   */
  gst_lspf_tracker_signals[SIGNAL_SET_TARGET] =
      g_signal_new_class_handler ("set-target", G_TYPE_FROM_CLASS (klass),
      G_SIGNAL_RUN_LAST | G_SIGNAL_ACTION,
      G_CALLBACK (gst_lspf_tracker_set_target_action), NULL, NULL, NULL,
      G_TYPE_NONE, 4, G_TYPE_INT, G_TYPE_INT, G_TYPE_INT, G_TYPE_INT);
  /**
   * GstLspfTracker::clear-target:
   * @tracker: the element
   *
   * Stops tracking from the next frame.
   */
  gst_lspf_tracker_signals[SIGNAL_CLEAR_TARGET] =
      g_signal_new_class_handler ("clear-target", G_TYPE_FROM_CLASS (klass),
      G_SIGNAL_RUN_LAST | G_SIGNAL_ACTION,
      G_CALLBACK (gst_lspf_tracker_clear_target_action), NULL, NULL, NULL,
      G_TYPE_NONE, 0);

  gst_element_class_set_static_metadata (element_class,
      "Local-search particle filter tracker", "Filter/Analyzer/Video",
      "Tracks an object chosen by click or properties with a local-search "
      "particle filter", "gst-lspf developers");
  gst_element_class_add_static_pad_template (element_class, &sink_template);
  gst_element_class_add_static_pad_template (element_class, &src_template);

  trans_class->start = GST_DEBUG_FUNCPTR (gst_lspf_tracker_start);
  trans_class->stop = GST_DEBUG_FUNCPTR (gst_lspf_tracker_stop);
  trans_class->src_event = GST_DEBUG_FUNCPTR (gst_lspf_tracker_src_event);
  trans_class->sink_event = GST_DEBUG_FUNCPTR (gst_lspf_tracker_sink_event);
  trans_class->before_transform =
      GST_DEBUG_FUNCPTR (gst_lspf_tracker_before_transform);
  trans_class->prepare_output_buffer =
      GST_DEBUG_FUNCPTR (gst_lspf_tracker_prepare_output_buffer);
  filter_class->set_info = GST_DEBUG_FUNCPTR (gst_lspf_tracker_set_info);
  filter_class->transform_frame_ip =
      GST_DEBUG_FUNCPTR (gst_lspf_tracker_transform_frame_ip);

  gst_type_mark_as_plugin_api (GST_TYPE_LSPF_DISTANCE, 0);
  gst_type_mark_as_plugin_api (GST_TYPE_LSPF_RESAMPLING, 0);
  gst_type_mark_as_plugin_api (GST_TYPE_LSPF_ESTIMATE, 0);
  gst_type_mark_as_plugin_api (GST_TYPE_LSPF_POST_MESSAGES, 0);
  gst_type_mark_as_plugin_api (GST_TYPE_LSPF_DSP, 0);
}

static void
gst_lspf_tracker_init (GstLspfTracker * self)
{
  lspf_config_init (&self->config);
  self->dsp = DEFAULT_DSP;
  self->dsp_name = gst_lspf_dsp_predict (self->dsp);
  self->template_width = DEFAULT_TEMPLATE_WIDTH;
  self->template_height = DEFAULT_TEMPLATE_HEIGHT;
  self->draw_rect = DEFAULT_DRAW_RECT;
  self->draw_particles = DEFAULT_DRAW_PARTICLES;
  self->box_color = DEFAULT_BOX_COLOR;
  self->lost_color = DEFAULT_LOST_COLOR;
  self->line_thickness = DEFAULT_LINE_THICKNESS;
  self->post_messages = DEFAULT_POST_MESSAGES;
  self->posted_state = LSPF_STATE_IDLE;

  /* Until a target is set there is nothing to draw. */
  gst_base_transform_set_passthrough (GST_BASE_TRANSFORM (self), TRUE);
}
