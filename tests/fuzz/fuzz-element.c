/* gst-lspf: libFuzzer target for the lspftracker element
 *
 * The input is a script for a GstHarness around the element: caps (any
 * of its formats, formats it does not take, sizes 1x1..1024x1024,
 * colorimetries), buffers of the right size, of wrong sizes and with padded strides,
 * serialized and flush events, navigation at any coordinate (NaN and
 * infinities included, with and without Shift), property values in and
 * out of range, the action signals (several targets: add, remove), ROI
 * metas on the buffers (any box, up to 300 a buffer) and state changes.
 *
 * Checks: no crash, no GLib critical (out-of-range property values are
 * warnings, and are expected), and, whenever nothing is drawn, every
 * buffer leaves exactly as it came.
 *
 * SPDX-License-Identifier: LGPL-2.1-or-later
 */
#include <stdlib.h>
#include <string.h>

#include <gst/gst.h>
#include <gst/check/gstharness.h>
#include <gst/video/video.h>
#include <gst/video/navigation.h>

#include "gstlspftracker.h"
#include "fuzz-reader.h"

#define MAX_PIXELS (1 << 18)
#define MAX_OPS 48

int LLVMFuzzerTestOneInput (const uint8_t * data, size_t size);
int LLVMFuzzerInitialize (int *argc, char ***argv);

static const gchar *formats[] = {
  "RGB", "BGR", "RGBx", "BGRx", "xRGB", "xBGR", "RGBA", "BGRA", "ARGB",
  "ABGR", "I420", "YV12", "NV12", "NV21", "YUY2", "UYVY",
  /* not accepted: negotiation must fail cleanly */
  "GRAY8", "RGB16",
};

static GParamSpec **pspecs;
static guint n_pspecs;

static void
log_writer (const gchar * domain, GLogLevelFlags level, const gchar * msg,
    gpointer user_data)
{
  /* A critical is a broken precondition somewhere: a bug. */
  if (level & (G_LOG_LEVEL_CRITICAL | G_LOG_LEVEL_ERROR)) {
    g_printerr ("%s-CRITICAL: %s\n", domain ? domain : "", msg);
    abort ();
  }
}

int
LLVMFuzzerInitialize (int *argc, char ***argv)
{
  GObjectClass *klass;

  /* Everything in this process: no registry, no plugin loading. */
  g_setenv ("GST_REGISTRY_DISABLE", "yes", TRUE);
  g_setenv ("GST_PLUGIN_SYSTEM_PATH_1_0", "", TRUE);
  g_setenv ("GST_PLUGIN_PATH_1_0", "", TRUE);
  gst_init (NULL, NULL);
  g_log_set_default_handler (log_writer, NULL);
  if (!GST_ELEMENT_REGISTER (lspftracker, NULL))
    abort ();
  klass = g_type_class_ref (GST_TYPE_LSPF_TRACKER);
  pspecs = g_object_class_list_properties (klass, &n_pspecs);
  return 0;
}

typedef struct
{
  GstHarness *h;
  GstVideoInfo info;
  gboolean have_info;
  GstCaps *caps;
  gboolean restarted;
  guint64 n;
} Fuzz;

/* The caps as an event: unlike gst_harness_set_src_caps() this does not
 * assert that the element takes them. */
static gboolean
send_caps (Fuzz * f)
{
  gboolean ok;

  if (f->restarted) {
    GstSegment seg;

    gst_segment_init (&seg, GST_FORMAT_TIME);
    gst_harness_push_event (f->h, gst_event_new_stream_start ("fuzz"));
    ok = gst_harness_push_event (f->h, gst_event_new_caps (gst_caps_ref
            (f->caps)));
    gst_harness_push_event (f->h, gst_event_new_segment (&seg));
    f->restarted = FALSE;
  } else {
    ok = gst_harness_push_event (f->h, gst_event_new_caps (gst_caps_ref
            (f->caps)));
  }
  return ok;
}

static void
set_caps (Fuzz * f, FuzzReader * r)
{
  /* no colorimetry (the default for the size), or one of each matrix and
   * range: from the framerate's byte, so that older scripts read alike */
  static const gchar *cms[] = { NULL, "bt709", "1:4:0:0", "bt2020",
    "2:5:0:0"
  };
  const gchar *format = formats[fuzz_u8 (r) % G_N_ELEMENTS (formats)];
  gint w = 1 + fuzz_u16 (r) % 1024, h = 1 + fuzz_u16 (r) % 1024;
  guint8 b;

  if (fuzz_u8 (r) & 1) {
    w = 1 + w % 48;
    h = 1 + h % 48;
  }
  while (w * h > MAX_PIXELS)
    h = (h + 1) / 2;
  b = fuzz_u8 (r);
  gst_clear_caps (&f->caps);
  f->caps = gst_caps_new_simple ("video/x-raw", "format", G_TYPE_STRING,
      format, "width", G_TYPE_INT, w, "height", G_TYPE_INT, h, "framerate",
      GST_TYPE_FRACTION, b % 61, 1, NULL);
  if (cms[b / 61])
    gst_caps_set_simple (f->caps, "colorimetry", G_TYPE_STRING, cms[b / 61],
        NULL);
  /* Buffers follow the caps the element took: a GstVideoMeta of another
   * format than the caps is a precondition failure in libgstvideo. */
  send_caps (f);
}

/* The caps the element has now, as buffers should follow them. */
static void
update_info (Fuzz * f)
{
  GstPad *sink = gst_element_get_static_pad (f->h->element, "sink");
  GstCaps *caps = gst_pad_get_current_caps (sink);

  f->have_info = caps && gst_video_info_from_caps (&f->info, caps);
  if (caps)
    gst_caps_unref (caps);
  gst_object_unref (sink);
}

static void
fill (GstBuffer * buf, FuzzReader * r)
{
  GstMapInfo map;
  guint32 seed = fuzz_u32 (r);
  gsize i;

  if (!gst_buffer_map (buf, &map, GST_MAP_WRITE))
    return;
  for (i = 0; i < map.size; i++) {
    seed = seed * 1664525u + 1013904223u;
    map.data[i] = seed >> 24;
  }
  gst_buffer_unmap (buf, &map);
}

static gboolean
draws (Fuzz * f)
{
  gboolean rect, particles;

  g_object_get (f->h->element, "draw-rect", &rect, "draw-particles",
      &particles, NULL);
  return rect || particles;
}

static gboolean
same_bytes (GstBuffer * a, GstBuffer * b)
{
  GstMapInfo ma, mb;
  gboolean same = TRUE;

  if (!gst_buffer_map (a, &ma, GST_MAP_READ))
    return TRUE;
  if (gst_buffer_map (b, &mb, GST_MAP_READ)) {
    same = ma.size == mb.size && (ma.size == 0
        || memcmp (ma.data, mb.data, ma.size) == 0);
    gst_buffer_unmap (b, &mb);
  }
  gst_buffer_unmap (a, &ma);
  return same;
}

static void
push_buffer (Fuzz * f, FuzzReader * r)
{
  uint8_t kind = fuzz_u8 (r);
  GstBuffer *buf, *out, *copy = NULL, *extra = NULL;
  gboolean passthrough = !draws (f);
  gsize size;

  update_info (f);
  size = f->have_info ? f->info.size : 64;

  if ((kind & 3) == 1) {
    /* wrong size: short, empty or long */
    size = fuzz_u32 (r) % (2 * size + 2);
    buf = gst_buffer_new_allocate (NULL, size, NULL);
  } else if ((kind & 3) == 2 && f->have_info) {
    /* padded rows and planes, described by a GstVideoMeta */
    GstVideoInfo info = f->info;
    GstVideoAlignment align;
    guint p;

    gst_video_alignment_reset (&align);
    align.padding_right = fuzz_u8 (r) % 64;
    align.padding_bottom = fuzz_u8 (r) % 8;
    for (p = 0; p < GST_VIDEO_MAX_PLANES; p++)
      align.stride_align[p] = (1u << (fuzz_u8 (r) % 6)) - 1;
    if (!gst_video_info_align (&info, &align))
      return;
    buf = gst_buffer_new_allocate (NULL, info.size, NULL);
    gst_buffer_add_video_meta_full (buf, GST_VIDEO_FRAME_FLAG_NONE,
        GST_VIDEO_INFO_FORMAT (&info), GST_VIDEO_INFO_WIDTH (&info),
        GST_VIDEO_INFO_HEIGHT (&info), GST_VIDEO_INFO_N_PLANES (&info),
        info.offset, info.stride);
  } else {
    buf = gst_buffer_new_allocate (NULL, size, NULL);
  }
  fill (buf, r);
  if (kind & 8) {
    /* a detector's boxes: anything a guint holds */
    guint i, n = fuzz_u8 (r) + (kind & 0x10 ? fuzz_u8 (r) / 8 * 8 : 0);

    for (i = 0; i < MIN (n, 300); i++) {
      guint x = fuzz_u16 (r), y = fuzz_u16 (r), w = fuzz_u16 (r);
      guint hh = fuzz_u16 (r);

      if (kind & 0x20) {
        x %= 256;
        y %= 256;
        w %= 128;
        hh %= 128;
      } else if (i & 1) {
        x = fuzz_u32 (r);
        w = fuzz_u32 (r);
      }
      gst_buffer_add_video_region_of_interest_meta (buf,
          (i & 2) ? "face" : "car", x, y, w, hh);
    }
  }
  GST_BUFFER_PTS (buf) = f->n * 40 * GST_MSECOND;
  GST_BUFFER_DURATION (buf) = 40 * GST_MSECOND;
  f->n++;

  /* Sometimes another holder: the element may not write in place. */
  if (kind & 4)
    extra = gst_buffer_ref (buf);
  if (passthrough || extra)
    copy = gst_buffer_copy_deep (buf);

  gst_harness_push (f->h, buf);
  while ((out = gst_harness_try_pull (f->h))) {
    /* passthrough changed a byte */
    if (passthrough && !same_bytes (out, copy))
      abort ();
    gst_buffer_unref (out);
  }
  /* a buffer shared with someone else was written to */
  if (extra && !same_bytes (extra, copy))
    abort ();
  if (copy)
    gst_buffer_unref (copy);
  if (extra)
    gst_buffer_unref (extra);
}

static void
set_property (Fuzz * f, FuzzReader * r)
{
  GParamSpec *p = pspecs[fuzz_u8 (r) % n_pspecs];
  GValue v = G_VALUE_INIT;
  GType t = G_PARAM_SPEC_VALUE_TYPE (p);

  if (!(p->flags & G_PARAM_WRITABLE) || (p->flags & G_PARAM_CONSTRUCT_ONLY))
    return;
  g_value_init (&v, t);
  if (G_IS_PARAM_SPEC_INT (p)) {
    GParamSpecInt *s = G_PARAM_SPEC_INT (p);
    g_value_set_int (&v, fuzz_int (r, s->minimum, MIN (s->maximum,
                (fuzz_u8 (r) & 1) ? 4096 : s->maximum)));
  } else if (G_IS_PARAM_SPEC_UINT (p)) {
    g_value_set_uint (&v, fuzz_u32 (r));
  } else if (G_IS_PARAM_SPEC_UINT64 (p)) {
    g_value_set_uint64 (&v, fuzz_u64 (r));
  } else if (G_IS_PARAM_SPEC_INT64 (p)) {
    g_value_set_int64 (&v, (gint64) fuzz_u64 (r));
  } else if (G_IS_PARAM_SPEC_DOUBLE (p)) {
    GParamSpecDouble *s = G_PARAM_SPEC_DOUBLE (p);
    g_value_set_double (&v, fuzz_double (r, s->minimum, s->maximum));
  } else if (G_IS_PARAM_SPEC_BOOLEAN (p)) {
    g_value_set_boolean (&v, fuzz_u8 (r) & 1);
  } else if (G_IS_PARAM_SPEC_ENUM (p)) {
    GEnumClass *e = G_PARAM_SPEC_ENUM (p)->enum_class;
    guint k = fuzz_u8 (r);
    /* a listed value, or any int */
    g_value_set_enum (&v, k < 240 ? e->values[k % e->n_values].value
        : (gint) fuzz_u32 (r));
  } else if (G_IS_PARAM_SPEC_STRING (p)) {
    static const gchar *strings[] = { "", "0", "face", "car" };
    g_value_set_string (&v, strings[fuzz_u8 (r) % 4]);
  } else {
    g_value_unset (&v);
    return;
  }
  /* Out-of-range values are refused by GObject with a warning. */
  g_object_set_property (G_OBJECT (f->h->element), p->name, &v);
  g_value_unset (&v);
}

static void
navigate (Fuzz * f, FuzzReader * r)
{
  uint8_t k = fuzz_u8 (r);
  gint button = k % 6;
  gdouble x = fuzz_double (r, -100.0, 1100.0);
  gdouble y = fuzz_double (r, -100.0, 1100.0);
  GstNavigationModifierType mods = (k & 0x40) ?
      GST_NAVIGATION_MODIFIER_SHIFT_MASK : 0;
  GstEvent *e;

  switch ((k >> 3) % 3) {
    case 0:
      e = gst_navigation_event_new_mouse_button_press (button, x, y, mods);
      break;
    case 1:
      e = gst_navigation_event_new_mouse_button_release (button, x, y, mods);
      break;
    default:
      e = gst_navigation_event_new_mouse_move (x, y, mods);
      break;
  }
  gst_harness_push_upstream_event (f->h, e);
}

static void
push_event (Fuzz * f, FuzzReader * r)
{
  GstSegment seg;

  switch (fuzz_u8 (r) % 6) {
    case 0:
      gst_harness_push_event (f->h, gst_event_new_flush_start ());
      gst_harness_push_event (f->h, gst_event_new_flush_stop (TRUE));
      break;
    case 1:
      gst_harness_push_event (f->h, gst_event_new_eos ());
      break;
    case 2:
      gst_segment_init (&seg, GST_FORMAT_TIME);
      seg.start = fuzz_u32 (r) * GST_MSECOND;
      seg.time = fuzz_u32 (r);
      if (fuzz_u8 (r) & 1) {
        /* Reverse playback needs a stop (GstSegment's rule: a segment
         * without one makes GstBaseTransform itself assert), as every
         * demuxer sends it. */
        seg.rate = -1.0;
        seg.stop = seg.start + (1 + fuzz_u16 (r)) * GST_MSECOND;
      }
      gst_harness_push_event (f->h, gst_event_new_segment (&seg));
      break;
    case 3:
      gst_harness_push_event (f->h, gst_event_new_gap (f->n * 40 *
              GST_MSECOND, GST_CLOCK_TIME_NONE));
      break;
    case 4:
      gst_harness_push_event (f->h, gst_event_new_flush_start ());
      gst_harness_push_event (f->h, gst_event_new_flush_stop (FALSE));
      break;
    default:
      gst_harness_push_event (f->h, gst_event_new_stream_start ("fuzz"));
      break;
  }
}

int
LLVMFuzzerTestOneInput (const uint8_t * data, size_t size)
{
  FuzzReader r;
  Fuzz f;
  GstEvent *ev;
  int i;

  fuzz_reader_init (&r, data, size);
  memset (&f, 0, sizeof (f));
  f.h = gst_harness_new ("lspftracker");
  f.restarted = TRUE;
  set_caps (&f, &r);

  for (i = 0; i < MAX_OPS && fuzz_left (&r); i++) {
    uint8_t op = fuzz_u8 (&r);

    switch (op % 10) {
      case 0:
        set_caps (&f, &r);
        break;
      case 1:
      case 2:
      case 3:
        push_buffer (&f, &r);
        break;
      case 4:
        set_property (&f, &r);
        break;
      case 5:
        navigate (&f, &r);
        break;
      case 6:
        push_event (&f, &r);
        break;
      case 7:
        if ((op & 0x30) == 0x10) {
          g_signal_emit_by_name (f.h->element, "clear-target");
        } else if ((op & 0x30) == 0x20) {
          gboolean ok;
          guint id = fuzz_u8 (&r);
          g_signal_emit_by_name (f.h->element, "remove-target", id, &ok);
        } else {
          gint x = fuzz_int (&r, -100, 1100), y = fuzz_int (&r, -100, 1100);
          gint w = fuzz_int (&r, -2, 1100), h = fuzz_int (&r, -2, 1100);
          gint id;

          if (op & 0x30) {
            g_signal_emit_by_name (f.h->element, "add-target", x, y, w, h,
                &id);
            if (id != -1 && id < 1)
              abort ();
          } else {
            g_signal_emit_by_name (f.h->element, "set-target", x, y, w, h);
          }
        }
        break;
      case 8:
        /* a stop and a restart, caps again */
        gst_element_set_state (f.h->element, (op & 0x10) ? GST_STATE_NULL
            : GST_STATE_READY);
        gst_harness_play (f.h);
        f.restarted = TRUE;
        send_caps (&f);
        break;
      default:
        /* drain what went upstream */
        while ((ev = gst_harness_try_pull_upstream_event (f.h)))
          gst_event_unref (ev);
        break;
    }
  }

  gst_clear_caps (&f.caps);
  gst_harness_teardown (f.h);
  return 0;
}
