/* gst-lspf: the lspftracker element
 *
 * SPDX-License-Identifier: LGPL-2.1-or-later
 */
/**
 * SECTION:element-lspftracker
 * @title: lspftracker
 *
 * Tracks one target, or up to #GstLspfTracker:max-targets of them, through
 * a video stream with the local-search particle filter (LSPF): particles
 * spread around the last estimate are weighed by how well their HSV
 * colour histogram matches the target's (and, by default, by a correlation
 * filter's answer: #GstLspfTracker:template-weight), the best one is
 * refined by hill climbing, and the particles are resampled; a scale
 * filter sets the box's size (#GstLspfTracker:scale-rate).  Each target
 * has its own particles, model, state and id (from 1, never reused in a
 * stream).
 *
 * The target is chosen by the object-initial-x, -y, -width and -height
 * properties (at any time: setting them while playing re-targets the
 * first target), by the #GstLspfTracker::set-target action signal, or with
 * the mouse in a video sink window: a left click selects a box of
 * template-width x template-height pixels centred on the point, a left
 * press, drag and release selects the dragged rectangle, a right click
 * stops tracking.  With Shift held a click or drag adds a target
 * (#GstLspfTracker::add-target does so from code) and a right click
 * removes the target under it (#GstLspfTracker::remove-target).  With
 * #GstLspfTracker:roi-meta-input, the #GstVideoRegionOfInterestMeta of an
 * upstream detector start and correct targets.  Navigation events are
 * always passed on upstream.
 *
 * For every frame while a target is set the element attaches one
 * #GstVideoRegionOfInterestMeta per target, its id the target's, of type
 * "object" or the upstream meta's (with a "lspftracker" parameter
 * structure holding `id`, `confidence` and `state`) and, as
 * #GstLspfTracker:post-messages and #GstLspfTracker:message-mode choose,
 * posts an element message named `lspftracker` with the first target's
 * box:
 *
 * - `timestamp`, `stream-time`, `running-time`, `duration` (#guint64):
 *   the frame's times, as facedetect posts them
 * - `x`, `y`, `width`, `height` (#gint): the box, in frame pixels
 * - `confidence` (#gdouble, 0..1)
 * - `state` (#gchararray): "tracking" or "lost"
 * - `targets` (#GValueArray of #GstStructure `target` with `id`, `x`, `y`,
 *   `width`, `height`, `confidence` and `state`): every target
 *
 * With draw-rect the boxes are drawn into the frame (dashed in lost-color
 * when the target is lost; with several targets, each with its id).  When nothing is drawn the element runs in
 * passthrough and only reads the frame.
 *
 * The element is a #GstPreset with one built-in preset, "paper": the
 * tracker of Majumdar et al. (one 8x8x8 HSV histogram of the box, no
 * edges, no template or scale filter), the same properties as the
 * gst-launch line below; `gst_preset_load_preset (GST_PRESET (tracker),
 * "paper")` sets them and no others, with the same effect as setting them
 * one by one (on a tracked target, from the next frame: the colour model
 * is made again, the template and the scale filter stop).
 * Presets an application saves under other names work as for any
 * element.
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
 * |[
 * gst-launch-1.0 v4l2src ! lspftracker max-targets=4 ! videoconvert ! \
 *     autovideosink
 * ]| Several targets: click the first, Shift + click the others, Shift +
 * right click one to drop it.  Each box carries its id.
 * |[
 * gst-launch-1.0 v4l2src ! videoconvert ! lspftracker grid-cols=1 \
 *     grid-rows=1 edge-weight=0 h-bins=8 s-bins=8 v-bins=8 s-min=26 \
 *     template-weight=0 scale-rate=0 global-places=0 sample-rows=0 ! \
 *     videoconvert ! autovideosink
 * ]| The paper's tracker (the "paper" preset).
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
#include "gstlspfpreset.h"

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
  SIGNAL_ADD_TARGET,
  SIGNAL_REMOVE_TARGET,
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
G_DEFINE_TYPE_WITH_CODE (GstLspfTracker, gst_lspf_tracker,
    GST_TYPE_VIDEO_FILTER, G_IMPLEMENT_INTERFACE (GST_TYPE_PRESET,
        gst_lspf_tracker_preset_init));
GST_ELEMENT_REGISTER_DEFINE (lspftracker, "lspftracker", GST_RANK_NONE,
    GST_TYPE_LSPF_TRACKER);

/* ---- commands ---- */

/* Queued commands at most: beyond, new ones are dropped (a flood of
 * clicks or signals while no frame comes must not grow memory). */
#define COMMANDS_MAX 256

/* Call with the object lock held. */
static guint
alloc_id (GstLspfTracker * self)
{
  /* Never reused in a stream; after 2^32 - 1 targets, the last id stays
   * (an id is also the ROI meta's gint id: see add_metas). */
  if (self->next_id < G_MAXUINT)
    return self->next_id++;
  return self->next_id;
}

static guint
alloc_id_locked (gpointer user_data)
{
  GstLspfTracker *self = user_data;
  guint id;

  GST_OBJECT_LOCK (self);
  id = alloc_id (self);
  GST_OBJECT_UNLOCK (self);
  return id;
}

/* Call with the object lock held.  The ids tracked once the queued
 * commands are applied, as far as can be told before the frame (a box
 * the core refuses, or a click beside every box, is not foreseen). */
static void
predict_ids (GstLspfTracker * self, GArray * ids)
{
  guint i, j;

  g_array_set_size (ids, 0);
  g_array_append_vals (ids, self->live_ids->data, self->live_ids->len);
  for (i = 0; i < self->commands->len; i++) {
    GstLspfTargetCommand *c =
        &g_array_index (self->commands, GstLspfTargetCommand, i);

    switch (c->type) {
      case GST_LSPF_TARGET_COMMAND_SET:
        g_array_set_size (ids, 0);
        g_array_append_val (ids, c->id);
        break;
      case GST_LSPF_TARGET_COMMAND_FIRST:
        if (ids->len == 0)
          g_array_append_val (ids, c->id);
        break;
      case GST_LSPF_TARGET_COMMAND_ADD:
        if (ids->len < self->settings.max_targets)
          g_array_append_val (ids, c->id);
        break;
      case GST_LSPF_TARGET_COMMAND_REMOVE:
        for (j = 0; j < ids->len; j++)
          if (g_array_index (ids, guint, j) == c->id)
            g_array_remove_index (ids, j--);
        break;
      case GST_LSPF_TARGET_COMMAND_CLEAR:
        g_array_set_size (ids, 0);
        break;
      case GST_LSPF_TARGET_COMMAND_REMOVE_AT:
        break;
    }
  }
}

/* Call with the object lock held.  Commands apply in order at the next
 * frame; a set or a clear replaces whatever was queued before it, so that,
 * as with one target, the last selection before a frame wins.  Returns the
 * id of the target it starts (0 for none). */
guint
gst_lspf_tracker_queue_command (GstLspfTracker * self,
    GstLspfTargetCommandType type, const LspfRect * box, guint id)
{
  GstLspfTargetCommand c = { type, {0, 0, 0, 0}, id };

  if (box)
    c.box = *box;
  if (type == GST_LSPF_TARGET_COMMAND_SET
      || type == GST_LSPF_TARGET_COMMAND_CLEAR)
    g_array_set_size (self->commands, 0);
  if (self->commands->len >= COMMANDS_MAX) {
    GST_DEBUG_OBJECT (self, "%u commands queued already: dropping one",
        self->commands->len);
    return 0;
  }
  if (type == GST_LSPF_TARGET_COMMAND_SET
      || type == GST_LSPF_TARGET_COMMAND_FIRST
      || type == GST_LSPF_TARGET_COMMAND_ADD)
    c.id = alloc_id (self);
  g_array_append_val (self->commands, c);
  GST_DEBUG_OBJECT (self, "queued command %d %d,%d %dx%d id %u", type,
      c.box.x, c.box.y, c.box.width, c.box.height, c.id);
  return c.id;
}

/* Call with the object lock held.  The template box centred on a point. */
static LspfRect
template_box (GstLspfTracker * self, gdouble cx, gdouble cy)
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
  return box;
}

static void
gst_lspf_tracker_set_target_action (GstLspfTracker * self, gint x, gint y,
    gint width, gint height)
{
  LspfRect box = { x, y, width, height };

  GST_OBJECT_LOCK (self);
  if (width <= 0 || height <= 0)
    box = template_box (self, x, y);
  gst_lspf_tracker_queue_command (self, GST_LSPF_TARGET_COMMAND_SET, &box, 0);
  GST_OBJECT_UNLOCK (self);
}

static void
gst_lspf_tracker_clear_target_action (GstLspfTracker * self)
{
  GST_OBJECT_LOCK (self);
  gst_lspf_tracker_queue_command (self, GST_LSPF_TARGET_COMMAND_CLEAR, NULL, 0);
  GST_OBJECT_UNLOCK (self);
}

static gint
gst_lspf_tracker_add_target_action (GstLspfTracker * self, gint x, gint y,
    gint width, gint height)
{
  LspfRect box = { x, y, width, height };
  GArray *ids = g_array_new (FALSE, FALSE, sizeof (guint));
  guint id = 0, max;

  GST_OBJECT_LOCK (self);
  if (width <= 0 || height <= 0)
    box = template_box (self, x, y);
  predict_ids (self, ids);
  max = self->settings.max_targets;
  if (ids->len < max)
    id = gst_lspf_tracker_queue_command (self, GST_LSPF_TARGET_COMMAND_ADD,
        &box, 0);
  GST_OBJECT_UNLOCK (self);
  g_array_free (ids, TRUE);

  if (id == 0) {
    GST_ELEMENT_WARNING (self, LIBRARY, SETTINGS,
        ("The new target is refused: %u targets are tracked already "
            "(max-targets)", max), ("add-target %d,%d %dx%d refused",
            box.x, box.y, box.width, box.height));
    return -1;
  }
  return (gint) MIN (id, (guint) G_MAXINT);
}

static gboolean
gst_lspf_tracker_remove_target_action (GstLspfTracker * self, guint id)
{
  GArray *ids = g_array_new (FALSE, FALSE, sizeof (guint));
  gboolean known = FALSE;
  guint i;

  GST_OBJECT_LOCK (self);
  predict_ids (self, ids);
  for (i = 0; i < ids->len; i++)
    known |= g_array_index (ids, guint, i) == id;
  if (known) {
    /* A target added since the last frame is taken out of the queue, so
     * that adding and removing while no frame comes keeps it short. */
    gboolean queued = FALSE;

    for (i = 0; i < self->commands->len && !queued; i++) {
      GstLspfTargetCommand *c =
          &g_array_index (self->commands, GstLspfTargetCommand, i);

      if (c->type == GST_LSPF_TARGET_COMMAND_ADD && c->id == id) {
        g_array_remove_index (self->commands, i);
        queued = TRUE;
      }
    }
    if (!queued)
      gst_lspf_tracker_queue_command (self, GST_LSPF_TARGET_COMMAND_REMOVE,
          NULL, id);
  }
  GST_OBJECT_UNLOCK (self);
  g_array_free (ids, TRUE);
  return known;
}

static void
handle_navigation (GstLspfTracker * self, GstEvent * event)
{
  GstNavigationEventType type = gst_navigation_event_get_type (event);
  GstNavigationModifierType state = GST_NAVIGATION_MODIFIER_NONE;
  gboolean shift;
  gint button;
  gdouble x, y;

  if (type != GST_NAVIGATION_EVENT_MOUSE_BUTTON_PRESS &&
      type != GST_NAVIGATION_EVENT_MOUSE_BUTTON_RELEASE)
    return;
  if (!gst_navigation_event_parse_mouse_button_event (event, &button, &x, &y))
    return;
#if GST_CHECK_VERSION (1, 22, 0)
  if (!gst_navigation_event_parse_modifier_state (event, &state))
    state = GST_NAVIGATION_MODIFIER_NONE;
#endif
  shift = (state & GST_NAVIGATION_MODIFIER_SHIFT_MASK) != 0;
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
      self->press_shift = shift;
      self->press_x = x;
      self->press_y = y;
    }
  } else if (button == 3) {
    self->pressed = FALSE;
    if (shift) {
      LspfRect at = { (gint) floor (x), (gint) floor (y), 0, 0 };
      gst_lspf_tracker_queue_command (self,
          GST_LSPF_TARGET_COMMAND_REMOVE_AT, &at, 0);
    } else {
      gst_lspf_tracker_queue_command (self, GST_LSPF_TARGET_COMMAND_CLEAR,
          NULL, 0);
    }
  } else if (button == 1 && self->pressed) {
    LspfRect box;

    self->pressed = FALSE;
    if (hypot (x - self->press_x, y - self->press_y) < CLICK_DISTANCE) {
      box = template_box (self, self->press_x, self->press_y);
    } else {
      gint x0 = (gint) floor (MIN (x, self->press_x));
      gint y0 = (gint) floor (MIN (y, self->press_y));

      box.x = x0;
      box.y = y0;
      box.width = (gint) ceil (MAX (x, self->press_x)) - x0;
      box.height = (gint) ceil (MAX (y, self->press_y)) - y0;
    }
    /* Shift at the press adds; the frame boundary checks max-targets. */
    gst_lspf_tracker_queue_command (self, self->press_shift || shift ?
        GST_LSPF_TARGET_COMMAND_ADD : GST_LSPF_TARGET_COMMAND_SET, &box, 0);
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
  gboolean ok;

  GST_OBJECT_LOCK (self);
  cfg = self->settings.config;
  dsp = self->settings.dsp;
  self->config_changed = FALSE;
  self->dsp_changed = FALSE;
  /* Each run starts on the box of the properties, unless a command
   * queued before the start says otherwise. */
  if (self->commands->len == 0 && self->initial.width > 0
      && self->initial.height > 0)
    gst_lspf_tracker_queue_command (self, GST_LSPF_TARGET_COMMAND_SET,
        &self->initial, 0);
  g_array_set_size (self->live_ids, 0);
  GST_OBJECT_UNLOCK (self);

  /* One idle tracker now, so that a failure shows at the start. */
  ok = gst_lspf_targets_init (&self->targets, GST_OBJECT (self), &cfg, dsp);
  if (!ok) {
    gst_lspf_targets_free_all (&self->targets);
    GST_ELEMENT_ERROR (self, RESOURCE, FAILED, (NULL),
        ("could not create the tracker"));
    return FALSE;
  }
  GST_OBJECT_LOCK (self);
  self->dsp_name = gst_lspf_targets_dsp_name (&self->targets);
  GST_OBJECT_UNLOCK (self);
  self->started = TRUE;
  self->active = FALSE;
  return TRUE;
}

static gboolean
gst_lspf_tracker_stop (GstBaseTransform * trans)
{
  GstLspfTracker *self = GST_LSPF_TRACKER (trans);

  self->started = FALSE;
  gst_lspf_targets_free_all (&self->targets);

  GST_OBJECT_LOCK (self);
  /* Ids count from 1 again in the next stream. */
  g_array_set_size (self->commands, 0);
  g_array_set_size (self->live_ids, 0);
  self->next_id = 1;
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
  if (!gst_lspf_video_yuv (in_info, &self->yuv_matrix, &self->yuv_range)
      && GST_VIDEO_INFO_IS_YUV (in_info)) {
    gchar *c = gst_video_colorimetry_to_string (&in_info->colorimetry);

    GST_ELEMENT_WARNING (self, STREAM, FORMAT, (NULL),
        ("colorimetry %s: its colour matrix has no conversion here, the "
            "frames are read as %s and their colours will be wrong",
            GST_STR_NULL (c), lspf_yuv_matrix_names[self->yuv_matrix].desc));
    g_free (c);
  }
  GST_DEBUG_OBJECT (self, "YUV read as %s, %s range",
      lspf_yuv_matrix_names[self->yuv_matrix].nick,
      self->yuv_range == LSPF_YUV_FULL ? "full" : "limited");
  return TRUE;
}

/* ---- per frame ---- */

/* Call with the object lock held.  Whether there will be targets once the
 * queued commands are applied (@have_targets: there are now). */
static gboolean
commands_leave_targets (GstLspfTracker * self, gboolean have_targets)
{
  gboolean targets = have_targets;
  guint i;

  for (i = 0; i < self->commands->len; i++) {
    switch (g_array_index (self->commands, GstLspfTargetCommand, i).type) {
      case GST_LSPF_TARGET_COMMAND_SET:
      case GST_LSPF_TARGET_COMMAND_FIRST:
      case GST_LSPF_TARGET_COMMAND_ADD:
        targets = TRUE;
        break;
      case GST_LSPF_TARGET_COMMAND_CLEAR:
        targets = FALSE;
        break;
      default:
        break;
    }
  }
  return targets;
}

static void
gst_lspf_tracker_before_transform (GstBaseTransform * trans, GstBuffer * buf)
{
  GstLspfTracker *self = GST_LSPF_TRACKER (trans);
  gboolean draws, passthrough, metas;

  GST_OBJECT_LOCK (self);
  draws = self->settings.draw_rect || self->settings.draw_particles;
  self->active = commands_leave_targets (self, self->started
      && gst_lspf_targets_count (&self->targets) > 0);
  metas = self->settings.roi_meta_input !=
      GST_LSPF_TRACKER_ROI_META_INPUT_IGNORE;
  GST_OBJECT_UNLOCK (self);

  /* A detector's box may start a target on this frame. */
  if (!self->active && metas && gst_buffer_get_meta (buf,
          GST_VIDEO_REGION_OF_INTEREST_META_API_TYPE))
    self->active = TRUE;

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

static void
post_result (GstLspfTracker * self, GstBuffer * buf)
{
  GstBaseTransform *trans = GST_BASE_TRANSFORM (self);
  const LspfResult *res = &gst_lspf_targets_get (&self->targets, 0)->res;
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

  /* The first target's fields, as with one target, then all of them. */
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
      "state", G_TYPE_STRING, gst_lspf_state_name (res->state), NULL);
  gst_lspf_targets_set_message_list (&self->targets, s);

  gst_element_post_message (GST_ELEMENT (self),
      gst_message_new_element (GST_OBJECT (self), s));
}

static void
draw_target (GstVideoFrame * frame, const GstLspfTarget * target,
    gboolean draw_id, const GstLspfSettings * s)
{
  const LspfResult *res = &target->res;
  GstLspfDrawColor color;
  gboolean lost = res->state == LSPF_STATE_LOST;

  gst_lspf_draw_color_init (&color, &frame->info,
      lost ? s->lost_color : s->box_color);

  if (s->draw_particles) {
    const LspfParticle *p;
    gint i, n = 0;

    p = lspf_tracker_get_particles (target->tracker, &n);
    for (i = 0; p && i < n; i++) {
      gst_lspf_draw_fill_rect (frame, &color, (gint) floorf (p[i].x) - 1,
          (gint) floorf (p[i].y) - 1, 2, 2);
    }
  }

  if (s->draw_rect) {
    gst_lspf_draw_box (frame, &color, res->box.x, res->box.y, res->box.width,
        res->box.height, s->line_thickness, lost);
    if (draw_id) {
      /* Above the box's top-left corner, or inside it at the frame's top
       * edge. */
      gint scale = MAX (1, s->line_thickness / 2 + 1);
      gint y = res->box.y - 6 * scale;

      if (y < 0)
        y = res->box.y + s->line_thickness + scale;
      gst_lspf_draw_number (frame, &color, res->box.x, y, target->id, scale);
    }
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
  /* The queue is swapped for the empty spare: no copy under the lock. */
  fs->commands = self->commands;
  self->commands = self->commands_spare;
  self->commands_spare = fs->commands;
  fs->reacquire = self->reacquire;
  self->config_changed = FALSE;
  self->dsp_changed = FALSE;
  self->reacquire = FALSE;
  GST_OBJECT_UNLOCK (self);
}

/* Gives the targets what changed: configuration, kernels and
 * reacquisition. */
static void
apply_settings (GstLspfTracker * self, const GstLspfFrameSettings * fs)
{
  GstLspfTargets *targets = &self->targets;

  gst_lspf_targets_begin_frame (targets);
  if (fs->config_changed)
    gst_lspf_targets_configure (targets, &fs->settings.config);
  if (fs->dsp_changed) {
    gst_lspf_targets_set_dsp (targets, fs->settings.dsp);
    GST_OBJECT_LOCK (self);
    self->dsp_name = gst_lspf_targets_dsp_name (targets);
    GST_OBJECT_UNLOCK (self);
  }
  if (fs->reacquire)
    gst_lspf_targets_reacquire (targets);
}

/* The result of one frame: message, ROI metas and drawing. */
static void
emit_result (GstLspfTracker * self, GstVideoFrame * frame,
    const GstLspfSettings * s)
{
  GstLspfTargets *targets = &self->targets;
  guint i, n = gst_lspf_targets_count (targets);
  gboolean post;

  post = s->post_messages;
  if (post && s->message_mode == GST_LSPF_TRACKER_MESSAGE_MODE_STATE_CHANGE) {
    /* A target set, lost or found again, or one gone. */
    post = targets->changed;
    for (i = 0; i < n; i++) {
      GstLspfTarget *target = gst_lspf_targets_get (targets, i);

      post |= target->just_set || target->res.state != target->posted_state;
    }
  }
  for (i = 0; i < n; i++) {
    GstLspfTarget *target = gst_lspf_targets_get (targets, i);

    target->posted_state = target->res.state;
  }
  if (post)
    post_result (self, frame->buffer);

  /* Writable but for a race with a command queued between
   * before_transform and now: then this one frame goes without meta. */
  if (gst_buffer_is_writable (frame->buffer))
    gst_lspf_targets_add_metas (targets, frame->buffer);
  else
    GST_DEBUG_OBJECT (self, "buffer not writable, no ROI meta");

  /* Mapped read-only in passthrough: then nothing is drawn.  Ids are
   * written beside the boxes when there may be several. */
  if ((s->draw_rect || s->draw_particles)
      && (frame->map[0].flags & GST_MAP_WRITE)) {
    for (i = 0; i < n; i++)
      draw_target (frame, gst_lspf_targets_get (targets, i),
          s->max_targets > 1, s);
  }
}

/* Applies the frame's commands, tracks every target, reads the
 * detector's boxes and emits the result. */
static GstFlowReturn
track_frame (GstLspfTracker * self, const GstLspfFrameSettings * fs,
    const LspfFrame * view, GstVideoFrame * frame, gboolean metas)
{
  const GstLspfSettings *s = &fs->settings;
  GstLspfTargets *targets = &self->targets;
  gint ret;

  gst_lspf_targets_apply (targets, view,
      (const GstLspfTargetCommand *) fs->commands->data, fs->commands->len,
      s->max_targets);

  ret = gst_lspf_targets_update (targets, view, s->target_timeout);
  if (ret != LSPF_OK) {
    GST_ELEMENT_ERROR (self, STREAM, FAILED, (NULL),
        ("tracker update failed: %s", lspf_error_string (ret)));
    return GST_FLOW_ERROR;
  }
  /* A detector's boxes are this frame's: matched against this frame's
   * boxes. */
  if (metas)
    gst_lspf_targets_read_metas (targets, frame->buffer, view,
        s->roi_meta_input, s->roi_meta_type, s->max_targets, alloc_id_locked,
        self);

  if (gst_lspf_targets_count (targets) > 0)
    emit_result (self, frame, s);
  return GST_FLOW_OK;
}

/* What add-target and remove-target see until the next frame. */
static void
publish_ids (GstLspfTracker * self)
{
  guint i, n = self->started ? gst_lspf_targets_count (&self->targets) : 0;

  GST_OBJECT_LOCK (self);
  g_array_set_size (self->live_ids, 0);
  for (i = 0; i < n; i++)
    g_array_append_val (self->live_ids,
        gst_lspf_targets_get (&self->targets, i)->id);
  GST_OBJECT_UNLOCK (self);
}

static GstFlowReturn
gst_lspf_tracker_transform_frame_ip (GstVideoFilter * filter,
    GstVideoFrame * frame)
{
  GstLspfTracker *self = GST_LSPF_TRACKER (filter);
  GstLspfFrameSettings fs;
  GstFlowReturn flow = GST_FLOW_OK;
  LspfFrame view;
  gboolean metas;

  if (G_UNLIKELY (!self->started))
    return GST_FLOW_OK;

  take_settings (self, &fs);
  apply_settings (self, &fs);

  metas = fs.settings.roi_meta_input != GST_LSPF_TRACKER_ROI_META_INPUT_IGNORE
      && gst_buffer_get_meta (frame->buffer,
      GST_VIDEO_REGION_OF_INTEREST_META_API_TYPE);

  if (fs.commands->len == 0 && !metas
      && gst_lspf_targets_count (&self->targets) == 0)
    goto done;

  if (!gst_lspf_video_frame_fits (frame)) {
    /* As the base class does with a buffer too small for its caps: say
     * so, and pass the frame on untouched. */
    GST_ELEMENT_WARNING (self, STREAM, FORMAT, (NULL),
        ("frame %" GST_TIME_FORMAT " has planes outside its memory, "
            "skipping it", GST_TIME_ARGS (GST_BUFFER_PTS (frame->buffer))));
    goto done;
  }

  if (!gst_lspf_video_frame_view (&view, self->format, self->yuv_matrix,
          self->yuv_range, frame)) {
    GST_ELEMENT_ERROR (self, STREAM, FORMAT, (NULL),
        ("unusable frame %dx%d %s", GST_VIDEO_FRAME_WIDTH (frame),
            GST_VIDEO_FRAME_HEIGHT (frame),
            gst_video_format_to_string (GST_VIDEO_FRAME_FORMAT (frame))));
    flow = GST_FLOW_ERROR;
    goto done;
  }

  flow = track_frame (self, &fs, &view, frame, metas);

done:
  g_array_set_size (fs.commands, 0);
  publish_ids (self);
  return flow;
}

/* ---- class ---- */

static void
gst_lspf_tracker_finalize (GObject * object)
{
  GstLspfTracker *self = GST_LSPF_TRACKER (object);

  gst_lspf_targets_free_all (&self->targets);
  g_array_free (self->commands, TRUE);
  g_array_free (self->commands_spare, TRUE);
  g_array_free (self->live_ids, TRUE);
  g_free (self->roi_meta_type);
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
   * Tracks the box from the next frame, in place of every target.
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
   * Stops tracking every target from the next frame.
   *
   * Since: 0.1
   */
  gst_lspf_tracker_signals[SIGNAL_CLEAR_TARGET] =
      g_signal_new_class_handler ("clear-target",
      G_TYPE_FROM_CLASS (gobject_class), G_SIGNAL_RUN_LAST | G_SIGNAL_ACTION,
      G_CALLBACK (gst_lspf_tracker_clear_target_action), NULL, NULL, NULL,
      G_TYPE_NONE, 0);
  /**
   * GstLspfTracker::add-target:
   * @tracker: the element
   * @x: left edge, in frame pixels
   * @y: top edge, in frame pixels
   * @width: width; 0 or less: the template box centred on (@x, @y)
   * @height: height; 0 or less: the template box centred on (@x, @y)
   *
   * Adds a target from the next frame, beside those tracked.
   *
   * Returns: the new target's id, or -1 when #GstLspfTracker:max-targets
   *   targets are tracked already (counting those queued); a box with no
   *   pixel in the next frame is refused then, with a warning
   *
   * Since: 0.2
   */
  gst_lspf_tracker_signals[SIGNAL_ADD_TARGET] =
      g_signal_new_class_handler ("add-target",
      G_TYPE_FROM_CLASS (gobject_class), G_SIGNAL_RUN_LAST | G_SIGNAL_ACTION,
      G_CALLBACK (gst_lspf_tracker_add_target_action), NULL, NULL, NULL,
      G_TYPE_INT, 4, G_TYPE_INT, G_TYPE_INT, G_TYPE_INT, G_TYPE_INT);
  /**
   * GstLspfTracker::remove-target:
   * @tracker: the element
   * @id: the target's id
   *
   * Stops tracking the target @id from the next frame.
   *
   * Returns: %TRUE when @id is tracked (or added since the last frame)
   *
   * Since: 0.2
   */
  gst_lspf_tracker_signals[SIGNAL_REMOVE_TARGET] =
      g_signal_new_class_handler ("remove-target",
      G_TYPE_FROM_CLASS (gobject_class), G_SIGNAL_RUN_LAST | G_SIGNAL_ACTION,
      G_CALLBACK (gst_lspf_tracker_remove_target_action), NULL, NULL, NULL,
      G_TYPE_BOOLEAN, 1, G_TYPE_UINT);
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
  self->settings.message_mode = DEFAULT_MESSAGE_MODE;
  self->settings.max_targets = DEFAULT_MAX_TARGETS;
  self->settings.target_timeout = DEFAULT_TARGET_TIMEOUT;
  self->settings.roi_meta_input = DEFAULT_ROI_META_INPUT;
  self->commands = g_array_new (FALSE, FALSE, sizeof (GstLspfTargetCommand));
  self->commands_spare =
      g_array_new (FALSE, FALSE, sizeof (GstLspfTargetCommand));
  self->live_ids = g_array_new (FALSE, FALSE, sizeof (guint));
  self->next_id = 1;

  /* Until a target is set there is nothing to draw. */
  gst_base_transform_set_passthrough (GST_BASE_TRANSFORM (self), TRUE);
}
