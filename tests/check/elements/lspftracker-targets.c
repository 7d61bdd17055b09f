/* gst-lspf: unit tests of lspftracker's several targets
 *
 * Synthetic RGB frames: a red square (A) moving right and down and a blue
 * square (B) moving left along the bottom, apart at all times, over a
 * cluttered, low-saturation background.
 *
 * SPDX-License-Identifier: LGPL-2.1-or-later
 */
#include <string.h>

#include <gst/check/gstcheck.h>
#include <gst/check/gstharness.h>
#include <gst/video/video.h>
#include <gst/video/navigation.h>
#include "lspf-harness.h"

#define W 160
#define H 120
#define SQ 20

/* Top-left corners of the squares in frame @n. */
static void
pos_a (gint n, gint * x, gint * y)
{
  *x = 20 + 3 * n;
  *y = 10 + 2 * n;
}

static void
pos_b (gint n, gint * x, gint * y)
{
  *x = 130 - 3 * n;
  *y = 96;
}

/* Frame @n with square A unless !@a, square B unless !@b. */
static GstBuffer *
make_frame2 (gint n, gboolean a, gboolean b)
{
  GstBuffer *buf = gst_buffer_new_allocate (NULL, W * H * 3, NULL);
  GstMapInfo map;
  gint x, y, ax, ay, bx, by;

  pos_a (n, &ax, &ay);
  pos_b (n, &bx, &by);
  fail_unless (gst_buffer_map (buf, &map, GST_MAP_WRITE));
  for (y = 0; y < H; y++) {
    guint8 *p = map.data + y * W * 3;

    for (x = 0; x < W; x++, p += 3) {
      guint32 k = ((x / 8) * 73856093u) ^ ((y / 8) * 19349663u);
      gint l = 60 + (k % 130);

      k = k * 2654435761u;
      p[0] = l + ((k >> 8) % 16);
      p[1] = l + ((k >> 12) % 16);
      p[2] = l + ((k >> 16) % 16);
      if (a && x >= ax && x < ax + SQ && y >= ay && y < ay + SQ) {
        p[0] = 230;
        p[1] = 40;
        p[2] = 40;
      }
      if (b && x >= bx && x < bx + SQ && y >= by && y < by + SQ) {
        p[0] = 40;
        p[1] = 70;
        p[2] = 230;
      }
    }
  }
  gst_buffer_unmap (buf, &map);
  GST_BUFFER_PTS (buf) = n * 40 * GST_MSECOND;
  GST_BUFFER_DURATION (buf) = 40 * GST_MSECOND;
  return buf;
}

static GstBuffer *
make_frame (gint n)
{
  return make_frame2 (n, TRUE, TRUE);
}

#define MAX_T 70

typedef struct
{
  guint id;
  gint x, y, width, height;
  gdouble confidence;
  gchar state[16];
} Target;

typedef struct
{
  /* today's fields: the first target */
  gint x, y, width, height;
  gchar state[16];
  guint n;
  Target t[MAX_T];
} Result;

/* The message's `targets`: a GValueArray of `target` structures. */
G_GNUC_BEGIN_IGNORE_DEPRECATIONS;
/* g_value_array_get_type (): the G_TYPE_VALUE_ARRAY macro warns even
 * here. */
static gboolean
targets_holds (const GValue * v)
{
  return v && G_VALUE_HOLDS (v, g_value_array_get_type ());
}

static guint
targets_len (const GValue * v)
{
  GValueArray *a;

  if (!targets_holds (v))
    return 0;
  a = g_value_get_boxed (v);
  return a ? a->n_values : 0;
}

static const GstStructure *
targets_nth (const GValue * v, guint i)
{
  GValueArray *a = g_value_get_boxed (v);

  return gst_value_get_structure (&a->values[i]);
}
G_GNUC_END_IGNORE_DEPRECATIONS;

static void
read_target (const GstStructure * s, Target * t)
{
  fail_unless (gst_structure_has_name (s, "target"));
  fail_unless (gst_structure_get (s, "id", G_TYPE_UINT, &t->id,
          "x", G_TYPE_INT, &t->x, "y", G_TYPE_INT, &t->y,
          "width", G_TYPE_INT, &t->width, "height", G_TYPE_INT, &t->height,
          "confidence", G_TYPE_DOUBLE, &t->confidence, NULL));
  g_strlcpy (t->state, gst_structure_get_string (s, "state"),
      sizeof (t->state));
}

/* Warnings seen by pop_result() and count_warnings(). */
static gint n_warnings;

/* Pops the next lspftracker message, FALSE when there is none. */
static gboolean
pop_result (GstBus * bus, Result * r)
{
  GstMessage *msg;
  const GstStructure *s;
  const GValue *list;
  guint i;

  while ((msg = gst_bus_pop (bus))) {
    if (GST_MESSAGE_TYPE (msg) == GST_MESSAGE_WARNING)
      n_warnings++;
    s = gst_message_get_structure (msg);
    if (GST_MESSAGE_TYPE (msg) == GST_MESSAGE_ELEMENT
        && gst_structure_has_name (s, "lspftracker"))
      break;
    gst_message_unref (msg);
  }
  if (!msg)
    return FALSE;

  memset (r, 0, sizeof (*r));
  fail_unless (gst_structure_get (s, "x", G_TYPE_INT, &r->x, "y",
          G_TYPE_INT, &r->y, "width", G_TYPE_INT, &r->width, "height",
          G_TYPE_INT, &r->height, NULL));
  g_strlcpy (r->state, gst_structure_get_string (s, "state"),
      sizeof (r->state));
  list = gst_structure_get_value (s, "targets");
  fail_unless (targets_holds (list));
  r->n = targets_len (list);
  fail_unless (r->n >= 1 && r->n <= MAX_T);
  for (i = 0; i < r->n; i++)
    read_target (targets_nth (list, i), &r->t[i]);
  /* The first target's fields are today's fields. */
  fail_unless_equals_int (r->t[0].x, r->x);
  fail_unless_equals_int (r->t[0].y, r->y);
  fail_unless_equals_int (r->t[0].width, r->width);
  fail_unless_equals_int (r->t[0].height, r->height);
  fail_unless_equals_string (r->t[0].state, r->state);
  gst_message_unref (msg);
  return TRUE;
}

/* Pushes @buf, pops its message (FALSE: none), drops the output. */
static gboolean
frame_result (GstHarness * h, GstBus * bus, GstBuffer * buf, Result * r)
{
  GstBuffer *out = gst_harness_push_and_pull (h, buf);

  fail_unless (out != NULL);
  gst_buffer_unref (out);
  return pop_result (bus, r);
}

static const Target *
find_target (const Result * r, guint id)
{
  guint i;

  for (i = 0; i < r->n; i++)
    if (r->t[i].id == id)
      return &r->t[i];
  return NULL;
}

/* The warnings posted since the last call. */
static gint
count_warnings (GstBus * bus)
{
  GstMessage *msg;
  gint n;

  while ((msg = gst_bus_pop (bus))) {
    if (GST_MESSAGE_TYPE (msg) == GST_MESSAGE_WARNING)
      n_warnings++;
    gst_message_unref (msg);
  }
  n = n_warnings;
  n_warnings = 0;
  return n;
}

static gint
add_target (GstHarness * h, gint x, gint y, gint w, gint hh)
{
  gint id = 0;

  g_signal_emit_by_name (h->element, "add-target", x, y, w, hh, &id);
  return id;
}

static gboolean
remove_target (GstHarness * h, guint id)
{
  gboolean ok = FALSE;

  g_signal_emit_by_name (h->element, "remove-target", id, &ok);
  return ok;
}

#define assert_near(a, b, tol) \
  fail_unless (ABS ((a) - (b)) <= (tol), "%s = %d, expected %d +- %d", \
      #a, (gint) (a), (gint) (b), (gint) (tol))

static GstHarness *
harness_new (GstBus ** bus)
{
  GstHarness *h;

  n_warnings = 0;
  h = lspf_harness_new ("RGB", W, H, NULL, bus);

  g_object_set (h->element, "seed", (guint64) 5, "draw-rect", FALSE, NULL);
  return h;
}

/* ---- properties ---- */

GST_START_TEST (test_target_properties)
{
  GstElement *e = gst_element_factory_make ("lspftracker", NULL);
  GParamSpec *p;
  gint max, timeout, input;
  gchar *type;

  g_object_get (e, "max-targets", &max, "target-timeout", &timeout,
      "roi-meta-input", &input, "roi-meta-type", &type, NULL);
  fail_unless_equals_int (max, 1);
  fail_unless_equals_int (timeout, 0);
  fail_unless_equals_int (input, 0);
  fail_unless_equals_string (type, "");
  g_free (type);

  p = g_object_class_find_property (G_OBJECT_GET_CLASS (e), "max-targets");
  fail_unless_equals_int (G_PARAM_SPEC_INT (p)->minimum, 1);
  fail_unless_equals_int (G_PARAM_SPEC_INT (p)->maximum, 64);
  fail_unless (p->flags & GST_PARAM_MUTABLE_PLAYING);
  p = g_object_class_find_property (G_OBJECT_GET_CLASS (e), "roi-meta-input");
  fail_unless_equals_string (g_type_name (p->value_type),
      "GstLspfTrackerRoiMetaInput");

  gst_util_set_object_arg (G_OBJECT (e), "roi-meta-input", "update");
  gst_util_set_object_arg (G_OBJECT (e), "roi-meta-type", "face");
  g_object_get (e, "roi-meta-input", &input, "roi-meta-type", &type, NULL);
  fail_unless_equals_int (input, 2);
  fail_unless_equals_string (type, "face");
  g_free (type);
  gst_object_unref (e);
}

GST_END_TEST;

/* ---- adding and removing ---- */

GST_START_TEST (test_signals_add_remove)
{
  GstBus *bus;
  GstHarness *h = harness_new (&bus);
  Result r;
  gint ax, ay, bx, by, id;

  g_object_set (h->element, "max-targets", 2, NULL);
  pos_a (0, &ax, &ay);
  pos_b (0, &bx, &by);
  fail_unless_equals_int (add_target (h, ax, ay, SQ, SQ), 1);
  fail_unless_equals_int (add_target (h, bx, by, SQ, SQ), 2);
  /* Full (counting what is queued): refused with a warning. */
  fail_unless_equals_int (add_target (h, 0, 0, SQ, SQ), -1);
  fail_unless (count_warnings (bus) >= 1);

  fail_unless (frame_result (h, bus, make_frame (0), &r));
  fail_unless_equals_int (r.n, 2);
  fail_unless_equals_int (r.t[0].id, 1);
  fail_unless_equals_int (r.t[0].x, ax);
  fail_unless_equals_int (r.t[1].id, 2);
  fail_unless_equals_int (r.t[1].x, bx);
  fail_unless_equals_int (r.t[1].y, by);
  fail_unless_equals_float (r.t[1].confidence, 1.0);

  /* Removing the first: the second becomes the first. */
  fail_unless (remove_target (h, 1));
  fail_if (remove_target (h, 1));
  fail_if (remove_target (h, 77));
  fail_unless (frame_result (h, bus, make_frame (1), &r));
  fail_unless_equals_int (r.n, 1);
  fail_unless_equals_int (r.t[0].id, 2);
  pos_b (1, &bx, &by);
  assert_near (r.x, bx, 4);

  /* Ids are never reused; the template box for width 0. */
  g_object_set (h->element, "template-width", 10, "template-height", 12, NULL);
  pos_a (2, &ax, &ay);
  id = add_target (h, ax + 10, ay + 10, 0, 0);
  fail_unless_equals_int (id, 3);
  fail_unless (frame_result (h, bus, make_frame (2), &r));
  fail_unless_equals_int (r.n, 2);
  fail_unless_equals_int (r.t[1].id, 3);
  fail_unless_equals_int (r.t[1].x, ax + 5);
  fail_unless_equals_int (r.t[1].y, ay + 4);
  fail_unless_equals_int (r.t[1].width, 10);
  fail_unless_equals_int (r.t[1].height, 12);

  /* Added and removed before a frame: never tracked, id not reused. */
  g_signal_emit_by_name (h->element, "clear-target");
  id = add_target (h, ax, ay, SQ, SQ);
  fail_unless_equals_int (id, 4);
  fail_unless (remove_target (h, 4));
  fail_if (frame_result (h, bus, make_frame (3), &r));
  fail_unless_equals_int (add_target (h, ax, ay, SQ, SQ), 5);

  /* set-target replaces every target by a new one. */
  fail_unless_equals_int (add_target (h, bx, by, SQ, SQ), 6);
  fail_unless (frame_result (h, bus, make_frame (4), &r));
  fail_unless_equals_int (r.n, 2);
  g_signal_emit_by_name (h->element, "set-target", bx, by, SQ, SQ);
  fail_unless (frame_result (h, bus, make_frame (5), &r));
  fail_unless_equals_int (r.n, 1);
  fail_unless_equals_int (r.t[0].id, 7);

  /* A box outside the frame is refused with a warning at the frame. */
  count_warnings (bus);
  fail_unless_equals_int (add_target (h, W + 10, H + 10, SQ, SQ), 8);
  fail_unless (frame_result (h, bus, make_frame (6), &r));
  fail_unless_equals_int (r.n, 1);
  fail_unless_equals_int (count_warnings (bus), 1);
  lspf_harness_free (h, bus);
}

GST_END_TEST;

static void
push_mouse (GstHarness * h, gint button, GstNavigationModifierType mods,
    gdouble x0, gdouble y0, gdouble x1, gdouble y1)
{
  fail_unless (gst_harness_push_upstream_event (h,
          gst_navigation_event_new_mouse_button_press (button, x0, y0, mods)));
  fail_unless (gst_harness_push_upstream_event (h,
          gst_navigation_event_new_mouse_button_release (button, x1, y1,
              mods)));
}

GST_START_TEST (test_clicks_with_modifiers)
{
  GstBus *bus;
  GstHarness *h = harness_new (&bus);
  GstNavigationModifierType shift = GST_NAVIGATION_MODIFIER_SHIFT_MASK;
  Result r;
  gint n = 0, ax, ay, bx, by;
  guint first_id;

  g_object_set (h->element, "max-targets", 3, "template-width", SQ,
      "template-height", SQ, NULL);

  /* A left click selects A. */
  pos_a (n, &ax, &ay);
  push_mouse (h, 1, 0, ax + SQ / 2, ay + SQ / 2, ax + SQ / 2, ay + SQ / 2);
  fail_unless (frame_result (h, bus, make_frame (n++), &r));
  fail_unless_equals_int (r.n, 1);
  fail_unless_equals_int (r.x, ax);
  first_id = r.t[0].id;

  /* Shift + click adds B; Shift + drag adds a third box. */
  pos_b (n, &bx, &by);
  push_mouse (h, 1, shift, bx + SQ / 2, by + SQ / 2, bx + SQ / 2, by + SQ / 2);
  push_mouse (h, 1, shift, 70, 40, 90, 60);
  fail_unless (frame_result (h, bus, make_frame (n++), &r));
  fail_unless_equals_int (r.n, 3);
  fail_unless_equals_int (r.t[0].id, first_id);
  fail_unless_equals_int (r.t[1].x, bx);
  fail_unless_equals_int (r.t[1].y, by);
  fail_unless_equals_int (r.t[2].x, 70);
  fail_unless_equals_int (r.t[2].width, 20);
  fail_unless (r.t[1].id > first_id && r.t[2].id > r.t[1].id);

  /* Full: a fourth Shift + click is refused, with a warning. */
  count_warnings (bus);
  push_mouse (h, 1, shift, 10, 60, 10, 60);
  fail_unless (frame_result (h, bus, make_frame (n++), &r));
  fail_unless_equals_int (r.n, 3);
  fail_unless_equals_int (count_warnings (bus), 1);

  /* Shift + right click on B's box removes B alone; beside every box,
   * nothing. */
  push_mouse (h, 3, shift, r.t[1].x + 3, r.t[1].y + 3, r.t[1].x + 3,
      r.t[1].y + 3);
  push_mouse (h, 3, shift, 2, 2, 2, 2);
  {
    guint b_id = r.t[1].id, c_id = r.t[2].id;

    fail_unless (frame_result (h, bus, make_frame (n++), &r));
    fail_unless_equals_int (r.n, 2);
    fail_unless_equals_int (r.t[0].id, first_id);
    fail_unless_equals_int (r.t[1].id, c_id);
    fail_if (find_target (&r, b_id));
  }

  /* A plain click replaces all by one, with a new id. */
  pos_a (n, &ax, &ay);
  push_mouse (h, 1, 0, ax + SQ / 2, ay + SQ / 2, ax + SQ / 2, ay + SQ / 2);
  fail_unless (frame_result (h, bus, make_frame (n++), &r));
  fail_unless_equals_int (r.n, 1);
  fail_unless (r.t[0].id > first_id + 2);

  /* A right click clears all. */
  push_mouse (h, 1, shift, 70, 40, 90, 60);
  fail_unless (frame_result (h, bus, make_frame (n++), &r));
  fail_unless_equals_int (r.n, 2);
  push_mouse (h, 3, 0, 5, 5, 5, 5);
  fail_if (frame_result (h, bus, make_frame (n++), &r));
  lspf_harness_free (h, bus);
}

GST_END_TEST;

/* ---- tracking several ---- */

/* The boxes of A or B (@which 0, 1) tracked alone over @n frames. */
static void
track_alone (gint which, gint n_frames, Target * out)
{
  GstBus *bus;
  GstHarness *h = harness_new (&bus);
  Result r;
  gint n, x, y;

  if (which == 0)
    pos_a (0, &x, &y);
  else
    pos_b (0, &x, &y);
  g_signal_emit_by_name (h->element, "set-target", x, y, SQ, SQ);
  for (n = 0; n < n_frames; n++) {
    fail_unless (frame_result (h, bus, make_frame (n), &r));
    fail_unless_equals_int (r.n, 1);
    out[n] = r.t[0];
  }
  lspf_harness_free (h, bus);
}

GST_START_TEST (test_two_targets_as_alone)
{
  const gint n_frames = 25;
  Target alone[2][25];
  GstBus *bus;
  GstHarness *h;
  Result r;
  gint n, k, x, y;

  track_alone (0, n_frames, alone[0]);
  track_alone (1, n_frames, alone[1]);

  h = harness_new (&bus);
  g_object_set (h->element, "max-targets", 2, NULL);
  pos_a (0, &x, &y);
  fail_unless_equals_int (add_target (h, x, y, SQ, SQ), 1);
  pos_b (0, &x, &y);
  fail_unless_equals_int (add_target (h, x, y, SQ, SQ), 2);
  for (n = 0; n < n_frames; n++) {
    fail_unless (frame_result (h, bus, make_frame (n), &r));
    fail_unless_equals_int (r.n, 2);
    for (k = 0; k < 2; k++) {
      const Target *t = find_target (&r, k + 1);

      fail_unless (t != NULL);
      if (k == 0)
        pos_a (n, &x, &y);
      else
        pos_b (n, &x, &y);
      /* On its square (the box's centre inside it, the evaluation's "on
       * target"; the box lags the square by a few pixels on some frames,
       * and its size moves), and exactly where it was tracked alone:
       * targets share nothing. */
      fail_unless (t->x + t->width / 2 >= x && t->x + t->width / 2 < x + SQ
          && t->y + t->height / 2 >= y && t->y + t->height / 2 < y + SQ,
          "target %d's box %d,%d %dx%d off its square at %d,%d", k + 1,
          t->x, t->y, t->width, t->height, x, y);
      fail_unless_equals_string (t->state, "tracking");
      fail_unless_equals_int (t->x, alone[k][n].x);
      fail_unless_equals_int (t->y, alone[k][n].y);
      fail_unless_equals_int (t->width, alone[k][n].width);
      fail_unless_equals_float (t->confidence, alone[k][n].confidence);
    }
  }
  lspf_harness_free (h, bus);
}

GST_END_TEST;

GST_START_TEST (test_target_timeout)
{
  gint timeout;

  for (timeout = 0; timeout <= 3; timeout += 3) {
    GstBus *bus;
    GstHarness *h = harness_new (&bus);
    Result r;
    gint n, x, y, lost = 0;

    g_object_set (h->element, "max-targets", 2, "target-timeout", timeout,
        NULL);
    pos_a (0, &x, &y);
    add_target (h, x, y, SQ, SQ);
    pos_b (0, &x, &y);
    add_target (h, x, y, SQ, SQ);
    for (n = 0; n < 4; n++)
      fail_unless (frame_result (h, bus, make_frame (n), &r));
    /* A goes; B stays. */
    for (; n < 20; n++) {
      fail_unless (frame_result (h, bus, make_frame2 (n, FALSE, TRUE), &r));
      if (find_target (&r, 1)) {
        if (strcmp (find_target (&r, 1)->state, "lost") == 0)
          lost++;
      }
      fail_unless (find_target (&r, 2) != NULL);
    }
    if (timeout == 0) {
      /* Searched for as long as it takes, with its id. */
      fail_unless (find_target (&r, 1) != NULL);
      fail_unless (lost >= 10);
    } else {
      /* Reported lost for exactly target-timeout frames, then dropped. */
      fail_unless_equals_int (lost, timeout);
      fail_unless_equals_int (r.n, 1);
      fail_unless_equals_int (r.t[0].id, 2);
    }
    lspf_harness_free (h, bus);
  }
}

GST_END_TEST;

GST_START_TEST (test_max_targets_lowered_and_initial)
{
  GstBus *bus;
  GstHarness *h = harness_new (&bus);
  Result r;
  gint x, y;

  g_object_set (h->element, "max-targets", 3, NULL);
  pos_a (0, &x, &y);
  add_target (h, x, y, SQ, SQ);
  pos_b (0, &x, &y);
  add_target (h, x, y, SQ, SQ);
  add_target (h, 70, 40, SQ, SQ);
  fail_unless (frame_result (h, bus, make_frame (0), &r));
  fail_unless_equals_int (r.n, 3);

  /* object-initial-* re-targets the first_id, keeping its id. */
  g_object_set (h->element, "object-initial-x", 60, "object-initial-y", 30,
      "object-initial-width", 24, "object-initial-height", 22, NULL);
  fail_unless (frame_result (h, bus, make_frame (1), &r));
  fail_unless_equals_int (r.n, 3);
  fail_unless_equals_int (r.t[0].id, 1);
  fail_unless_equals_int (r.x, 60);
  fail_unless_equals_int (r.y, 30);
  fail_unless_equals_int (r.width, 24);
  fail_unless_equals_int (r.t[1].id, 2);
  fail_unless_equals_int (r.t[2].id, 3);

  /* Fewer allowed: the latest go. */
  g_object_set (h->element, "max-targets", 1, NULL);
  fail_unless (frame_result (h, bus, make_frame (2), &r));
  fail_unless_equals_int (r.n, 1);
  fail_unless_equals_int (r.t[0].id, 1);
  lspf_harness_free (h, bus);
}

GST_END_TEST;

GST_START_TEST (test_ids_restart_each_stream)
{
  GstBus *bus;
  GstHarness *h = harness_new (&bus);
  GstCaps *caps;
  GstSegment seg;
  Result r;
  gint x, y;

  g_object_set (h->element, "max-targets", 2, NULL);
  pos_a (0, &x, &y);
  fail_unless_equals_int (add_target (h, x, y, SQ, SQ), 1);
  fail_unless_equals_int (add_target (h, x + 60, y, SQ, SQ), 2);
  fail_unless (frame_result (h, bus, make_frame (0), &r));
  fail_unless_equals_int (r.t[1].id, 2);

  fail_unless_equals_int (gst_element_set_state (h->element,
          GST_STATE_READY), GST_STATE_CHANGE_SUCCESS);
  fail_unless_equals_int (gst_element_set_state (h->element,
          GST_STATE_PLAYING), GST_STATE_CHANGE_SUCCESS);
  fail_unless (gst_harness_push_event (h,
          gst_event_new_stream_start ("again")));
  caps = gst_caps_from_string ("video/x-raw,format=RGB,width=160,height=120,"
      "framerate=25/1");
  fail_unless (gst_harness_push_event (h, gst_event_new_caps (caps)));
  gst_caps_unref (caps);
  gst_segment_init (&seg, GST_FORMAT_TIME);
  fail_unless (gst_harness_push_event (h, gst_event_new_segment (&seg)));

  /* Nothing tracked after a restart; ids from 1 again. */
  fail_if (frame_result (h, bus, make_frame (0), &r));
  fail_unless_equals_int (add_target (h, x, y, SQ, SQ), 1);
  fail_unless (frame_result (h, bus, make_frame (1), &r));
  fail_unless_equals_int (r.t[0].id, 1);
  lspf_harness_free (h, bus);
}

GST_END_TEST;

/* ---- output ---- */

GST_START_TEST (test_metas_per_target)
{
  GstBus *bus;
  GstHarness *h = harness_new (&bus);
  GstBuffer *out;
  gpointer state = NULL;
  GstMeta *m;
  gint x, y, n = 0;
  guint seen = 0;

  g_object_set (h->element, "max-targets", 2, NULL);
  pos_a (0, &x, &y);
  add_target (h, x, y, SQ, SQ);
  pos_b (0, &x, &y);
  add_target (h, x, y, SQ, SQ);
  out = gst_harness_push_and_pull (h, make_frame (0));
  while ((m = gst_buffer_iterate_meta_filtered (out, &state,
              GST_VIDEO_REGION_OF_INTEREST_META_API_TYPE))) {
    GstVideoRegionOfInterestMeta *meta = (GstVideoRegionOfInterestMeta *) m;
    const GstStructure *p =
        gst_video_region_of_interest_meta_get_param (meta, "lspftracker");
    guint id;
    gdouble conf;

    fail_unless (p != NULL);
    fail_unless (gst_structure_get_uint (p, "id", &id));
    fail_unless_equals_int (meta->id, id);
    fail_unless (gst_structure_get_double (p, "confidence", &conf));
    fail_unless_equals_float (conf, 1.0);
    fail_unless_equals_string (gst_structure_get_string (p, "state"),
        "tracking");
    if (id == 1)
      pos_a (0, &x, &y);
    else
      pos_b (0, &x, &y);
    fail_unless_equals_int (meta->x, x);
    fail_unless_equals_int (meta->y, y);
    fail_unless_equals_int (meta->w, SQ);
    seen |= 1 << id;
    n++;
  }
  fail_unless_equals_int (n, 2);
  fail_unless_equals_int (seen, 6);
  gst_buffer_unref (out);
  lspf_harness_free (h, bus);
}

GST_END_TEST;

/* In state-change mode a message comes when a target is added, lost or
 * removed, not on every frame. */
GST_START_TEST (test_state_change_messages)
{
  GstBus *bus;
  GstHarness *h = harness_new (&bus);
  Result r;
  gint n, x, y, count = 0;

  g_object_set (h->element, "max-targets", 2, "message-mode",
      1 /* state-change */ , NULL);
  pos_a (0, &x, &y);
  add_target (h, x, y, SQ, SQ);
  for (n = 0; n < 3; n++)
    count += frame_result (h, bus, make_frame (n), &r);
  fail_unless_equals_int (count, 1);
  pos_b (n, &x, &y);
  add_target (h, x, y, SQ, SQ);
  fail_unless (frame_result (h, bus, make_frame (n++), &r));
  fail_unless_equals_int (r.n, 2);
  fail_if (frame_result (h, bus, make_frame (n++), &r));
  fail_unless (remove_target (h, 1));
  fail_unless (frame_result (h, bus, make_frame (n++), &r));
  fail_unless_equals_int (r.n, 1);
  fail_if (frame_result (h, bus, make_frame (n++), &r));
  lspf_harness_free (h, bus);
}

GST_END_TEST;

/* With several targets each box has its id written above it; with one
 * target only the box is drawn, as before. */
GST_START_TEST (test_draw_ids)
{
  gint max;

  for (max = 1; max <= 2; max++) {
    GstBus *bus;
    GstHarness *h = harness_new (&bus);
    GstBuffer *in = make_frame (0), *out;
    GstMapInfo a, b;
    gint x, y, px, py, changed = 0;

    g_object_set (h->element, "max-targets", max, "draw-rect", TRUE,
        "line-thickness", 1, "box-color", 0xff00ff00, NULL);
    pos_b (0, &x, &y);
    add_target (h, x, y, SQ, SQ);
    out = gst_harness_push_and_pull (h, gst_buffer_copy_deep (in));
    fail_unless (gst_buffer_map (in, &a, GST_MAP_READ));
    fail_unless (gst_buffer_map (out, &b, GST_MAP_READ));
    /* The 6 rows above the box. */
    for (py = y - 6; py < y; py++)
      for (px = x; px < x + SQ; px++) {
        const guint8 *q = b.data + (py * W + px) * 3;

        if (memcmp (a.data + (py * W + px) * 3, q, 3) != 0) {
          changed++;
          fail_unless (q[0] == 0 && q[1] == 255 && q[2] == 0);
        }
      }
    gst_buffer_unmap (in, &a);
    gst_buffer_unmap (out, &b);
    /* "1" in the 3x5 font at scale 1 lights 8 pixels. */
    fail_unless_equals_int (changed, max == 1 ? 0 : 8);
    gst_buffer_unref (in);
    gst_buffer_unref (out);
    lspf_harness_free (h, bus);
  }
}

GST_END_TEST;

/* ---- ROI metas from upstream ---- */

static GstBuffer *
with_meta (GstBuffer * buf, const gchar * type, guint x, guint y, guint w,
    guint hh)
{
  gst_buffer_add_video_region_of_interest_meta (buf, type, x, y, w, hh);
  return buf;
}

GST_START_TEST (test_roi_meta_ignored_by_default)
{
  GstBus *bus;
  GstHarness *h = harness_new (&bus);
  Result r;
  gint x, y;

  g_object_set (h->element, "max-targets", 4, NULL);
  pos_a (0, &x, &y);
  fail_if (frame_result (h, bus, with_meta (make_frame (0), "face", x, y, SQ,
              SQ), &r));
  lspf_harness_free (h, bus);
}

GST_END_TEST;

GST_START_TEST (test_roi_meta_new)
{
  GstBus *bus;
  GstHarness *h = harness_new (&bus);
  GstBuffer *buf, *out;
  gpointer state = NULL;
  GstMeta *m;
  Result r;
  gint n, ax, ay, bx, by, ours = 0;

  g_object_set (h->element, "max-targets", 4, "roi-meta-input", 1, NULL);
  pos_a (0, &ax, &ay);
  pos_b (0, &bx, &by);
  buf = with_meta (make_frame (0), "face", ax, ay, SQ, SQ);
  with_meta (buf, "car", bx, by, SQ, SQ);
  out = gst_harness_push_and_pull (h, buf);
  fail_unless (pop_result (bus, &r));
  fail_unless_equals_int (r.n, 2);
  fail_unless_equals_int (r.t[0].id, 1);
  fail_unless_equals_int (r.t[0].x, ax);
  fail_unless_equals_int (r.t[1].id, 2);
  fail_unless_equals_int (r.t[1].x, bx);
  /* Ours carry the class of the box they came from, beside upstream's. */
  while ((m = gst_buffer_iterate_meta_filtered (out, &state,
              GST_VIDEO_REGION_OF_INTEREST_META_API_TYPE))) {
    GstVideoRegionOfInterestMeta *meta = (GstVideoRegionOfInterestMeta *) m;

    if (!gst_video_region_of_interest_meta_get_param (meta, "lspftracker"))
      continue;
    ours++;
    fail_unless_equals_string (g_quark_to_string (meta->roi_type),
        meta->id == 1 ? "face" : "car");
  }
  fail_unless_equals_int (ours, 2);
  gst_buffer_unref (out);

  /* Boxes on the tracked targets (a little off) start nothing; new mode
   * does not move them either. */
  for (n = 1; n < 5; n++) {
    pos_a (n, &ax, &ay);
    pos_b (n, &bx, &by);
    buf = with_meta (make_frame (n), "face", ax + 3, ay + 2, SQ, SQ);
    with_meta (buf, "car", bx - 2, by, SQ, SQ);
    fail_unless (frame_result (h, bus, buf, &r));
    fail_unless_equals_int (r.n, 2);
    fail_unless (r.t[0].x != ax + 3 || r.t[0].confidence < 1.0);
  }
  /* A box apart from both starts a third. */
  buf = with_meta (make_frame (n), "face", 70, 40, SQ, SQ);
  fail_unless (frame_result (h, bus, buf, &r));
  fail_unless_equals_int (r.n, 3);
  fail_unless_equals_int (r.t[2].id, 3);
  fail_unless_equals_int (r.t[2].x, 70);
  lspf_harness_free (h, bus);
}

GST_END_TEST;

GST_START_TEST (test_roi_meta_update)
{
  GstBus *bus;
  GstHarness *h = harness_new (&bus);
  GstBuffer *buf;
  Result r, last;
  gint n = 0, ax, ay;

  g_object_set (h->element, "max-targets", 2, "roi-meta-input", 2, NULL);
  pos_a (0, &ax, &ay);
  fail_unless (frame_result (h, bus, with_meta (make_frame (n++), "face", ax,
              ay, SQ, SQ), &r));
  fail_unless_equals_int (r.n, 1);
  for (; n < 4; n++)
    fail_unless (frame_result (h, bus, make_frame (n), &r));

  /* A correction overlapping the target: its box is taken, id kept. */
  pos_a (n, &ax, &ay);
  buf = with_meta (make_frame (n++), "face", ax + 3, ay + 3, SQ + 2, SQ);
  fail_unless (frame_result (h, bus, buf, &r));
  fail_unless_equals_int (r.n, 1);
  fail_unless_equals_int (r.t[0].id, 1);
  fail_unless_equals_int (r.x, ax + 3);
  fail_unless_equals_int (r.y, ay + 3);
  fail_unless_equals_int (r.width, SQ + 2);
  fail_unless_equals_float (r.t[0].confidence, 1.0);

  /* Lost while A is gone, then found again through a box where it was
   * last tracked, same id. */
  last = r;
  for (; n < 14; n++) {
    fail_unless (frame_result (h, bus, make_frame2 (n, FALSE, TRUE), &r));
    if (strcmp (r.state, "tracking") == 0)
      last = r;
  }
  fail_unless_equals_string (r.state, "lost");
  fail_unless_equals_int (r.t[0].id, 1);
  buf = with_meta (make_frame2 (n, FALSE, TRUE), "face", last.x + 1, last.y,
      last.width, last.height);
  fail_unless (frame_result (h, bus, buf, &r));
  fail_unless_equals_int (r.n, 1);
  fail_unless_equals_int (r.t[0].id, 1);
  fail_unless_equals_string (r.state, "tracking");
  lspf_harness_free (h, bus);
}

GST_END_TEST;

GST_START_TEST (test_roi_meta_type_filter)
{
  GstBus *bus;
  GstHarness *h = harness_new (&bus);
  GstBuffer *buf;
  Result r;
  gint ax, ay, bx, by;

  g_object_set (h->element, "max-targets", 4, "roi-meta-input", 1,
      "roi-meta-type", "face", NULL);
  pos_a (0, &ax, &ay);
  pos_b (0, &bx, &by);
  buf = with_meta (make_frame (0), "car", ax, ay, SQ, SQ);
  with_meta (buf, "face", bx, by, SQ, SQ);
  fail_unless (frame_result (h, bus, buf, &r));
  fail_unless_equals_int (r.n, 1);
  fail_unless_equals_int (r.x, bx);

  /* Back to any type. */
  g_object_set (h->element, "roi-meta-type", "", NULL);
  pos_a (1, &ax, &ay);
  buf = with_meta (make_frame (1), "car", ax, ay, SQ, SQ);
  fail_unless (frame_result (h, bus, buf, &r));
  fail_unless_equals_int (r.n, 2);
  lspf_harness_free (h, bus);
}

GST_END_TEST;

/* Boxes outside the frame, empty or huge, and thousands per buffer on
 * every frame: refused with one warning, never more targets than allowed,
 * and the frames flow. */
GST_START_TEST (test_roi_meta_hostile)
{
  GstBus *bus;
  GstHarness *h = harness_new (&bus);
  Result r;
  gint n, k, mode;

  for (mode = 1; mode <= 2; mode++) {
    g_object_set (h->element, "max-targets", 8, "roi-meta-input", mode, NULL);
    g_signal_emit_by_name (h->element, "clear-target");
    for (n = 0; n < 10; n++) {
      GstBuffer *buf = make_frame (n);
      guint32 s = n + 1;

      with_meta (buf, "x", W, 0, 10, 10);
      with_meta (buf, "x", 0, H + 100, 10, 10);
      with_meta (buf, "x", 5, 5, 0, 10);
      with_meta (buf, "x", 5, 5, 10, 0);
      with_meta (buf, "x", G_MAXUINT, G_MAXUINT, G_MAXUINT, G_MAXUINT);
      with_meta (buf, "x", 3, 3, G_MAXUINT, G_MAXUINT);
      for (k = 0; k < 3000; k++) {
        s = s * 1664525u + 1013904223u;
        with_meta (buf, "x", (s >> 8) % (2 * W), (s >> 16) % (2 * H),
            1 + (s >> 4) % 60, 1 + (s >> 12) % 60);
      }
      if (frame_result (h, bus, buf, &r))
        fail_unless (r.n <= 8);
    }
    fail_unless (r.n >= 1);
  }
  /* One warning for all the refused boxes of the stream. */
  fail_unless_equals_int (count_warnings (bus), 1);
  lspf_harness_free (h, bus);
}

GST_END_TEST;

/* What the element refuses, it says on the bus: a setting over the bins'
 * limit, a box outside the frame. */
GST_START_TEST (test_refusals_warn)
{
  GstBus *bus;
  GstHarness *h = harness_new (&bus);
  GstMessage *msg;
  GError *err = NULL;
  gchar *dbg = NULL;
  Result r;
  gint hb;

  g_object_set (h->element, "h-bins", 16, "s-bins", 16, NULL);
  g_object_get (h->element, "s-bins", &hb, NULL);
  fail_unless_equals_int (hb, 4);
  msg = gst_bus_pop_filtered (bus, GST_MESSAGE_WARNING);
  fail_unless (msg != NULL);
  gst_message_parse_warning (msg, &err, &dbg);
  fail_unless (strstr (err->message, "s-bins") != NULL, "%s", err->message);
  fail_unless (strstr (dbg, "256") != NULL, "%s", dbg);
  g_clear_error (&err);
  g_free (dbg);
  gst_message_unref (msg);

  g_signal_emit_by_name (h->element, "set-target", W + 5, 0, 10, 10);
  fail_if (frame_result (h, bus, make_frame (0), &r));
  fail_unless_equals_int (count_warnings (bus), 1);
  lspf_harness_free (h, bus);
}

GST_END_TEST;

static Suite *
lspftracker_targets_suite (void)
{
  Suite *s = suite_create ("lspftracker-targets");
  TCase *tc = tcase_create ("general");

  suite_add_tcase (s, tc);
  tcase_add_test (tc, test_target_properties);
  tcase_add_test (tc, test_signals_add_remove);
  tcase_add_test (tc, test_clicks_with_modifiers);
  tcase_add_test (tc, test_two_targets_as_alone);
  tcase_add_test (tc, test_target_timeout);
  tcase_add_test (tc, test_max_targets_lowered_and_initial);
  tcase_add_test (tc, test_ids_restart_each_stream);
  tcase_add_test (tc, test_metas_per_target);
  tcase_add_test (tc, test_state_change_messages);
  tcase_add_test (tc, test_draw_ids);
  tcase_add_test (tc, test_roi_meta_ignored_by_default);
  tcase_add_test (tc, test_roi_meta_new);
  tcase_add_test (tc, test_roi_meta_update);
  tcase_add_test (tc, test_roi_meta_type_filter);
  tcase_add_test (tc, test_roi_meta_hostile);
  tcase_add_test (tc, test_refusals_warn);
  return s;
}

GST_CHECK_MAIN (lspftracker_targets);
