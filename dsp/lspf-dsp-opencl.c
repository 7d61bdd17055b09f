/* gst-lspf: the "opencl" kernels: the DSP of the paper as an OpenCL 1.2
 * device
 *
 * Per table: one context, one in-order queue and one program built once
 * for the chosen device; buffers grow and are reused across frames.  The
 * bin map is computed on the device from the frame rows the region
 * covers and read back (the contract wants it on the host); histograms
 * upload the host map again, since the caller may change it in between.
 * Histograms: one work-group per box, counted in local memory.
 * Scores: one work-item per box, the reference's formulas in the same
 * order, in double where the device has cl_khr_fp64 (then bit-identical:
 * IEEE division and sqrt are correctly rounded and contraction is off),
 * else in float (the table is then named "opencl-float").
 *
 * SPDX-License-Identifier: LGPL-2.1-or-later
 */
#define CL_TARGET_OPENCL_VERSION 120
#include <CL/cl.h>

#include "lspf-dsp-impl.h"
#include "lspf-dsp-pixel.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* The kernels.  Integer arithmetic as lspf-dsp-pixel.h and the measures
 * as lspf-dsp-measure.c (docs/kernels.md). */
static const char kernel_source[] =
    "#pragma OPENCL FP_CONTRACT OFF\n"
    "#ifdef LSPF_FP64\n"
    "#pragma OPENCL EXTENSION cl_khr_fp64 : enable\n"
    "typedef double real;\n"
    "#else\n"
    "typedef float real;\n"
    "#endif\n"
    "\n"
    "/* floor (x / 4096) without shifting a negative number */\n"
    "inline int floor_shift12 (int x) {\n"
    "  return x >= 0 ? x >> 12 : -((-x + 4095) >> 12);\n"
    "}\n"
    "inline int descale (int x) {\n"
    "  if (x < 0) return 0;\n"
    "  x >>= 20;\n"
    "  return x > 255 ? 255 : x;\n"
    "}\n"
    "\n"
    "/* format: 0..9 packed RGB (bpp, r, g, b offsets given), 10 4:2:0\n"
    " * planar (u, v plane and step given), 14 4:2:2 (y0, u, v offsets) */\n"
    "__kernel void bin_map (__global const uchar *p0,\n"
    "    __global const uchar *p1, __global const uchar *p2,\n"
    "    int s0, int s1, int s2, int kind, int bpp, int o0, int o1, int o2,\n"
    "    int cstep, int x0, int y0, int w, int h, int cy0,\n"
    "    int h_bins, int s_bins, int v_bins, int s_min, int v_min,\n"
    "    int yoff, int cy, int cvr, int cvg, int cug, int cub,\n"
    "    __global uchar *map) {\n"
    "  int i = get_global_id (0), j = get_global_id (1);\n"
    "  if (i >= w || j >= h) return;\n"
    "  int x = x0 + i, r, g, b;\n"
    "  __global const uchar *row = p0 + (size_t) j * s0;\n"
    "  if (kind == 0) {\n"
    "    __global const uchar *p = row + (size_t) x * bpp;\n"
    "    r = p[o0]; g = p[o1]; b = p[o2];\n"
    "  } else {\n"
    "    int Y, U, V;\n"
    "    if (kind == 1) {\n"
    "      int c = ((y0 + j) / 2 - cy0);\n"
    "      Y = row[x];\n"
    "      U = p1[(size_t) c * s1 + (x / 2) * cstep + o1];\n"
    "      V = p2[(size_t) c * s2 + (x / 2) * cstep + o2];\n"
    "    } else {\n"
    "      __global const uchar *m = row + (size_t) (x / 2) * 4;\n"
    "      Y = m[o0 + 2 * (x & 1)]; U = m[o1]; V = m[o2];\n"
    "    }\n"
    "    int yy = (Y > yoff ? Y - yoff : 0) * cy;\n"
    "    U -= 128; V -= 128;\n"
    "    r = descale (yy + cvr * V + (1 << 19));\n"
    "    g = descale (yy + cvg * V + cug * U + (1 << 19));\n"
    "    b = descale (yy + cub * U + (1 << 19));\n"
    "  }\n"
    "  int v = max (max (r, g), b), vmin = min (min (r, g), b);\n"
    "  int d = v - vmin, hh;\n"
    "  if (v == r) hh = g - b;\n"
    "  else if (v == g) hh = b - r + 2 * d;\n"
    "  else hh = r - g + 4 * d;\n"
    "  int hdiv = d == 0 ? 0 : (2 * (180 << 12) + 6 * d) / (12 * d);\n"
    "  int sdiv = v == 0 ? 0 : (2 * (255 << 12) + v) / (2 * v);\n"
    "  hh = floor_shift12 (hh * hdiv + 2048);\n"
    "  if (hh < 0) hh += 180;\n"
    "  int s = (d * sdiv + 2048) >> 12;\n"
    "  uchar bin;\n"
    "  if (s < s_min || v < v_min)\n"
    "    bin = (uchar) (h_bins * s_bins + v * v_bins / 256);\n"
    "  else\n"
    "    bin = (uchar) ((hh * h_bins / 180) * s_bins + s * s_bins / 256);\n"
    "  map[(size_t) j * w + i] = bin;\n"
    "}\n"
    "\n"
    "/* one work-group per box (map coordinates x0, y0, x1, y1) */\n"
    "__kernel void histograms (__global const uchar *map, int stride,\n"
    "    __global const int4 *boxes, int n_bins, __global uint *hists) {\n"
    "  __local uint h[256];\n"
    "  int k = get_group_id (0), l = get_local_id (0);\n"
    "  int ls = get_local_size (0);\n"
    "  int4 b = boxes[k];\n"
    "  for (int i = l; i < 256; i += ls) h[i] = 0;\n"
    "  barrier (CLK_LOCAL_MEM_FENCE);\n"
    "  int w = b.z - b.x, n = w * (b.w - b.y);\n"
    "  for (int p = l; p < n; p += ls) {\n"
    "    int y = b.y + p / w, x = b.x + p % w;\n"
    "    atomic_inc (&h[map[(size_t) y * stride + x]]);\n"
    "  }\n"
    "  barrier (CLK_LOCAL_MEM_FENCE);\n"
    "  for (int i = l; i < n_bins; i += ls)\n"
    "    hists[(size_t) k * n_bins + i] = h[i];\n"
    "}\n"
    "\n"
    "inline real clamp01 (real x) {\n"
    "  return x >= (real) 0 ? (x <= (real) 1 ? x : (real) 1) : (real) 0;\n"
    "}\n"
    "\n"
    "/* ref: p[256], sqrt_p[256], mean, dev_norm */\n"
    "__kernel void scores (int measure, int n_bins, __global const real *ref,\n"
    "    __global const uint *hists, __global const uint *totals, int n,\n"
    "    __global real *out) {\n"
    "  int k = get_global_id (0);\n"
    "  if (k >= n) return;\n"
    "  __global const uint *c = hists + (size_t) k * n_bins;\n"
    "  __global const real *p = ref, *sp = ref + 256;\n"
    "  real mean = ref[512], dev_norm = ref[513], total = (real) totals[k];\n"
    "  real res = 0;\n"
    "  if (totals[k] == 0) { out[k] = 0; return; }\n"
    "  if (measure == 0) {\n"
    "    real bc = 0;\n"
    "    for (int i = 0; i < n_bins; i++) bc += sp[i] * sqrt ((real) c[i]);\n"
    "    res = clamp01 (bc / sqrt (total));\n"
    "  } else if (measure == 1) {\n"
    "    real chi2 = 0;\n"
    "    for (int i = 0; i < n_bins; i++) {\n"
    "      real q = (real) c[i] / total, sum = p[i] + q;\n"
    "      if (sum > (real) 0) { real d = p[i] - q; chi2 += d * d / sum; }\n"
    "    }\n"
    "    res = clamp01 ((real) 1 - chi2 / (real) 2);\n"
    "  } else if (measure == 2) {\n"
    "    real num = 0, dev = 0;\n"
    "    for (int i = 0; i < n_bins; i++) {\n"
    "      real dq = (real) c[i] / total - mean;\n"
    "      num += (p[i] - mean) * dq;\n"
    "      dev += dq * dq;\n"
    "    }\n"
    "    if (dev_norm == (real) 0 || dev == (real) 0)\n"
    "      res = dev_norm == (real) 0 && dev == (real) 0 ? (real) 1 : (real) 0;\n"
    "    else\n"
    "      res = clamp01 (num / (dev_norm * sqrt (dev)));\n"
    "  } else if (measure == 3) {\n"
    "    real sum = 0;\n"
    "    for (int i = 0; i < n_bins; i++) {\n"
    "      real q = (real) c[i] / total;\n"
    "      sum += p[i] < q ? p[i] : q;\n"
    "    }\n"
    "    res = clamp01 (sum);\n"
    "  }\n"
    "  out[k] = res;\n"
    "}\n";

/* A device buffer that grows. */
typedef struct
{
  cl_mem mem;
  size_t size;
} Buf;

typedef struct
{
  cl_context ctx;
  cl_command_queue queue;
  cl_program program;
  cl_kernel k_bin, k_hist, k_scores;
  int fp64;
  size_t wg;                    /* work-group size for histograms */
  Buf planes[3], map, boxes, hists, totals, ref, scores;


  /* host scratch */
  cl_int *box_buf;
  size_t box_cap;
  void *score_buf;
  size_t score_cap;
} Ocl;

static int
buf_ensure (Ocl * o, Buf * b, size_t size, cl_mem_flags flags)
{
  cl_int err;

  if (size == 0)
    size = 1;
  if (b->mem && b->size >= size)
    return 0;
  if (b->mem)
    clReleaseMemObject (b->mem);
  /* grow by half again, so that slowly growing regions do not
   * reallocate every frame */
  size += size / 2;
  b->mem = clCreateBuffer (o->ctx, flags, size, NULL, &err);
  b->size = b->mem ? size : 0;
  return b->mem ? 0 : -1;
}

static void
buf_free (Buf * b)
{
  if (b->mem)
    clReleaseMemObject (b->mem);
  b->mem = NULL;
  b->size = 0;
}

/* The measures the kernel source's scores() has, LspfMeasure 0 to 3;
 * others are scored on the host. */
#define OCL_MEASURES 4

/* ---- device choice ---- */

typedef struct
{
  cl_platform_id platform;
  cl_device_id device;
} DevPick;

/* The device LSPF_OPENCL_DEVICE names (index over all platforms'
 * devices, or a substring of the device or platform name); unset: the
 * first GPU, else the first device.  0, or -1 with a reason. */
static int
pick_device (DevPick * pick, const char **why)
{
  cl_platform_id plats[16];
  cl_uint np = 0;
  int index = 0, want_index = -1, found = 0, found_gpu = 0;
  const char *want = getenv ("LSPF_OPENCL_DEVICE");
  char *end;

  if (want && !*want)
    want = NULL;
  if (want) {
    long v = strtol (want, &end, 10);
    if (*end == '\0')
      want_index = (int) v;
  }
  if (clGetPlatformIDs (16, plats, &np) != CL_SUCCESS || np == 0) {
    *why = "opencl: no OpenCL platform (ICD loader found none)";
    return -1;
  }
  for (cl_uint p = 0; p < np && p < 16; p++) {
    cl_device_id devs[16];
    cl_uint nd = 0;
    char pname[256] = "";

    clGetPlatformInfo (plats[p], CL_PLATFORM_NAME, sizeof (pname), pname,
        NULL);
    if (clGetDeviceIDs (plats[p], CL_DEVICE_TYPE_ALL, 16, devs, &nd)
        != CL_SUCCESS)
      continue;
    for (cl_uint d = 0; d < nd && d < 16; d++, index++) {
      char dname[256] = "";
      cl_device_type type = 0;
      int match;

      clGetDeviceInfo (devs[d], CL_DEVICE_NAME, sizeof (dname), dname, NULL);
      clGetDeviceInfo (devs[d], CL_DEVICE_TYPE, sizeof (type), &type, NULL);
      if (want)
        match = want_index >= 0 ? index == want_index
            : (strstr (dname, want) != NULL || strstr (pname, want) != NULL);
      else
        match = !found || (!found_gpu && (type & CL_DEVICE_TYPE_GPU));
      if (match && (want ? !found : 1)) {
        pick->platform = plats[p];
        pick->device = devs[d];
        found_gpu = found_gpu || (type & CL_DEVICE_TYPE_GPU);
        found = 1;
      }
    }
  }
  if (!found) {
    *why = want ? "opencl: no device matches LSPF_OPENCL_DEVICE"
        : "opencl: no OpenCL device";
    return -1;
  }
  return 0;
}

int
lspf_dsp_opencl_probe (const char **why)
{
  DevPick pick;

  return pick_device (&pick, why) == 0;
}

/* ---- kernels ---- */

static inline Ocl *
get (const LspfDspOps * ops)
{
  return (Ocl *) ops->priv;
}

typedef struct
{
  int bpp, r, g, b;
} Packed;

static const Packed packed[LSPF_FORMAT_I420] = {
  {3, 0, 1, 2}, {3, 2, 1, 0}, {4, 0, 1, 2}, {4, 2, 1, 0}, {4, 1, 2, 3},
  {4, 3, 2, 1}, {4, 0, 1, 2}, {4, 2, 1, 0}, {4, 1, 2, 3}, {4, 3, 2, 1}
};

/* Uploads rows [r0, r1) of a plane (whole rows, @row_bytes used of each)
 * into @b; the device sees them at stride @stride. */
static int
upload_rows (Ocl * o, Buf * b, const uint8_t * plane, int stride, int r0,
    int r1, size_t row_bytes)
{
  size_t bytes = (size_t) (r1 - r0 - 1) * stride + row_bytes;

  if (buf_ensure (o, b, bytes, CL_MEM_READ_ONLY) != 0)
    return -1;
  return clEnqueueWriteBuffer (o->queue, b->mem, CL_FALSE, 0, bytes,
      plane + (size_t) r0 * stride, 0, NULL, NULL) == CL_SUCCESS ? 0 : -1;
}

/* How the bin kernel reads a frame: kind 0 packed RGB (bpp, offsets of
 * R, G, B), 1 4:2:0 (chroma step, offsets of U and V in an interleaved
 * plane, first chroma row, planes), 2 4:2:2 (offsets of Y0, U, V). */
typedef struct
{
  cl_int kind, bpp, o0, o1, o2, cstep, cy0;
  int np;
} BinLayout;

static void
bin_layout (const LspfFrame * f, const LspfRect * r, BinLayout * l)
{
  memset (l, 0, sizeof (*l));
  l->cstep = 1;
  l->np = 1;
  if (f->format < LSPF_FORMAT_I420) {
    const Packed *pk = &packed[f->format];
    l->bpp = pk->bpp;
    l->o0 = pk->r;
    l->o1 = pk->g;
    l->o2 = pk->b;
  } else if (f->format == LSPF_FORMAT_YUY2 || f->format == LSPF_FORMAT_UYVY) {
    l->kind = 2;
    if (f->format == LSPF_FORMAT_YUY2) {
      l->o0 = 0;
      l->o1 = 1;
      l->o2 = 3;
    } else {
      l->o0 = 1;
      l->o1 = 0;
      l->o2 = 2;
    }
  } else {
    l->kind = 1;
    l->cy0 = r->y / 2;
    l->np = f->format <= LSPF_FORMAT_YV12 ? 3 : 2;
    if (f->format == LSPF_FORMAT_NV12 || f->format == LSPF_FORMAT_NV21) {
      l->cstep = 2;
      l->o1 = f->format == LSPF_FORMAT_NV12 ? 0 : 1;
      l->o2 = 1 - l->o1;
    }
  }
}

/* Uploads the rows of @f's planes that @r covers; @m1, @m2 and @s1, @s2
 * receive the U and V planes' buffers and strides.  0, or -1. */
static int
upload_planes (Ocl * o, const LspfFrame * f, const LspfRect * r,
    const BinLayout * l, cl_mem * m1, cl_mem * m2, cl_int * s1, cl_int * s2)
{
  /* only the rows the region covers travel; the device reads them at
   * the frame's strides, so columns need no repacking; the bytes of a row
   * the layout uses: the last row may be unpadded */
  size_t rb0 = l->kind == 0 ? (size_t) f->width * l->bpp : l->kind == 1 ?
      (size_t) f->width : 4 * (size_t) ((f->width + 1) / 2);
  int c1, cw;
  size_t rb1;

  if (upload_rows (o, &o->planes[0], f->planes[0], f->strides[0], r->y,
          r->y + r->height, rb0) != 0)
    return -1;
  *m1 = *m2 = o->planes[0].mem;
  *s1 = *s2 = 0;
  if (l->kind != 1)
    return 0;
  c1 = (r->y + r->height - 1) / 2 + 1;
  cw = (f->width + 1) / 2;
  rb1 = (size_t) cw * l->cstep;
  *s1 = f->strides[1];
  if (upload_rows (o, &o->planes[1], f->planes[1], *s1, l->cy0, c1, rb1) != 0)
    return -1;
  *m1 = *m2 = o->planes[1].mem;
  if (l->np != 3) {
    *s2 = *s1;
    return 0;
  }
  *s2 = f->strides[2];
  if (upload_rows (o, &o->planes[2], f->planes[2], *s2, l->cy0, c1, rb1) != 0)
    return -1;
  *m2 = o->planes[2].mem;
  if (f->format == LSPF_FORMAT_YV12) {
    cl_mem t = *m1;
    cl_int ts = *s1;
    *m1 = *m2;
    *m2 = t;
    *s1 = *s2;
    *s2 = ts;
  }
  return 0;
}

static void
ocl_bin_map (const LspfDspOps * ops, const LspfFrame * f,
    const LspfRect * r, const LspfBinning * bn, uint8_t * map,
    int map_stride)
{
  Ocl *o = get (ops);
  BinLayout l;
  cl_int s1, s2;
  cl_mem m1, m2;
  size_t gws[2];

  if (r->x < 0 || r->y < 0 || r->width < 1 || r->height < 1
      || r->x > f->width - r->width || r->y > f->height - r->height)
    return;

  bin_layout (f, r, &l);
  if (upload_planes (o, f, r, &l, &m1, &m2, &s1, &s2) != 0)
    return;
  if (buf_ensure (o, &o->map, (size_t) r->width * r->height,
          CL_MEM_READ_WRITE) != 0)
    return;

  {
    cl_kernel k = o->k_bin;
    const LspfYuvCoeffs *c = frame_coeffs (f);
    cl_int a[] = { f->strides[0], s1, s2, l.kind, l.bpp, l.o0, l.o1, l.o2,
      l.cstep, r->x, r->y, r->width, r->height, l.cy0, bn->h_bins,
      bn->s_bins, bn->v_bins, bn->s_min, bn->v_min, c->y_offset, c->cy,
      c->cvr, c->cvg, c->cug, c->cub
    };
    int i = 0;

    clSetKernelArg (k, i++, sizeof (cl_mem), &o->planes[0].mem);
    clSetKernelArg (k, i++, sizeof (cl_mem), &m1);
    clSetKernelArg (k, i++, sizeof (cl_mem), &m2);
    for (size_t j = 0; j < sizeof (a) / sizeof (a[0]); j++)
      clSetKernelArg (k, i++, sizeof (cl_int), &a[j]);
    clSetKernelArg (k, i++, sizeof (cl_mem), &o->map.mem);
  }
  gws[0] = ((size_t) r->width + 15) / 16 * 16;
  gws[1] = ((size_t) r->height + 3) / 4 * 4;
  if (clEnqueueNDRangeKernel (o->queue, o->k_bin, 2, NULL, gws, NULL, 0, NULL,
          NULL) != CL_SUCCESS)
    return;
  {
    size_t origin[3] = { 0, 0, 0 };
    size_t region[3] = { (size_t) r->width, (size_t) r->height, 1 };
    if (clEnqueueReadBufferRect (o->queue, o->map.mem, CL_TRUE, origin,
            origin, region, (size_t) r->width, 0, (size_t) map_stride, 0,
            map, 0, NULL, NULL) != CL_SUCCESS)
      return;
  }
}

static void
ocl_histograms (const LspfDspOps * ops, const uint8_t * map, int stride,
    const LspfRect * region, const LspfRect * boxes, int n, int n_bins,
    uint32_t * hists, uint32_t * totals)
{
  Ocl *o = get (ops);
  cl_int dev_stride = stride, nb = n_bins;
  long long rx1 = (long long) region->x + region->width;
  long long ry1 = (long long) region->y + region->height;
  int m = 0;

  if (n_bins < 1 || n < 1)
    return;
  if ((size_t) n * 4 > o->box_cap) {
    free (o->box_buf);
    o->box_cap = (size_t) n * 4;
    o->box_buf = malloc (o->box_cap * sizeof (cl_int));
  }
  /* clip on the host: the device sees boxes in map coordinates, empty
   * ones as 0x0 (their group writes zeros) */
  for (int k = 0; k < n; k++) {
    const LspfRect *b = &boxes[k];
    long long x0 = b->x, y0 = b->y, x1 = x0 + b->width, y1 = y0 + b->height;
    cl_int *d = o->box_buf + 4 * k;

    if (x0 < region->x)
      x0 = region->x;
    if (y0 < region->y)
      y0 = region->y;
    if (x1 > rx1)
      x1 = rx1;
    if (y1 > ry1)
      y1 = ry1;
    if (b->width <= 0 || b->height <= 0 || x1 <= x0 || y1 <= y0) {
      d[0] = d[1] = d[2] = d[3] = 0;
      totals[k] = 0;
    } else {
      d[0] = (cl_int) (x0 - region->x);
      d[1] = (cl_int) (y0 - region->y);
      d[2] = (cl_int) (x1 - region->x);
      d[3] = (cl_int) (y1 - region->y);
      totals[k] = (uint32_t) ((x1 - x0) * (y1 - y0));
      m++;
    }
  }
  if (m == 0) {
    memset (hists, 0, (size_t) n * n_bins * sizeof (uint32_t));
    return;
  }

  /* the map travels with every call: the caller may have changed it
   * since bin_map, so the device copy is not trusted (a region of
   * 200x240 is 48 KB) */
  {
    size_t bytes = (size_t) stride * (region->height - 1) + region->width;
    if (buf_ensure (o, &o->map, bytes, CL_MEM_READ_WRITE) != 0
        || clEnqueueWriteBuffer (o->queue, o->map.mem, CL_FALSE, 0, bytes,
            map, 0, NULL, NULL) != CL_SUCCESS)
      return;
  }
  if (buf_ensure (o, &o->boxes, (size_t) n * 4 * sizeof (cl_int),
          CL_MEM_READ_ONLY) != 0
      || buf_ensure (o, &o->hists, (size_t) n * n_bins * sizeof (cl_uint),
          CL_MEM_WRITE_ONLY) != 0)
    return;
  clEnqueueWriteBuffer (o->queue, o->boxes.mem, CL_FALSE, 0,
      (size_t) n * 4 * sizeof (cl_int), o->box_buf, 0, NULL, NULL);
  clSetKernelArg (o->k_hist, 0, sizeof (cl_mem), &o->map.mem);
  clSetKernelArg (o->k_hist, 1, sizeof (cl_int), &dev_stride);
  clSetKernelArg (o->k_hist, 2, sizeof (cl_mem), &o->boxes.mem);
  clSetKernelArg (o->k_hist, 3, sizeof (cl_int), &nb);
  clSetKernelArg (o->k_hist, 4, sizeof (cl_mem), &o->hists.mem);
  {
    size_t gws = (size_t) n * o->wg, lws = o->wg;
    if (clEnqueueNDRangeKernel (o->queue, o->k_hist, 1, NULL, &gws, &lws, 0,
            NULL, NULL) != CL_SUCCESS)
      return;
  }
  clEnqueueReadBuffer (o->queue, o->hists.mem, CL_TRUE, 0,
      (size_t) n * n_bins * sizeof (cl_uint), hists, 0, NULL, NULL);
}

static void
ocl_scores (const LspfDspOps * ops, LspfMeasure measure,
    const LspfRefHist * ref, const uint32_t * hists, const uint32_t * totals,
    int n, double *scores)
{
  Ocl *o = get (ops);
  size_t rs = o->fp64 ? sizeof (double) : sizeof (float);
  size_t nh = (size_t) n * ref->n_bins;
  cl_int m = measure, nb = ref->n_bins, nn = n;
  union
  {
    double d[514];
    float f[514];
  } rb;

  if (n < 1)
    return;
  if (nb < 1 || measure < 0 || measure >= LSPF_MEASURE_COUNT) {
    for (int k = 0; k < n; k++)
      scores[k] = 0.0;
    return;
  }
  if (measure >= OCL_MEASURES) {
    /* A measure the kernel source does not have yet: its C form. */
    for (int k = 0; k < n; k++)
      scores[k] = lspf_measure_score (measure, ref, hists + (size_t) k * nb,
          totals[k]);
    return;
  }
  for (int i = 0; i < 256; i++) {
    if (o->fp64) {
      rb.d[i] = ref->p[i];
      rb.d[256 + i] = ref->sqrt_p[i];
    } else {
      rb.f[i] = (float) ref->p[i];
      rb.f[256 + i] = (float) ref->sqrt_p[i];
    }
  }
  if (o->fp64) {
    rb.d[512] = ref->mean;
    rb.d[513] = ref->dev_norm;
  } else {
    rb.f[512] = (float) ref->mean;
    rb.f[513] = (float) ref->dev_norm;
  }
  if (buf_ensure (o, &o->ref, 514 * rs, CL_MEM_READ_ONLY) != 0
      || buf_ensure (o, &o->hists, nh * sizeof (cl_uint), CL_MEM_READ_WRITE)
      != 0 || buf_ensure (o, &o->totals, (size_t) n * sizeof (cl_uint),
          CL_MEM_READ_ONLY) != 0
      || buf_ensure (o, &o->scores, (size_t) n * rs, CL_MEM_WRITE_ONLY) != 0)
    return;
  if ((size_t) n * rs > o->score_cap) {
    free (o->score_buf);
    o->score_cap = (size_t) n * rs;
    o->score_buf = malloc (o->score_cap);
  }
  clEnqueueWriteBuffer (o->queue, o->ref.mem, CL_FALSE, 0, 514 * rs, &rb, 0,
      NULL, NULL);
  clEnqueueWriteBuffer (o->queue, o->hists.mem, CL_FALSE, 0,
      nh * sizeof (cl_uint), hists, 0, NULL, NULL);
  clEnqueueWriteBuffer (o->queue, o->totals.mem, CL_FALSE, 0,
      (size_t) n * sizeof (cl_uint), totals, 0, NULL, NULL);
  clSetKernelArg (o->k_scores, 0, sizeof (cl_int), &m);
  clSetKernelArg (o->k_scores, 1, sizeof (cl_int), &nb);
  clSetKernelArg (o->k_scores, 2, sizeof (cl_mem), &o->ref.mem);
  clSetKernelArg (o->k_scores, 3, sizeof (cl_mem), &o->hists.mem);
  clSetKernelArg (o->k_scores, 4, sizeof (cl_mem), &o->totals.mem);
  clSetKernelArg (o->k_scores, 5, sizeof (cl_int), &nn);
  clSetKernelArg (o->k_scores, 6, sizeof (cl_mem), &o->scores.mem);
  {
    size_t gws = ((size_t) n + 63) / 64 * 64;
    if (clEnqueueNDRangeKernel (o->queue, o->k_scores, 1, NULL, &gws, NULL,
            0, NULL, NULL) != CL_SUCCESS)
      return;
  }
  clEnqueueReadBuffer (o->queue, o->scores.mem, CL_TRUE, 0, (size_t) n * rs,
      o->score_buf, 0, NULL, NULL);
  for (int k = 0; k < n; k++)
    scores[k] = o->fp64 ? ((double *) o->score_buf)[k]
        : (double) ((float *) o->score_buf)[k];
}

/* ---- life cycle ---- */

static void
ocl_release (Ocl * o)
{
  Buf *bufs[] = { &o->planes[0], &o->planes[1], &o->planes[2], &o->map,
    &o->boxes, &o->hists, &o->totals, &o->ref, &o->scores
  };

  for (size_t i = 0; i < sizeof (bufs) / sizeof (bufs[0]); i++)
    buf_free (bufs[i]);
  if (o->k_bin)
    clReleaseKernel (o->k_bin);
  if (o->k_hist)
    clReleaseKernel (o->k_hist);
  if (o->k_scores)
    clReleaseKernel (o->k_scores);
  if (o->program)
    clReleaseProgram (o->program);
  if (o->queue)
    clReleaseCommandQueue (o->queue);
  if (o->ctx)
    clReleaseContext (o->ctx);
  free (o->box_buf);
  free (o->score_buf);
  free (o);
}

int
lspf_dsp_opencl_init (LspfDspOps * ops, const char **why)
{
  DevPick pick;
  Ocl *o;
  cl_int err;
  const char *src = kernel_source;
  char ext[4096] = "";
  size_t max_wg = 64;

  if (pick_device (&pick, why) != 0)
    return -1;
  o = calloc (1, sizeof (Ocl));
  if (!o) {
    *why = "opencl: out of memory";
    return -1;
  }
  o->ctx = clCreateContext (NULL, 1, &pick.device, NULL, NULL, &err);
  if (!o->ctx) {
    *why = "opencl: cannot create a context";
    goto fail;
  }
  o->queue = clCreateCommandQueue (o->ctx, pick.device, 0, &err);
  if (!o->queue) {
    *why = "opencl: cannot create a command queue";
    goto fail;
  }
  clGetDeviceInfo (pick.device, CL_DEVICE_EXTENSIONS, sizeof (ext) - 1, ext,
      NULL);
  o->fp64 = strstr (ext, "cl_khr_fp64") != NULL;
  o->program = clCreateProgramWithSource (o->ctx, 1, &src, NULL, &err);
  if (!o->program || clBuildProgram (o->program, 1, &pick.device,
          o->fp64 ? "-cl-std=CL1.2 -DLSPF_FP64" : "-cl-std=CL1.2", NULL,
          NULL) != CL_SUCCESS) {
    *why = "opencl: the kernels do not build for this device";
    goto fail;
  }
  o->k_bin = clCreateKernel (o->program, "bin_map", &err);
  o->k_hist = clCreateKernel (o->program, "histograms", &err);
  o->k_scores = clCreateKernel (o->program, "scores", &err);
  if (!o->k_bin || !o->k_hist || !o->k_scores) {
    *why = "opencl: cannot create the kernels";
    goto fail;
  }
  clGetKernelWorkGroupInfo (o->k_hist, pick.device,
      CL_KERNEL_WORK_GROUP_SIZE, sizeof (max_wg), &max_wg, NULL);
  o->wg = max_wg < 64 ? max_wg : 64;

  ops->name = o->fp64 ? "opencl" : "opencl-float";
  ops->bin_map = ocl_bin_map;
  ops->histograms = ocl_histograms;
  ops->scores = ocl_scores;
  ops->priv = o;
  return 0;

fail:
  ocl_release (o);
  return -1;
}

void
lspf_dsp_opencl_fini (LspfDspOps * ops)
{
  if (ops->priv)
    ocl_release (get (ops));
  ops->priv = NULL;
}
