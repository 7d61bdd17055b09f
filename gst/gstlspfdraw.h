/* gst-lspf: drawing boxes into raw video frames
 *
 * SPDX-License-Identifier: LGPL-2.1-or-later
 */
#ifndef __GST_LSPF_DRAW_H__
#define __GST_LSPF_DRAW_H__

#include <gst/video/video.h>
#include "lspf.h"

G_BEGIN_DECLS

/* One colour, ready to be written into any supported format: the value of
 * each component in the order of GstVideoFormatInfo (R, G, B, A for RGB
 * formats; Y, U, V for YUV ones). */
typedef struct
{
  guint8 comp[GST_VIDEO_MAX_COMPONENTS];
} GstLspfDrawColor;

void gst_lspf_draw_color_init (GstLspfDrawColor * color,
    const GstVideoInfo * info, guint32 argb);

void gst_lspf_draw_rgb_to_yuv (guint8 r, guint8 g, guint8 b,
    LspfYuvMatrix matrix, LspfYuvRange range, guint8 * y, guint8 * u,
    guint8 * v);

void gst_lspf_draw_fill_rect (GstVideoFrame * frame,
    const GstLspfDrawColor * color, gint x, gint y, gint width, gint height);

void gst_lspf_draw_box (GstVideoFrame * frame, const GstLspfDrawColor * color,
    gint x, gint y, gint width, gint height, gint thickness, gboolean dashed);

gint gst_lspf_draw_number (GstVideoFrame * frame,
    const GstLspfDrawColor * color, gint x, gint y, guint number, gint scale);

G_END_DECLS

#endif /* __GST_LSPF_DRAW_H__ */
