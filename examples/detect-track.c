/* gst-lspf example: detect, then track.  gst-plugins-bad's facedetect
 * finds faces (on every frame, posting them on the bus); every K-th
 * frame's faces are put on the buffer as GstVideoRegionOfInterestMeta of
 * type "face" before lspftracker, which starts a target from a new face
 * and corrects a tracked one (roi-meta-input=update) and tracks them all
 * in between, each with its id.
 *
 *   detect-track [--every K] [--max-targets N] [--frames N] [--headless]
 *       FILE|URI|camera|test
 *
 * Needs Debian's gstreamer1.0-opencv (facedetect) and opencv-data (its
 * Haar cascades).  Uninstalled: GST_PLUGIN_PATH=build/gst
 * build/examples/detect-track ...  Prints one line per frame with every
 * target; exits 1 on a pipeline error.
 *
 * SPDX-License-Identifier: LGPL-2.1-or-later
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <gst/gst.h>
#include <gst/video/video.h>

typedef struct
{
  GMutex lock;
  /* The faces of the last detection, and the frame they are for. */
  GstClockTime faces_pts;
  GArray *faces;                /* of GstVideoRectangle */
  guint every;
  guint64 frame;
  GMainLoop *loop;
  gboolean failed;
} App;

/* facedetect posts from its streaming thread before it pushes the frame
 * on: a sync handler sees the faces before the frame reaches the probe. */
static void
on_sync_element (GstBus * bus, GstMessage * msg, gpointer user_data)
{
  App *app = user_data;
  const GstStructure *s = gst_message_get_structure (msg);
  const GValue *faces;
  guint64 ts;
  guint i;

  if (!gst_structure_has_name (s, "facedetect")
      || !gst_structure_get_uint64 (s, "timestamp", &ts))
    return;
  faces = gst_structure_get_value (s, "faces");

  g_mutex_lock (&app->lock);
  app->faces_pts = ts;
  g_array_set_size (app->faces, 0);
  for (i = 0; faces && GST_VALUE_HOLDS_LIST (faces)
      && i < gst_value_list_get_size (faces); i++) {
    const GstStructure *f =
        gst_value_get_structure (gst_value_list_get_value (faces, i));
    guint x, y, w, h;

    if (gst_structure_get (f, "x", G_TYPE_UINT, &x, "y", G_TYPE_UINT, &y,
            "width", G_TYPE_UINT, &w, "height", G_TYPE_UINT, &h, NULL)) {
      GstVideoRectangle r = { x, y, w, h };
      g_array_append_val (app->faces, r);
    }
  }
  g_mutex_unlock (&app->lock);
}

/* Before lspftracker: every K-th frame carries the detector's boxes. */
static GstPadProbeReturn
add_face_metas (GstPad * pad, GstPadProbeInfo * info, gpointer user_data)
{
  App *app = user_data;
  GstBuffer *buf = GST_PAD_PROBE_INFO_BUFFER (info);
  guint i;

  g_mutex_lock (&app->lock);
  if (app->frame++ % app->every == 0 && app->faces->len > 0
      && app->faces_pts == GST_BUFFER_PTS (buf)) {
    buf = gst_buffer_make_writable (buf);
    for (i = 0; i < app->faces->len; i++) {
      GstVideoRectangle *r = &g_array_index (app->faces, GstVideoRectangle,
          i);
      gst_buffer_add_video_region_of_interest_meta (buf, "face", r->x, r->y,
          r->w, r->h);
    }
    GST_PAD_PROBE_INFO_DATA (info) = buf;
  }
  g_mutex_unlock (&app->lock);
  return GST_PAD_PROBE_OK;
}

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
print_targets (const GstStructure * s)
{
  const GValue *list = gst_structure_get_value (s, "targets");
  guint64 ts = 0;
  guint i;

  gst_structure_get_uint64 (s, "timestamp", &ts);
  printf ("%9.3f", (gdouble) ts / GST_SECOND);
  for (i = 0; i < targets_len (list); i++) {
    const GstStructure *t = targets_nth (list, i);
    guint id;
    gint x, y, w, h;
    gdouble c;

    if (gst_structure_get (t, "id", G_TYPE_UINT, &id, "x", G_TYPE_INT, &x,
            "y", G_TYPE_INT, &y, "width", G_TYPE_INT, &w, "height",
            G_TYPE_INT, &h, "confidence", G_TYPE_DOUBLE, &c, NULL))
      printf ("  #%u %d,%d %dx%d %.2f %s", id, x, y, w, h, c,
          gst_structure_get_string (t, "state"));
  }
  printf ("\n");
  fflush (stdout);
}

static gboolean
on_message (GstBus * bus, GstMessage * msg, gpointer user_data)
{
  App *app = user_data;

  switch (GST_MESSAGE_TYPE (msg)) {
    case GST_MESSAGE_ELEMENT:{
      const GstStructure *s = gst_message_get_structure (msg);

      if (gst_structure_has_name (s, "lspftracker"))
        print_targets (s);
      break;
    }
    case GST_MESSAGE_WARNING:{
      GError *err = NULL;

      gst_message_parse_warning (msg, &err, NULL);
      fprintf (stderr, "warning: %s\n", err->message);
      g_clear_error (&err);
      break;
    }
    case GST_MESSAGE_ERROR:{
      GError *err = NULL;
      gchar *dbg = NULL;

      gst_message_parse_error (msg, &err, &dbg);
      fprintf (stderr, "error: %s (%s)\n", err->message, dbg ? dbg : "");
      g_clear_error (&err);
      g_free (dbg);
      app->failed = TRUE;
      g_main_loop_quit (app->loop);
      break;
    }
    case GST_MESSAGE_EOS:
      g_main_loop_quit (app->loop);
      break;
    default:
      break;
  }
  return G_SOURCE_CONTINUE;
}

int
main (int argc, char **argv)
{
  gint every = 10, max_targets = 4, frames = -1;
  gboolean headless = FALSE;
  GOptionEntry entries[] = {
    {"every", 'k', 0, G_OPTION_ARG_INT, &every,
        "Give the detector's boxes every K-th frame (10)", "K"},
    {"max-targets", 'n', 0, G_OPTION_ARG_INT, &max_targets,
        "Targets tracked at once (4)", "N"},
    {"frames", 'f', 0, G_OPTION_ARG_INT, &frames,
        "Stop after N frames", "N"},
    {"headless", 0, 0, G_OPTION_ARG_NONE, &headless,
        "No window: print the targets only", NULL},
    {NULL}
  };
  GOptionContext *ctx =
      g_option_context_new ("FILE|URI|camera|test - detect faces, then "
      "track them");
  GError *err = NULL;
  GstElement *pipeline, *tracker;
  GstBus *bus;
  GstPad *pad;
  gchar *src, *desc;
  App app = { 0 };

  g_option_context_add_main_entries (ctx, entries, NULL);
  g_option_context_add_group (ctx, gst_init_get_option_group ());
  if (!g_option_context_parse (ctx, &argc, &argv, &err) || argc != 2
      || every < 1 || max_targets < 1 || max_targets > 64) {
    fprintf (stderr, "%s\n%s", err ? err->message : "",
        g_option_context_get_help (ctx, TRUE, NULL));
    return 2;
  }
  g_option_context_free (ctx);

  if (strcmp (argv[1], "camera") == 0)
    src = g_strdup ("v4l2src");
  else if (strcmp (argv[1], "test") == 0)
    src = g_strdup ("videotestsrc pattern=ball");
  else if (gst_uri_is_valid (argv[1]))
    src = g_strdup_printf ("uridecodebin uri=\"%s\"", argv[1]);
  else
    src = g_strdup_printf ("filesrc location=\"%s\" ! decodebin", argv[1]);
  /* facedetect reads RGB; lspftracker takes it as it is. */
  desc = g_strdup_printf ("%s ! videoconvert ! identity eos-after=%d ! "
      "facedetect display=false ! lspftracker name=tracker "
      "roi-meta-input=update roi-meta-type=face max-targets=%d "
      "target-timeout=25 draw-rect=%s ! videoconvert ! %s", src,
      frames, max_targets, headless ? "false" : "true",
      headless ? "fakesink" : "autovideosink");
  pipeline = gst_parse_launch (desc, &err);
  g_free (src);
  g_free (desc);
  if (!pipeline) {
    fprintf (stderr, "error: %s\n", err->message);
    g_clear_error (&err);
    return 1;
  }

  g_mutex_init (&app.lock);
  app.faces = g_array_new (FALSE, FALSE, sizeof (GstVideoRectangle));
  app.faces_pts = GST_CLOCK_TIME_NONE;
  app.every = every;
  app.loop = g_main_loop_new (NULL, FALSE);

  tracker = gst_bin_get_by_name (GST_BIN (pipeline), "tracker");
  pad = gst_element_get_static_pad (tracker, "sink");
  gst_pad_add_probe (pad, GST_PAD_PROBE_TYPE_BUFFER, add_face_metas, &app,
      NULL);
  gst_object_unref (pad);
  gst_object_unref (tracker);

  bus = gst_element_get_bus (pipeline);
  gst_bus_enable_sync_message_emission (bus);
  g_signal_connect (bus, "sync-message::element",
      G_CALLBACK (on_sync_element), &app);
  gst_bus_add_watch (bus, on_message, &app);

  if (gst_element_set_state (pipeline, GST_STATE_PLAYING) ==
      GST_STATE_CHANGE_FAILURE) {
    fprintf (stderr, "error: the pipeline does not start\n");
    app.failed = TRUE;
  } else {
    g_main_loop_run (app.loop);
  }
  gst_element_set_state (pipeline, GST_STATE_NULL);

  gst_bus_remove_watch (bus);
  gst_bus_disable_sync_message_emission (bus);
  gst_object_unref (bus);
  gst_object_unref (pipeline);
  g_main_loop_unref (app.loop);
  g_array_free (app.faces, TRUE);
  g_mutex_clear (&app.lock);
  return app.failed ? 1 : 0;
}
