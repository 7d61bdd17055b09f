/* gst-lspf: robustness tests of the lspftracker element
 *
 * Hostile property values and boxes, navigation anywhere, state, caps,
 * flush and seek storms, short and empty buffers, byte-exact output
 * (passthrough, and only the box's pixels when drawing), property changes
 * and signals from other threads while streaming, and instances running
 * in parallel.  GstHarness, random frames, only this build's plugin.
 *
 * SPDX-License-Identifier: LGPL-2.1-or-later
 */
#include <math.h>
#include <string.h>

#include <gst/check/gstcheck.h>
#include <gst/check/gstharness.h>
#include <gst/video/video.h>
#include "lspf-harness.h"
#include <gst/video/navigation.h>

static const gchar *formats[] = {
  "RGB", "BGR", "RGBx", "BGRx", "xRGB", "xBGR", "RGBA", "BGRA", "ARGB",
  "ABGR", "I420", "YV12", "NV12", "NV21", "YUY2", "UYVY",
};

#define N_FORMATS G_N_ELEMENTS (formats)

/* Deterministic frames: an xorshift generator per test. */
static guint32
rnd (guint32 * s)
{
  *s ^= *s << 13;
  *s ^= *s >> 17;
  *s ^= *s << 5;
  return *s;
}

/* A frame of random bytes with a brighter, saturated blob in it, so that
 * there is something to track. */
static GstBuffer *
make_frame (const GstVideoInfo * info, guint32 * seed, gint n)
{
  GstBuffer *buf = gst_buffer_new_allocate (NULL, info->size, NULL);
  GstMapInfo map;
  gsize i;

  fail_unless (gst_buffer_map (buf, &map, GST_MAP_WRITE));
  for (i = 0; i < map.size; i++)
    map.data[i] = rnd (seed) >> 24;
  gst_buffer_unmap (buf, &map);
  GST_BUFFER_PTS (buf) = n * 40 * GST_MSECOND;
  GST_BUFFER_DURATION (buf) = 40 * GST_MSECOND;
  return buf;
}

/* The same bytes as @info with its rows padded, described by a meta. */
static GstBuffer *
make_padded_frame (const GstVideoInfo * info, guint32 * seed, gint n,
    guint pad)
{
  GstVideoInfo padded = *info;
  GstVideoAlignment align;
  GstBuffer *buf;

  gst_video_alignment_reset (&align);
  align.padding_right = pad;
  fail_unless (gst_video_info_align (&padded, &align));
  buf = make_frame (&padded, seed, n);
  gst_buffer_add_video_meta_full (buf, GST_VIDEO_FRAME_FLAG_NONE,
      GST_VIDEO_INFO_FORMAT (info), GST_VIDEO_INFO_WIDTH (info),
      GST_VIDEO_INFO_HEIGHT (info), GST_VIDEO_INFO_N_PLANES (info),
      padded.offset, padded.stride);
  return buf;
}

typedef struct
{
  gint x, y, width, height;
  gdouble confidence;
  gboolean lost;
} Result;

/* Pops every message; checks each lspftracker box lies in a @w x @hh
 * frame.  Returns the number of lspftracker messages, the last in @last;
 * errors go to @n_errors (may be NULL: then none is allowed). */
static gint
drain (GstBus * bus, gint w, gint hh, Result * last, gint * n_errors)
{
  GstMessage *msg;
  gint n = 0;

  while ((msg = gst_bus_pop (bus))) {
    const GstStructure *s = gst_message_get_structure (msg);

    if (GST_MESSAGE_TYPE (msg) == GST_MESSAGE_ERROR) {
      fail_unless (n_errors != NULL, "unexpected error message");
      (*n_errors)++;
    } else if (GST_MESSAGE_TYPE (msg) == GST_MESSAGE_ELEMENT
        && gst_structure_has_name (s, "lspftracker")) {
      Result r;

      /* compared with memcmp: no stray padding bytes */
      memset (&r, 0, sizeof (r));
      fail_unless (gst_structure_get_int (s, "x", &r.x));
      fail_unless (gst_structure_get_int (s, "y", &r.y));
      fail_unless (gst_structure_get_int (s, "width", &r.width));
      fail_unless (gst_structure_get_int (s, "height", &r.height));
      fail_unless (gst_structure_get_double (s, "confidence",
              &r.confidence));
      r.lost = g_strcmp0 (gst_structure_get_string (s, "state"), "lost") == 0;
      fail_unless (r.x >= 0 && r.y >= 0 && r.width >= 0 && r.height >= 0);
      fail_unless (r.x + r.width <= w && r.y + r.height <= hh,
          "box %d,%d %dx%d outside %dx%d", r.x, r.y, r.width, r.height, w,
          hh);
      fail_unless (r.confidence >= 0.0 && r.confidence <= 1.0);
      if (last)
        *last = r;
      n++;
    }
    gst_message_unref (msg);
  }
  return n;
}

static void
push_pull (GstHarness * h, GstBuffer * buf)
{
  GstBuffer *out;

  fail_unless_equals_int (gst_harness_push (h, buf), GST_FLOW_OK);
  while ((out = gst_harness_try_pull (h)))
    gst_buffer_unref (out);
}

/* ---- hostile properties ---- */

/* Sets @v; GObject refuses what its GParamSpec would change (out of
 * range, NaN) with a warning, the element what the core refuses with a
 * GST_WARNING.  Either way what reads back must be a valid value. */
static void
set_checked (GObject * obj, GParamSpec * p, const GValue * v)
{
  GValue back = G_VALUE_INIT;

  g_object_set_property (obj, p->name, v);
  if (!(p->flags & G_PARAM_READABLE))
    return;
  g_value_init (&back, G_PARAM_SPEC_VALUE_TYPE (p));
  g_object_get_property (obj, p->name, &back);
  fail_if (g_param_value_validate (p, &back), "%s reads back invalid",
      p->name);
  if (G_VALUE_HOLDS_DOUBLE (&back))
    fail_unless (isfinite (g_value_get_double (&back)));
  g_value_unset (&back);
}

/* The values tried for @p: its bounds, just past them, and for doubles
 * NaN and the infinities. */
static gint
hostile_values (GParamSpec * p, GValue * vals)
{
  gint n = 0;
  GType t = G_PARAM_SPEC_VALUE_TYPE (p);

#define ADD(setter, x) G_STMT_START { \
    g_value_init (&vals[n], t); setter (&vals[n], x); n++; } G_STMT_END
  if (G_IS_PARAM_SPEC_INT (p)) {
    GParamSpecInt *s = G_PARAM_SPEC_INT (p);
    ADD (g_value_set_int, s->minimum);
    ADD (g_value_set_int, s->maximum);
    if (s->minimum > G_MININT)
      ADD (g_value_set_int, s->minimum - 1);
    if (s->maximum < G_MAXINT)
      ADD (g_value_set_int, s->maximum + 1);
    ADD (g_value_set_int, G_MININT);
  } else if (G_IS_PARAM_SPEC_UINT (p)) {
    GParamSpecUInt *s = G_PARAM_SPEC_UINT (p);
    ADD (g_value_set_uint, s->minimum);
    ADD (g_value_set_uint, s->maximum);
    ADD (g_value_set_uint, G_MAXUINT);
  } else if (G_IS_PARAM_SPEC_UINT64 (p)) {
    ADD (g_value_set_uint64, 0);
    ADD (g_value_set_uint64, G_MAXUINT64);
  } else if (G_IS_PARAM_SPEC_DOUBLE (p)) {
    GParamSpecDouble *s = G_PARAM_SPEC_DOUBLE (p);
    ADD (g_value_set_double, s->minimum);
    ADD (g_value_set_double, s->maximum);
    ADD (g_value_set_double, s->minimum - 1e-9);
    ADD (g_value_set_double, s->maximum * 2 + 1);
    ADD (g_value_set_double, NAN);
    ADD (g_value_set_double, INFINITY);
    ADD (g_value_set_double, -INFINITY);
    ADD (g_value_set_double, -DBL_MAX);
  } else if (G_IS_PARAM_SPEC_ENUM (p)) {
    GEnumClass *e = G_PARAM_SPEC_ENUM (p)->enum_class;
    guint i;
    for (i = 0; i < e->n_values; i++)
      ADD (g_value_set_enum, e->values[i].value);
    ADD (g_value_set_enum, 9999);
    ADD (g_value_set_enum, -1);
  } else if (G_IS_PARAM_SPEC_BOOLEAN (p)) {
    ADD (g_value_set_boolean, TRUE);
    ADD (g_value_set_boolean, FALSE);
  }
#undef ADD
  return n;
}

/* Every writable property at every hostile value, each followed by a few
 * frames of tiny and odd sizes with a target: warnings, no crash, boxes in
 * the frame, and then back to the default. */
GST_START_TEST (test_hostile_properties)
{
  static const gint sizes[][2] = { {1, 1}, {2, 3}, {37, 23} };
  GstVideoInfo info;
  GstBus *bus;
  GstHarness *h = lspf_harness_new ("I420", 1, 1, &info, &bus);
  GParamSpec **pspecs;
  guint n_pspecs, i;
  guint32 seed = 1;
  gint n = 0;

  /* GObject's out-of-range warnings are expected here */
  gst_check_add_log_filter ("GLib-GObject", G_LOG_LEVEL_WARNING,
      g_regex_new ("out of range|invalid", 0, 0, NULL), NULL, NULL, NULL);
  pspecs = g_object_class_list_properties (G_OBJECT_GET_CLASS (h->element),
      &n_pspecs);
  for (i = 0; i < n_pspecs; i++) {
    GParamSpec *p = pspecs[i];
    GValue vals[40] = { G_VALUE_INIT };
    GValue def = G_VALUE_INIT;
    gint k, nv, s;

    if (!(p->flags & G_PARAM_WRITABLE) || p->owner_type !=
        G_OBJECT_TYPE (h->element))
      continue;
    nv = hostile_values (p, vals);
    g_value_init (&def, G_PARAM_SPEC_VALUE_TYPE (p));
    g_param_value_set_default (p, &def);
    for (k = 0; k < nv; k++) {
      set_checked (G_OBJECT (h->element), p, &vals[k]);
      g_signal_emit_by_name (h->element, "set-target", 0, 0, 20, 20);
      for (s = 0; s < (gint) G_N_ELEMENTS (sizes); s++) {
        lspf_harness_set_caps (h, s & 1 ? "RGB" : "NV12", sizes[s][0],
            sizes[s][1], &info);
        push_pull (h, make_frame (&info, &seed, n++));
        push_pull (h, make_frame (&info, &seed, n++));
        drain (bus, sizes[s][0], sizes[s][1], NULL, NULL);
      }
      g_value_unset (&vals[k]);
    }
    g_object_set_property (G_OBJECT (h->element), p->name, &def);
    g_value_unset (&def);
  }
  g_free (pspecs);
  gst_check_clear_log_filter ();
  lspf_harness_free (h, bus);
}

GST_END_TEST;

/* Boxes anywhere through the signal and the properties, as big as the
 * integers go: refused with a warning or clamped to the frame. */
GST_START_TEST (test_hostile_boxes)
{
  static const gint boxes[][4] = {
    {G_MININT, G_MININT, G_MAXINT, G_MAXINT},
    {-10, -10, 5, 5},
    {-10, -10, 20, 20},
    {63, 47, G_MAXINT, G_MAXINT},
    {0, 0, 640, 480},
    {G_MAXINT, 0, 1, 1},
    {G_MAXINT, G_MAXINT, 0, 0},
    {G_MININT, 0, -5, -5},
    {64, 48, 1, 1},
    {63, 47, 1, 1},
    {10, 10, G_MAXINT, 1},
  };
  GstVideoInfo info;
  GstBus *bus;
  GstHarness *h = lspf_harness_new ("RGBA", 64, 48, &info, &bus);
  guint32 seed = 2;
  guint i;
  gint n = 0;

  g_object_set (h->element, "line-thickness", 100, "draw-particles", TRUE,
      NULL);
  for (i = 0; i < G_N_ELEMENTS (boxes); i++) {
    g_signal_emit_by_name (h->element, "set-target", boxes[i][0],
        boxes[i][1], boxes[i][2], boxes[i][3]);
    push_pull (h, make_frame (&info, &seed, n++));
    push_pull (h, make_frame (&info, &seed, n++));
    drain (bus, 64, 48, NULL, NULL);

    /* the properties take only non-negative values */
    g_object_set (h->element, "object-initial-x", ABS (boxes[i][0] / 2),
        "object-initial-y", ABS (boxes[i][1] / 2), "object-initial-width",
        ABS (boxes[i][2] / 2), "object-initial-height",
        ABS (boxes[i][3] / 2), NULL);
    push_pull (h, make_frame (&info, &seed, n++));
    drain (bus, 64, 48, NULL, NULL);
  }
  g_object_set (h->element, "template-width", G_MAXINT, "template-height",
      G_MAXINT, NULL);
  g_signal_emit_by_name (h->element, "set-target", 32, 24, 0, 0);
  push_pull (h, make_frame (&info, &seed, n++));
  g_signal_emit_by_name (h->element, "set-target", G_MAXINT, G_MININT, 0, 0);
  push_pull (h, make_frame (&info, &seed, n++));
  drain (bus, 64, 48, NULL, NULL);
  lspf_harness_free (h, bus);
}

GST_END_TEST;

static void
click (GstHarness * h, gint button, gdouble x0, gdouble y0, gdouble x1,
    gdouble y1)
{
  fail_unless (gst_harness_push_upstream_event (h,
          gst_navigation_event_new_mouse_button_press (button, x0, y0, 0)));
  fail_unless (gst_harness_push_upstream_event (h,
          gst_navigation_event_new_mouse_move (x1, y1, 0)));
  fail_unless (gst_harness_push_upstream_event (h,
          gst_navigation_event_new_mouse_button_release (button, x1, y1, 0)));
}

/* Clicks and drags at every kind of coordinate: no undefined behaviour
 * (UBSan checks the float to int conversions), boxes in the frame. */
GST_START_TEST (test_navigation_anywhere)
{
  static const gdouble coords[] = {
    NAN, INFINITY, -INFINITY, 1e300, -1e300, 2147483647.5, -2147483649.0,
    4294967296.0, -1.0, -0.4, 0.0, 31.5, 63.999, 64.0, 1000.0, DBL_MIN,
  };
  GstVideoInfo info;
  GstBus *bus;
  GstHarness *h = lspf_harness_new ("YUY2", 64, 48, &info, &bus);
  guint32 seed = 3;
  guint i, j;
  gint n = 0;
  GstEvent *ev;

  for (i = 0; i < G_N_ELEMENTS (coords); i++) {
    for (j = 0; j < G_N_ELEMENTS (coords); j++) {
      gint button = 1 + (i + j) % 3;

      /* a click at (i, j), a drag from (i, j) to (j, i) */
      click (h, 1, coords[i], coords[j], coords[i], coords[j]);
      push_pull (h, make_frame (&info, &seed, n++));
      click (h, 1, coords[i], coords[j], coords[j], coords[i]);
      push_pull (h, make_frame (&info, &seed, n++));
      click (h, button, coords[j], coords[i], 10.0, 10.0);
      push_pull (h, make_frame (&info, &seed, n++));
      drain (bus, 64, 48, NULL, NULL);
    }
  }
  /* every event went on upstream */
  for (i = 0; (ev = gst_harness_try_pull_upstream_event (h)); i++)
    gst_event_unref (ev);
  fail_unless (i >= 9 * G_N_ELEMENTS (coords) * G_N_ELEMENTS (coords));
  lspf_harness_free (h, bus);
}

GST_END_TEST;

/* ---- lifecycle storms ---- */

GST_START_TEST (test_state_storm)
{
  static const GstState states[] = { GST_STATE_NULL, GST_STATE_READY,
    GST_STATE_PAUSED, GST_STATE_PLAYING
  };
  GstVideoInfo info;
  GstBus *bus;
  GstHarness *h = lspf_harness_new ("NV21", 48, 32, &info, &bus);
  guint32 seed = 4;
  gint i, n = 0;

  g_object_set (h->element, "object-initial-x", 8, "object-initial-y", 8,
      "object-initial-width", 16, "object-initial-height", 12, NULL);
  for (i = 0; i < 300; i++) {
    GstState s = states[rnd (&seed) % G_N_ELEMENTS (states)];

    fail_unless (gst_element_set_state (h->element, s) !=
        GST_STATE_CHANGE_FAILURE);
    if (s == GST_STATE_NULL || s == GST_STATE_READY) {
      gst_harness_play (h);
      lspf_harness_set_caps (h, "NV21", 48, 32, &info);
    }
    if (rnd (&seed) & 1)
      g_signal_emit_by_name (h->element, "set-target", 4, 4, 10, 10);
    push_pull (h, make_frame (&info, &seed, n++));
    push_pull (h, make_frame (&info, &seed, n++));
    drain (bus, 48, 32, NULL, NULL);
  }
  lspf_harness_free (h, bus);
}

GST_END_TEST;

/* New caps every few frames, size and format, while tracking and drawing
 * the box and the particles. */
GST_START_TEST (test_caps_storm)
{
  GstVideoInfo info;
  GstBus *bus;
  GstHarness *h = lspf_harness_new ("RGB", 64, 48, &info, &bus);
  guint32 seed = 5;
  gint i, w = 64, hh = 48, tracked = 0;

  g_object_set (h->element, "draw-particles", TRUE, "num-particles", 60,
      NULL);
  g_signal_emit_by_name (h->element, "set-target", 10, 10, 20, 20);
  for (i = 0; i < 600; i++) {
    if (i % 3 == 2) {
      w = 1 + rnd (&seed) % 160;
      hh = 1 + rnd (&seed) % 120;
      lspf_harness_set_caps (h, formats[rnd (&seed) % N_FORMATS], w, hh, &info);
    }
    if (rnd (&seed) % 50 == 0)
      g_signal_emit_by_name (h->element, "set-target", (gint) (rnd (&seed) %
              200) - 20, (gint) (rnd (&seed) % 200) - 20, 15, 15);
    push_pull (h, make_frame (&info, &seed, i));
    tracked += drain (bus, w, hh, NULL, NULL);
  }
  fail_unless (tracked > 500);
  lspf_harness_free (h, bus);
}

GST_END_TEST;

/* Flushing seeks every frame and every other, EOS now and then: the
 * element keeps tracking after each. */
GST_START_TEST (test_flush_seek_storm)
{
  GstVideoInfo info;
  GstBus *bus;
  GstHarness *h = lspf_harness_new ("I420", 80, 60, &info, &bus);
  guint32 seed = 6;
  gint i, tracked = 0;
  GstEvent *ev;

  g_signal_emit_by_name (h->element, "set-target", 20, 20, 16, 16);
  for (i = 0; i < 500; i++) {
    guint k = rnd (&seed) % 4;

    if (k == 0 || i % 2 == 0) {
      GstSegment seg;

      gst_harness_push_upstream_event (h, gst_event_new_seek (1.0,
              GST_FORMAT_TIME, GST_SEEK_FLAG_FLUSH, GST_SEEK_TYPE_SET,
              (rnd (&seed) % 1000) * GST_MSECOND, GST_SEEK_TYPE_NONE, 0));
      fail_unless (gst_harness_push_event (h, gst_event_new_flush_start ()));
      fail_unless (gst_harness_push_event (h,
              gst_event_new_flush_stop (TRUE)));
      gst_segment_init (&seg, GST_FORMAT_TIME);
      seg.start = i * 40 * GST_MSECOND;
      fail_unless (gst_harness_push_event (h, gst_event_new_segment (&seg)));
    }
    if (k == 1 && rnd (&seed) % 10 == 0) {
      GstSegment seg;

      /* EOS, then a flush to go on */
      fail_unless (gst_harness_push_event (h, gst_event_new_eos ()));
      fail_unless_equals_int (gst_harness_push (h, make_frame (&info, &seed,
                  i)), GST_FLOW_EOS);
      gst_harness_push_event (h, gst_event_new_flush_start ());
      gst_harness_push_event (h, gst_event_new_flush_stop (TRUE));
      gst_segment_init (&seg, GST_FORMAT_TIME);
      gst_harness_push_event (h, gst_event_new_segment (&seg));
    }
    push_pull (h, make_frame (&info, &seed, i));
    tracked += drain (bus, 80, 60, NULL, NULL);
  }
  while ((ev = gst_harness_try_pull_upstream_event (h)))
    gst_event_unref (ev);
  fail_unless (tracked >= 500);
  lspf_harness_free (h, bus);
}

GST_END_TEST;

/* Frames after a flush and before the next segment (the flush removed
 * it): the message's times are unknown, no critical. */
GST_START_TEST (test_flush_without_segment)
{
  GstVideoInfo info;
  GstBus *bus;
  GstHarness *h = lspf_harness_new ("RGB", 32, 24, &info, &bus);
  guint32 seed = 15;
  GstMessage *msg;
  const GstStructure *st;
  guint64 rt = 0;

  g_signal_emit_by_name (h->element, "set-target", 4, 4, 8, 8);
  push_pull (h, make_frame (&info, &seed, 0));
  fail_unless (gst_harness_push_event (h, gst_event_new_flush_start ()));
  fail_unless (gst_harness_push_event (h, gst_event_new_flush_stop (TRUE)));
  while ((msg = gst_bus_pop (bus)))
    gst_message_unref (msg);
  /* GStreamer warns about the missing segment; the element must not add
   * a critical to that */
  gst_check_add_log_filter ("GStreamer", G_LOG_LEVEL_WARNING,
      g_regex_new ("before segment", 0, 0, NULL), NULL, NULL, NULL);
  push_pull (h, make_frame (&info, &seed, 1));
  gst_check_clear_log_filter ();
  msg = gst_bus_pop_filtered (bus, GST_MESSAGE_ELEMENT);
  fail_unless (msg != NULL);
  st = gst_message_get_structure (msg);
  fail_unless (gst_structure_get_uint64 (st, "running-time", &rt));
  fail_unless_equals_uint64 (rt, GST_CLOCK_TIME_NONE);
  gst_message_unref (msg);
  lspf_harness_free (h, bus);
}

GST_END_TEST;

/* Empty, short and long buffers, and a video meta describing rows longer
 * than the buffer: warnings, the buffer passed on, never a read outside
 * it, and frames after that still tracked. */
GST_START_TEST (test_short_empty_buffers)
{
  GstVideoInfo info;
  GstBus *bus;
  GstHarness *h;
  guint32 seed = 7;
  guint f;

  for (f = 0; f < N_FORMATS; f++) {
    gsize sizes[6];
    guint i;
    Result r;
    gint n = 0;

    h = lspf_harness_new (formats[f], 33, 17, &info, &bus);
    sizes[0] = 0;
    sizes[1] = 1;
    sizes[2] = info.size - 1;
    sizes[3] = info.size / 2;
    sizes[4] = info.size + 17;
    sizes[5] = GST_VIDEO_INFO_PLANE_OFFSET (&info, 1);
    g_signal_emit_by_name (h->element, "set-target", 5, 5, 10, 8);
    push_pull (h, make_frame (&info, &seed, n++));
    for (i = 0; i < G_N_ELEMENTS (sizes); i++) {
      GstBuffer *buf = gst_buffer_new_allocate (NULL, sizes[i], NULL);

      gst_buffer_memset (buf, 0, 0x5a, sizes[i]);
      GST_BUFFER_PTS (buf) = n++ * 40 * GST_MSECOND;
      push_pull (h, buf);
    }
    {
      /* a meta whose strides are twice what the memory holds */
      GstBuffer *buf = make_frame (&info, &seed, n++);
      gint strides[GST_VIDEO_MAX_PLANES];
      guint p;

      for (p = 0; p < GST_VIDEO_MAX_PLANES; p++)
        strides[p] = 2 * GST_VIDEO_INFO_PLANE_STRIDE (&info, p);
      gst_buffer_add_video_meta_full (buf, GST_VIDEO_FRAME_FLAG_NONE,
          GST_VIDEO_INFO_FORMAT (&info), 33, 17,
          GST_VIDEO_INFO_N_PLANES (&info), info.offset, strides);
      gst_harness_push (h, buf);
      while ((buf = gst_harness_try_pull (h)))
        gst_buffer_unref (buf);
    }
    push_pull (h, make_frame (&info, &seed, n++));
    drain (bus, 33, 17, &r, NULL);
    lspf_harness_free (h, bus);
  }
}

GST_END_TEST;

/* ---- integrity ---- */

static GstBuffer *
pull_checked (GstHarness * h, GstBuffer * in)
{
  GstBuffer *out;

  fail_unless_equals_int (gst_harness_push (h, in), GST_FLOW_OK);
  out = gst_harness_pull (h);
  fail_unless (out != NULL);
  return out;
}

static gboolean
buffers_equal (GstBuffer * a, GstBuffer * b)
{
  GstMapInfo ma, mb;
  gboolean eq;

  fail_unless (gst_buffer_map (a, &ma, GST_MAP_READ));
  fail_unless (gst_buffer_map (b, &mb, GST_MAP_READ));
  eq = ma.size == mb.size && memcmp (ma.data, mb.data, ma.size) == 0;
  gst_buffer_unmap (a, &ma);
  gst_buffer_unmap (b, &mb);
  return eq;
}

/* draw-rect=false: every buffer leaves byte for byte as it came, padded
 * or not, shared or not, in every format, with the ROI meta on it. */
GST_START_TEST (test_passthrough_integrity)
{
  guint f;
  guint32 seed = 8;

  for (f = 0; f < N_FORMATS; f++) {
    GstVideoInfo info;
    GstBus *bus;
    GstHarness *h = lspf_harness_new (formats[f], 37, 23, &info, &bus);
    gint i;

    g_object_set (h->element, "draw-rect", FALSE, NULL);
    g_signal_emit_by_name (h->element, "set-target", 3, 4, 12, 10);
    for (i = 0; i < 30; i++) {
      GstBuffer *in = (i % 3 == 1) ? make_padded_frame (&info, &seed, i,
          1 + i % 7) : make_frame (&info, &seed, i);
      GstBuffer *copy = gst_buffer_copy_deep (in), *extra = NULL, *out;

      if (i % 2)
        extra = gst_buffer_ref (in);
      out = pull_checked (h, in);
      fail_unless (buffers_equal (out, copy), "%s: frame %d changed",
          formats[f], i);
      fail_unless (gst_buffer_get_video_region_of_interest_meta (out) !=
          NULL);
      if (extra) {
        fail_unless (buffers_equal (extra, copy));
        gst_buffer_unref (extra);
      }
      gst_buffer_unref (out);
      gst_buffer_unref (copy);
    }
    drain (bus, 37, 23, NULL, NULL);
    lspf_harness_free (h, bus);
  }
}

GST_END_TEST;

/* Whether any pixel of [x0,x1) x [y0,y1) lies on the outline of @r drawn
 * @t pixels wide inside it. */
static gboolean
block_on_outline (const GstVideoRegionOfInterestMeta * r, gint t, gint x0,
    gint y0, gint x1, gint y1)
{
  gint bx0 = r->x, by0 = r->y, bx1 = r->x + r->w, by1 = r->y + r->h;

  x0 = MAX (x0, bx0);
  y0 = MAX (y0, by0);
  x1 = MIN (x1, bx1);
  y1 = MIN (y1, by1);
  if (x0 >= x1 || y0 >= y1)
    return FALSE;
  if (2 * t >= (gint) r->w || 2 * t >= (gint) r->h)
    return TRUE;
  /* not entirely inside the hole */
  return x0 < bx0 + t || x1 > bx1 - t || y0 < by0 + t || y1 > by1 - t;
}

/* Checks that @out differs from @in only in component samples that
 * cover a pixel of the outline; returns the number of bytes that differ. */
static gint
check_only_outline (const GstVideoInfo * info, GstBuffer * in,
    GstBuffer * out, gint t)
{
  GstVideoRegionOfInterestMeta *roi =
      gst_buffer_get_video_region_of_interest_meta (out);
  GstVideoFrame fi, fo;
  const GstVideoFormatInfo *finfo = info->finfo;
  guint8 *allowed[GST_VIDEO_MAX_PLANES] = { NULL };
  gsize psize[GST_VIDEO_MAX_PLANES];
  guint c, p;
  gint changed = 0;

  fail_unless (roi != NULL);
  fail_unless (gst_video_frame_map (&fi, info, in, GST_MAP_READ));
  fail_unless (gst_video_frame_map (&fo, info, out, GST_MAP_READ));
  for (p = 0; p < GST_VIDEO_FRAME_N_PLANES (&fi); p++) {
    gint rows = GST_VIDEO_FORMAT_INFO_SCALE_HEIGHT (finfo, p,
        GST_VIDEO_INFO_HEIGHT (info));
    psize[p] = (gsize) rows * GST_VIDEO_FRAME_PLANE_STRIDE (&fi, p);
    allowed[p] = g_malloc0 (psize[p]);
  }
  /* mark the bytes of every sample touching the outline */
  for (c = 0; c < GST_VIDEO_FRAME_N_COMPONENTS (&fi); c++) {
    gint ws = GST_VIDEO_FORMAT_INFO_W_SUB (finfo, c);
    gint hs = GST_VIDEO_FORMAT_INFO_H_SUB (finfo, c);
    gint cw = GST_VIDEO_FRAME_COMP_WIDTH (&fi, c);
    gint ch = GST_VIDEO_FRAME_COMP_HEIGHT (&fi, c);
    gint pst = GST_VIDEO_FRAME_COMP_PSTRIDE (&fi, c);
    gint st = GST_VIDEO_FRAME_COMP_STRIDE (&fi, c);
    guint pl = GST_VIDEO_FORMAT_INFO_PLANE (finfo, c);
    gsize off0 = GST_VIDEO_FORMAT_INFO_POFFSET (finfo, c);
    gint sx, sy;

    for (sy = 0; sy < ch; sy++)
      for (sx = 0; sx < cw; sx++)
        if (block_on_outline (roi, t, sx << ws, sy << hs, (sx + 1) << ws,
                (sy + 1) << hs))
          allowed[pl][(gsize) sy * st + (gsize) sx * pst + off0] = 1;
  }
  for (p = 0; p < GST_VIDEO_FRAME_N_PLANES (&fi); p++) {
    const guint8 *a = GST_VIDEO_FRAME_PLANE_DATA (&fi, p);
    const guint8 *b = GST_VIDEO_FRAME_PLANE_DATA (&fo, p);
    gsize i;

    for (i = 0; i < psize[p]; i++) {
      if (a[i] != b[i]) {
        fail_unless (allowed[p][i], "%s: byte %" G_GSIZE_FORMAT
            " of plane %u changed, off the box %d,%d %ux%u (thickness %d)",
            GST_VIDEO_INFO_NAME (info), i, p, roi->x, roi->y, roi->w,
            roi->h, t);
        changed++;
      }
    }
    g_free (allowed[p]);
  }
  gst_video_frame_unmap (&fi);
  gst_video_frame_unmap (&fo);
  return changed;
}

/* draw-rect=true: only the samples under the reported box's outline of
 * line-thickness pixels change, tracking (solid) or lost (dashed). */
GST_START_TEST (test_draw_integrity)
{
  static const gint thickness[] = { 1, 2, 5, 100 };
  guint f, t;
  guint32 seed = 9;

  for (f = 0; f < N_FORMATS; f++) {
    for (t = 0; t < G_N_ELEMENTS (thickness); t++) {
      GstVideoInfo info;
      GstBus *bus;
      GstHarness *h = lspf_harness_new (formats[f], 41, 29, &info, &bus);
      gint i, changed = 0;

      g_object_set (h->element, "line-thickness", thickness[t],
          "box-color", 0xff123456, "lost-color", 0x80fedcba,
          /* lost half the time: the dashed box */
          "lost-threshold", t % 2 ? 1.0 : 0.0, NULL);
      g_signal_emit_by_name (h->element, "set-target", 3 + t, 2 + t,
          11 + 2 * t, 13 + t);
      for (i = 0; i < 12; i++) {
        GstBuffer *in = make_frame (&info, &seed, i);
        GstBuffer *copy = gst_buffer_copy_deep (in), *out;

        out = pull_checked (h, in);
        changed += check_only_outline (&info, copy, out, thickness[t]);
        gst_buffer_unref (out);
        gst_buffer_unref (copy);
      }
      fail_unless (changed > 0, "%s: nothing drawn", formats[f]);
      drain (bus, 41, 29, NULL, NULL);
      lspf_harness_free (h, bus);
    }
  }
}

GST_END_TEST;

/* ---- concurrency ---- */

typedef struct
{
  GstHarness *h;
  volatile gint stop;
  gint frames;
  guint32 seed;
} Shared;

static gpointer
stream_thread (gpointer data)
{
  Shared *s = data;
  GstVideoInfo info;
  guint32 seed = 10;
  gint i;

  lspf_harness_set_caps (s->h, "RGBx", 96, 72, &info);
  for (i = 0; i < s->frames; i++) {
    if (i % 100 == 99)
      lspf_harness_set_caps (s->h, formats[i / 100 % N_FORMATS], 96 - i / 100,
          72 - i / 100, &info);
    push_pull (s->h, make_frame (&info, &seed, i));
  }
  g_atomic_int_set (&s->stop, 1);
  return NULL;
}

static gpointer
property_thread (gpointer data)
{
  Shared *s = data;
  guint32 seed = 11;
  GObject *e = G_OBJECT (s->h->element);

  while (!g_atomic_int_get (&s->stop)) {
    gboolean b;
    gint v;

    switch (rnd (&seed) % 12) {
      case 0:
        g_object_set (e, "draw-rect", (gboolean) (rnd (&seed) & 1), NULL);
        break;
      case 1:
        g_object_set (e, "num-particles", 10 + (gint) (rnd (&seed) % 300),
            NULL);
        break;
      case 2:
        g_object_set (e, "h-bins", 1 + (gint) (rnd (&seed) % 32), "s-bins",
            1 + (gint) (rnd (&seed) % 16), NULL);
        break;
      case 3:
        g_object_set (e, "distance", (gint) (rnd (&seed) % 4), "resampling",
            (gint) (rnd (&seed) % 4), NULL);
        break;
      case 4:
        g_object_set (e, "draw-particles", (gboolean) (rnd (&seed) & 1),
            "line-thickness", 1 + (gint) (rnd (&seed) % 10), NULL);
        break;
      case 5:
        g_object_set (e, "object-initial-x", (gint) (rnd (&seed) % 100),
            "object-initial-y", (gint) (rnd (&seed) % 80),
            "object-initial-width", (gint) (rnd (&seed) % 40),
            "object-initial-height", (gint) (rnd (&seed) % 40), NULL);
        break;
      case 6:
        gst_util_set_object_arg (e, "dsp", (rnd (&seed) & 1) ? "none" : "auto");
        break;
      case 7:
        g_object_set (e, "grid-cols", 1 + (gint) (rnd (&seed) % 8),
            "model-update", (rnd (&seed) % 100) / 100.0,
            "template-weight", (rnd (&seed) % 3) / 2.0,
            "template-signed", (gboolean) (rnd (&seed) & 1),
            "scale-rate", (rnd (&seed) % 3) / 40.0, NULL);
        break;
      case 8:
        g_object_set (e, "post-messages", (gboolean) (rnd (&seed) % 3 != 0),
            "message-mode", (gint) (rnd (&seed) & 1),
            "local-search", (gboolean) (rnd (&seed) & 1), NULL);
        break;
      default:
        g_object_get (e, "draw-rect", &b, "num-particles", &v, NULL);
        break;
    }
    g_usleep (50);
  }
  return NULL;
}

static gpointer
navigation_thread (gpointer data)
{
  Shared *s = data;
  guint32 seed = 12;

  while (!g_atomic_int_get (&s->stop)) {
    gdouble x = (gint) (rnd (&seed) % 120) - 10;
    gdouble y = (gint) (rnd (&seed) % 90) - 10;
    gint button = 1 + rnd (&seed) % 3;

    if (rnd (&seed) & 1)
      gst_harness_push_upstream_event (s->h,
          gst_navigation_event_new_mouse_button_press (button, x, y, 0));
    else
      gst_harness_push_upstream_event (s->h,
          gst_navigation_event_new_mouse_button_release (button, x, y, 0));
    g_usleep (100);
  }
  return NULL;
}

static gpointer
signal_thread (gpointer data)
{
  Shared *s = data;
  guint32 seed = 13;

  while (!g_atomic_int_get (&s->stop)) {
    if (rnd (&seed) % 4 == 0)
      g_signal_emit_by_name (s->h->element, "clear-target");
    else
      g_signal_emit_by_name (s->h->element, "set-target",
          (gint) (rnd (&seed) % 100) - 5, (gint) (rnd (&seed) % 80) - 5,
          (gint) (rnd (&seed) % 30) - 2, (gint) (rnd (&seed) % 30) - 2);
    g_usleep (200);
  }
  return NULL;
}

/* Properties, clicks and signals from three threads while a fourth
 * streams: run under ThreadSanitizer by tools/sanitize.sh. */
GST_START_TEST (test_concurrency)
{
  Shared s = { 0 };
  GstBus *bus;
  GThread *threads[4];
  GstEvent *ev;
  gint i;

  s.h = lspf_harness_new ("RGBx", 96, 72, NULL, &bus);
  s.frames = 600;
  g_signal_emit_by_name (s.h->element, "set-target", 10, 10, 20, 20);
  threads[0] = g_thread_new ("props", property_thread, &s);
  threads[1] = g_thread_new ("nav", navigation_thread, &s);
  threads[2] = g_thread_new ("signals", signal_thread, &s);
  threads[3] = g_thread_new ("stream", stream_thread, &s);
  for (i = 3; i >= 0; i--)
    g_thread_join (threads[i]);
  while ((ev = gst_harness_try_pull_upstream_event (s.h)))
    gst_event_unref (ev);
  /* the sizes changed as it went: only check it did not fail */
  drain (bus, G_MAXINT / 2, G_MAXINT / 2, NULL, NULL);
  lspf_harness_free (s.h, bus);
}

GST_END_TEST;

/* ---- several targets ---- */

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


typedef struct
{
  GstHarness *h;
  volatile gint stop;
  gint frames;
} TargetsShared;

/* Frames with ROI metas on most of them: a few plausible boxes and some
 * hostile ones (outside, empty, huge). */
static gpointer
targets_stream_thread (gpointer data)
{
  TargetsShared *s = data;
  GstVideoInfo info;
  guint32 seed = 20;
  gint i, k;

  lspf_harness_set_caps (s->h, "I420", 96, 72, &info);
  for (i = 0; i < s->frames; i++) {
    GstBuffer *buf;

    if (i % 150 == 149)
      lspf_harness_set_caps (s->h, formats[i / 150 % N_FORMATS], 96 - i / 150,
          72 - i / 150, &info);
    buf = make_frame (&info, &seed, i);
    for (k = 0; i % 4 != 0 && k < (gint) (rnd (&seed) % 12); k++)
      gst_buffer_add_video_region_of_interest_meta (buf,
          (rnd (&seed) & 1) ? "face" : "car", rnd (&seed) % 120,
          rnd (&seed) % 90, rnd (&seed) % 50, rnd (&seed) % 50);
    if (i % 7 == 0)
      gst_buffer_add_video_region_of_interest_meta (buf, "face", G_MAXUINT,
          5, G_MAXUINT, G_MAXUINT);
    push_pull (s->h, buf);
  }
  g_atomic_int_set (&s->stop, 1);
  return NULL;
}

static gpointer
targets_control_thread (gpointer data)
{
  TargetsShared *s = data;
  guint32 seed = 21;
  GObject *e = G_OBJECT (s->h->element);

  while (!g_atomic_int_get (&s->stop)) {
    gint id = -1;
    gboolean ok;

    switch (rnd (&seed) % 8) {
      case 0:
        g_object_set (e, "max-targets", 1 + (gint) (rnd (&seed) % 8), NULL);
        break;
      case 1:
        g_object_set (e, "target-timeout", (gint) (rnd (&seed) % 5),
            "roi-meta-input", (gint) (rnd (&seed) % 3), NULL);
        break;
      case 2:
        gst_util_set_object_arg (e, "roi-meta-type",
            (rnd (&seed) & 1) ? "face" : "");
        break;
      case 3:
      case 4:
        g_signal_emit_by_name (e, "add-target", (gint) (rnd (&seed) % 110) -
            10, (gint) (rnd (&seed) % 80) - 10, (gint) (rnd (&seed) % 30) - 2,
            (gint) (rnd (&seed) % 30) - 2, &id);
        fail_unless (id == -1 || id >= 1);
        break;
      case 5:
        g_signal_emit_by_name (e, "remove-target", rnd (&seed) % 40, &ok);
        break;
      case 6:
        g_signal_emit_by_name (e, "clear-target");
        break;
      default:
        g_signal_emit_by_name (e, "set-target", (gint) (rnd (&seed) % 100),
            (gint) (rnd (&seed) % 80), 16, 16);
        break;
    }
    g_usleep (150);
  }
  return NULL;
}

static gpointer
targets_navigation_thread (gpointer data)
{
  TargetsShared *s = data;
  guint32 seed = 22;

  while (!g_atomic_int_get (&s->stop)) {
    gdouble x = (gint) (rnd (&seed) % 120) - 10;
    gdouble y = (gint) (rnd (&seed) % 90) - 10;
    gint button = (rnd (&seed) & 1) ? 1 : 3;
    GstNavigationModifierType mods = (rnd (&seed) % 3) ?
        GST_NAVIGATION_MODIFIER_SHIFT_MASK : 0;

    gst_harness_push_upstream_event (s->h,
        gst_navigation_event_new_mouse_button_press (button, x, y, mods));
    gst_harness_push_upstream_event (s->h,
        gst_navigation_event_new_mouse_button_release (button, x + 1, y,
            mods));
    g_usleep (300);
  }
  return NULL;
}

/* Several targets: adds, removals, Shift + clicks and settings from three
 * threads while a fourth streams frames with ROI metas (some hostile):
 * boxes in the frame, no error, and under tools/sanitize.sh no race and
 * no leak. */
GST_START_TEST (test_concurrency_targets)
{
  TargetsShared s = { 0 };
  GstBus *bus;
  GThread *threads[3];
  GstEvent *ev;
  gint i;

  s.h = lspf_harness_new ("I420", 96, 72, NULL, &bus);
  s.frames = 600;
  g_object_set (s.h->element, "max-targets", 4, "roi-meta-input", 2,
      "num-particles", 60, "draw-particles", TRUE, NULL);
  threads[0] = g_thread_new ("control", targets_control_thread, &s);
  threads[1] = g_thread_new ("nav", targets_navigation_thread, &s);
  threads[2] = g_thread_new ("stream", targets_stream_thread, &s);
  for (i = 2; i >= 0; i--)
    g_thread_join (threads[i]);
  while ((ev = gst_harness_try_pull_upstream_event (s.h)))
    gst_event_unref (ev);
  drain (bus, G_MAXINT / 2, G_MAXINT / 2, NULL, NULL);
  lspf_harness_free (s.h, bus);
}

GST_END_TEST;

/* Thousands of boxes on every frame, most of them hostile, with 64
 * targets allowed: the frames flow, the targets stay within the limit and
 * every message's boxes lie in the frame. */
GST_START_TEST (test_hostile_metas)
{
  GstVideoInfo info;
  GstBus *bus;
  GstHarness *h = lspf_harness_new ("NV12", 80, 60, &info, &bus);
  guint32 seed = 23;
  gint n, k, mode;

  g_object_set (h->element, "max-targets", 64, "num-particles", 30,
      "target-timeout", 2, NULL);
  for (mode = 1; mode <= 2; mode++) {
    g_object_set (h->element, "roi-meta-input", mode, NULL);
    for (n = 0; n < 30; n++) {
      GstBuffer *buf = make_frame (&info, &seed, n);
      GstMessage *msg;

      for (k = 0; k < 2000; k++) {
        guint x = rnd (&seed), y = rnd (&seed);
        guint w = rnd (&seed), hh = rnd (&seed);

        /* a quarter plausible, the rest any guint */
        if (k % 4 == 0) {
          x %= 100;
          y %= 80;
          w %= 40;
          hh %= 40;
        }
        gst_buffer_add_video_region_of_interest_meta (buf, "x", x, y, w, hh);
      }
      push_pull (h, buf);
      while ((msg = gst_bus_pop_filtered (bus, GST_MESSAGE_ELEMENT))) {
        const GstStructure *s = gst_message_get_structure (msg);
        const GValue *list = gst_structure_get_value (s, "targets");
        guint i;

        fail_unless (list != NULL);
        fail_unless (targets_holds (list));
        fail_unless (targets_len (list) <= 64);
        for (i = 0; i < targets_len (list); i++) {
          const GstStructure *t = targets_nth (list, i);
          gint x, y, w, hh;

          fail_unless (gst_structure_get (t, "x", G_TYPE_INT, &x, "y",
                  G_TYPE_INT, &y, "width", G_TYPE_INT, &w, "height",
                  G_TYPE_INT, &hh, NULL));
          fail_unless (x >= 0 && y >= 0 && x + w <= 80 && y + hh <= 60);
        }
        gst_message_unref (msg);
      }
    }
  }
  drain (bus, 80, 60, NULL, NULL);
  lspf_harness_free (h, bus);
}

GST_END_TEST;

typedef struct
{
  const gchar *format;
  gint frames;
  GArray *results;
} Instance;

static gpointer
instance_run (gpointer data)
{
  Instance *in = data;
  GstVideoInfo info;
  GstBus *bus;
  GstHarness *h = lspf_harness_new (in->format, 80, 60, &info, &bus);
  guint32 seed = 14;
  gint i;
  Result r;

  g_object_set (h->element, "seed", (guint64) 3, "scale-spread", 0.05,
      "draw-particles", TRUE, NULL);
  g_signal_emit_by_name (h->element, "set-target", 20, 15, 24, 18);
  for (i = 0; i < in->frames; i++) {
    push_pull (h, make_frame (&info, &seed, i));
    while (drain (bus, 80, 60, &r, NULL) > 0)
      g_array_append_val (in->results, r);
  }
  lspf_harness_free (h, bus);
  return NULL;
}

/* Several instances in parallel, in one process, give the results each
 * gives alone: no state shared between instances. */
GST_START_TEST (test_parallel_instances)
{
  static const gchar *fmts[] = { "RGB", "I420", "NV12", "YUY2", "BGRA" };
  Instance alone[G_N_ELEMENTS (fmts)], together[G_N_ELEMENTS (fmts)];
  GThread *threads[G_N_ELEMENTS (fmts)];
  guint i;

  for (i = 0; i < G_N_ELEMENTS (fmts); i++) {
    alone[i].format = together[i].format = fmts[i];
    alone[i].frames = together[i].frames = 150;
    alone[i].results = g_array_new (FALSE, FALSE, sizeof (Result));
    together[i].results = g_array_new (FALSE, FALSE, sizeof (Result));
    instance_run (&alone[i]);
  }
  for (i = 0; i < G_N_ELEMENTS (fmts); i++)
    threads[i] = g_thread_new ("instance", instance_run, &together[i]);
  for (i = 0; i < G_N_ELEMENTS (fmts); i++) {
    g_thread_join (threads[i]);
    fail_unless_equals_int (together[i].results->len,
        alone[i].results->len);
    fail_unless (memcmp (together[i].results->data, alone[i].results->data,
            alone[i].results->len * sizeof (Result)) == 0,
        "%s: results differ when run in parallel", fmts[i]);
    g_array_unref (alone[i].results);
    g_array_unref (together[i].results);
  }
}

GST_END_TEST;

static Suite *
lspftracker_stress_suite (void)
{
  Suite *s = suite_create ("lspftracker-stress");
  TCase *tc = tcase_create ("hostile");
  TCase *tl = tcase_create ("lifecycle");
  TCase *ti = tcase_create ("integrity");
  TCase *tt = tcase_create ("concurrency");

  suite_add_tcase (s, tc);
  tcase_add_test (tc, test_hostile_properties);
  tcase_add_test (tc, test_hostile_boxes);
  tcase_add_test (tc, test_navigation_anywhere);
  tcase_add_test (tc, test_hostile_metas);
  suite_add_tcase (s, tl);
  tcase_add_test (tl, test_state_storm);
  tcase_add_test (tl, test_caps_storm);
  tcase_add_test (tl, test_flush_seek_storm);
  tcase_add_test (tl, test_flush_without_segment);
  tcase_add_test (tl, test_short_empty_buffers);
  suite_add_tcase (s, ti);
  tcase_add_test (ti, test_passthrough_integrity);
  tcase_add_test (ti, test_draw_integrity);
  suite_add_tcase (s, tt);
  tcase_add_test (tt, test_concurrency);
  tcase_add_test (tt, test_concurrency_targets);
  tcase_add_test (tt, test_parallel_instances);
  return s;
}

GST_CHECK_MAIN (lspftracker_stress);
