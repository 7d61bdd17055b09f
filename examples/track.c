/* gst-lspf example: track a target in a file or a camera with lspftracker
 * and print the boxes that the element posts on the bus.
 *
 *   track [--init x,y,w,h] [--headless] [--frames N] FILE|URI|camera
 *   track --test-source [--init x,y,w,h] [--headless] [--frames N]
 *
 * Without --init, click the target in the window (drag for a box, right
 * click to stop).  --test-source tracks videotestsrc's ball (from the box
 * 140,100 40x40 unless --init says otherwise), --frames N stops after N
 * frames.  Exits 1 when the pipeline posts an error, 2 on bad arguments.
 * Uninstalled: meson devenv -C build examples/track ...
 *
 * SPDX-License-Identifier: LGPL-2.1-or-later
 */
#include <stdio.h>
#include <string.h>

#include <gst/gst.h>

typedef struct
{
  GMainLoop *loop;
  gboolean failed;
} App;

static gboolean
on_message (GstBus * bus, GstMessage * msg, gpointer user_data)
{
  App *app = user_data;

  switch (GST_MESSAGE_TYPE (msg)) {
    case GST_MESSAGE_ELEMENT:{
      const GstStructure *s = gst_message_get_structure (msg);
      guint64 ts;
      gint x, y, w, h;
      gdouble confidence;

      if (!gst_structure_has_name (s, "lspftracker"))
        break;
      if (gst_structure_get (s, "timestamp", G_TYPE_UINT64, &ts,
              "x", G_TYPE_INT, &x, "y", G_TYPE_INT, &y,
              "width", G_TYPE_INT, &w, "height", G_TYPE_INT, &h,
              "confidence", G_TYPE_DOUBLE, &confidence, NULL))
        printf ("%9.3f x=%d y=%d w=%d h=%d confidence=%.3f %s\n",
            (gdouble) ts / GST_SECOND, x, y, w, h, confidence,
            gst_structure_get_string (s, "state"));
      fflush (stdout);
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
  gchar *init = NULL, *src, *desc, *uri, *stop;
  gboolean headless = FALSE, test_source = FALSE;
  gint frames = 0;
  GOptionEntry entries[] = {
    {"init", 0, 0, G_OPTION_ARG_STRING, &init,
        "Box to track from the first frame (else click)", "x,y,w,h"},
    {"headless", 0, 0, G_OPTION_ARG_NONE, &headless,
        "No window: fakesink, as fast as possible", NULL},
    {"frames", 0, 0, G_OPTION_ARG_INT, &frames,
        "Stop after N frames (0: at the end of the stream)", "N"},
    {"test-source", 0, 0, G_OPTION_ARG_NONE, &test_source,
        "Track videotestsrc's ball instead of a FILE, URI or camera", NULL},
    {NULL}
  };
  App app = { NULL, FALSE };
  GOptionContext *ctx;
  GError *err = NULL;
  GstElement *pipeline, *tracker;
  GstBus *bus;
  gint x, y, w, h;

  ctx = g_option_context_new ("FILE|URI|camera");
  g_option_context_add_main_entries (ctx, entries, NULL);
  g_option_context_add_group (ctx, gst_init_get_option_group ());
  if (!g_option_context_parse (ctx, &argc, &argv, &err)
      || argc != (test_source ? 1 : 2) || frames < 0) {
    fprintf (stderr, "%s\n", err ? err->message : frames < 0 ?
        "--frames wants N >= 0" : test_source ?
        "--test-source takes no FILE, URI or 'camera'" :
        "give one FILE, URI or 'camera'");
    fprintf (stderr, "%s", g_option_context_get_help (ctx, TRUE, NULL));
    return 2;
  }
  g_option_context_free (ctx);

  if (test_source) {
    /* An orange ball on dark blue, as tools/demo.sh: at frame 0 it lies
     * in 141..179 x 101..139. */
    src = g_strdup ("videotestsrc pattern=ball foreground-color=0xffff8000 "
        "background-color=0xff1e3c78 ! video/x-raw,format=I420,width=320,"
        "height=240,framerate=30/1");
    if (!init)
      init = g_strdup ("140,100,40,40");
  } else if (g_str_equal (argv[1], "camera")) {
    src = g_strdup ("v4l2src ! videoconvert");
  } else {
    uri = gst_uri_is_valid (argv[1]) ? g_strdup (argv[1]) :
        gst_filename_to_uri (argv[1], NULL);
    src = g_strdup_printf ("uridecodebin uri=\"%s\" ! videoconvert", uri);
    g_free (uri);
  }
  /* identity sends EOS after N buffers, whatever the source. */
  stop = frames > 0 ? g_strdup_printf ("identity eos-after=%d ! ", frames) :
      g_strdup ("");
  desc = g_strdup_printf ("%s ! lspftracker name=tracker ! %s%s", src, stop,
      headless ? "fakesink sync=false" : "videoconvert ! autovideosink");
  pipeline = gst_parse_launch (desc, &err);
  g_free (src);
  g_free (stop);
  g_free (desc);
  if (!pipeline) {
    fprintf (stderr, "cannot build the pipeline: %s\n", err->message);
    return 1;
  }

  tracker = gst_bin_get_by_name (GST_BIN (pipeline), "tracker");
  if (init) {
    if (sscanf (init, "%d,%d,%d,%d", &x, &y, &w, &h) != 4 || w <= 0
        || h <= 0) {
      fprintf (stderr, "--init wants x,y,w,h with w, h > 0\n");
      return 2;
    }
    g_object_set (tracker, "object-initial-x", x, "object-initial-y", y,
        "object-initial-width", w, "object-initial-height", h, NULL);
  }
  gst_object_unref (tracker);

  app.loop = g_main_loop_new (NULL, FALSE);
  bus = gst_element_get_bus (pipeline);
  gst_bus_add_watch (bus, on_message, &app);
  if (gst_element_set_state (pipeline, GST_STATE_PLAYING) ==
      GST_STATE_CHANGE_FAILURE) {
    /* the error message that says why is on the bus */
    app.failed = TRUE;
  }
  g_main_loop_run (app.loop);

  gst_element_set_state (pipeline, GST_STATE_NULL);
  gst_bus_remove_watch (bus);
  gst_object_unref (bus);
  gst_object_unref (pipeline);
  g_main_loop_unref (app.loop);
  g_free (init);
  return app.failed ? 1 : 0;
}
