/* gst-lspf: the dsp property of lspftracker
 *
 * SPDX-License-Identifier: LGPL-2.1-or-later
 */
#ifndef __GST_LSPF_DSP_H__
#define __GST_LSPF_DSP_H__

#include <gst/gst.h>
#include "lspf-dsp.h"

G_BEGIN_DECLS

/**
 * GstLspfDsp:
 * @GST_LSPF_DSP_NONE: the portable C reference kernels (the paper's
 *   "without DSP")
 * @GST_LSPF_DSP_AUTO: the fastest implementation this build and machine
 *   have (simd, else opencl, else none)
 * @GST_LSPF_DSP_SIMD: the optimised CPU kernels (OpenCV, vector code,
 *   incremental histograms), equal results to none
 * @GST_LSPF_DSP_OPENCL: the kernels offloaded through OpenCL 1.2 (device
 *   chosen by the LSPF_OPENCL_DEVICE environment variable)
 *
 * Which kernel implementation the tracker uses.  New implementations get
 * new values after the existing ones, so that saved settings keep their
 * meaning.
 *
 * Since: 0.1
 */
typedef enum
{
  GST_LSPF_DSP_NONE = 0,
  GST_LSPF_DSP_AUTO = 1,
  GST_LSPF_DSP_SIMD = 2,
  GST_LSPF_DSP_OPENCL = 3,
} GstLspfDsp;

#define GST_TYPE_LSPF_DSP (gst_lspf_dsp_get_type ())
GType gst_lspf_dsp_get_type (void);

LspfDspOps *gst_lspf_dsp_new (GstObject * element, GstLspfDsp dsp);

const gchar *gst_lspf_dsp_predict (GstLspfDsp dsp);

G_END_DECLS

#endif /* __GST_LSPF_DSP_H__ */
