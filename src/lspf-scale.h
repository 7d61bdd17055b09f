/* gst-lspf: the scale filter (private to src/)
 *
 * SPDX-License-Identifier: LGPL-2.1-or-later
 */
#ifndef LSPF_SCALE_H
#define LSPF_SCALE_H

#include "lspf.h"
#include "lspf-patch.h"

/* Scales the filter compares per frame (odd: the middle one is the
 * current scale) and the ratio between neighbouring ones. */
#define LSPF_SCALE_COUNT 17
#define LSPF_SCALE_STEP 1.03

typedef struct _LspfScaleFilter LspfScaleFilter;

LspfScaleFilter *lspf_scale_new (void);
void lspf_scale_free (LspfScaleFilter * s);

/* Where @s's samples keep an RGB frame's luma (its owner forgets it for
 * each new frame); NULL: each reads the frame itself. */
void lspf_scale_share_luma (LspfScaleFilter * s, LspfLumaCache * cache);

/* Learns the target of @tw x @th pixels at scale 1, shown at @scale and
 * centred on (@cx, @cy) in @frame, from scratch (features by @ops' kernel:
 * any table gives the same answers).  LSPF_OK, or
 * LSPF_ERROR_NO_MEMORY. */
int lspf_scale_init (LspfScaleFilter * s, const LspfDspOps * ops,
    const LspfFrame * frame,
    double cx, double cy, int tw, int th, double scale);

/* The scale among @scale * LSPF_SCALE_STEP^k, |k| <= LSPF_SCALE_COUNT / 2,
 * whose sample around (@cx, @cy) the filter answers most strongly to,
 * moved towards the stronger of its neighbours by the vertex of a
 * parabola through the three answers (at most half a step); @scale
 * when the filter has not learnt a target. */
double lspf_scale_detect (LspfScaleFilter * s, const LspfDspOps * ops,
    const LspfFrame * frame,
    double cx, double cy, double scale);

/* Takes the samples at @scale around (@cx, @cy) in @frame that
 * lspf_scale_update (@frame NULL) then learns, as lspf_scale_detect
 * leaves its own. */
void lspf_scale_sample (LspfScaleFilter * s, const LspfDspOps * ops,
    const LspfFrame * frame, double cx, double cy, double scale);

/* Whether @s holds samples at @scale around (@cx, @cy), taken by the
 * last lspf_scale_detect or lspf_scale_sample (its owner knows of which
 * frame). */
int lspf_scale_sampled (const LspfScaleFilter * s, double cx, double cy,
    double scale);

/* Blends the sample at @scale around (@cx, @cy) into the filter at
 * @rate (0..1).  @frame NULL: the samples the last lspf_scale_detect or
 * lspf_scale_sample took, of the same frame, at the same (@cx, @cy) and
 * @scale (nothing is learnt where they are not those). */
void lspf_scale_update (LspfScaleFilter * s, const LspfDspOps * ops,
    const LspfFrame * frame,
    double cx, double cy, double scale, double rate);

#endif /* LSPF_SCALE_H */
