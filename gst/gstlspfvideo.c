/* gst-lspf: GStreamer video frames as the core's frame views
 *
 * SPDX-License-Identifier: LGPL-2.1-or-later
 */
#ifdef HAVE_CONFIG_H
#include "config.h"
#endif

#include <string.h>

#include "gstlspfvideo.h"

/**
 * gst_lspf_video_format:
 * @format: a GStreamer video format
 *
 * Returns: the same layout as #LspfFormat, or %LSPF_FORMAT_COUNT for a
 * format the core does not read.
 */
LspfFormat
gst_lspf_video_format (GstVideoFormat format)
{
  switch (format) {
    case GST_VIDEO_FORMAT_RGB:
      return LSPF_FORMAT_RGB;
    case GST_VIDEO_FORMAT_BGR:
      return LSPF_FORMAT_BGR;
    case GST_VIDEO_FORMAT_RGBx:
      return LSPF_FORMAT_RGBX;
    case GST_VIDEO_FORMAT_BGRx:
      return LSPF_FORMAT_BGRX;
    case GST_VIDEO_FORMAT_xRGB:
      return LSPF_FORMAT_XRGB;
    case GST_VIDEO_FORMAT_xBGR:
      return LSPF_FORMAT_XBGR;
    case GST_VIDEO_FORMAT_RGBA:
      return LSPF_FORMAT_RGBA;
    case GST_VIDEO_FORMAT_BGRA:
      return LSPF_FORMAT_BGRA;
    case GST_VIDEO_FORMAT_ARGB:
      return LSPF_FORMAT_ARGB;
    case GST_VIDEO_FORMAT_ABGR:
      return LSPF_FORMAT_ABGR;
    case GST_VIDEO_FORMAT_I420:
      return LSPF_FORMAT_I420;
    case GST_VIDEO_FORMAT_YV12:
      return LSPF_FORMAT_YV12;
    case GST_VIDEO_FORMAT_NV12:
      return LSPF_FORMAT_NV12;
    case GST_VIDEO_FORMAT_NV21:
      return LSPF_FORMAT_NV21;
    case GST_VIDEO_FORMAT_YUY2:
      return LSPF_FORMAT_YUY2;
    case GST_VIDEO_FORMAT_UYVY:
      return LSPF_FORMAT_UYVY;
    default:
      return LSPF_FORMAT_COUNT;
  }
}

/**
 * gst_lspf_video_frame_view:
 * @view: (out): the view
 * @format: the frame's format, as gst_lspf_video_format() gave it in
 *   set_info
 * @frame: a mapped frame
 *
 * A view of @frame: the mapped planes with their strides, no copy.  The
 * plane order of GStreamer and LspfFormat agree (YV12: Y, V, U).
 *
 * Returns: whether the view is usable (lspf_frame_is_valid()).
 */
gboolean
gst_lspf_video_frame_view (LspfFrame * view, LspfFormat format,
    const GstVideoFrame * frame)
{
  guint i;

  memset (view, 0, sizeof (*view));
  view->format = format;
  view->width = GST_VIDEO_FRAME_WIDTH (frame);
  view->height = GST_VIDEO_FRAME_HEIGHT (frame);
  for (i = 0; i < GST_VIDEO_FRAME_N_PLANES (frame) && i < 3; i++) {
    view->planes[i] = GST_VIDEO_FRAME_PLANE_DATA (frame, i);
    view->strides[i] = GST_VIDEO_FRAME_PLANE_STRIDE (frame, i);
  }
  return lspf_frame_is_valid (view);
}

/**
 * gst_lspf_video_frame_fits:
 * @frame: a mapped frame
 *
 * Whether every row the core reads and the box drawing writes lies in
 * the memory mapped for its plane.  gst_video_frame_map() checks the size
 * of a buffer against its caps, but not the strides and offsets of a
 * GstVideoMeta against the memory holding them.
 *
 * Returns: %TRUE when every plane fits its memory.
 */
gboolean
gst_lspf_video_frame_fits (const GstVideoFrame * frame)
{
  const GstVideoFormatInfo *finfo = frame->info.finfo;
  guint p, c;

  for (p = 0; p < GST_VIDEO_FRAME_N_PLANES (frame); p++) {
    const GstMapInfo *map = frame->meta ? &frame->map[p] : &frame->map[0];
    const guint8 *data = GST_VIDEO_FRAME_PLANE_DATA (frame, p);
    gint stride = GST_VIDEO_FRAME_PLANE_STRIDE (frame, p);
    gint rows = GST_VIDEO_FORMAT_INFO_SCALE_HEIGHT (finfo, p,
        GST_VIDEO_FRAME_HEIGHT (frame));
    guint64 row = 0, end;

    for (c = 0; c < GST_VIDEO_FRAME_N_COMPONENTS (frame); c++) {
      guint64 cw = GST_VIDEO_FRAME_COMP_WIDTH (frame, c);
      guint64 ps = GST_VIDEO_FRAME_COMP_PSTRIDE (frame, c);

      if (GST_VIDEO_FORMAT_INFO_PLANE (finfo, c) != p || cw == 0)
        continue;
      row = MAX (row, GST_VIDEO_FORMAT_INFO_POFFSET (finfo, c) +
          (cw - 1) * ps + 1);
      row = MAX (row, cw * ps);
    }
    if (stride <= 0 || rows <= 0 || !map->data || data < map->data)
      return FALSE;
    end = (guint64) (data - map->data) + (guint64) stride * (rows - 1) + row;
    if (end > map->size)
      return FALSE;
  }
  return TRUE;
}
