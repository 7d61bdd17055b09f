/* gst-lspf: the targets of lspftracker
 *
 * The element tracks up to max-targets targets, each with a core tracker
 * of its own (particles, model, state): the core stays single-target.
 * This unit owns the list, applies the queued commands at the frame
 * boundary, starts and corrects targets from upstream ROI metas, drops
 * targets lost too long, and turns the results into the message's
 * `targets` list and one ROI meta per target.  The ids come from the
 * element, which hands them out under its lock.
 *
 * Trackers of removed targets are kept (idle) for the next new target, so
 * that a re-selection costs no allocation, as the single tracker of
 * earlier versions did not.
 *
 * SPDX-License-Identifier: LGPL-2.1-or-later
 */
#ifdef HAVE_CONFIG_H
#include "config.h"
#endif

#include <gst/video/gstvideometa.h>

#include "gstlspftargets.h"

GST_DEBUG_CATEGORY_EXTERN (gst_lspf_tracker_debug);
#define GST_CAT_DEFAULT gst_lspf_tracker_debug

/* Idle trackers kept for new targets, at most. */
#define POOL_MAX 8

GType
gst_lspf_tracker_roi_meta_input_get_type (void)
{
  static GType type = 0;
  static const GEnumValue values[] = {
    {GST_LSPF_TRACKER_ROI_META_INPUT_IGNORE, "Do not read ROI metas",
        "ignore"},
    {GST_LSPF_TRACKER_ROI_META_INPUT_NEW,
        "A box overlapping no target starts one", "new"},
    {GST_LSPF_TRACKER_ROI_META_INPUT_UPDATE,
          "As new, and a box overlapping a target re-initialises it",
        "update"},
    {0, NULL, NULL},
  };

  if (g_once_init_enter (&type)) {
    GType t = g_enum_register_static ("GstLspfTrackerRoiMetaInput", values);
    g_once_init_leave (&type, t);
  }
  return type;
}

const gchar *
gst_lspf_state_name (LspfState state)
{
  return state == LSPF_STATE_LOST ? "lost" : "tracking";
}

/* Intersection over union; 0 when either box is empty. */
gdouble
gst_lspf_rect_iou (const LspfRect * a, const LspfRect * b)
{
  gint64 x0, y0, x1, y1, inter, ua, ub;

  if (a->width <= 0 || a->height <= 0 || b->width <= 0 || b->height <= 0)
    return 0.0;
  x0 = MAX (a->x, b->x);
  y0 = MAX (a->y, b->y);
  x1 = MIN ((gint64) a->x + a->width, (gint64) b->x + b->width);
  y1 = MIN ((gint64) a->y + a->height, (gint64) b->y + b->height);
  if (x1 <= x0 || y1 <= y0)
    return 0.0;
  inter = (x1 - x0) * (y1 - y0);
  ua = (gint64) a->width * a->height;
  ub = (gint64) b->width * b->height;
  return (gdouble) inter / (gdouble) (ua + ub - inter);
}

static void
target_free (GstLspfTarget * target)
{
  /* The tracker uses the table: free it first. */
  g_clear_pointer (&target->tracker, lspf_tracker_free);
  g_clear_pointer (&target->ops, lspf_dsp_free);
  g_free (target);
}

static GstLspfTarget *
target_new (GstLspfTargets * t)
{
  GstLspfTarget *target = g_new0 (GstLspfTarget, 1);

  target->ops = gst_lspf_dsp_new (t->element, t->dsp);
  if (target->ops)
    target->tracker = lspf_tracker_new (&t->cfg, target->ops);
  if (!target->tracker) {
    target_free (target);
    return NULL;
  }
  return target;
}

/* An idle target: from the pool, else new.  NULL when memory is short. */
static GstLspfTarget *
take_spare (GstLspfTargets * t)
{
  GstLspfTarget *target;

  if (t->pool->len > 0)
    target = g_ptr_array_steal_index_fast (t->pool, t->pool->len - 1);
  else
    target = target_new (t);
  if (target) {
    target->id = 0;
    target->has_result = FALSE;
    target->just_set = FALSE;
    target->roi_type = 0;
    target->lost_frames = 0;
    target->posted_state = LSPF_STATE_IDLE;
  }
  return target;
}

static void
give_back (GstLspfTargets * t, GstLspfTarget * target)
{
  lspf_tracker_reset (target->tracker);
  if (t->pool->len < POOL_MAX)
    g_ptr_array_add (t->pool, target);
  else
    target_free (target);
}

/**
 * gst_lspf_targets_init:
 *
 * No targets, and one idle tracker made with @cfg and @dsp, so that a
 * setting the core refuses or a lack of memory shows at the start.
 * Returns FALSE when that tracker cannot be made.
 */
gboolean
gst_lspf_targets_init (GstLspfTargets * t, GstObject * element,
    const LspfConfig * cfg, GstLspfDsp dsp)
{
  GstLspfTarget *spare;

  memset (t, 0, sizeof (*t));
  t->element = element;
  t->cfg = *cfg;
  t->dsp = dsp;
  t->list = g_ptr_array_new_with_free_func ((GDestroyNotify) target_free);
  t->pool = g_ptr_array_new_with_free_func ((GDestroyNotify) target_free);
  spare = target_new (t);
  if (!spare)
    return FALSE;
  g_ptr_array_add (t->pool, spare);
  return TRUE;
}

/* The name of the kernels in use, or NULL before init. */
const gchar *
gst_lspf_targets_dsp_name (const GstLspfTargets * t)
{
  GstLspfTarget *any = NULL;

  if (t->list && t->list->len)
    any = gst_lspf_targets_get (t, 0);
  else if (t->pool && t->pool->len)
    any = g_ptr_array_index (t->pool, 0);
  return any ? any->ops->name : NULL;
}

void
gst_lspf_targets_free_all (GstLspfTargets * t)
{
  if (t->list)
    g_ptr_array_free (t->list, TRUE);
  if (t->pool)
    g_ptr_array_free (t->pool, TRUE);
  t->list = t->pool = NULL;
}

/* Removes every target. */
void
gst_lspf_targets_clear (GstLspfTargets * t)
{
  if (t->list->len)
    t->changed = TRUE;
  while (t->list->len)
    give_back (t, g_ptr_array_steal_index (t->list, t->list->len - 1));
}

void
gst_lspf_targets_remove (GstLspfTargets * t, guint index)
{
  GstLspfTarget *target = g_ptr_array_steal_index (t->list, index);

  GST_DEBUG_OBJECT (t->element, "target %u removed", target->id);
  give_back (t, target);
  t->changed = TRUE;
}

/* Keeps the first @n targets. */
void
gst_lspf_targets_truncate (GstLspfTargets * t, guint n)
{
  while (t->list->len > n)
    gst_lspf_targets_remove (t, t->list->len - 1);
}

gint
gst_lspf_targets_find_id (const GstLspfTargets * t, guint id)
{
  guint i;

  for (i = 0; i < t->list->len; i++)
    if (gst_lspf_targets_get (t, i)->id == id)
      return i;
  return -1;
}

static void
for_each_tracker (GstLspfTargets * t, void (*func) (GstLspfTargets * t,
        GstLspfTarget * target))
{
  guint i;

  for (i = 0; i < t->list->len; i++)
    func (t, gst_lspf_targets_get (t, i));
  for (i = 0; i < t->pool->len; i++)
    func (t, g_ptr_array_index (t->pool, i));
}

static void
configure_one (GstLspfTargets * t, GstLspfTarget * target)
{
  if (lspf_tracker_configure (target->tracker, &t->cfg) != LSPF_OK)
    GST_WARNING_OBJECT (t->element, "configuration refused by the tracker");
}

/* Applies @cfg to every target from this frame on, and to new ones. */
void
gst_lspf_targets_configure (GstLspfTargets * t, const LspfConfig * cfg)
{
  t->cfg = *cfg;
  for_each_tracker (t, configure_one);
}

static void
set_dsp_one (GstLspfTargets * t, GstLspfTarget * target)
{
  /* A table per tracker (OpenCL state, caches): make the new one, hand
   * it over, then free the old. */
  LspfDspOps *ops = gst_lspf_dsp_new (t->element, t->dsp);

  if (!ops)
    return;
  lspf_tracker_set_ops (target->tracker, ops);
  lspf_dsp_free (target->ops);
  target->ops = ops;
}

void
gst_lspf_targets_set_dsp (GstLspfTargets * t, GstLspfDsp dsp)
{
  t->dsp = dsp;
  for_each_tracker (t, set_dsp_one);
}

/* After a seek: every target is searched for in the whole next frame. */
void
gst_lspf_targets_reacquire (GstLspfTargets * t)
{
  guint i;

  for (i = 0; i < t->list->len; i++)
    lspf_tracker_reacquire (gst_lspf_targets_get (t, i)->tracker);
}

/* Before the frame's commands: no target has a result yet. */
void
gst_lspf_targets_begin_frame (GstLspfTargets * t)
{
  guint i;

  t->changed = FALSE;
  for (i = 0; i < t->list->len; i++) {
    GstLspfTarget *target = gst_lspf_targets_get (t, i);

    target->has_result = FALSE;
    target->just_set = FALSE;
  }
}

static void
refuse_box (GstLspfTargets * t, const gchar * what, const LspfRect * box,
    const gchar * why)
{
  GST_ELEMENT_WARNING (GST_ELEMENT (t->element), STREAM, FAILED,
      ("The %s is refused: %s", what, why),
      ("box %d,%d %dx%d refused: %s", box->x, box->y, box->width,
          box->height, why));
}

static void
check_contrast (GstLspfTargets * t, const LspfResult * res)
{
  GST_DEBUG_OBJECT (t->element, "target %d,%d %dx%d, contrast %.3f",
      res->box.x, res->box.y, res->box.width, res->box.height, res->contrast);
  /* Tracked all the same: the scene may brighten, and a user may select
   * again. */
  if (res->contrast < LSPF_LOW_CONTRAST)
    GST_ELEMENT_WARNING (GST_ELEMENT (t->element), STREAM, FAILED,
        ("The selected target can hardly be told from its surroundings"),
        ("target %d,%d %dx%d: its 8 neighbouring boxes match its model "
            "within %.3f of itself (a uniform or dark region; %.2f at "
            "least is good); its colours can hardly place or judge it, %s",
            res->box.x, res->box.y, res->box.width, res->box.height,
            res->contrast, LSPF_LOW_CONTRAST, t->cfg.template_weight > 0.0 ?
            "so once the template answers it well, the template alone "
            "judges whether it is there" :
            "and with template-weight 0 nothing else does"));
}

/* (Re)initialises @target on @box.  On refusal @target is as it was. */
static gint
init_target (GstLspfTargets * t, GstLspfTarget * target,
    const LspfFrame * view, const LspfRect * box, gboolean quiet)
{
  LspfResult res;
  gint ret = lspf_tracker_set_target (target->tracker, view, box, &res);

  if (ret != LSPF_OK)
    return ret;
  target->res = res;
  target->seen = res.box;
  target->has_result = TRUE;
  target->just_set = TRUE;
  target->lost_frames = 0;
  if (!quiet)
    check_contrast (t, &res);
  return LSPF_OK;
}

/* A new target on @box with @id, appended.  Returns the target, NULL
 * when refused (with the reason in @ret). */
static GstLspfTarget *
start_target (GstLspfTargets * t, const LspfFrame * view,
    const LspfRect * box, guint id, GQuark roi_type, gboolean quiet, gint * ret)
{
  GstLspfTarget *target = take_spare (t);

  if (!target) {
    *ret = LSPF_ERROR_NO_MEMORY;
    return NULL;
  }
  *ret = init_target (t, target, view, box, quiet);
  if (*ret != LSPF_OK) {
    give_back (t, target);
    return NULL;
  }
  target->id = id;
  target->roi_type = roi_type;
  g_ptr_array_add (t->list, target);
  t->changed = TRUE;
  GST_DEBUG_OBJECT (t->element, "target %u started at %d,%d %dx%d", id,
      target->res.box.x, target->res.box.y, target->res.box.width,
      target->res.box.height);
  return target;
}

/* The last target (the one drawn on top) whose box holds (@x, @y). */
static gint
find_at (const GstLspfTargets * t, gint x, gint y)
{
  gint i;

  for (i = (gint) t->list->len - 1; i >= 0; i--) {
    const LspfRect *b = &gst_lspf_targets_get (t, i)->res.box;

    if (x >= b->x && y >= b->y && (gint64) x < (gint64) b->x + b->width
        && (gint64) y < (gint64) b->y + b->height)
      return i;
  }
  return -1;
}

/**
 * gst_lspf_targets_apply:
 *
 * Applies the commands queued since the last frame, in order.  A box the
 * core refuses posts a warning and changes nothing.
 */
void
gst_lspf_targets_apply (GstLspfTargets * t, const LspfFrame * view,
    const GstLspfTargetCommand * commands, guint n_commands, guint max_targets)
{
  guint i;
  gint ret, idx;

  for (i = 0; i < n_commands; i++) {
    const GstLspfTargetCommand *c = &commands[i];

    switch (c->type) {
      case GST_LSPF_TARGET_COMMAND_SET:
        if (t->list->len == 0) {
          if (!start_target (t, view, &c->box, c->id, 0, FALSE, &ret))
            refuse_box (t, "target", &c->box, lspf_error_string (ret));
        } else {
          /* The first target's tracker takes the new one, as the single
           * tracker always did: no new memory for a re-selection. */
          GstLspfTarget *first = gst_lspf_targets_get (t, 0);

          ret = init_target (t, first, view, &c->box, FALSE);
          if (ret != LSPF_OK) {
            refuse_box (t, "target", &c->box, lspf_error_string (ret));
            break;
          }
          gst_lspf_targets_truncate (t, 1);
          first->id = c->id;
          first->roi_type = 0;
          t->changed = TRUE;
        }
        break;
      case GST_LSPF_TARGET_COMMAND_FIRST:
        if (t->list->len == 0) {
          if (!start_target (t, view, &c->box, c->id, 0, FALSE, &ret))
            refuse_box (t, "target", &c->box, lspf_error_string (ret));
        } else {
          GstLspfTarget *first = gst_lspf_targets_get (t, 0);

          ret = init_target (t, first, view, &c->box, FALSE);
          if (ret != LSPF_OK)
            refuse_box (t, "target", &c->box, lspf_error_string (ret));
          else
            first->roi_type = 0;
        }
        break;
      case GST_LSPF_TARGET_COMMAND_ADD:
        if (t->list->len >= max_targets) {
          refuse_box (t, "new target", &c->box,
              "max-targets targets are tracked already");
        } else if (!start_target (t, view, &c->box, c->id, 0, FALSE, &ret)) {
          refuse_box (t, "new target", &c->box, lspf_error_string (ret));
        }
        break;
      case GST_LSPF_TARGET_COMMAND_REMOVE:
        idx = gst_lspf_targets_find_id (t, c->id);
        if (idx >= 0)
          gst_lspf_targets_remove (t, idx);
        break;
      case GST_LSPF_TARGET_COMMAND_REMOVE_AT:
        idx = find_at (t, c->box.x, c->box.y);
        if (idx >= 0)
          gst_lspf_targets_remove (t, idx);
        else
          GST_DEBUG_OBJECT (t->element, "no target at %d,%d", c->box.x,
              c->box.y);
        break;
      case GST_LSPF_TARGET_COMMAND_CLEAR:
        GST_DEBUG_OBJECT (t->element, "targets cleared");
        gst_lspf_targets_clear (t);
        break;
    }
  }
  /* max-targets may have been lowered: the latest targets go. */
  gst_lspf_targets_truncate (t, max_targets);
}

/* A meta's box as an LspfRect clipped to the frame; FALSE (with the
 * reason) when it has no pixel in it. */
static gboolean
meta_box (const GstVideoRegionOfInterestMeta * meta, const LspfFrame * view,
    LspfRect * box, const gchar ** why)
{
  if (meta->w == 0 || meta->h == 0) {
    *why = "the box is empty";
    return FALSE;
  }
  if (meta->x >= (guint) view->width || meta->y >= (guint) view->height) {
    *why = "the box is outside the frame";
    return FALSE;
  }
  box->x = meta->x;
  box->y = meta->y;
  box->width = MIN (meta->w, (guint) view->width - meta->x);
  box->height = MIN (meta->h, (guint) view->height - meta->y);
  return TRUE;
}

static void
refuse_meta (GstLspfTargets * t, const GstVideoRegionOfInterestMeta * meta,
    const gchar * why)
{
  /* A detector may send such boxes on every frame: one warning a stream,
   * then debug lines. */
  if (!t->warned_meta) {
    t->warned_meta = TRUE;
    GST_ELEMENT_WARNING (GST_ELEMENT (t->element), STREAM, FAILED,
        ("A region of interest is refused: %s", why),
        ("ROI meta %s %u,%u %ux%u refused: %s (warned once a stream, "
            "later ones are debug lines)", g_quark_to_string (meta->roi_type),
            meta->x, meta->y, meta->w, meta->h, why));
  } else {
    GST_DEBUG_OBJECT (t->element, "ROI meta %u,%u %ux%u refused: %s",
        meta->x, meta->y, meta->w, meta->h, why);
  }
}

/**
 * gst_lspf_targets_read_metas:
 * @type: the roi_type to read, 0 for any
 * @new_id: hands out the id of a target started here
 *
 * Reads the #GstVideoRegionOfInterestMeta of @buf (before any of ours is
 * added), after the update: the boxes are compared with this frame's.  A
 * box overlapping no target by GST_LSPF_TARGETS_SAME_IOU starts
 * one while fewer than @max_targets are tracked; in update mode a box
 * overlapping one re-initialises the target it overlaps most, once a
 * frame (a lost target: where it was last tracked).  Each box costs one
 * IoU per target, each target at most one model per frame, whatever the
 * number of metas.
 */
void
gst_lspf_targets_read_metas (GstLspfTargets * t, GstBuffer * buf,
    const LspfFrame * view, GstLspfTrackerRoiMetaInput mode, GQuark type,
    guint max_targets, GstLspfTargetsIdFunc new_id, gpointer user_data)
{
  gpointer state = NULL;
  GstMeta *m;

  if (mode == GST_LSPF_TRACKER_ROI_META_INPUT_IGNORE)
    return;

  while ((m = gst_buffer_iterate_meta_filtered (buf, &state,
              GST_VIDEO_REGION_OF_INTEREST_META_API_TYPE))) {
    GstVideoRegionOfInterestMeta *meta = (GstVideoRegionOfInterestMeta *) m;
    const gchar *why = NULL;
    LspfRect box;
    gdouble best_iou = 0.0;
    gint best = -1, ret;
    guint i;

    if (type != 0 && meta->roi_type != type)
      continue;
    if (!meta_box (meta, view, &box, &why)) {
      refuse_meta (t, meta, why);
      continue;
    }

    /* A lost target's box wanders over the frame: it is where it was
     * last seen. */
    for (i = 0; i < t->list->len; i++) {
      GstLspfTarget *target = gst_lspf_targets_get (t, i);
      gdouble iou = gst_lspf_rect_iou (&box,
          target->res.state == LSPF_STATE_LOST ? &target->seen :
          &target->res.box);

      if (iou > best_iou) {
        best_iou = iou;
        best = i;
      }
    }

    if (best >= 0 && best_iou >= GST_LSPF_TARGETS_SAME_IOU) {
      GstLspfTarget *target = gst_lspf_targets_get (t, best);

      /* Started or corrected this frame already: one model a frame. */
      if (mode != GST_LSPF_TRACKER_ROI_META_INPUT_UPDATE || target->just_set)
        continue;
      ret = init_target (t, target, view, &box, TRUE);
      if (ret != LSPF_OK) {
        refuse_meta (t, meta, lspf_error_string (ret));
        continue;
      }
      target->roi_type = meta->roi_type;
      GST_LOG_OBJECT (t->element, "target %u re-initialised from a ROI meta "
          "at %d,%d %dx%d (IoU %.2f)", target->id, box.x, box.y, box.width,
          box.height, best_iou);
    } else if (t->list->len < max_targets) {
      if (!start_target (t, view, &box, new_id (user_data), meta->roi_type,
              TRUE, &ret))
        refuse_meta (t, meta, lspf_error_string (ret));
    }
  }
}

/**
 * gst_lspf_targets_update:
 * @timeout: frames a target may stay lost, 0 for ever
 *
 * Tracks every target not set this frame; a target lost for more than
 * @timeout frames in a row is removed.  Returns LSPF_OK or the core's
 * error.
 */
gint
gst_lspf_targets_update (GstLspfTargets * t, const LspfFrame * view,
    guint timeout)
{
  guint i = 0;
  gint ret;

  while (i < t->list->len) {
    GstLspfTarget *target = gst_lspf_targets_get (t, i);

    if (!target->just_set) {
      ret = lspf_tracker_update (target->tracker, view, &target->res);
      if (ret == LSPF_ERROR_NO_TARGET) {
        gst_lspf_targets_remove (t, i);
        continue;
      } else if (ret != LSPF_OK) {
        return ret;
      }
      target->has_result = TRUE;
      if (target->res.state == LSPF_STATE_LOST) {
        target->lost_frames++;
      } else {
        target->lost_frames = 0;
        target->seen = target->res.box;
      }
      if (timeout > 0 && target->lost_frames > timeout) {
        GST_DEBUG_OBJECT (t->element, "target %u lost for %u frames: "
            "dropped", target->id, target->lost_frames - 1);
        gst_lspf_targets_remove (t, i);
        continue;
      }
    }
    GST_LOG_OBJECT (t->element, "target %u %s %d,%d %dx%d confidence %.3f",
        target->id, gst_lspf_state_name (target->res.state),
        target->res.box.x, target->res.box.y, target->res.box.width,
        target->res.box.height, target->res.confidence);
    i++;
  }
  return LSPF_OK;
}

/* Sets `targets` on @s: one `target` structure per target, in a
 * GValueArray as level's rms and peak, so that bindings without
 * GStreamer's own overrides (PyGObject alone) read it as a list. */
void
gst_lspf_targets_set_message_list (const GstLspfTargets * t, GstStructure * s)
{
  GValue list = G_VALUE_INIT, item = G_VALUE_INIT;
  GValueArray *arr;
  guint i;

  G_GNUC_BEGIN_IGNORE_DEPRECATIONS;
  arr = g_value_array_new (t->list->len);
  for (i = 0; i < t->list->len; i++) {
    const GstLspfTarget *target = gst_lspf_targets_get (t, i);

    if (!target->has_result)
      continue;
    g_value_init (&item, GST_TYPE_STRUCTURE);
    g_value_take_boxed (&item, gst_structure_new ("target",
            "id", G_TYPE_UINT, target->id,
            "x", G_TYPE_INT, target->res.box.x,
            "y", G_TYPE_INT, target->res.box.y,
            "width", G_TYPE_INT, target->res.box.width,
            "height", G_TYPE_INT, target->res.box.height,
            "confidence", G_TYPE_DOUBLE, target->res.confidence,
            "state", G_TYPE_STRING, gst_lspf_state_name (target->res.state),
            NULL));
    g_value_array_append (arr, &item);
    g_value_unset (&item);
  }
  g_value_init (&list, g_value_array_get_type ());
  g_value_take_boxed (&list, arr);
  G_GNUC_END_IGNORE_DEPRECATIONS;
  gst_structure_take_value (s, "targets", &list);
}

/* One ROI meta per target: id the target's, roi_type the meta's it came
 * from or "object", parameters "lspftracker" with id, confidence, state. */
void
gst_lspf_targets_add_metas (const GstLspfTargets * t, GstBuffer * buf)
{
  static GQuark object = 0;
  guint i;

  if (!object)
    object = g_quark_from_static_string ("object");

  for (i = 0; i < t->list->len; i++) {
    const GstLspfTarget *target = gst_lspf_targets_get (t, i);
    const LspfResult *res = &target->res;
    GstVideoRegionOfInterestMeta *meta;

    if (!target->has_result)
      continue;
    meta = gst_buffer_add_video_region_of_interest_meta_id (buf,
        target->roi_type ? target->roi_type : object, MAX (res->box.x, 0),
        MAX (res->box.y, 0), MAX (res->box.width, 0), MAX (res->box.height, 0));
    meta->id = (gint) MIN (target->id, (guint) G_MAXINT);
    gst_video_region_of_interest_meta_add_param (meta,
        gst_structure_new ("lspftracker",
            "id", G_TYPE_UINT, target->id,
            "confidence", G_TYPE_DOUBLE, res->confidence,
            "state", G_TYPE_STRING, gst_lspf_state_name (res->state), NULL));
  }
}
