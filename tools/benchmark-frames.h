/* gst-lspf: decoding a sequence into memory once, for the kernel tests
 * and the core-level benchmark
 *
 * Header-only (one user per program).  Needs GStreamer (gstreamer-app,
 * gstreamer-video): frames are decoded by `filesrc ! decodebin !
 * videoconvert ! videoscale` into tightly packed buffers.
 *
 * SPDX-License-Identifier: LGPL-2.1-or-later
 */
#ifndef LSPF_BENCHMARK_FRAMES_H
#define LSPF_BENCHMARK_FRAMES_H

#include <gst/app/gstappsink.h>
#include <gst/gst.h>
#include <gst/video/video.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "lspf-dsp.h"

typedef struct
{
  int n, width, height;
  LspfFormat format;
  size_t frame_bytes;
  uint8_t *data;                /* n frames, frame_bytes apart */
  int offsets[3], strides[3];
} LspfClip;

/* Decodes up to @max_frames frames (0: all) of the video @path as
 * @format ("I420", "RGB", "RGBx", ...; the matching @lformat), scaled to
 * @width x @height (0: as decoded).  Returns 0, or -1 with a message. */
static inline int
lspf_clip_decode (LspfClip * clip, const char *path, const char *format,
    LspfFormat lformat, int width, int height, int max_frames)
{
  GError *err = NULL;
  gchar *desc, *size = NULL;
  GstElement *pipe, *sink;
  GstBus *bus;
  GstSample *s;
  size_t cap = 0;

  memset (clip, 0, sizeof (*clip));
  gst_init (NULL, NULL);
  if (width > 0)
    size = g_strdup_printf (",width=%d,height=%d", width, height);
  desc = g_strdup_printf ("filesrc location=\"%s\" ! decodebin ! "
      "videoconvert ! videoscale method=bilinear ! "
      "video/x-raw,format=%s%s ! appsink name=s sync=false", path, format,
      size ? size : "");
  pipe = gst_parse_launch (desc, &err);
  g_free (desc);
  g_free (size);
  if (!pipe) {
    fprintf (stderr, "decode: %s\n", err ? err->message : "no pipeline");
    g_clear_error (&err);
    return -1;
  }
  sink = gst_bin_get_by_name (GST_BIN (pipe), "s");
  bus = gst_element_get_bus (pipe);
  gst_element_set_state (pipe, GST_STATE_PLAYING);
  while (max_frames == 0 || clip->n < max_frames) {
    GstVideoInfo info;
    GstBuffer *buf;
    GstMapInfo map;
    GstMessage *msg;

    /* an error (no decoder, a broken file) never brings EOS to the sink:
     * wait for a sample a while at a time and look at the bus between */
    s = gst_app_sink_try_pull_sample (GST_APP_SINK (sink), GST_SECOND / 10);
    if (!s) {
      if (gst_app_sink_is_eos (GST_APP_SINK (sink)))
        break;
      msg = gst_bus_pop_filtered (bus, GST_MESSAGE_ERROR);
      if (msg) {
        gst_message_parse_error (msg, &err, NULL);
        fprintf (stderr, "decode: %s: %s\n", path, err->message);
        g_clear_error (&err);
        gst_message_unref (msg);
        break;
      }
      continue;
    }
    buf = gst_sample_get_buffer (s);

    gst_video_info_from_caps (&info, gst_sample_get_caps (s));
    if (clip->n == 0) {
      clip->width = GST_VIDEO_INFO_WIDTH (&info);
      clip->height = GST_VIDEO_INFO_HEIGHT (&info);
      clip->format = lformat;
      clip->frame_bytes = GST_VIDEO_INFO_SIZE (&info);
      for (int p = 0; p < 3; p++) {
        clip->offsets[p] = (int) GST_VIDEO_INFO_PLANE_OFFSET (&info, p);
        clip->strides[p] = GST_VIDEO_INFO_PLANE_STRIDE (&info, p);
      }
    }
    if ((size_t) (clip->n + 1) * clip->frame_bytes > cap) {
      cap = cap ? 2 * cap : 64 * clip->frame_bytes;
      clip->data = realloc (clip->data, cap);
    }
    gst_buffer_map (buf, &map, GST_MAP_READ);
    memcpy (clip->data + (size_t) clip->n * clip->frame_bytes, map.data,
        MIN (map.size, clip->frame_bytes));
    gst_buffer_unmap (buf, &map);
    gst_sample_unref (s);
    clip->n++;
  }
  gst_element_set_state (pipe, GST_STATE_NULL);
  gst_object_unref (bus);
  gst_object_unref (sink);
  gst_object_unref (pipe);
  if (clip->n == 0) {
    fprintf (stderr, "decode: no frame from %s\n", path);
    return -1;
  }
  return 0;
}

/* Frame @i of @clip as a view. */
static inline LspfFrame
lspf_clip_frame (const LspfClip * clip, int i)
{
  LspfFrame f;
  const uint8_t *base = clip->data + (size_t) i * clip->frame_bytes;
  int planes = clip->format >= LSPF_FORMAT_I420 ?
      (clip->format <= LSPF_FORMAT_YV12 ? 3 :
      clip->format <= LSPF_FORMAT_NV21 ? 2 : 1) : 1;

  memset (&f, 0, sizeof (f));
  f.format = clip->format;
  f.width = clip->width;
  f.height = clip->height;
  for (int p = 0; p < planes; p++) {
    f.planes[p] = base + clip->offsets[p];
    f.strides[p] = clip->strides[p];
  }
  return f;
}

static inline void
lspf_clip_clear (LspfClip * clip)
{
  free (clip->data);
  memset (clip, 0, sizeof (*clip));
}

/* The first box of a TLD sequence (init.txt: x1,y1,x2,y2), scaled by
 * (@sx, @sy); 0, or -1. */
static inline int
lspf_read_init_box (const char *path, double sx, double sy, LspfRect * box)
{
  double x1, y1, x2, y2;
  FILE *f = fopen (path, "r");
  int ok;

  if (!f)
    return -1;
  ok = fscanf (f, "%lf%*[, \t]%lf%*[, \t]%lf%*[, \t]%lf", &x1, &y1, &x2,
      &y2) == 4;
  fclose (f);
  if (!ok)
    return -1;
  box->x = (int) (x1 * sx + 0.5);
  box->y = (int) (y1 * sy + 0.5);
  box->width = (int) ((x2 - x1) * sx + 0.5);
  box->height = (int) ((y2 - y1) * sy + 0.5);
  return 0;
}

#endif /* LSPF_BENCHMARK_FRAMES_H */
