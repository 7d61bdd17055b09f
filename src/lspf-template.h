/* gst-lspf: the template term, a correlation filter (private to src/)
 *
 * SPDX-License-Identifier: LGPL-2.1-or-later
 */
#ifndef LSPF_TEMPLATE_H
#define LSPF_TEMPLATE_H

#include "lspf.h"
#include "lspf-patch.h"

/* How fast the template learns the tracked box (Staple's 0.01 and
 * DSST's 0.025 bracket it). */
#define LSPF_TEMPLATE_RATE 0.02

typedef struct _LspfTemplate LspfTemplate;

LspfTemplate *lspf_template_new (void);
void lspf_template_free (LspfTemplate * f);

/* Where @f's samplings keep an RGB frame's luma (its owner forgets it
 * for each new frame); NULL: each reads the frame itself. */
void lspf_template_share_luma (LspfTemplate * f, LspfLumaCache * cache);

/* Learns the @w x @h box centred on (@cx, @cy) from scratch, on cells of
 * signed orientations (@signed_orient, LSPF_CELL_SIGNED) or unsigned ones,
 * and grey.  @ops: the kernels that compute the features (any table: the
 * same answers).  LSPF_OK or LSPF_ERROR_NO_MEMORY. */
int lspf_template_init (LspfTemplate * f, const LspfDspOps * ops,
    const LspfFrame * frame,
    double cx, double cy, double w, double h, int signed_orient);

/* Answers the frame in a window around (@cx, @cy) for a box of @w x @h:
 * afterwards lspf_template_at() scores places in it.  LSPF_OK, or an
 * error (then every place scores 0). */
int lspf_template_detect (LspfTemplate * f, const LspfDspOps * ops,
    const LspfFrame * frame,
    double cx, double cy, double w, double h);

/* The filter's answer (0..1, 1 where the target is as learnt) for a box
 * centred on (@x, @y), from the last detection; 0 outside its window. */
double lspf_template_at (const LspfTemplate * f, double x, double y);

/* Where the last detection answered most strongly: centre and answer. */
double lspf_template_peak (const LspfTemplate * f, double *x, double *y);

/* The peak-to-sidelobe ratio of the last detection (Bolme et al. 2010):
 * 20 to 60 on a target tracked well, below about 7 on an occlusion or a
 * failure; 0 without one. */
double lspf_template_psr (const LspfTemplate * f);

/* As lspf_template_detect() on the window @src (same target size; @f
 * itself too) last sampled, of the same frame, without sampling it
 * again. */
void lspf_template_detect_from (LspfTemplate * f, const LspfTemplate * src);

/* Whether @f's last sampling (by init, detect or update) was of the
 * window lspf_template_detect() would sample for (@cx, @cy, @w, @h). */
int lspf_template_sampled (const LspfTemplate * f, double cx, double cy,
    double w, double h);

/* Blends the box centred on (@cx, @cy) into the filter at @rate. */
void lspf_template_update (LspfTemplate * f, const LspfDspOps * ops,
    const LspfFrame * frame,
    double cx, double cy, double w, double h, double rate);

/* Blends into @f, at @rate, the window that @src (same target size; @f
 * itself too) last sampled, as lspf_template_update() on that window
 * would, without sampling it again. */
void lspf_template_update_from (LspfTemplate * f, const LspfTemplate * src,
    double rate);

#endif /* LSPF_TEMPLATE_H */
