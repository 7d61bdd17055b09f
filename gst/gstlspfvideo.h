/* gst-lspf: GStreamer video frames as the core's frame views
 *
 * SPDX-License-Identifier: LGPL-2.1-or-later
 */
#ifndef __GST_LSPF_VIDEO_H__
#define __GST_LSPF_VIDEO_H__

#include <gst/video/video.h>
#include "lspf.h"

G_BEGIN_DECLS

LspfFormat gst_lspf_video_format (GstVideoFormat format);

gboolean gst_lspf_video_yuv (const GstVideoInfo * info,
    LspfYuvMatrix * matrix, LspfYuvRange * range);

GstVideoColorMatrix gst_lspf_video_color_matrix (LspfYuvMatrix matrix);

gboolean gst_lspf_video_frame_view (LspfFrame * view, LspfFormat format,
    LspfYuvMatrix matrix, LspfYuvRange range, const GstVideoFrame * frame);

gboolean gst_lspf_video_frame_fits (const GstVideoFrame * frame);

G_END_DECLS

#endif /* __GST_LSPF_VIDEO_H__ */
