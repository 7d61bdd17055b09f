/* gst-lspf: lspftracker in a real pipeline over a recorded sequence
 *
 * filesrc ! decodebin ! videoconvert ! lspftracker ! fakesink over a TLD
 * sequence from ../shared/data (LSPF_DATA_DIR), initialised from its
 * init.txt; the mean IoU of the boxes in the element's messages against
 * gt.txt over the first frames must reach a floor.  Skips (exit 77) when
 * the data is absent, as in a fresh clone.
 *
 * SPDX-License-Identifier: LGPL-2.1-or-later
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include <gst/gst.h>

#define SKIP 77

/* Measured on car, I420, seed 1, frames 2..200 where the car is visible,
 * defaults otherwise: mean IoU 0.874 (0.64 with the paper's colour-only
 * 1x1 histogram).  The floor leaves room for tuning; below it tracking
 * through a real pipeline is broken, not merely tuned differently.
 * (david is nearly black where its target starts: no histogram describes
 * it, see docs/accuracy.md.) */
#define SEQUENCE "car"
#define N_FRAMES 200
#define IOU_FLOOR 0.80

typedef struct
{
  gdouble x1, y1, x2, y2;
} Box;

/* Reads up to @max boxes of 4 numbers (x1,y1,x2,y2; NaN when absent). */
static gint
read_boxes (const gchar * path, Box * boxes, gint max)
{
  gchar *text = NULL, **lines;
  gint i, n = 0;

  if (!g_file_get_contents (path, &text, NULL, NULL))
    return -1;
  lines = g_strsplit (text, "\n", -1);
  for (i = 0; lines[i] && n < max; i++) {
    gchar **f;
    gint k, m = 0;
    gdouble v[4];

    g_strdelimit (lines[i], ",\t\r", ' ');
    f = g_strsplit (g_strstrip (lines[i]), " ", -1);
    for (k = 0; f[k] && m < 4; k++)
      if (*f[k])
        v[m++] = g_ascii_strtod (f[k], NULL);
    g_strfreev (f);
    if (m == 4) {
      boxes[n].x1 = v[0];
      boxes[n].y1 = v[1];
      boxes[n].x2 = v[2];
      boxes[n].y2 = v[3];
      n++;
    }
  }
  g_strfreev (lines);
  g_free (text);
  return n;
}

static gdouble
iou (const Box * a, const Box * b)
{
  gdouble w = MIN (a->x2, b->x2) - MAX (a->x1, b->x1);
  gdouble h = MIN (a->y2, b->y2) - MAX (a->y1, b->y1);
  gdouble inter = w > 0 && h > 0 ? w * h : 0;
  gdouble uni = (a->x2 - a->x1) * (a->y2 - a->y1) +
      (b->x2 - b->x1) * (b->y2 - b->y1) - inter;

  return uni > 0 ? inter / uni : 0;
}

int
main (int argc, char **argv)
{
  const gchar *data = g_getenv ("LSPF_DATA_DIR");
  const gchar *seq = g_getenv ("LSPF_SEQUENCE");
  gchar *dir, *video, *gt_path, *init_path, *desc;
  Box gt[N_FRAMES], init;
  GstElement *pipeline;
  GstBus *bus;
  GError *err = NULL;
  gint n_gt, n = 0, scored = 0;
  gdouble sum = 0, mean;
  gboolean done = FALSE, ok = TRUE, no_decoder = FALSE;
  GstClockTime last_ts = GST_CLOCK_TIME_NONE;

  gst_init (&argc, &argv);
  if (!seq)
    seq = SEQUENCE;

  dir = g_build_filename (data ? data : "../shared/data", "sequences", seq,
      NULL);
  video = g_strdup_printf ("%s/%s.mpg", dir, seq);
  gt_path = g_build_filename (dir, "gt.txt", NULL);
  init_path = g_build_filename (dir, "init.txt", NULL);
  if (!g_file_test (video, G_FILE_TEST_EXISTS)
      || read_boxes (init_path, &init, 1) != 1
      || (n_gt = read_boxes (gt_path, gt, N_FRAMES)) < N_FRAMES) {
    g_printerr ("SKIP: sequence '%s' not found in %s (set LSPF_DATA_DIR)\n",
        seq, dir);
    return SKIP;
  }

  desc = g_strdup_printf ("filesrc location=\"%s\" ! decodebin ! videoconvert "
      "! video/x-raw,format=I420 ! lspftracker name=t seed=1 draw-rect=false "
      "object-initial-x=%d object-initial-y=%d object-initial-width=%d "
      "object-initial-height=%d ! fakesink sync=false", video,
      (gint) init.x1, (gint) init.y1, (gint) (init.x2 - init.x1),
      (gint) (init.y2 - init.y1));
  pipeline = gst_parse_launch (desc, &err);
  if (!pipeline) {
    /* A machine without the decoders cannot run this test. */
    g_printerr ("SKIP: cannot build '%s': %s\n", desc, err->message);
    return SKIP;
  }
  g_free (desc);

  bus = gst_element_get_bus (pipeline);
  gst_element_set_state (pipeline, GST_STATE_PLAYING);
  while (!done) {
    GstMessage *msg = gst_bus_timed_pop_filtered (bus, 30 * GST_SECOND,
        GST_MESSAGE_ELEMENT | GST_MESSAGE_EOS | GST_MESSAGE_ERROR);
    const GstStructure *s;

    if (!msg) {
      g_printerr ("FAIL: no message for 30 s\n");
      ok = FALSE;
      break;
    }
    switch (GST_MESSAGE_TYPE (msg)) {
      case GST_MESSAGE_ELEMENT:
        s = gst_message_get_structure (msg);
        if (gst_structure_has_name (s, "lspftracker")) {
          gint x, y, w, h;
          guint64 ts;
          Box b;

          gst_structure_get (s, "x", G_TYPE_INT, &x, "y", G_TYPE_INT, &y,
              "width", G_TYPE_INT, &w, "height", G_TYPE_INT, &h,
              "timestamp", G_TYPE_UINT64, &ts, NULL);
          /* One message per decoded frame, in order. */
          if (GST_CLOCK_TIME_IS_VALID (last_ts) && ts <= last_ts) {
            g_printerr ("FAIL: timestamps out of order\n");
            ok = FALSE;
          }
          last_ts = ts;
          b.x1 = x;
          b.y1 = y;
          b.x2 = x + w;
          b.y2 = y + h;
          /* Frame 1 is the initialisation; score 2..N where visible. */
          if (n > 0 && !isnan (gt[n].x1)) {
            sum += iou (&b, &gt[n]);
            scored++;
          }
          if (++n >= N_FRAMES)
            done = TRUE;
        }
        break;
      case GST_MESSAGE_ERROR:{
        GError *e = NULL;

        gst_message_parse_error (msg, &e, NULL);
        /* decodebin without a decoder for the file: this machine cannot
         * run the test, which is not the element failing it */
        if (n == 0 && (g_error_matches (e, GST_STREAM_ERROR,
                    GST_STREAM_ERROR_CODEC_NOT_FOUND)
                || g_error_matches (e, GST_CORE_ERROR,
                    GST_CORE_ERROR_MISSING_PLUGIN))) {
          g_printerr ("SKIP: no decoder for %s: %s\n", video, e->message);
          no_decoder = TRUE;
        } else {
          g_printerr ("FAIL: %s\n", e->message);
          ok = FALSE;
        }
        g_clear_error (&e);
        done = TRUE;
        break;
      }
      default:
        done = TRUE;
        break;
    }
    gst_message_unref (msg);
  }
  gst_element_set_state (pipeline, GST_STATE_NULL);
  gst_object_unref (bus);
  gst_object_unref (pipeline);
  if (no_decoder) {
    g_free (dir);
    g_free (video);
    g_free (gt_path);
    g_free (init_path);
    return SKIP;
  }

  mean = scored ? sum / scored : 0;
  g_printerr ("%s: %d frames, %d scored, mean IoU %.3f (floor %.2f)\n",
      seq, n, scored, mean, IOU_FLOOR);
  if (n < N_FRAMES) {
    g_printerr ("FAIL: only %d frames\n", n);
    ok = FALSE;
  }
  if (mean < IOU_FLOOR) {
    g_printerr ("FAIL: mean IoU below the floor\n");
    ok = FALSE;
  }
  g_free (dir);
  g_free (video);
  g_free (gt_path);
  g_free (init_path);
  return ok ? 0 : 1;
}
