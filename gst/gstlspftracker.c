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

#include <gst/video/navigation.h>
#include <gst/video/gstvideometa.h>

#include "gstlspftracker.h"
#include "gstlspfdraw.h"
#include "gstlspfvideo.h"
#include "gstlspftrackerprops.h"

GST_DEBUG_CATEGORY (gst_lspf_tracker_debug);
#define GST_CAT_DEFAULT gst_lspf_tracker_debug

/* A press and release closer than this are a click, not a drag. */
#define CLICK_DISTANCE 4.0
/* Navigation coordinates are clamped to this, so that boxes built from
 * them fit a gint. */
#define NAV_COORD_MAX (G_MAXINT / 4.0)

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

/* ---- commands ---- */

/* Call with the object lock held.  The last command before a frame wins:
 * a later set replaces an earlier one, a clear cancels it. */
void
gst_lspf_tracker_queue_command (GstLspfTracker * self, GstLspfCommand command,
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
  gst_lspf_tracker_queue_command (self, GST_LSPF_COMMAND_SET, &box);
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
    gst_lspf_tracker_queue_command (self, GST_LSPF_COMMAND_SET, &box);
  }
  GST_OBJECT_UNLOCK (self);
}

static void
gst_lspf_tracker_clear_target_action (GstLspfTracker * self)
{
  GST_OBJECT_LOCK (self);
  gst_lspf_tracker_queue_command (self, GST_LSPF_COMMAND_CLEAR, NULL);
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
    gst_lspf_tracker_queue_command (self, GST_LSPF_COMMAND_CLEAR, NULL);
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
      gst_lspf_tracker_queue_command (self, GST_LSPF_COMMAND_SET, &box);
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
  cfg = self->settings.config;
  dsp = self->settings.dsp;
  self->config_changed = FALSE;
  self->dsp_changed = FALSE;
  /* Each run starts on the box of the properties, unless a command
   * queued before the start says otherwise. */
  if (self->command == GST_LSPF_COMMAND_NONE && self->initial.width > 0
      && self->initial.height > 0)
    gst_lspf_tracker_queue_command (self, GST_LSPF_COMMAND_SET, &self->initial);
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
  GstLspfTracker *self = GST_LSPF_TRACKER (filter);

  /* The tracker keeps its model over a change of size or format and
   * clamps its box to the new frames: only the layout is needed. */
  GST_DEBUG_OBJECT (filter, "caps %" GST_PTR_FORMAT, incaps);
  self->format = gst_lspf_video_format (GST_VIDEO_INFO_FORMAT (in_info));
  if (self->format == LSPF_FORMAT_COUNT) {
    GST_ERROR_OBJECT (self, "unsupported format %s",
        gst_video_format_to_string (GST_VIDEO_INFO_FORMAT (in_info)));
    return FALSE;
  }
  return TRUE;
}

/* ---- per frame ---- */

static void
gst_lspf_tracker_before_transform (GstBaseTransform * trans, GstBuffer * buf)
{
  GstLspfTracker *self = GST_LSPF_TRACKER (trans);
  gboolean draws, set_queued, clear_queued, passthrough;

  GST_OBJECT_LOCK (self);
  draws = self->settings.draw_rect || self->settings.draw_particles;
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
    const LspfResult * res, const GstLspfSettings * s)
{
  GstLspfDrawColor color;
  gboolean lost = res->state == LSPF_STATE_LOST;

  gst_lspf_draw_color_init (&color, &frame->info,
      lost ? s->lost_color : s->box_color);

  if (s->draw_particles) {
    const LspfParticle *p;
    gint i, n = 0;

    p = lspf_tracker_get_particles (self->tracker, &n);
    for (i = 0; p && i < n; i++) {
      gst_lspf_draw_fill_rect (frame, &color, (gint) floorf (p[i].x) - 1,
          (gint) floorf (p[i].y) - 1, 2, 2);
    }
  }

  if (s->draw_rect) {
    gst_lspf_draw_box (frame, &color, res->box.x, res->box.y, res->box.width,
        res->box.height, s->line_thickness, lost);
  }
}

/* The frame boundary: takes what properties, signals and clicks queued,
 * all at once. */
static void
take_settings (GstLspfTracker * self, GstLspfFrameSettings * fs)
{
  GST_OBJECT_LOCK (self);
  fs->settings = self->settings;
  fs->config_changed = self->config_changed;
  fs->dsp_changed = self->dsp_changed;
  fs->command = self->command;
  fs->command_box = self->command_box;
  fs->reacquire = self->reacquire;
  self->config_changed = FALSE;
  self->dsp_changed = FALSE;
  self->command = GST_LSPF_COMMAND_NONE;
  self->reacquire = FALSE;
  GST_OBJECT_UNLOCK (self);
}

/* Gives the tracker what changed: configuration, kernels, reacquisition
 * and a clear. */
static void
apply_settings (GstLspfTracker * self, const GstLspfFrameSettings * fs)
{
  if (fs->config_changed
      && lspf_tracker_configure (self->tracker,
          &fs->settings.config) != LSPF_OK)
    GST_WARNING_OBJECT (self, "configuration refused by the tracker");
  if (fs->dsp_changed) {
    /* A table per instance (OpenCL state, caches): make the new one, hand
     * it over, then free the old. */
    LspfDspOps *ops = gst_lspf_dsp_new (GST_OBJECT (self), fs->settings.dsp);
    if (ops) {
      lspf_tracker_set_ops (self->tracker, ops);
      lspf_dsp_free (self->ops);
      self->ops = ops;
      GST_OBJECT_LOCK (self);
      self->dsp_name = ops->name;
      GST_OBJECT_UNLOCK (self);
    }
  }
  if (fs->reacquire)
    lspf_tracker_reacquire (self->tracker);

  if (fs->command == GST_LSPF_COMMAND_CLEAR) {
    GST_DEBUG_OBJECT (self, "target cleared");
    lspf_tracker_reset (self->tracker);
  }
}

/* Takes @box as the tracker's target on @view; FALSE when refused. */
static gboolean
set_target (GstLspfTracker * self, const LspfFrame * view,
    const LspfRect * box, LspfResult * res)
{
  gint ret = lspf_tracker_set_target (self->tracker, view, box, res);

  if (ret != LSPF_OK) {
    GST_WARNING_OBJECT (self, "target %d,%d %dx%d refused: %s", box->x,
        box->y, box->width, box->height, lspf_error_string (ret));
    return FALSE;
  }
  GST_DEBUG_OBJECT (self, "target %d,%d %dx%d, contrast %.3f",
      res->box.x, res->box.y, res->box.width, res->box.height, res->contrast);
  /* Tracked all the same: the scene may brighten, and a user may select
   * again. */
  if (res->contrast < LSPF_LOW_CONTRAST)
    GST_ELEMENT_WARNING (self, STREAM, FAILED,
        ("The selected target can hardly be told from its surroundings"),
        ("target %d,%d %dx%d: its 8 neighbouring boxes match its model "
            "within %.3f of itself (a uniform or dark region; %.2f at "
            "least is good); tracking and the lost state will be "
            "unreliable", res->box.x,
            res->box.y, res->box.width, res->box.height, res->contrast,
            LSPF_LOW_CONTRAST));
  return TRUE;
}

/* The result of one frame: message, ROI meta and drawing. */
static void
emit_result (GstLspfTracker * self, GstVideoFrame * frame,
    const LspfResult * res, gboolean just_set, const GstLspfSettings * s)
{
  gboolean post;

  GST_LOG_OBJECT (self, "%s %d,%d %dx%d confidence %.3f",
      state_name (res->state), res->box.x, res->box.y, res->box.width,
      res->box.height, res->confidence);

  post = s->post_messages == GST_LSPF_POST_MESSAGES_EVERY_FRAME ||
      (s->post_messages == GST_LSPF_POST_MESSAGES_STATE_CHANGE &&
      (just_set || res->state != self->posted_state));
  if (post)
    post_result (self, frame->buffer, res);
  self->posted_state = res->state;

  add_meta (self, frame->buffer, res);

  /* Mapped read-only in passthrough: then nothing is drawn. */
  if ((s->draw_rect || s->draw_particles)
      && (frame->map[0].flags & GST_MAP_WRITE))
    draw_result (self, frame, res, s);
}

/* Runs the tracker on one frame (setting its target first when a set is
 * queued) and emits the result. */
static GstFlowReturn
track_frame (GstLspfTracker * self, const GstLspfFrameSettings * fs,
    const LspfFrame * view, GstVideoFrame * frame)
{
  LspfResult res;
  gboolean just_set = FALSE;
  gint ret;

  if (fs->command == GST_LSPF_COMMAND_SET)
    just_set = set_target (self, view, &fs->command_box, &res);

  if (!just_set) {
    ret = lspf_tracker_update (self->tracker, view, &res);
    if (ret == LSPF_ERROR_NO_TARGET) {
      self->posted_state = LSPF_STATE_IDLE;
      return GST_FLOW_OK;
    } else if (ret != LSPF_OK) {
      GST_ELEMENT_ERROR (self, STREAM, FAILED, (NULL),
          ("tracker update failed: %s", lspf_error_string (ret)));
      return GST_FLOW_ERROR;
    }
  }

  emit_result (self, frame, &res, just_set, &fs->settings);
  return GST_FLOW_OK;
}

static GstFlowReturn
gst_lspf_tracker_transform_frame_ip (GstVideoFilter * filter,
    GstVideoFrame * frame)
{
  GstLspfTracker *self = GST_LSPF_TRACKER (filter);
  GstLspfFrameSettings fs;
  LspfFrame view;

  if (G_UNLIKELY (!self->tracker))
    return GST_FLOW_OK;

  take_settings (self, &fs);
  apply_settings (self, &fs);

  if (fs.command != GST_LSPF_COMMAND_SET
      && lspf_tracker_get_state (self->tracker) == LSPF_STATE_IDLE) {
    self->posted_state = LSPF_STATE_IDLE;
    return GST_FLOW_OK;
  }

  if (!gst_lspf_video_frame_fits (frame)) {
    /* As the base class does with a buffer too small for its caps: say
     * so, and pass the frame on untouched. */
    GST_ELEMENT_WARNING (self, STREAM, FORMAT, (NULL),
        ("frame %" GST_TIME_FORMAT " has planes outside its memory, "
            "skipping it", GST_TIME_ARGS (GST_BUFFER_PTS (frame->buffer))));
    return GST_FLOW_OK;
  }

  if (!gst_lspf_video_frame_view (&view, self->format, frame)) {
    GST_ELEMENT_ERROR (self, STREAM, FORMAT, (NULL),
        ("unusable frame %dx%d %s", GST_VIDEO_FRAME_WIDTH (frame),
            GST_VIDEO_FRAME_HEIGHT (frame),
            gst_video_format_to_string (GST_VIDEO_FRAME_FORMAT (frame))));
    return GST_FLOW_ERROR;
  }

  return track_frame (self, &fs, &view, frame);
}

/* ---- class ---- */

static void
gst_lspf_tracker_finalize (GObject * object)
{
  GstLspfTracker *self = GST_LSPF_TRACKER (object);

  g_clear_pointer (&self->tracker, lspf_tracker_free);
  g_clear_pointer (&self->ops, lspf_dsp_free);
  G_OBJECT_CLASS (parent_class)->finalize (object);
}

/* The box to track and the box a click selects. */
static void
install_signals (GObjectClass * gobject_class)
{
  /**
   * GstLspfTracker::set-target:
   * @tracker: the element
   * @x: left edge, in frame pixels
   * @y: top edge, in frame pixels
   * @width: width; 0 or less: the template box centred on (@x, @y)
   * @height: height; 0 or less: the template box centred on (@x, @y)
   *
   * Tracks the box from the next frame.
   *
   * Since: 0.1
   */
  gst_lspf_tracker_signals[SIGNAL_SET_TARGET] =
      g_signal_new_class_handler ("set-target",
      G_TYPE_FROM_CLASS (gobject_class), G_SIGNAL_RUN_LAST | G_SIGNAL_ACTION,
      G_CALLBACK (gst_lspf_tracker_set_target_action), NULL, NULL, NULL,
      G_TYPE_NONE, 4, G_TYPE_INT, G_TYPE_INT, G_TYPE_INT, G_TYPE_INT);
  /**
   * GstLspfTracker::clear-target:
   * @tracker: the element
   *
   * Stops tracking from the next frame.
   *
   * Since: 0.1
   */
  gst_lspf_tracker_signals[SIGNAL_CLEAR_TARGET] =
      g_signal_new_class_handler ("clear-target",
      G_TYPE_FROM_CLASS (gobject_class), G_SIGNAL_RUN_LAST | G_SIGNAL_ACTION,
      G_CALLBACK (gst_lspf_tracker_clear_target_action), NULL, NULL, NULL,
      G_TYPE_NONE, 0);
}

static void
gst_lspf_tracker_class_init (GstLspfTrackerClass * klass)
{
  GObjectClass *gobject_class = G_OBJECT_CLASS (klass);
  GstElementClass *element_class = GST_ELEMENT_CLASS (klass);
  GstBaseTransformClass *trans_class = GST_BASE_TRANSFORM_CLASS (klass);
  GstVideoFilterClass *filter_class = GST_VIDEO_FILTER_CLASS (klass);

  GST_DEBUG_CATEGORY_INIT (gst_lspf_tracker_debug, "lspftracker", 0,
      "Local-search particle filter tracker");

  gobject_class->set_property = gst_lspf_tracker_set_property;
  gobject_class->get_property = gst_lspf_tracker_get_property;
  gobject_class->finalize = gst_lspf_tracker_finalize;

  gst_lspf_tracker_install_properties (gobject_class);
  install_signals (gobject_class);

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

}

static void
gst_lspf_tracker_init (GstLspfTracker * self)
{
  lspf_config_init (&self->settings.config);
  self->settings.dsp = DEFAULT_DSP;
  self->dsp_name = gst_lspf_dsp_predict (self->settings.dsp);
  self->template_width = DEFAULT_TEMPLATE_WIDTH;
  self->template_height = DEFAULT_TEMPLATE_HEIGHT;
  self->settings.draw_rect = DEFAULT_DRAW_RECT;
  self->settings.draw_particles = DEFAULT_DRAW_PARTICLES;
  self->settings.box_color = DEFAULT_BOX_COLOR;
  self->settings.lost_color = DEFAULT_LOST_COLOR;
  self->settings.line_thickness = DEFAULT_LINE_THICKNESS;
  self->settings.post_messages = DEFAULT_POST_MESSAGES;
  self->posted_state = LSPF_STATE_IDLE;

  /* Until a target is set there is nothing to draw. */
  gst_base_transform_set_passthrough (GST_BASE_TRANSFORM (self), TRUE);
}
