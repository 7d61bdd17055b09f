/* gst-lspf: unit tests of the lspftracker element
 *
 * Synthetic frames: a red square moving over a cluttered, low-saturation
 * background, painted in RGB and converted to each format with
 * libgstvideo's converter (no plugins needed).
 *
 * SPDX-License-Identifier: LGPL-2.1-or-later
 */
#include <string.h>

#include <gst/check/gstcheck.h>
#include <gst/check/gstharness.h>
#include <gst/video/video.h>
#include "lspf-harness.h"
#include <gst/video/navigation.h>

#define W 160
#define H 120
#define SQ 20

static const gchar *formats[] = {
  "RGB", "BGR", "RGBx", "BGRx", "xRGB", "xBGR", "RGBA", "BGRA", "ARGB",
  "ABGR", "I420", "YV12", "NV12", "NV21", "YUY2", "UYVY",
};

/* Top-left corner of the square in frame @n. */
static void
target_pos (gint n, gint * x, gint * y)
{
  *x = 20 + 3 * n;
  *y = 16 + 2 * n;
}

/* Paints frame @n: the square at (@tx, @ty) unless @tx < 0. */
static void
paint_scene (guint8 * rgb, gint stride, gint w, gint h, gint tx, gint ty)
{
  gint x, y;

  for (y = 0; y < h; y++) {
    guint8 *p = rgb + y * stride;

    for (x = 0; x < w; x++, p += 3) {
      guint32 k = ((x / 8) * 73856093u) ^ ((y / 8) * 19349663u);
      gint l = 60 + (k % 130);

      k = k * 2654435761u;
      p[0] = l + ((k >> 8) % 16);
      p[1] = l + ((k >> 12) % 16);
      p[2] = l + ((k >> 16) % 16);
      if (tx >= 0 && x >= tx && x < tx + SQ && y >= ty && y < ty + SQ) {
        p[0] = 230;
        p[1] = 40;
        p[2] = 40;
      }
    }
  }
}

typedef void (*PaintFunc) (guint8 * rgb, gint stride, gint w, gint h,
    gconstpointer data);

/* A frame of @info (its strides honoured through a GstVideoMeta when they
 * are not the default ones) painted in RGB by @paint, then converted by
 * GStreamer's own converter, undithered. */
static GstBuffer *
painted_frame (const GstVideoInfo * info, PaintFunc paint, gconstpointer data)
{
  GstVideoInfo rgb_info, std;
  GstVideoFrame src, dst;
  GstVideoConverter *conv;
  GstBuffer *rgb, *buf;
  gint w = GST_VIDEO_INFO_WIDTH (info), h = GST_VIDEO_INFO_HEIGHT (info);

  gst_video_info_set_format (&rgb_info, GST_VIDEO_FORMAT_RGB, w, h);
  rgb_info.fps_n = info->fps_n;
  rgb_info.fps_d = info->fps_d;
  rgb = gst_buffer_new_allocate (NULL, rgb_info.size, NULL);
  fail_unless (gst_video_frame_map (&src, &rgb_info, rgb, GST_MAP_WRITE));
  paint (GST_VIDEO_FRAME_PLANE_DATA (&src, 0),
      GST_VIDEO_FRAME_PLANE_STRIDE (&src, 0), w, h, data);

  buf = gst_buffer_new_allocate (NULL, info->size, NULL);
  gst_video_info_set_format (&std, GST_VIDEO_INFO_FORMAT (info), w, h);
  if (memcmp (std.stride, info->stride, sizeof (std.stride)) != 0)
    gst_buffer_add_video_meta_full (buf, GST_VIDEO_FRAME_FLAG_NONE,
        GST_VIDEO_INFO_FORMAT (info), w, h, GST_VIDEO_INFO_N_PLANES (info),
        (gsize *) info->offset, (gint *) info->stride);
  fail_unless (gst_video_frame_map (&dst, info, buf, GST_MAP_WRITE));

  conv = gst_video_converter_new (&rgb_info, (GstVideoInfo *) info,
      gst_structure_new ("options",
          GST_VIDEO_CONVERTER_OPT_DITHER_METHOD, GST_TYPE_VIDEO_DITHER_METHOD,
          GST_VIDEO_DITHER_NONE, NULL));
  gst_video_converter_frame (conv, &src, &dst);
  gst_video_converter_free (conv);
  gst_video_frame_unmap (&dst);
  gst_video_frame_unmap (&src);
  gst_buffer_unref (rgb);
  return buf;
}

static void
paint_square (guint8 * rgb, gint stride, gint w, gint h, gconstpointer data)
{
  const gint *at = data;

  paint_scene (rgb, stride, w, h, at[0], at[1]);
}

/* A frame of @info with the square at (@tx, @ty). */
static GstBuffer *
make_frame_at (const GstVideoInfo * info, gint n, gint tx, gint ty)
{
  gint at[2] = { tx, ty };
  GstBuffer *buf = painted_frame (info, paint_square, at);

  GST_BUFFER_PTS (buf) = n * 40 * GST_MSECOND;
  GST_BUFFER_DURATION (buf) = 40 * GST_MSECOND;
  return buf;
}

static GstBuffer *
make_frame (const GstVideoInfo * info, gint n)
{
  gint tx, ty;

  target_pos (n, &tx, &ty);
  return make_frame_at (info, n, tx, ty);
}

typedef struct
{
  gint x, y, width, height;
  gdouble confidence;
  gchar state[16];
  GstClockTime timestamp;
} Result;

/* Pops the next lspftracker message, FALSE when there is none. */
static gboolean
pop_result (GstBus * bus, Result * r)
{
  GstMessage *msg;
  const GstStructure *s;

  while ((msg = gst_bus_pop_filtered (bus, GST_MESSAGE_ELEMENT))) {
    s = gst_message_get_structure (msg);
    if (gst_structure_has_name (s, "lspftracker"))
      break;
    gst_message_unref (msg);
  }
  if (!msg)
    return FALSE;

  fail_unless (gst_structure_get_int (s, "x", &r->x));
  fail_unless (gst_structure_get_int (s, "y", &r->y));
  fail_unless (gst_structure_get_int (s, "width", &r->width));
  fail_unless (gst_structure_get_int (s, "height", &r->height));
  fail_unless (gst_structure_get_double (s, "confidence", &r->confidence));
  fail_unless (gst_structure_get_uint64 (s, "timestamp", &r->timestamp));
  g_strlcpy (r->state, gst_structure_get_string (s, "state"),
      sizeof (r->state));
  gst_message_unref (msg);
  return TRUE;
}

static void
push_and_pull (GstHarness * h, GstBuffer * buf)
{
  GstBuffer *out;

  fail_unless_equals_int (gst_harness_push (h, buf), GST_FLOW_OK);
  out = gst_harness_pull (h);
  fail_unless (out != NULL);
  gst_buffer_unref (out);
}

static void
set_initial_box (GstHarness * h, gint x, gint y, gint w, gint hh)
{
  g_object_set (h->element, "object-initial-x", x, "object-initial-y", y,
      "object-initial-width", w, "object-initial-height", hh, NULL);
}

#define assert_near(a, b, tol) \
  fail_unless (ABS ((a) - (b)) <= (tol), "%s = %d, expected %d +- %d", \
      #a, (gint) (a), (gint) (b), (gint) (tol))

/* Tracks the square over @n frames and checks every box, with the colour
 * model alone: a box of fixed size that follows within 4 px.  (The
 * defaults' template and scale filter see little in a plain square but its
 * outline: test_track_defaults.) */
static void
track_and_check (const gchar * format, gint n_frames)
{
  GstVideoInfo info;
  GstBus *bus;
  GstHarness *h = lspf_harness_new (format, W, H, &info, &bus);
  Result r;
  gint n, tx, ty;

  g_object_set (h->element, "seed", (guint64) 7, "template-weight", 0.0,
      "scale-rate", 0.0, NULL);
  target_pos (0, &tx, &ty);
  set_initial_box (h, tx, ty, SQ, SQ);

  for (n = 0; n < n_frames; n++) {
    push_and_pull (h, make_frame (&info, n));
    fail_unless (pop_result (bus, &r), "%s: no message at frame %d", format,
        n);
    target_pos (n, &tx, &ty);
    fail_unless_equals_uint64 (r.timestamp, n * 40 * GST_MSECOND);
    fail_unless_equals_string (r.state, "tracking");
    fail_unless (r.confidence >= 0.0 && r.confidence <= 1.0);
    assert_near (r.x, tx, 4);
    assert_near (r.y, ty, 4);
    fail_unless_equals_int (r.width, SQ);
    fail_unless_equals_int (r.height, SQ);
  }
  fail_if (pop_result (bus, &r));
  lspf_harness_free (h, bus);
}

/* ---- caps and formats ---- */

GST_START_TEST (test_all_formats_track)
{
  /* Every format, an odd size too: negotiated, mapped, tracked. */
  guint i;

  for (i = 0; i < G_N_ELEMENTS (formats); i++) {
    GstVideoInfo info;
    GstBus *bus;
    GstHarness *h;
    Result r;
    gint n;

    GST_INFO ("format %s", formats[i]);
    track_and_check (formats[i], 6);

    h = lspf_harness_new (formats[i], W + 1, H + 1, &info, &bus);
    set_initial_box (h, W - 10, H - 10, SQ, SQ);
    for (n = 0; n < 3; n++) {
      push_and_pull (h, make_frame (&info, n));
      fail_unless (pop_result (bus, &r));
      /* Clamped to the frame. */
      fail_unless (r.x >= 0 && r.x + r.width <= W + 1);
      fail_unless (r.y >= 0 && r.y + r.height <= H + 1);
    }
    lspf_harness_free (h, bus);
  }
}

GST_END_TEST;

GST_START_TEST (test_padded_stride)
{
  /* Frames with rows padded beyond the width give the same boxes. */
  GstVideoInfo info, padded;
  GstBus *bus, *bus2;
  GstHarness *h = lspf_harness_new ("RGB", W, H, &info, &bus);
  GstHarness *h2 = lspf_harness_new ("RGB", W, H, NULL, &bus2);
  Result a, b;
  gint n, tx, ty;

  padded = info;
  padded.stride[0] = GST_ROUND_UP_64 (W * 3 + 1);
  padded.size = padded.stride[0] * H;

  target_pos (0, &tx, &ty);
  set_initial_box (h, tx, ty, SQ, SQ);
  set_initial_box (h2, tx, ty, SQ, SQ);
  for (n = 0; n < 8; n++) {
    push_and_pull (h, make_frame (&info, n));
    push_and_pull (h2, make_frame (&padded, n));
    fail_unless (pop_result (bus, &a));
    fail_unless (pop_result (bus2, &b));
    fail_unless_equals_int (a.x, b.x);
    fail_unless_equals_int (a.y, b.y);
    fail_unless_equals_float (a.confidence, b.confidence);
  }
  lspf_harness_free (h, bus);
  lspf_harness_free (h2, bus2);
}

GST_END_TEST;

GST_START_TEST (test_track_i420_nv12_yuy2)
{
  track_and_check ("I420", 20);
  track_and_check ("NV12", 20);
  track_and_check ("YUY2", 20);
}

GST_END_TEST;

/* The defaults on the same square: tracking on every frame, the box's
 * centre inside the square and its size within a quarter of the
 * square's. */
GST_START_TEST (test_track_defaults)
{
  const gchar *fmts[] = { "RGB", "I420", "YUY2" };
  guint k;

  for (k = 0; k < G_N_ELEMENTS (fmts); k++) {
    GstVideoInfo info;
    GstBus *bus;
    GstHarness *h = lspf_harness_new (fmts[k], W, H, &info, &bus);
    Result r;
    gint n, tx, ty;

    g_object_set (h->element, "seed", (guint64) 7, NULL);
    target_pos (0, &tx, &ty);
    set_initial_box (h, tx, ty, SQ, SQ);
    for (n = 0; n < 20; n++) {
      gint cx, cy;

      push_and_pull (h, make_frame (&info, n));
      fail_unless (pop_result (bus, &r));
      target_pos (n, &tx, &ty);
      cx = r.x + r.width / 2;
      cy = r.y + r.height / 2;
      fail_unless_equals_string (r.state, "tracking");
      fail_unless (cx >= tx && cx < tx + SQ && cy >= ty && cy < ty + SQ,
          "%s frame %d: centre %d,%d outside the square at %d,%d", fmts[k],
          n, cx, cy, tx, ty);
      fail_unless (r.width >= SQ * 3 / 4 && r.width <= SQ * 5 / 4
          && r.height >= SQ * 3 / 4 && r.height <= SQ * 5 / 4,
          "%s frame %d: %dx%d", fmts[k], n, r.width, r.height);
    }
    lspf_harness_free (h, bus);
  }
}

GST_END_TEST;

GST_START_TEST (test_track_rgb)
{
  track_and_check ("RGB", 20);
  track_and_check ("BGRx", 20);
}

GST_END_TEST;

/* A target selected in a black frame matches its surroundings exactly:
 * the element warns on the bus once, and tracks all the same.  The
 * textured scene's square does not warn. */
GST_START_TEST (test_indistinct_target_warns)
{
  gint k;

  for (k = 0; k < 2; k++) {
    GstVideoInfo info;
    GstBus *bus;
    GstHarness *h = lspf_harness_new ("RGB", W, H, &info, &bus);
    GstMessage *msg;
    gint n, warnings = 0, results = 0;

    set_initial_box (h, 60, 40, SQ, SQ);
    for (n = 0; n < 3; n++) {
      GstBuffer *buf;
      if (k == 0) {
        buf = gst_buffer_new_allocate (NULL, info.size, NULL);
        gst_buffer_memset (buf, 0, 0, info.size);
        GST_BUFFER_PTS (buf) = n * 40 * GST_MSECOND;
      } else {
        buf = make_frame_at (&info, n, 60, 40);
      }
      push_and_pull (h, buf);
    }
    /* Not pop_result (): filtering would drop the warning. */
    while ((msg = gst_bus_pop (bus))) {
      if (GST_MESSAGE_TYPE (msg) == GST_MESSAGE_WARNING) {
        GError *err = NULL;
        gst_message_parse_warning (msg, &err, NULL);
        fail_unless (strstr (err->message, "surroundings") != NULL,
            "unexpected warning: %s", err->message);
        g_error_free (err);
        warnings++;
      } else if (GST_MESSAGE_TYPE (msg) == GST_MESSAGE_ELEMENT) {
        results++;
      }
      gst_message_unref (msg);
    }
    fail_unless_equals_int (results, 3);
    fail_unless_equals_int (warnings, k == 0 ? 1 : 0);
    lspf_harness_free (h, bus);
  }
}

GST_END_TEST;

/* ---- properties ---- */

typedef struct
{
  const gchar *name;
  gdouble good;                 /* a valid value other than the default */
  gdouble bad;                  /* out of range (NAN: none) */
} PropCase;

GST_START_TEST (test_properties)
{
  static const PropCase cases[] = {
    {"object-initial-x", 5, -1}, {"object-initial-y", 6, -1},
    {"object-initial-width", 7, -1}, {"object-initial-height", 8, -1},
    {"template-width", 30, 0}, {"template-height", 50, 0},
    {"num-particles", 100, 0}, {"num-particles", 100, 100001},
    {"distance", 2, 7}, {"resampling", 3, 9}, {"estimate", 1, 5},
    {"message-mode", 1, 6}, {"post-messages", 0, NAN}, {"dsp", 0, 99},
    {"local-search", 0, NAN}, {"draw-rect", 0, NAN},
    {"draw-particles", 1, NAN}, {"seed", 12345, NAN},
    {"spread", 3.5, -1}, {"velocity-gain", 0.5, 1.5},
    {"scale-spread", 0.1, 2}, {"scale-min", 0.5, 0.001},
    {"scale-max", 2, 0.5}, {"h-bins", 10, 33}, {"s-bins", 4, 17},
    {"v-bins", 4, 0}, {"s-min", 40, 256}, {"v-min", 40, 256},
    {"grid-cols", 2, 9}, {"grid-rows", 3, 0},
    {"edge-weight", 0.25, 1.5}, {"edge-bins", 4, 17}, {"edge-min", 30, -1},
    {"search-step", 4, 65}, {"search-max-iterations", 10, 1001},
    {"likelihood-lambda", 10, -1}, {"lost-threshold", 0.3, 1.1},
    {"reacquire-threshold", 0.7, -0.1}, {"model-update", 0.1, 2},
    {"lost-spread", 0.5, -0.5}, {"lost-spread", 0, 101},
    {"background-weight", 0.5, 4.5}, {"background-level", 0.4, 1.1},
    {"distractors", 0, 9}, {"global-places", 0, 65},
    {"lost-search-interval", 3, 0}, {"lost-search-interval", 3, 1001},
    {"sample-rows", 16, -1}, {"sample-rows", 16, 4097},
    {"box-color", 0xff0000ff, NAN}, {"lost-color", 0xffffff00, NAN},
    {"line-thickness", 3, 0}, {"line-thickness", 3, 101},
    {"max-targets", 4, 0}, {"max-targets", 4, 65},
    {"target-timeout", 10, -1}, {"roi-meta-input", 2, 5},
  };
  GstElement *e = gst_element_factory_make ("lspftracker", NULL);
  GObjectClass *klass = G_OBJECT_GET_CLASS (e);
  gchar *dsp_in_use = NULL;
  guint i;

  for (i = 0; i < G_N_ELEMENTS (cases); i++) {
    GParamSpec *pspec = g_object_class_find_property (klass, cases[i].name);
    GValue v = G_VALUE_INIT, d = G_VALUE_INIT, got = G_VALUE_INIT;
    GValue dv = G_VALUE_INIT;

    fail_unless (pspec != NULL, "no property %s", cases[i].name);
    fail_unless (pspec->flags & G_PARAM_WRITABLE);
    fail_unless (pspec->flags & GST_PARAM_MUTABLE_PLAYING, "%s",
        cases[i].name);
    fail_unless (g_param_spec_get_blurb (pspec) != NULL);

    /* A new element has the default (checked once per name). */
    if (i == 0 || !g_str_equal (cases[i - 1].name, cases[i].name)) {
      g_value_init (&got, pspec->value_type);
      g_object_get_property (G_OBJECT (e), cases[i].name, &got);
      fail_unless (g_param_value_defaults (pspec, &got),
          "%s not at its default", cases[i].name);
      g_value_unset (&got);
    }

    /* Set and read back. */
    g_value_init (&d, G_TYPE_DOUBLE);
    g_value_set_double (&d, cases[i].good);
    g_value_init (&v, pspec->value_type);
    if (G_TYPE_IS_ENUM (pspec->value_type))
      g_value_set_enum (&v, (gint) cases[i].good);
    else if (pspec->value_type == G_TYPE_BOOLEAN)
      g_value_set_boolean (&v, cases[i].good != 0);
    else if (pspec->value_type == G_TYPE_UINT)
      g_value_set_uint (&v, (guint) cases[i].good);
    else
      fail_unless (g_value_transform (&d, &v));
    g_object_set_property (G_OBJECT (e), cases[i].name, &v);
    g_value_init (&got, pspec->value_type);
    g_object_get_property (G_OBJECT (e), cases[i].name, &got);
    fail_unless (g_param_values_cmp (pspec, &v, &got) == 0,
        "%s did not take its value", cases[i].name);

    /* Out of range: the param spec refuses it (g_object_set() warns and
     * keeps the value). */
    if (!isnan (cases[i].bad)) {
      g_value_init (&dv, pspec->value_type);
      if (G_TYPE_IS_ENUM (pspec->value_type))
        g_value_set_enum (&dv, (gint) cases[i].bad);
      else {
        GValue bd = G_VALUE_INIT;

        g_value_init (&bd, G_TYPE_DOUBLE);
        g_value_set_double (&bd, cases[i].bad);
        fail_unless (g_value_transform (&bd, &dv));
        g_value_unset (&bd);
      }
      fail_unless (g_param_value_validate (pspec, &dv),
          "%s accepts %f", cases[i].name, cases[i].bad);
      g_value_unset (&dv);
    }
    g_value_unset (&got);
    g_value_unset (&v);
    g_value_unset (&d);
  }

  /* auto names a real path; none is always none. */
  g_object_set (e, "dsp", 1, NULL);
  g_object_get (e, "dsp-in-use", &dsp_in_use, NULL);
  fail_unless (g_strv_contains ((const gchar *[]) {"none", "simd", "opencl",
              "opencl-float", NULL}, dsp_in_use), "dsp-in-use %s", dsp_in_use);
  g_free (dsp_in_use);
  g_object_set (e, "dsp", 0, NULL);
  g_object_get (e, "dsp-in-use", &dsp_in_use, NULL);
  fail_unless_equals_string (dsp_in_use, "none");
  g_free (dsp_in_use);
  gst_object_unref (e);
}

GST_END_TEST;

GST_START_TEST (test_property_defaults)
{
  GstElement *e = gst_element_factory_make ("lspftracker", NULL);
  gint tw, th, np, thick;
  guint box, lost;
  gboolean draw, ls, dp;

  g_object_get (e, "template-width", &tw, "template-height", &th,
      "num-particles", &np, "draw-rect", &draw, "local-search", &ls,
      "draw-particles", &dp, "box-color", &box, "lost-color", &lost,
      "line-thickness", &thick, NULL);
  fail_unless_equals_int (tw, 40);
  fail_unless_equals_int (th, 80);
  fail_unless_equals_int (np, 250);
  fail_unless (draw && ls && !dp);
  fail_unless_equals_int (box, 0xff00ff00);
  fail_unless_equals_int (lost, 0xffff0000);
  fail_unless_equals_int (thick, 2);
  gst_object_unref (e);
}

GST_END_TEST;

GST_START_TEST (test_invalid_combination_kept)
{
  /* 16 x 16 hue-saturation bins + 16 value bins are more than the 256 a
   * histogram holds: the second setting is refused. */
  GstElement *e = gst_element_factory_make ("lspftracker", NULL);
  gint hb, sb;

  g_object_set (e, "h-bins", 16, NULL);
  g_object_set (e, "s-bins", 16, NULL);
  g_object_get (e, "h-bins", &hb, "s-bins", &sb, NULL);
  fail_unless_equals_int (hb, 16);
  fail_unless_equals_int (sb, 4);
  gst_object_unref (e);
}

GST_END_TEST;

/* ---- selecting the target ---- */

static void
push_mouse (GstHarness * h, gint button, gdouble x0, gdouble y0, gdouble x1,
    gdouble y1)
{
  fail_unless (gst_harness_push_upstream_event (h,
          gst_navigation_event_new_mouse_button_press (button, x0, y0,
              GST_NAVIGATION_MODIFIER_NONE)));
  fail_unless (gst_harness_push_upstream_event (h,
          gst_navigation_event_new_mouse_button_release (button, x1, y1,
              GST_NAVIGATION_MODIFIER_NONE)));
}

GST_START_TEST (test_click_drag_right_click)
{
  GstVideoInfo info;
  GstBus *bus;
  GstHarness *h = lspf_harness_new ("RGB", W, H, &info, &bus);
  GstEvent *ev;
  Result r;
  gint n = 0, tx, ty, n_nav = 0;

  g_object_set (h->element, "template-width", SQ, "template-height", SQ,
      NULL);

  /* Nothing selected: no message. */
  push_and_pull (h, make_frame (&info, n++));
  fail_if (pop_result (bus, &r));

  /* A click (2 px of jitter) on the square's centre. */
  target_pos (n, &tx, &ty);
  push_mouse (h, 1, tx + SQ / 2, ty + SQ / 2, tx + SQ / 2 + 2, ty + SQ / 2);
  /* Both events went on upstream. */
  while ((ev = gst_harness_try_pull_upstream_event (h))) {
    if (GST_EVENT_TYPE (ev) == GST_EVENT_NAVIGATION)
      n_nav++;
    gst_event_unref (ev);
  }
  fail_unless_equals_int (n_nav, 2);

  push_and_pull (h, make_frame (&info, n++));
  fail_unless (pop_result (bus, &r));
  fail_unless_equals_int (r.x, tx);
  fail_unless_equals_int (r.y, ty);
  fail_unless_equals_int (r.width, SQ);
  fail_unless_equals_int (r.height, SQ);
  fail_unless_equals_float (r.confidence, 1.0);

  push_and_pull (h, make_frame (&info, n++));
  fail_unless (pop_result (bus, &r));

  /* A drag selects the dragged rectangle, in any direction. */
  target_pos (n, &tx, &ty);
  push_mouse (h, 1, tx + 16, ty + 12, tx + 2, ty + 1);
  push_and_pull (h, make_frame (&info, n++));
  fail_unless (pop_result (bus, &r));
  fail_unless_equals_int (r.x, tx + 2);
  fail_unless_equals_int (r.y, ty + 1);
  fail_unless_equals_int (r.width, 14);
  fail_unless_equals_int (r.height, 11);

  /* A right click stops tracking. */
  push_mouse (h, 3, 5, 5, 5, 5);
  push_and_pull (h, make_frame (&info, n++));
  fail_if (pop_result (bus, &r));
  push_and_pull (h, make_frame (&info, n++));
  fail_if (pop_result (bus, &r));

  /* A release without its press selects nothing. */
  fail_unless (gst_harness_push_upstream_event (h,
          gst_navigation_event_new_mouse_button_release (1, 50, 50,
              GST_NAVIGATION_MODIFIER_NONE)));
  push_and_pull (h, make_frame (&info, n++));
  fail_if (pop_result (bus, &r));

  lspf_harness_free (h, bus);
}

GST_END_TEST;

GST_START_TEST (test_action_signals)
{
  GstVideoInfo info;
  GstBus *bus;
  GstHarness *h = lspf_harness_new ("I420", W, H, &info, &bus);
  Result r;
  gint tx, ty;

  target_pos (0, &tx, &ty);
  g_signal_emit_by_name (h->element, "set-target", tx, ty, SQ, SQ);
  push_and_pull (h, make_frame (&info, 0));
  fail_unless (pop_result (bus, &r));
  fail_unless_equals_int (r.x, tx);
  fail_unless_equals_int (r.width, SQ);

  /* Width 0: the template box centred on the point. */
  g_object_set (h->element, "template-width", 10, "template-height", 12,
      NULL);
  g_signal_emit_by_name (h->element, "set-target", 50, 60, 0, 0);
  push_and_pull (h, make_frame (&info, 1));
  fail_unless (pop_result (bus, &r));
  fail_unless_equals_int (r.x, 45);
  fail_unless_equals_int (r.y, 54);
  fail_unless_equals_int (r.width, 10);
  fail_unless_equals_int (r.height, 12);

  g_signal_emit_by_name (h->element, "clear-target");
  push_and_pull (h, make_frame (&info, 2));
  fail_if (pop_result (bus, &r));

  /* Properties re-target while playing. */
  target_pos (3, &tx, &ty);
  set_initial_box (h, tx, ty, SQ, SQ);
  push_and_pull (h, make_frame (&info, 3));
  fail_unless (pop_result (bus, &r));
  fail_unless_equals_int (r.x, tx);
  fail_unless_equals_int (r.y, ty);

  /* A box outside the frame is refused; tracking goes on. */
  g_signal_emit_by_name (h->element, "set-target", W + 50, H + 50, 10, 10);
  push_and_pull (h, make_frame (&info, 4));
  fail_unless (pop_result (bus, &r));
  target_pos (4, &tx, &ty);
  assert_near (r.x, tx, 4);
  lspf_harness_free (h, bus);
}

GST_END_TEST;

/* ---- output ---- */

GST_START_TEST (test_message_fields_and_meta)
{
  GstVideoInfo info;
  GstBus *bus;
  GstHarness *h = lspf_harness_new ("NV12", W, H, &info, &bus);
  GstSegment seg;
  GstMessage *msg;
  const GstStructure *s, *p;
  GstVideoRegionOfInterestMeta *meta;
  GstBuffer *out;
  guint64 ts, st, rt, dur;
  gdouble conf;
  gint tx, ty, x, y, w, hh;

  /* A segment starting at 1 s makes the three times differ. */
  gst_segment_init (&seg, GST_FORMAT_TIME);
  seg.start = GST_SECOND;
  seg.time = 10 * GST_SECOND;
  fail_unless (gst_harness_push_event (h, gst_event_new_segment (&seg)));

  target_pos (0, &tx, &ty);
  set_initial_box (h, tx, ty, SQ, SQ);
  out = make_frame (&info, 0);
  GST_BUFFER_PTS (out) = GST_SECOND + 40 * GST_MSECOND;
  out = gst_harness_push_and_pull (h, out);

  msg = gst_bus_pop_filtered (bus, GST_MESSAGE_ELEMENT);
  fail_unless (msg != NULL);
  fail_unless (GST_MESSAGE_SRC (msg) == GST_OBJECT (h->element));
  s = gst_message_get_structure (msg);
  fail_unless (gst_structure_has_name (s, "lspftracker"));
  fail_unless (gst_structure_get (s, "timestamp", G_TYPE_UINT64, &ts,
          "stream-time", G_TYPE_UINT64, &st, "running-time", G_TYPE_UINT64,
          &rt, "duration", G_TYPE_UINT64, &dur, "x", G_TYPE_INT, &x, "y",
          G_TYPE_INT, &y, "width", G_TYPE_INT, &w, "height", G_TYPE_INT, &hh,
          "confidence", G_TYPE_DOUBLE, &conf, NULL));
  fail_unless_equals_uint64 (ts, GST_SECOND + 40 * GST_MSECOND);
  fail_unless_equals_uint64 (st, 10 * GST_SECOND + 40 * GST_MSECOND);
  fail_unless_equals_uint64 (rt, 40 * GST_MSECOND);
  fail_unless_equals_uint64 (dur, 40 * GST_MSECOND);
  fail_unless_equals_int (x, tx);
  fail_unless_equals_int (y, ty);
  fail_unless_equals_string (gst_structure_get_string (s, "state"),
      "tracking");
  gst_message_unref (msg);

  meta = gst_buffer_get_video_region_of_interest_meta (out);
  fail_unless (meta != NULL);
  fail_unless_equals_string (g_quark_to_string (meta->roi_type), "object");
  fail_unless_equals_int (meta->x, tx);
  fail_unless_equals_int (meta->y, ty);
  fail_unless_equals_int (meta->w, SQ);
  fail_unless_equals_int (meta->h, SQ);
  p = gst_video_region_of_interest_meta_get_param (meta, "lspftracker");
  fail_unless (p != NULL);
  fail_unless (gst_structure_get_double (p, "confidence", &conf));
  fail_unless_equals_float (conf, 1.0);
  fail_unless_equals_string (gst_structure_get_string (p, "state"),
      "tracking");
  gst_buffer_unref (out);

  /* Without a target: no meta. */
  g_signal_emit_by_name (h->element, "clear-target");
  out = gst_harness_push_and_pull (h, make_frame (&info, 1));
  fail_unless (gst_buffer_get_video_region_of_interest_meta (out) == NULL);
  gst_buffer_unref (out);
  lspf_harness_free (h, bus);
}

GST_END_TEST;

GST_START_TEST (test_post_messages_modes)
{
  GstVideoInfo info;
  GstBus *bus;
  GstHarness *h = lspf_harness_new ("RGB", W, H, &info, &bus);
  GstBuffer *out;
  Result r;
  gint n, tx, ty, count = 0;

  g_object_set (h->element, "message-mode", 1 /* state-change */ , NULL);
  target_pos (0, &tx, &ty);
  set_initial_box (h, tx, ty, SQ, SQ);
  for (n = 0; n < 6; n++)
    push_and_pull (h, make_frame (&info, n));
  while (pop_result (bus, &r))
    count++;
  fail_unless_equals_int (count, 1);

  /* Losing the target is a change of state. */
  for (; n < 12; n++)
    push_and_pull (h, make_frame_at (&info, n, -1, -1));
  fail_unless (pop_result (bus, &r));
  fail_unless_equals_string (r.state, "lost");
  fail_if (pop_result (bus, &r));

  g_object_set (h->element, "post-messages", FALSE, NULL);
  set_initial_box (h, tx, ty, SQ, SQ);
  out = gst_harness_push_and_pull (h, make_frame (&info, n));
  fail_if (pop_result (bus, &r));
  /* Meta regardless. */
  fail_unless (gst_buffer_get_video_region_of_interest_meta (out) != NULL);
  gst_buffer_unref (out);
  lspf_harness_free (h, bus);
}

GST_END_TEST;

GST_START_TEST (test_passthrough_identical_bytes)
{
  GstVideoInfo info;
  GstBus *bus;
  GstHarness *h = lspf_harness_new ("I420", W, H, &info, &bus);
  GstBuffer *in, *out;
  GstMapInfo a, b;
  Result r;
  gint n, tx, ty;

  g_object_set (h->element, "draw-rect", FALSE, NULL);
  target_pos (0, &tx, &ty);
  set_initial_box (h, tx, ty, SQ, SQ);

  for (n = 0; n < 4; n++) {
    in = make_frame (&info, n);
    /* Keep a ref: the element gets a buffer it may not write. */
    gst_buffer_ref (in);
    out = gst_harness_push_and_pull (h, in);
    fail_unless (gst_base_transform_is_passthrough (GST_BASE_TRANSFORM
            (h->element)));
    fail_unless (pop_result (bus, &r));

    /* Same pixels, in the same memory: a shallow copy carries the meta. */
    fail_unless (out != in);
    fail_unless (gst_buffer_peek_memory (out, 0) ==
        gst_buffer_peek_memory (in, 0));
    fail_unless (gst_buffer_map (in, &a, GST_MAP_READ));
    fail_unless (gst_buffer_map (out, &b, GST_MAP_READ));
    fail_unless_equals_int (a.size, b.size);
    fail_unless (memcmp (a.data, b.data, a.size) == 0);
    gst_buffer_unmap (in, &a);
    gst_buffer_unmap (out, &b);
    fail_unless (gst_buffer_get_video_region_of_interest_meta (out) != NULL);
    fail_unless (gst_buffer_get_video_region_of_interest_meta (in) == NULL);
    gst_buffer_unref (out);
    gst_buffer_unref (in);
  }

  /* A writable input is passed on as it is. */
  in = make_frame (&info, n);
  out = gst_harness_push_and_pull (h, in);
  fail_unless (out == in);
  fail_unless (gst_buffer_get_video_region_of_interest_meta (out) != NULL);
  gst_buffer_unref (out);

  /* Drawing but no target: passthrough too, the buffer untouched. */
  g_object_set (h->element, "draw-rect", TRUE, NULL);
  g_signal_emit_by_name (h->element, "clear-target");
  in = make_frame (&info, n);
  gst_buffer_ref (in);
  out = gst_harness_push_and_pull (h, in);
  fail_unless (out == in);
  fail_unless (gst_buffer_get_video_region_of_interest_meta (out) == NULL);
  gst_buffer_unref (out);
  gst_buffer_unref (in);
  lspf_harness_free (h, bus);
}

GST_END_TEST;

static void
get_rgb (GstVideoFrame * f, gint x, gint y, guint8 * rgb)
{
  const guint8 *p = (const guint8 *) GST_VIDEO_FRAME_PLANE_DATA (f, 0) +
      y * GST_VIDEO_FRAME_PLANE_STRIDE (f, 0) + x * 3;
  rgb[0] = p[0];
  rgb[1] = p[1];
  rgb[2] = p[2];
}

GST_START_TEST (test_draw_box_rgb)
{
  GstVideoInfo info;
  GstBus *bus;
  GstHarness *h = lspf_harness_new ("RGB", W, H, &info, &bus);
  GstVideoFrame f;
  GstBuffer *out;
  guint8 c[3];
  gint tx, ty, n;
  Result r;

  target_pos (0, &tx, &ty);
  set_initial_box (h, tx, ty, SQ, SQ);
  out = gst_harness_push_and_pull (h, make_frame (&info, 0));
  fail_unless (pop_result (bus, &r));
  fail_unless (gst_video_frame_map (&f, &info, out, GST_MAP_READ));
  /* Both lines of thickness 2 on each edge are green... */
  get_rgb (&f, tx, ty + SQ / 2, c);
  fail_unless (c[0] == 0 && c[1] == 255 && c[2] == 0);
  get_rgb (&f, tx + 1, ty + SQ / 2, c);
  fail_unless (c[0] == 0 && c[1] == 255 && c[2] == 0);
  get_rgb (&f, tx + SQ - 1, ty + 3, c);
  fail_unless (c[0] == 0 && c[1] == 255 && c[2] == 0);
  get_rgb (&f, tx + 5, ty + SQ - 2, c);
  fail_unless (c[0] == 0 && c[1] == 255 && c[2] == 0);
  /* ...the inside and outside are not. */
  get_rgb (&f, tx + 2, ty + SQ / 2, c);
  fail_unless (c[0] == 230 && c[1] == 40);
  get_rgb (&f, tx - 1, ty + SQ / 2, c);
  fail_if (c[1] == 255);
  gst_video_frame_unmap (&f);
  gst_buffer_unref (out);

  /* Lost: dashed, in the lost colour. */
  for (n = 1; n < 10; n++) {
    out = gst_harness_push_and_pull (h, make_frame_at (&info, n, -1, -1));
    fail_unless (pop_result (bus, &r));
    if (g_str_equal (r.state, "lost"))
      break;
    gst_buffer_unref (out);
  }
  fail_unless_equals_string (r.state, "lost");
  fail_unless (gst_video_frame_map (&f, &info, out, GST_MAP_READ));
  if (r.y >= 0 && r.x + 8 < W) {
    get_rgb (&f, r.x + 1, r.y, c);
    fail_unless (c[0] == 255 && c[1] == 0 && c[2] == 0);
    /* A gap between the dashes. */
    get_rgb (&f, r.x + 7, r.y, c);
    fail_if (c[0] == 255 && c[1] == 0 && c[2] == 0);
  }
  gst_video_frame_unmap (&f);
  gst_buffer_unref (out);
  lspf_harness_free (h, bus);
}

GST_END_TEST;

static void
paint_colour (guint8 * rgb, gint stride, gint w, gint h, gconstpointer data)
{
  guint32 argb = *(const guint32 *) data;
  gint x, y;

  for (y = 0; y < h; y++)
    for (x = 0; x < w; x++) {
      guint8 *p = rgb + y * stride + x * 3;
      p[0] = argb >> 16;
      p[1] = argb >> 8;
      p[2] = argb;
    }
}

/* Y, U, V of @argb's colour in @info's format and colorimetry, as
 * GStreamer's own converter gives them. */
static void
yuv_of (const GstVideoInfo * info, guint32 argb, guint8 yuv[3])
{
  GstVideoInfo small = *info;
  GstVideoFrame f;
  GstBuffer *b;
  gint c;

  gst_video_info_set_interlaced_format (&small, GST_VIDEO_INFO_FORMAT (info),
      GST_VIDEO_INTERLACE_MODE_PROGRESSIVE, 2, 2);
  small.colorimetry = info->colorimetry;
  small.fps_n = info->fps_n;
  small.fps_d = info->fps_d;
  b = painted_frame (&small, paint_colour, &argb);
  fail_unless (gst_video_frame_map (&f, &small, b, GST_MAP_READ));
  for (c = 0; c < 3; c++)
    yuv[c] = *(guint8 *) GST_VIDEO_FRAME_COMP_DATA (&f, c);
  gst_video_frame_unmap (&f);
  gst_buffer_unref (b);
}

/* Sets @format caps of colorimetry @cm on @h; fills @info. */
static void
set_caps_colorimetry (GstHarness * h, const gchar * format,
    const gchar * cm, GstVideoInfo * info)
{
  GstCaps *caps = gst_caps_new_simple ("video/x-raw", "format",
      G_TYPE_STRING, format, "width", G_TYPE_INT, W, "height", G_TYPE_INT,
      H, "framerate", GST_TYPE_FRACTION, 25, 1, "colorimetry", G_TYPE_STRING,
      cm, NULL);

  fail_unless (gst_video_info_from_caps (info, caps));
  gst_harness_set_src_caps (h, caps);
}

GST_START_TEST (test_draw_box_yuv)
{
  static const gchar *yuv[] = { "I420", "NV21", "UYVY" };
  /* BT.601, BT.709, BT.709 full range, BT.2020 */
  static const gchar *cms[] = { "bt601", "bt709", "1:3:5:1", "bt2020" };
  guint i, k;

  for (i = 0; i < G_N_ELEMENTS (yuv); i++)
    for (k = 0; k < G_N_ELEMENTS (cms); k++) {
      GstVideoInfo info;
      GstBus *bus;
      GstHarness *h = lspf_harness_new (yuv[i], W, H, &info, &bus);
      GstVideoFrame f;
      GstBuffer *out;
      const guint8 *yp, *up, *vp;
      guint8 want[3];
      gint tx, ty, xs, ys;

      set_caps_colorimetry (h, yuv[i], cms[k], &info);
      g_object_set (h->element, "box-color", 0xff00ff00, NULL);
      target_pos (0, &tx, &ty);
      set_initial_box (h, tx, ty, SQ, SQ);
      out = gst_harness_push_and_pull (h, make_frame (&info, 0));
      fail_unless (gst_video_frame_map (&f, &info, out, GST_MAP_READ));

      /* Green as videoconvert writes it in these caps (within 1: its
       * integer matrices round otherwise), at the left edge. */
      yuv_of (&info, 0xff00ff00, want);
      xs = tx;
      ys = ty + SQ / 2;
      yp = GST_VIDEO_FRAME_COMP_DATA (&f, 0) +
          ys * GST_VIDEO_FRAME_COMP_STRIDE (&f, 0) +
          xs * GST_VIDEO_FRAME_COMP_PSTRIDE (&f, 0);
      up = GST_VIDEO_FRAME_COMP_DATA (&f, 1) +
          (ys >> GST_VIDEO_FORMAT_INFO_H_SUB (f.info.finfo, 1)) *
          GST_VIDEO_FRAME_COMP_STRIDE (&f, 1) +
          (xs >> GST_VIDEO_FORMAT_INFO_W_SUB (f.info.finfo, 1)) *
          GST_VIDEO_FRAME_COMP_PSTRIDE (&f, 1);
      vp = GST_VIDEO_FRAME_COMP_DATA (&f, 2) +
          (ys >> GST_VIDEO_FORMAT_INFO_H_SUB (f.info.finfo, 2)) *
          GST_VIDEO_FRAME_COMP_STRIDE (&f, 2) +
          (xs >> GST_VIDEO_FORMAT_INFO_W_SUB (f.info.finfo, 2)) *
          GST_VIDEO_FRAME_COMP_PSTRIDE (&f, 2);
      fail_unless (ABS (*yp - want[0]) <= 1 && ABS (*up - want[1]) <= 1
          && ABS (*vp - want[2]) <= 1, "%s %s: drew %d %d %d, green is "
          "%d %d %d", yuv[i], cms[k], *yp, *up, *vp, want[0], want[1],
          want[2]);
      /* The centre of the square is untouched (red, far from green). */
      yp = GST_VIDEO_FRAME_COMP_DATA (&f, 0) +
          ys * GST_VIDEO_FRAME_COMP_STRIDE (&f, 0) +
          (tx + SQ / 2) * GST_VIDEO_FRAME_COMP_PSTRIDE (&f, 0);
      fail_if (ABS (*yp - want[0]) <= 8);
      gst_video_frame_unmap (&f);
      gst_buffer_unref (out);
      lspf_harness_free (h, bus);
    }
}

GST_END_TEST;

/* A patch of saturated colours, one per 2x2 block (so that 4:2:0 keeps
 * them), on the usual background: many pixels near hue boundaries, where
 * reading YUV by the wrong matrix moves them to other bins. */
static void
paint_patch (guint8 * rgb, gint stride, gint w, gint h, gconstpointer data)
{
  const gint *at = data;
  gint x, y;

  paint_scene (rgb, stride, w, h, -1, -1);
  for (y = at[1]; y < at[1] + 2 * SQ; y++)
    for (x = at[0]; x < at[0] + 2 * SQ; x++) {
      guint32 k = ((x / 2) * 2654435761u) ^ ((y / 2) * 40503u);
      guint8 *p = rgb + y * stride + x * 3;

      k *= 2246822519u;
      p[0] = 40 + (k >> 8) % 200;
      p[1] = 40 + (k >> 16) % 200;
      p[2] = 40 + (k >> 24) % 200;
      p[(k >> 4) % 3] = 20;     /* saturated: one channel low */
    }
}

static GstBuffer *
make_patch_frame (const GstVideoInfo * info, gint tx, gint ty)
{
  gint at[2] = { tx, ty };

  return painted_frame (info, paint_patch, at);
}

/* The confidence on frame 2, @yuv_cm's YUV of the patch, of a target
 * whose model was taken on frame 1, the patch in RGB; the YUV frame's caps
 * say @caps_cm. */
static gdouble
confidence_after_rgb (const gchar * format, const gchar * yuv_cm,
    const gchar * caps_cm)
{
  GstVideoInfo rgb_info, yuv_info, caps_info;
  GstBus *bus;
  GstHarness *h = lspf_harness_new ("RGB", W, H, &rgb_info, &bus);
  GstBuffer *b;
  Result r;

  /* the colour model alone (edges and the template are luma, the same
   * under any matrix), with fine hue bins: 11.25 degrees, a few times the
   * shift a wrong matrix gives a saturated colour */
  g_object_set (h->element, "edge-weight", 0.0, "template-weight", 0.0,
      "scale-rate", 0.0, "h-bins", 16, "s-bins", 8, NULL);
  set_initial_box (h, 40, 30, 2 * SQ, 2 * SQ);
  push_and_pull (h, make_patch_frame (&rgb_info, 40, 30));
  fail_unless (pop_result (bus, &r));

  /* the same picture, converted by videoconvert's own code to YUV of
   * @yuv_cm, under caps that name @caps_cm */
  set_caps_colorimetry (h, format, yuv_cm, &yuv_info);
  b = make_patch_frame (&yuv_info, 40, 30);
  set_caps_colorimetry (h, format, caps_cm, &caps_info);
  push_and_pull (h, b);
  fail_unless (pop_result (bus, &r));
  lspf_harness_free (h, bus);
  return r.confidence;
}

/* A camera's BT.709 frames give the model their RGB gives, when the caps
 * say BT.709 (and not when they say BT.601); likewise full range. */
GST_START_TEST (test_colorimetry_model)
{
  static const gchar *fmts[] = { "I420", "NV12", "YUY2" };
  static const gchar *cms[][2] = {
    {"bt709", "bt601"}, {"1:3:5:1", "bt709"}, {"bt2020", "bt601"},
    {"bt601", "bt709"}
  };
  guint i, k;

  for (i = 0; i < G_N_ELEMENTS (fmts); i++)
    for (k = 0; k < G_N_ELEMENTS (cms); k++) {
      gdouble right = confidence_after_rgb (fmts[i], cms[k][0], cms[k][0]);
      gdouble wrong = confidence_after_rgb (fmts[i], cms[k][0], cms[k][1]);

      GST_INFO ("%s %s: %.3f read as such, %.3f as %s", fmts[i], cms[k][0],
          right, wrong, cms[k][1]);
      fail_unless (right >= 0.9, "%s %s: confidence %.3f", fmts[i],
          cms[k][0], right);
      fail_unless (right > wrong + 0.1, "%s %s: confidence %.3f, as %s "
          "%.3f", fmts[i], cms[k][0], right, cms[k][1], wrong);
    }
}

GST_END_TEST;

GST_START_TEST (test_draw_particles)
{
  GstVideoInfo info;
  GstBus *bus;
  GstHarness *h = lspf_harness_new ("RGBA", W, H, &info, &bus);
  GstBuffer *in, *out;
  GstMapInfo a, b;
  gint tx, ty;

  g_object_set (h->element, "draw-rect", FALSE, "draw-particles", TRUE,
      NULL);
  target_pos (0, &tx, &ty);
  set_initial_box (h, tx, ty, SQ, SQ);
  push_and_pull (h, make_frame (&info, 0));
  in = make_frame (&info, 1);
  gst_buffer_ref (in);
  out = gst_harness_push_and_pull (h, in);
  fail_if (gst_base_transform_is_passthrough (GST_BASE_TRANSFORM
          (h->element)));
  /* Dots were drawn: the output differs from the input. */
  fail_unless (gst_buffer_map (in, &a, GST_MAP_READ));
  fail_unless (gst_buffer_map (out, &b, GST_MAP_READ));
  fail_unless (memcmp (a.data, b.data, a.size) != 0);
  gst_buffer_unmap (in, &a);
  gst_buffer_unmap (out, &b);
  gst_buffer_unref (in);
  gst_buffer_unref (out);
  lspf_harness_free (h, bus);
}

GST_END_TEST;

/* ---- lifecycle ---- */

GST_START_TEST (test_flush_reacquires)
{
  GstVideoInfo info;
  GstBus *bus;
  GstHarness *h = lspf_harness_new ("RGB", W, H, &info, &bus);
  GstSegment seg;
  Result r;
  gint n, tx, ty;

  target_pos (0, &tx, &ty);
  set_initial_box (h, tx, ty, SQ, SQ);
  for (n = 0; n < 5; n++) {
    push_and_pull (h, make_frame (&info, n));
    fail_unless (pop_result (bus, &r));
  }

  /* A seek: flush, and the square is elsewhere. */
  fail_unless (gst_harness_push_event (h, gst_event_new_flush_start ()));
  fail_unless (gst_harness_push_event (h, gst_event_new_flush_stop (TRUE)));
  gst_segment_init (&seg, GST_FORMAT_TIME);
  fail_unless (gst_harness_push_event (h, gst_event_new_segment (&seg)));

  /* The model survives: the whole-frame search finds the square. */
  for (n = 0; n < 8; n++) {
    push_and_pull (h, make_frame_at (&info, n, 120, 80));
    fail_unless (pop_result (bus, &r), "no message after the flush");
  }
  fail_unless_equals_string (r.state, "tracking");
  assert_near (r.x, 120, 4);
  assert_near (r.y, 80, 4);
  lspf_harness_free (h, bus);
}

GST_END_TEST;

GST_START_TEST (test_caps_change)
{
  GstVideoInfo info, big, yuv;
  GstBus *bus;
  GstHarness *h = lspf_harness_new ("RGB", W, H, &info, &bus);
  GstCaps *caps;
  Result r;
  gint n, tx, ty;

  target_pos (0, &tx, &ty);
  set_initial_box (h, tx, ty, SQ, SQ);
  for (n = 0; n < 4; n++) {
    push_and_pull (h, make_frame (&info, n));
    fail_unless (pop_result (bus, &r));
  }

  /* Bigger frames in another format: the model is kept. */
  gst_harness_set_src_caps_str (h,
      "video/x-raw,format=YUY2,width=200,height=150,framerate=25/1");
  caps = gst_caps_from_string
      ("video/x-raw,format=YUY2,width=200,height=150,framerate=25/1");
  fail_unless (gst_video_info_from_caps (&big, caps));
  gst_caps_unref (caps);
  for (; n < 8; n++) {
    push_and_pull (h, make_frame (&big, n));
    fail_unless (pop_result (bus, &r));
    target_pos (n, &tx, &ty);
    assert_near (r.x, tx, 4);
    assert_near (r.y, ty, 4);
  }

  /* Smaller frames than the box's place: clamped, no crash. */
  gst_harness_set_src_caps_str (h,
      "video/x-raw,format=NV12,width=32,height=24,framerate=25/1");
  caps = gst_caps_from_string
      ("video/x-raw,format=NV12,width=32,height=24,framerate=25/1");
  fail_unless (gst_video_info_from_caps (&yuv, caps));
  gst_caps_unref (caps);
  for (; n < 11; n++) {
    push_and_pull (h, make_frame_at (&yuv, n, 5, 2));
    fail_unless (pop_result (bus, &r));
    fail_unless (r.x >= 0 && r.x + r.width <= 32);
    fail_unless (r.y >= 0 && r.y + r.height <= 24);
  }
  lspf_harness_free (h, bus);
}

GST_END_TEST;

static void
restart_stream (GstHarness * h, const GstVideoInfo * info)
{
  GstCaps *caps = gst_video_info_to_caps (info);
  GstSegment seg;

  fail_unless (gst_harness_push_event (h,
          gst_event_new_stream_start ("restart")));
  fail_unless (gst_harness_push_event (h, gst_event_new_caps (caps)));
  gst_segment_init (&seg, GST_FORMAT_TIME);
  fail_unless (gst_harness_push_event (h, gst_event_new_segment (&seg)));
  gst_caps_unref (caps);
}

GST_START_TEST (test_state_cycle)
{
  GstVideoInfo info;
  GstBus *bus;
  GstHarness *h = lspf_harness_new ("BGRA", W, H, &info, &bus);
  Result r;
  gint n, cycle, tx, ty;

  target_pos (0, &tx, &ty);
  set_initial_box (h, tx, ty, SQ, SQ);
  for (cycle = 0; cycle < 3; cycle++) {
    for (n = 0; n < 4; n++) {
      push_and_pull (h, make_frame (&info, n));
      fail_unless (pop_result (bus, &r));
      if (n == 0) {
        /* Each start begins on the box of the properties. */
        fail_unless_equals_int (r.x, tx);
        fail_unless_equals_int (r.y, ty);
      }
    }
    fail_unless_equals_int (gst_element_set_state (h->element,
            cycle == 1 ? GST_STATE_NULL : GST_STATE_READY),
        GST_STATE_CHANGE_SUCCESS);
    fail_unless_equals_int (gst_element_set_state (h->element,
            GST_STATE_PLAYING), GST_STATE_CHANGE_SUCCESS);
    restart_stream (h, &info);
  }
  lspf_harness_free (h, bus);
}

GST_END_TEST;

GST_START_TEST (test_buffer_too_small)
{
  GstVideoInfo info;
  GstBus *bus;
  GstHarness *h = lspf_harness_new ("RGB", W, H, &info, &bus);
  GstMessage *msg;
  GstBuffer *small;
  gint tx, ty;

  target_pos (0, &tx, &ty);
  set_initial_box (h, tx, ty, SQ, SQ);
  small = gst_buffer_new_allocate (NULL, 100, NULL);
  /* The base class refuses to map it and says so; no crash.  It passes
   * the buffer on untouched. */
  fail_unless_equals_int (gst_harness_push (h, small), GST_FLOW_OK);
  gst_buffer_unref (gst_harness_pull (h));
  msg = gst_bus_pop_filtered (bus, GST_MESSAGE_WARNING | GST_MESSAGE_ERROR);
  fail_unless (msg != NULL);
  gst_message_unref (msg);
  /* And the stream goes on. */
  push_and_pull (h, make_frame (&info, 0));
  lspf_harness_free (h, bus);
}

GST_END_TEST;

static GArray *
run_seeded_dsp (guint64 seed, gint dsp, gchar ** dsp_in_use)
{
  GstVideoInfo info;
  GstBus *bus;
  GstHarness *h = lspf_harness_new ("I420", W, H, &info, &bus);
  GArray *out = g_array_new (FALSE, TRUE, sizeof (Result));
  Result r;
  gint n, tx, ty;

  g_object_set (h->element, "seed", seed, "estimate", 1, "dsp", dsp, NULL);
  target_pos (0, &tx, &ty);
  set_initial_box (h, tx, ty, SQ, SQ);
  for (n = 0; n < 15; n++) {
    push_and_pull (h, make_frame (&info, n));
    fail_unless (pop_result (bus, &r));
    g_array_append_val (out, r);
  }
  if (dsp_in_use)
    g_object_get (h->element, "dsp-in-use", dsp_in_use, NULL);
  lspf_harness_free (h, bus);
  return out;
}

static GArray *
run_seeded (guint64 seed)
{
  return run_seeded_dsp (seed, 0, NULL);
}

static void
assert_same_results (GArray * a, GArray * b)
{
  guint i;

  fail_unless_equals_int (a->len, b->len);
  for (i = 0; i < a->len; i++) {
    Result *ra = &g_array_index (a, Result, i);
    Result *rb = &g_array_index (b, Result, i);

    fail_unless_equals_int (ra->x, rb->x);
    fail_unless_equals_int (ra->y, rb->y);
    fail_unless_equals_int (ra->width, rb->width);
    fail_unless_equals_int (ra->height, rb->height);
    /* Bit for bit. */
    fail_unless (memcmp (&ra->confidence, &rb->confidence,
            sizeof (gdouble)) == 0);
    fail_unless_equals_string (ra->state, rb->state);
  }
}

GST_START_TEST (test_seed_determinism)
{
  GArray *a = run_seeded (1234), *b = run_seeded (1234);

  assert_same_results (a, b);
  g_array_unref (a);
  g_array_unref (b);
}

GST_END_TEST;

/* Every dsp path gives the reference's results (opencl, whose scores may
 * be single precision on some devices, is checked in tests/dsp). */
GST_START_TEST (test_dsp_paths_equal)
{
  gchar *in_use = NULL;
  GArray *a = run_seeded_dsp (77, 0, NULL), *b;

  b = run_seeded_dsp (77, 2, &in_use);
  if (g_strcmp0 (in_use, "simd") == 0)
    assert_same_results (a, b);
  else
    GST_INFO ("simd not built: dsp fell back to %s", in_use);
  g_free (in_use);
  g_array_unref (b);
  g_array_unref (a);
}

GST_END_TEST;

GST_START_TEST (test_settings_while_playing)
{
  /* Changing the tracker's settings between frames is safe. */
  GstVideoInfo info;
  GstBus *bus;
  GstHarness *h = lspf_harness_new ("RGBx", W, H, &info, &bus);
  Result r;
  gint n, tx, ty;

  target_pos (0, &tx, &ty);
  set_initial_box (h, tx, ty, SQ, SQ);
  for (n = 0; n < 12; n++) {
    switch (n) {
      case 2:
        g_object_set (h->element, "num-particles", 50, "distance", 3, NULL);
        break;
      case 4:
        g_object_set (h->element, "h-bins", 12, "s-bins", 6, NULL);
        break;
      case 6:
        g_object_set (h->element, "resampling", 3, "local-search", FALSE,
            "dsp", 0, NULL);
        break;
      case 8:
        g_object_set (h->element, "num-particles", 400, "search-step", 1,
            "dsp", 1, NULL);
        break;
      default:
        break;
    }
    push_and_pull (h, make_frame (&info, n));
    fail_unless (pop_result (bus, &r));
    target_pos (n, &tx, &ty);
    assert_near (r.x, tx, 5);
    assert_near (r.y, ty, 5);
  }
  lspf_harness_free (h, bus);
}

GST_END_TEST;

static Suite *
lspftracker_suite (void)
{
  Suite *s = suite_create ("lspftracker");
  TCase *tc = tcase_create ("general");

  suite_add_tcase (s, tc);
  tcase_add_test (tc, test_all_formats_track);
  tcase_add_test (tc, test_padded_stride);
  tcase_add_test (tc, test_track_rgb);
  tcase_add_test (tc, test_track_defaults);
  tcase_add_test (tc, test_indistinct_target_warns);
  tcase_add_test (tc, test_track_i420_nv12_yuy2);
  tcase_add_test (tc, test_properties);
  tcase_add_test (tc, test_property_defaults);
  tcase_add_test (tc, test_invalid_combination_kept);
  tcase_add_test (tc, test_click_drag_right_click);
  tcase_add_test (tc, test_action_signals);
  tcase_add_test (tc, test_message_fields_and_meta);
  tcase_add_test (tc, test_post_messages_modes);
  tcase_add_test (tc, test_passthrough_identical_bytes);
  tcase_add_test (tc, test_draw_box_rgb);
  tcase_add_test (tc, test_draw_box_yuv);
  tcase_add_test (tc, test_colorimetry_model);
  tcase_add_test (tc, test_draw_particles);
  tcase_add_test (tc, test_flush_reacquires);
  tcase_add_test (tc, test_caps_change);
  tcase_add_test (tc, test_state_cycle);
  tcase_add_test (tc, test_buffer_too_small);
  tcase_add_test (tc, test_seed_determinism);
  tcase_add_test (tc, test_dsp_paths_equal);
  tcase_add_test (tc, test_settings_while_playing);
  return s;
}

GST_CHECK_MAIN (lspftracker);
