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
 * gst_lspf_video_yuv:
 * @info: the caps' video info
 * @matrix: (out): the YUV -> RGB matrix to convert with
 * @range: (out): the range of the samples
 *
 * How the core reads @info's YUV samples: by its colorimetry's matrix and
 * range.  What the caps leave unknown is read as GStreamer's video info
 * fills in caps without colorimetry: BT.601 up to 576 lines, BT.709 up
 * to 2159, BT.2020 from 2160; limited range.
 *
 * Returns: %FALSE when @info names a matrix the core has no conversion
 * for (GST_VIDEO_COLOR_MATRIX_RGB, planes of G, B, R in a YUV format):
 * it is then read by the default for its size, and colours are wrong.
 */
gboolean
gst_lspf_video_yuv (const GstVideoInfo * info, LspfYuvMatrix * matrix,
    LspfYuvRange * range)
{
  gboolean known = TRUE;
  gint height = GST_VIDEO_INFO_HEIGHT (info);

  *range = info->colorimetry.range == GST_VIDEO_COLOR_RANGE_0_255 ?
      LSPF_YUV_FULL : LSPF_YUV_LIMITED;
  switch (info->colorimetry.matrix) {
    case GST_VIDEO_COLOR_MATRIX_BT601:
      *matrix = LSPF_YUV_BT601;
      return TRUE;
    case GST_VIDEO_COLOR_MATRIX_BT709:
      *matrix = LSPF_YUV_BT709;
      return TRUE;
    case GST_VIDEO_COLOR_MATRIX_BT2020:
      *matrix = LSPF_YUV_BT2020;
      return TRUE;
    case GST_VIDEO_COLOR_MATRIX_SMPTE240M:
      *matrix = LSPF_YUV_SMPTE240M;
      return TRUE;
    case GST_VIDEO_COLOR_MATRIX_FCC:
      *matrix = LSPF_YUV_FCC;
      return TRUE;
    case GST_VIDEO_COLOR_MATRIX_UNKNOWN:
      break;
    default:
      known = FALSE;
      break;
  }
  *matrix = height >= 2160 ? LSPF_YUV_BT2020 : height > 576 ?
      LSPF_YUV_BT709 : LSPF_YUV_BT601;
  return known;
}

/**
 * gst_lspf_video_color_matrix:
 *
 * Returns: GStreamer's name of @matrix.
 */
GstVideoColorMatrix
gst_lspf_video_color_matrix (LspfYuvMatrix matrix)
{
  switch (matrix) {
    case LSPF_YUV_BT709:
      return GST_VIDEO_COLOR_MATRIX_BT709;
    case LSPF_YUV_BT2020:
      return GST_VIDEO_COLOR_MATRIX_BT2020;
    case LSPF_YUV_SMPTE240M:
      return GST_VIDEO_COLOR_MATRIX_SMPTE240M;
    case LSPF_YUV_FCC:
      return GST_VIDEO_COLOR_MATRIX_FCC;
    default:
      return GST_VIDEO_COLOR_MATRIX_BT601;
  }
}

/**
 * gst_lspf_video_frame_view:
 * @view: (out): the view
 * @format: the frame's format, as gst_lspf_video_format() gave it in
 *   set_info
 * @matrix: @range: how YUV samples are read, as gst_lspf_video_yuv()
 *   gave them in set_info
 * @frame: a mapped frame
 *
 * A view of @frame: the mapped planes with their strides, no copy.  The
 * plane order of GStreamer and LspfFormat agree (YV12: Y, V, U).
 *
 * Returns: whether the view is usable (lspf_frame_is_valid()).
 */
gboolean
gst_lspf_video_frame_view (LspfFrame * view, LspfFormat format,
    LspfYuvMatrix matrix, LspfYuvRange range, const GstVideoFrame * frame)
{
  guint i;

  memset (view, 0, sizeof (*view));
  view->format = format;
  view->matrix = matrix;
  view->range = range;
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
