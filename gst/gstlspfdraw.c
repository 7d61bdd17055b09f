/* gst-lspf: drawing boxes into raw video frames
 *
 * Solid rectangles written straight into the frame, component by
 * component, from the format's own description (plane, offset, pixel
 * stride, subsampling): one loop serves the packed RGB orders, planar and
 * semi-planar 4:2:0 and packed 4:2:2.  No blending: the overlay is a few
 * lines, and a GstVideoOverlayComposition would cost a blend per frame.
 *
 * SPDX-License-Identifier: LGPL-2.1-or-later
 */
#ifdef HAVE_CONFIG_H
#include "config.h"
#endif

#include "gstlspfdraw.h"
#include "gstlspfvideo.h"

/* Dashes of lost boxes: this many pixels on, then as many off. */
#define DASH 6

static guint8
round_clamp (gdouble x)
{
  return (guint8) CLAMP (x + 0.5, 0.0, 255.0);
}

/**
 * gst_lspf_draw_rgb_to_yuv:
 *
 * @r, @g, @b in YUV of @matrix and @range, rounded: what the tracker reads
 * back as the same colour.
 */
void
gst_lspf_draw_rgb_to_yuv (guint8 r, guint8 g, guint8 b, LspfYuvMatrix matrix,
    LspfYuvRange range, guint8 * y, guint8 * u, guint8 * v)
{
  gdouble kr = 0.299, kb = 0.114, luma, pb, pr;
  gboolean full = range == LSPF_YUV_FULL;

  gst_video_color_matrix_get_Kr_Kb (gst_lspf_video_color_matrix (matrix),
      &kr, &kb);
  luma = (kr * r + (1.0 - kr - kb) * g + kb * b) / 255.0;
  pb = (b / 255.0 - luma) / (2.0 * (1.0 - kb));
  pr = (r / 255.0 - luma) / (2.0 * (1.0 - kr));
  *y = round_clamp (full ? 255.0 * luma : 16.0 + 219.0 * luma);
  *u = round_clamp (128.0 + (full ? 255.0 : 224.0) * pb);
  *v = round_clamp (128.0 + (full ? 255.0 : 224.0) * pr);
}

/**
 * gst_lspf_draw_color_init:
 * @argb: 0xAARRGGBB; the alpha is written to formats with an alpha
 *   channel, never blended
 */
void
gst_lspf_draw_color_init (GstLspfDrawColor * color, const GstVideoInfo * info,
    guint32 argb)
{
  guint8 a = argb >> 24, r = argb >> 16, g = argb >> 8, b = argb;

  memset (color, 0, sizeof (*color));
  if (GST_VIDEO_INFO_IS_YUV (info)) {
    LspfYuvMatrix matrix;
    LspfYuvRange range;

    /* the colorimetry the tracker reads the frame with */
    gst_lspf_video_yuv (info, &matrix, &range);
    gst_lspf_draw_rgb_to_yuv (r, g, b, matrix, range, &color->comp[0],
        &color->comp[1], &color->comp[2]);
    color->comp[3] = a;
  } else {
    color->comp[GST_VIDEO_COMP_R] = r;
    color->comp[GST_VIDEO_COMP_G] = g;
    color->comp[GST_VIDEO_COMP_B] = b;
    color->comp[GST_VIDEO_COMP_A] = a;
  }
}

/**
 * gst_lspf_draw_fill_rect:
 * @frame: a frame mapped for writing
 *
 * Fills the part of the rectangle inside @frame.  Subsampled chroma is
 * written for every chroma sample that the rectangle touches.
 */
void
gst_lspf_draw_fill_rect (GstVideoFrame * frame, const GstLspfDrawColor * color,
    gint x, gint y, gint width, gint height)
{
  const GstVideoFormatInfo *finfo = frame->info.finfo;
  gint fw = GST_VIDEO_FRAME_WIDTH (frame);
  gint fh = GST_VIDEO_FRAME_HEIGHT (frame);
  gint x0 = MAX (x, 0), y0 = MAX (y, 0);
  gint x1 = MIN ((gint64) x + width, fw), y1 = MIN ((gint64) y + height, fh);
  guint c;

  if (width <= 0 || height <= 0 || x0 >= x1 || y0 >= y1)
    return;

  for (c = 0; c < GST_VIDEO_FRAME_N_COMPONENTS (frame); c++) {
    guint8 *data = GST_VIDEO_FRAME_COMP_DATA (frame, c);
    gint stride = GST_VIDEO_FRAME_COMP_STRIDE (frame, c);
    gint pstride = GST_VIDEO_FRAME_COMP_PSTRIDE (frame, c);
    gint ws = GST_VIDEO_FORMAT_INFO_W_SUB (finfo, c);
    gint hs = GST_VIDEO_FORMAT_INFO_H_SUB (finfo, c);
    /* Subsampled extent: first sample touched up to last sample touched. */
    gint cx0 = x0 >> ws, cx1 = GST_VIDEO_SUB_SCALE (ws, x1);
    gint cy0 = y0 >> hs, cy1 = GST_VIDEO_SUB_SCALE (hs, y1);
    guint8 value = color->comp[c];
    gint i, j;

    for (j = cy0; j < cy1; j++) {
      guint8 *p = data + (gsize) j * stride + (gsize) cx0 * pstride;

      if (pstride == 1) {
        memset (p, value, cx1 - cx0);
        continue;
      }
      for (i = cx0; i < cx1; i++, p += pstride)
        *p = value;
    }
  }
}

/* One edge, dashed or not, along x (horizontal) or y. */
static void
draw_edge (GstVideoFrame * frame, const GstLspfDrawColor * color, gint x,
    gint y, gint length, gint thickness, gboolean horizontal, gboolean dashed)
{
  gint pos, step = dashed ? 2 * DASH : length;
  gint on = dashed ? DASH : length;

  for (pos = 0; pos < length; pos += step) {
    gint n = MIN (on, length - pos);

    if (horizontal)
      gst_lspf_draw_fill_rect (frame, color, x + pos, y, n, thickness);
    else
      gst_lspf_draw_fill_rect (frame, color, x, y + pos, thickness, n);
  }
}

/**
 * gst_lspf_draw_box:
 * @thickness: line width in pixels, drawn inside the box
 * @dashed: draw the outline as dashes
 *
 * Draws the outline of a box, clipped to @frame.
 */
void
gst_lspf_draw_box (GstVideoFrame * frame, const GstLspfDrawColor * color,
    gint x, gint y, gint width, gint height, gint thickness, gboolean dashed)
{
  if (width <= 0 || height <= 0 || thickness <= 0)
    return;

  /* A box thinner than two lines is all line. */
  if (2 * thickness >= width || 2 * thickness >= height) {
    gst_lspf_draw_fill_rect (frame, color, x, y, width, height);
    return;
  }

  draw_edge (frame, color, x, y, width, thickness, TRUE, dashed);
  draw_edge (frame, color, x, y + height - thickness, width, thickness, TRUE,
      dashed);
  draw_edge (frame, color, x, y + thickness, height - 2 * thickness,
      thickness, FALSE, dashed);
  draw_edge (frame, color, x + width - thickness, y + thickness,
      height - 2 * thickness, thickness, FALSE, dashed);
}

/* 3x5 digits, one row per 3 low bits (bit 2 is the left column). */
static const guint8 digit_font[10][5] = {
  {7, 5, 5, 5, 7}, {2, 6, 2, 2, 7}, {7, 1, 7, 4, 7}, {7, 1, 7, 1, 7},
  {5, 5, 7, 1, 1}, {7, 4, 7, 1, 7}, {7, 4, 7, 5, 7}, {7, 1, 1, 1, 1},
  {7, 5, 7, 5, 7}, {7, 5, 7, 1, 7},
};

/**
 * gst_lspf_draw_number:
 * @frame: a frame mapped for writing
 * @x: left edge of the first digit
 * @y: top edge of the digits
 * @number: what to write, in decimal
 * @scale: pixels per font pixel (at least 1)
 *
 * Writes @number with a built-in 3x5 digit font, each digit
 * 4 * @scale pixels wide (with its gap) and 5 * @scale high, clipped to
 * @frame.  Returns the width written.
 */
gint
gst_lspf_draw_number (GstVideoFrame * frame, const GstLspfDrawColor * color,
    gint x, gint y, guint number, gint scale)
{
  gchar text[16];
  gint n, i, row, col;

  scale = CLAMP (scale, 1, 64);
  /* Far outside: nothing to write, and no sum below can overflow. */
  if (x >= GST_VIDEO_FRAME_WIDTH (frame) || y >= GST_VIDEO_FRAME_HEIGHT (frame)
      || x < -G_MAXINT / 2 || y < -G_MAXINT / 2)
    return 0;
  n = g_snprintf (text, sizeof (text), "%u", number);
  for (i = 0; i < n; i++) {
    const guint8 *glyph = digit_font[text[i] - '0'];
    gint gx = x + i * 4 * scale;

    for (row = 0; row < 5; row++)
      for (col = 0; col < 3; col++)
        if (glyph[row] & (4 >> col))
          gst_lspf_draw_fill_rect (frame, color, gx + col * scale,
              y + row * scale, scale, scale);
  }
  return n * 4 * scale;
}
