/* gst-lspf: the properties of lspftracker
 *
 * The element's own properties by hand; the tracker's parameters, one per
 * row of the core's table, by gstlspfparams.c from PROP_LAST on.  All are
 * read and written under the object lock and reach the streaming thread
 * at the next frame boundary.
 *
 * SPDX-License-Identifier: LGPL-2.1-or-later
 */
#ifdef HAVE_CONFIG_H
#include "config.h"
#endif

#include "gstlspftrackerprops.h"

GST_DEBUG_CATEGORY_EXTERN (gst_lspf_tracker_debug);
#define GST_CAT_DEFAULT gst_lspf_tracker_debug

/* The element's own properties; the tracker's parameters follow
 * PROP_LAST, one per row of the core's table (gstlspfparams.c). */
enum
{
  PROP_0,
  PROP_OBJECT_INITIAL_X,
  PROP_OBJECT_INITIAL_Y,
  PROP_OBJECT_INITIAL_WIDTH,
  PROP_OBJECT_INITIAL_HEIGHT,
  PROP_TEMPLATE_WIDTH,
  PROP_TEMPLATE_HEIGHT,
  PROP_DSP,
  PROP_DSP_IN_USE,
  PROP_DRAW_RECT,
  PROP_DRAW_PARTICLES,
  PROP_POST_MESSAGES,
  PROP_MESSAGE_MODE,
  PROP_BOX_COLOR,
  PROP_LOST_COLOR,
  PROP_LINE_THICKNESS,
  PROP_MAX_TARGETS,
  PROP_TARGET_TIMEOUT,
  PROP_ROI_META_INPUT,
  PROP_ROI_META_TYPE,
  PROP_LAST
};

#define GST_TYPE_LSPF_TRACKER_MESSAGE_MODE \
  (gst_lspf_tracker_message_mode_get_type ())
static GType
gst_lspf_tracker_message_mode_get_type (void)
{
  static GType type = 0;
  static const GEnumValue values[] = {
    {GST_LSPF_TRACKER_MESSAGE_MODE_EVERY_FRAME, "Every frame with a target",
        "every-frame"},
    {GST_LSPF_TRACKER_MESSAGE_MODE_STATE_CHANGE,
        "When a target is set, lost, found again or removed", "state-change"},
    {0, NULL, NULL},
  };

  if (g_once_init_enter (&type)) {
    GType t = g_enum_register_static ("GstLspfTrackerMessageMode", values);
    g_once_init_leave (&type, t);
  }
  return type;
}

/* ---- properties ---- */

/* Call with the object lock held.  Takes @cfg when the core accepts it;
 * else keeps the previous value and returns why (to free), for a warning
 * posted once the lock is released. */
static gchar *
try_config (GstLspfTracker * self, const LspfConfig * cfg)
{
  const LspfBinning *b = &cfg->binning;
  const char *why = NULL;

  if (lspf_config_validate (cfg, &why) != LSPF_OK) {
    /* The usual one, in numbers: a bin index must fit a byte. */
    if (lspf_binning_n_bins (b) == 0 && b->h_bins * b->s_bins + b->v_bins >
        LSPF_MAX_BINS)
      return g_strdup_printf ("h-bins * s-bins + v-bins = %d * %d + %d "
          "exceeds %d", b->h_bins, b->s_bins, b->v_bins, LSPF_MAX_BINS);
    return g_strdup (why ? why : "out of range");
  }
  self->settings.config = *cfg;
  self->config_changed = TRUE;
  return NULL;
}

void
gst_lspf_tracker_set_property (GObject * object, guint prop_id,
    const GValue * value, GParamSpec * pspec)
{
  GstLspfTracker *self = GST_LSPF_TRACKER (object);
  GstLspfSettings *s = &self->settings;
  gchar *refused = NULL;

  GST_OBJECT_LOCK (self);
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
      s->dsp = g_value_get_enum (value);
      /* What it will be until the streaming thread makes the table. */
      self->dsp_name = gst_lspf_dsp_predict (s->dsp);
      self->dsp_changed = TRUE;
      break;
    case PROP_DRAW_RECT:
      s->draw_rect = g_value_get_boolean (value);
      break;
    case PROP_DRAW_PARTICLES:
      s->draw_particles = g_value_get_boolean (value);
      break;
    case PROP_POST_MESSAGES:
      s->post_messages = g_value_get_boolean (value);
      break;
    case PROP_MESSAGE_MODE:
      s->message_mode = g_value_get_enum (value);
      break;
    case PROP_BOX_COLOR:
      s->box_color = g_value_get_uint (value);
      break;
    case PROP_LOST_COLOR:
      s->lost_color = g_value_get_uint (value);
      break;
    case PROP_LINE_THICKNESS:
      s->line_thickness = g_value_get_int (value);
      break;
    case PROP_MAX_TARGETS:
      s->max_targets = g_value_get_int (value);
      break;
    case PROP_TARGET_TIMEOUT:
      s->target_timeout = g_value_get_int (value);
      break;
    case PROP_ROI_META_INPUT:
      s->roi_meta_input = g_value_get_enum (value);
      break;
    case PROP_ROI_META_TYPE:
      g_free (self->roi_meta_type);
      self->roi_meta_type = g_value_dup_string (value);
      s->roi_meta_type = self->roi_meta_type && *self->roi_meta_type ?
          g_quark_from_string (self->roi_meta_type) : 0;
      break;
    default:{
      LspfConfig cfg = s->config;

      if (prop_id >= PROP_LAST
          && gst_lspf_params_set (&cfg, prop_id - PROP_LAST, value))
        refused = try_config (self, &cfg);
      else
        G_OBJECT_WARN_INVALID_PROPERTY_ID (object, prop_id, pspec);
      break;
    }
  }

  /* A complete box (re)targets the first target from the next frame. */
  if (prop_id >= PROP_OBJECT_INITIAL_X && prop_id <= PROP_OBJECT_INITIAL_HEIGHT
      && self->initial.width > 0 && self->initial.height > 0)
    gst_lspf_tracker_queue_command (self, GST_LSPF_TARGET_COMMAND_FIRST,
        &self->initial, 0);

  GST_OBJECT_UNLOCK (self);

  /* Posting takes the object lock: after releasing it. */
  if (refused)
    GST_ELEMENT_WARNING (self, LIBRARY, SETTINGS,
        ("The setting of %s is refused: %s", pspec->name, refused),
        ("%s: invalid setting (%s), keeping the previous value",
            pspec->name, refused));
  g_free (refused);
}

void
gst_lspf_tracker_get_property (GObject * object, guint prop_id,
    GValue * value, GParamSpec * pspec)
{
  GstLspfTracker *self = GST_LSPF_TRACKER (object);
  const GstLspfSettings *s = &self->settings;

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
    case PROP_DSP:
      g_value_set_enum (value, s->dsp);
      break;
    case PROP_DSP_IN_USE:
      g_value_set_string (value, self->dsp_name);
      break;
    case PROP_DRAW_RECT:
      g_value_set_boolean (value, s->draw_rect);
      break;
    case PROP_DRAW_PARTICLES:
      g_value_set_boolean (value, s->draw_particles);
      break;
    case PROP_POST_MESSAGES:
      g_value_set_boolean (value, s->post_messages);
      break;
    case PROP_MESSAGE_MODE:
      g_value_set_enum (value, s->message_mode);
      break;
    case PROP_BOX_COLOR:
      g_value_set_uint (value, s->box_color);
      break;
    case PROP_LOST_COLOR:
      g_value_set_uint (value, s->lost_color);
      break;
    case PROP_LINE_THICKNESS:
      g_value_set_int (value, s->line_thickness);
      break;
    case PROP_MAX_TARGETS:
      g_value_set_int (value, s->max_targets);
      break;
    case PROP_TARGET_TIMEOUT:
      g_value_set_int (value, s->target_timeout);
      break;
    case PROP_ROI_META_INPUT:
      g_value_set_enum (value, s->roi_meta_input);
      break;
    case PROP_ROI_META_TYPE:
      g_value_set_string (value, self->roi_meta_type ? self->roi_meta_type :
          "");
      break;
    default:
      if (prop_id < PROP_LAST
          || !gst_lspf_params_get (&s->config, prop_id - PROP_LAST, value))
        G_OBJECT_WARN_INVALID_PROPERTY_ID (object, prop_id, pspec);
      break;
  }
  GST_OBJECT_UNLOCK (self);
}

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
install_target_properties (GObjectClass * gobject_class)
{
  /**
   * GstLspfTracker:object-initial-x:
   *
   * Left edge of the box to track, in frame pixels.  The box is tracked
   * from the next frame once object-initial-width and
   * object-initial-height are both greater than 0; setting any of the four
   * while playing re-targets, and every start tracks it anew.  With
   * several targets it sets the first target (re-targeting it keeps its
   * id) and leaves the others.
   *
   * Since: 0.1
   */
  install_int (gobject_class, PROP_OBJECT_INITIAL_X, "object-initial-x",
      "Initial X", "Left edge of the box to track, in pixels",
      0, G_MAXINT, 0);
  /**
   * GstLspfTracker:object-initial-y:
   *
   * Top edge of the box to track, in frame pixels.
   *
   * Since: 0.1
   */
  install_int (gobject_class, PROP_OBJECT_INITIAL_Y, "object-initial-y",
      "Initial Y", "Top edge of the box to track, in pixels",
      0, G_MAXINT, 0);
  /**
   * GstLspfTracker:object-initial-width:
   *
   * Width of the box to track; 0 for no box.
   *
   * Since: 0.1
   */
  install_int (gobject_class, PROP_OBJECT_INITIAL_WIDTH,
      "object-initial-width", "Initial width",
      "Width of the box to track, in pixels (0: none)", 0, G_MAXINT, 0);
  /**
   * GstLspfTracker:object-initial-height:
   *
   * Height of the box to track; 0 for no box.
   *
   * Since: 0.1
   */
  install_int (gobject_class, PROP_OBJECT_INITIAL_HEIGHT,
      "object-initial-height", "Initial height",
      "Height of the box to track, in pixels (0: none)", 0, G_MAXINT, 0);
  /**
   * GstLspfTracker:template-width:
   *
   * Width of the box that a click selects, centred on the click.
   *
   * Since: 0.1
   */
  install_int (gobject_class, PROP_TEMPLATE_WIDTH, "template-width",
      "Template width", "Width of the box a click selects, in pixels",
      1, G_MAXINT, DEFAULT_TEMPLATE_WIDTH);
  /**
   * GstLspfTracker:template-height:
   *
   * Height of the box that a click selects, centred on the click.
   *
   * Since: 0.1
   */
  install_int (gobject_class, PROP_TEMPLATE_HEIGHT, "template-height",
      "Template height", "Height of the box a click selects, in pixels",
      1, G_MAXINT, DEFAULT_TEMPLATE_HEIGHT);
}

/* The kernels. */
static void
install_dsp_properties (GObjectClass * gobject_class)
{
  /**
   * GstLspfTracker:dsp:
   *
   * Which kernel implementation converts to HSV, counts the histograms
   * and compares them (what the paper put on the DSP): none (the
   * reference), simd, opencl, or auto, the best available.  A path this
   * machine lacks falls back with a warning; #GstLspfTracker:dsp-in-use
   * says what is used.  Every path gives the same boxes.
   *
   * Since: 0.1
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
   *
   * Since: 0.1
   */
  g_object_class_install_property (gobject_class, PROP_DSP_IN_USE,
      g_param_spec_string ("dsp-in-use", "DSP in use",
          "Kernel implementation in use", "none",
          G_PARAM_READABLE | G_PARAM_STATIC_STRINGS));
}

/* What the element draws and posts. */
static void
install_output_properties (GObjectClass * gobject_class)
{
  /**
   * GstLspfTracker:draw-rect:
   *
   * Draw the box into the frames.
   *
   * Since: 0.1
   */
  g_object_class_install_property (gobject_class, PROP_DRAW_RECT,
      g_param_spec_boolean ("draw-rect", "Draw rectangle",
          "Draw the tracked box into the frames", DEFAULT_DRAW_RECT,
          PROP_FLAGS));
  /**
   * GstLspfTracker:draw-particles:
   *
   * Draw each particle's centre as a dot.
   *
   * Since: 0.1
   */
  g_object_class_install_property (gobject_class, PROP_DRAW_PARTICLES,
      g_param_spec_boolean ("draw-particles", "Draw particles",
          "Draw the particles' centres as dots", DEFAULT_DRAW_PARTICLES,
          PROP_FLAGS));
  /**
   * GstLspfTracker:post-messages:
   *
   * Post the `lspftracker` element message, when
   * #GstLspfTracker:message-mode says.  Before 0.2 this property was an
   * enum of three modes: `never` is now `false`, `state-change` is
   * #GstLspfTracker:message-mode=state-change, `every-frame` the default.
   *
   * Since: 0.1
   */
  g_object_class_install_property (gobject_class, PROP_POST_MESSAGES,
      g_param_spec_boolean ("post-messages", "Post messages",
          "Post lspftracker element messages", DEFAULT_POST_MESSAGES,
          PROP_FLAGS));
  /**
   * GstLspfTracker:message-mode:
   *
   * When to post the `lspftracker` element message: on every frame with a
   * target, or only when a target is set, lost, found again or removed
   * (as facedetect's `updates`).
   *
   * Since: 0.2
   */
  g_object_class_install_property (gobject_class, PROP_MESSAGE_MODE,
      g_param_spec_enum ("message-mode", "Message mode",
          "When to post lspftracker element messages",
          GST_TYPE_LSPF_TRACKER_MESSAGE_MODE, DEFAULT_MESSAGE_MODE,
          PROP_FLAGS));
  /**
   * GstLspfTracker:box-color:
   *
   * Colour of the box while tracking, as 0xAARRGGBB.  Alpha is written to
   * formats that have an alpha channel, not blended.
   *
   * Since: 0.1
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
   *
   * Since: 0.1
   */
  g_object_class_install_property (gobject_class, PROP_LOST_COLOR,
      g_param_spec_uint ("lost-color", "Lost color",
          "Colour of the dashed box while the target is lost (0xAARRGGBB)",
          0, G_MAXUINT32, DEFAULT_LOST_COLOR, PROP_FLAGS));
  /**
   * GstLspfTracker:line-thickness:
   *
   * Width of the box's lines in pixels, drawn inside the box.
   *
   * Since: 0.1
   */
  install_int (gobject_class, PROP_LINE_THICKNESS, "line-thickness",
      "Line thickness", "Width of the box's lines, in pixels", 1, 100,
      DEFAULT_LINE_THICKNESS);
}

/**
 * gst_lspf_tracker_install_properties:
 * @gobject_class: the element's class
 *
 * Installs the element's own properties, then the tracker's parameters.
 */
/* Several targets, and targets from upstream ROI metas. */
static void
install_targets_properties (GObjectClass * gobject_class)
{
  /**
   * GstLspfTracker:max-targets:
   *
   * How many targets are tracked at once, each with its own particles,
   * model, state and id.  With 1 the element tracks one target as it
   * always did.  Lowering it while playing drops the latest targets at
   * the next frame.
   *
   * Since: 0.2
   */
  install_int (gobject_class, PROP_MAX_TARGETS, "max-targets",
      "Max targets", "How many targets are tracked at once", 1,
      GST_LSPF_TARGETS_MAX, DEFAULT_MAX_TARGETS);
  /**
   * GstLspfTracker:target-timeout:
   *
   * Frames a target may stay lost: a target reported lost for this many
   * frames in a row is dropped at the next (its id is not used again).
   * 0 keeps lost targets for ever, searched for in every frame.
   *
   * Since: 0.2
   */
  install_int (gobject_class, PROP_TARGET_TIMEOUT, "target-timeout",
      "Target timeout", "Frames lost after which a target is dropped "
      "(0: never)", 0, G_MAXINT, DEFAULT_TARGET_TIMEOUT);
  /**
   * GstLspfTracker:roi-meta-input:
   *
   * What to do with the #GstVideoRegionOfInterestMeta of incoming buffers
   * (a detector's boxes), compared with the frame's tracked boxes: ignore
   * them; start a target from each box that overlaps no tracked target
   * (IoU below 0.3) while fewer than #GstLspfTracker:max-targets are
   * tracked; or also re-initialise the target a box overlaps most (its
   * box and model, keeping its id; a lost target, matched where it was
   * last tracked, is found again).  A target takes the roi_type of the
   * meta it came from.
   *
   * Since: 0.2
   */
  g_object_class_install_property (gobject_class, PROP_ROI_META_INPUT,
      g_param_spec_enum ("roi-meta-input", "ROI meta input",
          "What incoming ROI metas do", GST_TYPE_LSPF_TRACKER_ROI_META_INPUT,
          DEFAULT_ROI_META_INPUT, PROP_FLAGS));
  /**
   * GstLspfTracker:roi-meta-type:
   *
   * Only incoming ROI metas of this roi_type (e.g. "face") are read;
   * empty reads every one.
   *
   * Since: 0.2
   */
  g_object_class_install_property (gobject_class, PROP_ROI_META_TYPE,
      g_param_spec_string ("roi-meta-type", "ROI meta type",
          "roi_type of the incoming ROI metas to read (empty: any)", "",
          PROP_FLAGS));
}

void
gst_lspf_tracker_install_properties (GObjectClass * gobject_class)
{
  install_target_properties (gobject_class);
  install_dsp_properties (gobject_class);
  install_output_properties (gobject_class);
  install_targets_properties (gobject_class);
  /* The tracker's parameters, from the core's table. */
  gst_lspf_params_install (gobject_class, PROP_LAST);

  gst_type_mark_as_plugin_api (GST_TYPE_LSPF_TRACKER_MESSAGE_MODE, 0);
  gst_type_mark_as_plugin_api (GST_TYPE_LSPF_DSP, 0);
  gst_type_mark_as_plugin_api (GST_TYPE_LSPF_TRACKER_ROI_META_INPUT, 0);
}
