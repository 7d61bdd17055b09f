/* gst-lspf: the tracker on a fixed run of frames, for counting the
 * instructions one frame costs (docs/benchmarks.md, "Per-frame cost on
 * ARM").
 *
 * Usage: frame-cost --raw FILE --size WxH --box x,y,w,h [--frames N]
 *                   [--path none|simd] [--paper] [--rgb] [--set KEY=VALUE]...
 *   FILE holds raw I420 frames as GStreamer lays them out (rows padded
 *   to 4 bytes), e.g. from
 *     gst-launch-1.0 filesrc location=david.mpg ! decodebin ! videoconvert
 *       ! video/x-raw,format=I420 ! filesink location=david.i420
 *   The whole file is read whatever N is; the box is selected in frame 0
 *   and lspf_tracker_update runs on frames 1..N with the kernels of the
 *   path (default simd), the defaults or, with --paper, the paper's
 *   tracker (LSPF_PAPER_SETTINGS: 1x1 colour only, no filters); 250
 *   particles.  Each --set then sets a property (sample-rows=0).  With
 *   --rgb every frame is converted first to packed RGB (lspf_yuv_to_rgb,
 *   the whole file whatever N is), which the tracker then reads.  Two
 *   runs that differ only in N
 *   differ only by N2 - N1 updates: (count(N2) - count(N1)) / (N2 - N1)
 *   is the cost of one frame under any instruction counter (valgrind,
 *   qemu), without GStreamer or decoding in the count.
 *
 * SPDX-License-Identifier: LGPL-2.1-or-later
 */
#include "lspf.h"
#include "lspf-dsp.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define ROUND4(x) (((x) + 3) & ~3)

int
main (int argc, char **argv)
{
  const char *raw = NULL, *path_name = "simd";
  int w = 0, h = 0, frames = 20, paper = 0, rgb = 0, p, n_frames;
  int stride_y, stride_c, ch;
  size_t frame_bytes, size, cap = 0;
  uint8_t *data = NULL, *rgb_data = NULL;
  FILE *fp;
  LspfRect box = { 0, 0, 0, 0 };
  LspfConfig cfg;
  LspfDspOps *ops;
  LspfDspPath got;
  LspfTracker *tr;
  LspfResult res;
  const char *why = NULL, *sets[32];
  int n_sets = 0;
  long evals = 0;

  for (int i = 1; i < argc; i++) {
    if (!strcmp (argv[i], "--raw") && i + 1 < argc)
      raw = argv[++i];
    else if (!strcmp (argv[i], "--size") && i + 1 < argc)
      sscanf (argv[++i], "%dx%d", &w, &h);
    else if (!strcmp (argv[i], "--box") && i + 1 < argc)
      sscanf (argv[++i], "%d,%d,%d,%d", &box.x, &box.y, &box.width,
          &box.height);
    else if (!strcmp (argv[i], "--frames") && i + 1 < argc)
      frames = atoi (argv[++i]);
    else if (!strcmp (argv[i], "--path") && i + 1 < argc)
      path_name = argv[++i];
    else if (!strcmp (argv[i], "--paper"))
      paper = 1;
    else if (!strcmp (argv[i], "--rgb"))
      rgb = 1;
    else if (!strcmp (argv[i], "--set") && i + 1 < argc && n_sets < 32)
      sets[n_sets++] = argv[++i];
    else
      raw = NULL, w = 0, i = argc;
  }
  if (!raw || w <= 0 || h <= 0 || box.width <= 0 || box.height <= 0) {
    fprintf (stderr, "usage: %s --raw FILE --size WxH --box x,y,w,h "
        "[--frames N] [--path none|simd] [--paper] [--rgb] "
        "[--set KEY=VALUE]...\n",
        argv[0]);
    return 2;
  }
  p = lspf_dsp_path_from_name (path_name);
  if (p < 0 || p == LSPF_DSP_PATH_AUTO) {
    fprintf (stderr, "unknown path %s\n", path_name);
    return 2;
  }

  stride_y = ROUND4 (w);
  stride_c = ROUND4 ((w + 1) / 2);
  ch = (h + 1) / 2;
  frame_bytes = (size_t) stride_y * h + 2 * (size_t) stride_c * ch;
  fp = fopen (raw, "rb");
  if (!fp) {
    perror (raw);
    return 1;
  }
  size = 0;
  for (;;) {
    size_t got_bytes;
    if (size + frame_bytes > cap) {
      cap = cap ? 2 * cap : 64 * frame_bytes;
      data = realloc (data, cap);
    }
    got_bytes = fread (data + size, 1, cap - size, fp);
    if (got_bytes == 0)
      break;
    size += got_bytes;
  }
  fclose (fp);
  n_frames = (int) (size / frame_bytes);
  if (frames < 0 || frames >= n_frames) {
    fprintf (stderr, "--frames must be below the %d frames in %s\n",
        n_frames, raw);
    return 2;
  }
  if (rgb) {
    rgb_data = malloc ((size_t) n_frames * w * h * 3);
    if (!rgb_data) {
      fprintf (stderr, "out of memory\n");
      return 1;
    }
    for (int i = 0; i < n_frames; i++) {
      const uint8_t *base = data + (size_t) i * frame_bytes;
      const uint8_t *u = base + (size_t) stride_y * h;
      const uint8_t *v = u + (size_t) stride_c * ch;
      uint8_t *o = rgb_data + (size_t) i * w * h * 3;

      for (int y = 0; y < h; y++)
        for (int x = 0; x < w; x++, o += 3)
          lspf_yuv_to_rgb (base[(size_t) y * stride_y + x],
              u[(size_t) (y / 2) * stride_c + x / 2],
              v[(size_t) (y / 2) * stride_c + x / 2], o, o + 1, o + 2);
    }
  }
  ops = lspf_dsp_new ((LspfDspPath) p, &got, &why);
  if (!ops || got != (LspfDspPath) p) {
    fprintf (stderr, "path %s is not available: %s\n", path_name,
        why ? why : "?");
    return 77;
  }

  if (paper)
    lspf_config_paper (&cfg);
  else
    lspf_config_init (&cfg);
  for (int i = 0; i < n_sets; i++)
    if (lspf_config_apply (&cfg, sets[i], &why) != LSPF_OK) {
      fprintf (stderr, "bad --set %s: %s\n", sets[i], why ? why : "?");
      return 2;
    }
  tr = lspf_tracker_new (&cfg, ops);
  if (!tr) {
    fprintf (stderr, "the settings are not valid\n");
    return 2;
  }
  for (int i = 0; i <= frames; i++) {
    const uint8_t *base = data + (size_t) i * frame_bytes;
    LspfFrame f;

    memset (&f, 0, sizeof (f));
    f.width = w;
    f.height = h;
    if (rgb) {
      f.format = LSPF_FORMAT_RGB;
      f.planes[0] = rgb_data + (size_t) i * w * h * 3;
      f.strides[0] = 3 * w;
    } else {
      f.format = LSPF_FORMAT_I420;
      f.planes[0] = base;
      f.planes[1] = base + (size_t) stride_y * h;
      f.planes[2] = f.planes[1] + (size_t) stride_c * ch;
      f.strides[0] = stride_y;
      f.strides[1] = f.strides[2] = stride_c;
    }
    if (i == 0) {
      lspf_tracker_set_target (tr, &f, &box, &res);
    } else {
      lspf_tracker_update (tr, &f, &res);
      evals += res.evaluations;
    }
  }
  printf ("%dx%d, path %s, %s model: %d frames tracked, %.1f histograms "
      "per frame, last box %d,%d %dx%d\n", w, h, path_name,
      paper ? "paper's" : "default", frames,
      frames ? (double) evals / frames : 0.0, res.box.x, res.box.y,
      res.box.width, res.box.height);
  lspf_tracker_free (tr);
  lspf_dsp_free (ops);
  free (data);
  free (rgb_data);
  return 0;
}
