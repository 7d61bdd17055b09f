/* lspf-core-eval: the tracking core on real sequences, without GStreamer
 *
 * For quick parameter sweeps: decodes each sequence with OpenCV, runs the
 * core from the first ground-truth box and prints the OTB success AUC,
 * precision at 20 px and the lost statistics.  The official evaluation,
 * through real pipelines and against the peers, is tools/lspf-eval.py.
 *
 *   lspf-core-eval [key=value ...] SEQUENCE_DIR ...
 *   lspf-core-eval --help
 *
 * Keys: every tracker parameter under its lspftracker property name
 * (num-particles=500 distance=chi-square edge-weight=0; --help lists them
 * from the core's table, with ranges and defaults), the short names of
 * older versions (particles, measure, sigma, ...: see aliases below), and
 * frames=N, verbose=1, upscale=F (frames and boxes resized by this factor:
 * a bigger target in a bigger frame), every=K (frames 0, K, 2K, ... only,
 * their ground truth likewise: K times the motion between frames, as at a
 * K times lower frame rate; frames=N counts the frames read), grey=1
 * (frames without colour: each pixel its luma in all three channels),
 * dim=F (a darker scene: every channel of every pixel times F, 0 < F <= 1;
 * the colours of a dim scene, as in david's first frames, tell a target
 * less well from its surroundings),
 * zoom=F (a camera zooming in steadily about the frame's centre, by F
 * over the sequence, frame and ground truth alike: the target's size
 * changes F times; F < 1 zooms out, the borders repeated), i420=1 (the
 * frames reach the core as I420, as from a camera or a decoder: each 2 x 2
 * block's chroma the mean of its pixels', as videoconvert makes it; an odd
 * last column or row repeated to make the size even; i420=2 keeps each
 * block's top-left chroma instead, as cvtColor's BGR -> I420 does),
 * dsp=none|simd|opencl|auto (kernels; default none), dump=1 (instead of
 * the table, every frame's state, box, confidence, score, spread and
 * contrast at full precision, for byte-for-byte comparisons of two
 * builds; dump=2 adds the colour confidence and the judge's PSR, cc= and
 * psr=; dump=3 adds each update's wall time, ms=, and the process's CPU
 * time over it, cpu= (ms; on a shared machine the steadier one), for
 * timings: such lines differ from run to run), paper=1 (the paper's tracker,
 * LSPF_PAPER_SETTINGS; the keys after it change it).
 *
 * SPDX-License-Identifier: LGPL-2.1-or-later
 */
#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>
#include <sys/stat.h>
#include <time.h>

#include "lspf.h"

struct Box
{
  double x, y, w, h;
  bool present;
};

static bool
exists (const std::string & p)
{
  struct stat st;
  return stat (p.c_str (), &st) == 0;
}

/* One line of numbers separated by commas, tabs or spaces. */
static std::vector < double >
parse_line (std::string line)
{
  std::vector < double >v;
  for (char &c:line)
    if (c == ',' || c == '\t' || c == '\r')
      c = ' ';
  std::istringstream is (line);
  std::string tok;
  while (is >> tok)
    v.push_back (tok == "NaN" || tok == "nan" ? NAN : atof (tok.c_str ()));
  return v;
}

static std::vector < Box >
read_gt (const std::string & path, bool corners)
{
  std::vector < Box > gt;
  std::ifstream f (path);
  std::string line;
  while (std::getline (f, line)) {
    std::vector < double >v = parse_line (line);
    Box b = { 0, 0, 0, 0, false };
    if (v.size () == 4 && !std::isnan (v[0])) {
      b.present = true;
      if (corners)
        b = { v[0], v[1], v[2] - v[0], v[3] - v[1], true };
      else
        b = { v[0], v[1], v[2], v[3], true };
    } else if (v.size () == 8) {
      double x0 = v[0], x1 = v[0], y0 = v[1], y1 = v[1];
      for (int i = 0; i < 8; i += 2) {
        x0 = std::min (x0, v[i]);
        x1 = std::max (x1, v[i]);
        y0 = std::min (y0, v[i + 1]);
        y1 = std::max (y1, v[i + 1]);
      }
      b = { x0, y0, x1 - x0, y1 - y0, true };
    } else if (v.empty ()) {
      continue;
    }
    if (b.present && (b.w <= 0 || b.h <= 0))
      b.present = false;
    gt.push_back (b);
  }
  return gt;
}

/* Frames and ground truth of an OTB, VOT or TLD folder. */
static bool
load (const std::string & dir, std::vector < cv::Mat > &frames,
    std::vector < Box > &gt, int max_frames)
{
  std::string name = dir.substr (dir.find_last_of ('/') + 1);
  if (exists (dir + "/gt.txt")) {
    gt = read_gt (dir + "/gt.txt", true);
    cv::VideoCapture cap (dir + "/" + name + ".mpg");
    cv::Mat m;
    while ((int) frames.size () < max_frames && cap.read (m))
      frames.push_back (m.clone ());
  } else {
    const char *sub = exists (dir + "/img") ? "img" : "color";
    const char *fmt = sub[0] == 'i' ? "%s/%s/%04d.jpg" : "%s/%s/%08d.jpg";
    gt = read_gt (dir + (sub[0] == 'i' ? "/groundtruth_rect.txt" :
            "/groundtruth.txt"), false);
    for (int i = 1; (int) frames.size () < max_frames; i++) {
      char p[4096];
      snprintf (p, sizeof (p), fmt, dir.c_str (), sub, i);
      if (!exists (p))
        break;
      frames.push_back (cv::imread (p, cv::IMREAD_COLOR));
    }
  }
  return !frames.empty () && !gt.empty ();
}

static double
iou (const LspfRect & a, const Box & b)
{
  double x0 = std::max ((double) a.x, b.x), y0 = std::max ((double) a.y, b.y);
  double x1 = std::min ((double) a.x + a.width, b.x + b.w);
  double y1 = std::min ((double) a.y + a.height, b.y + b.h);
  double in = std::max (0.0, x1 - x0) * std::max (0.0, y1 - y0);
  double un = (double) a.width * a.height + b.w * b.h - in;
  return un > 0 ? in / un : 0;
}

/* The short keys of earlier versions, still read. */
static const struct
{
  const char *key, *name;
} aliases[] = {
  {"particles", "num-particles"}, {"measure", "distance"},
  {"sigma", "spread"}, {"velocity", "velocity-gain"},
  {"sigma_scale", "scale-spread"}, {"ls", "local-search"},
  {"step", "search-step"}, {"iters", "search-max-iterations"},
  {"lambda", "likelihood-lambda"}, {"lost", "lost-threshold"},
  {"reacquire", "reacquire-threshold"}, {"update", "model-update"},
  {"hbins", "h-bins"}, {"sbins", "s-bins"}, {"vbins", "v-bins"},
  {"smin", "s-min"}, {"vmin", "v-min"}, {"gx", "grid-cols"},
  {"gy", "grid-rows"}, {"gw", "edge-weight"}, {"gbins", "edge-bins"},
  {"gmin", "edge-min"}, {"lostspread", "lost-spread"},
  {"bgw", "background-weight"}, {"bglevel", "background-level"},
  {"dis", "distractors"},
};

static const LspfParam *
find_param (const std::string & key)
{
  for (const auto & a:aliases)
    if (key == a.key)
      return lspf_config_find_param (a.name);
  return lspf_config_find_param (key.c_str ());
}

/* The sequence under changed conditions (the keys every, grey, dim, zoom
 * and upscale of the header), frames and ground truth alike. */
static void
change_conditions (std::vector < cv::Mat > &frames, std::vector < Box > &gt,
    int every, int grey, double dim, double zoom, double upscale)
{
  size_t n;

  if (every > 1) {
    /* Frames 0, K, 2K, ...: the sequence at a K times lower rate. */
    size_t k = 0;
    for (size_t i = 0; i < frames.size () && i < gt.size (); i += every) {
      frames[k] = frames[i];
      gt[k++] = gt[i];
    }
    frames.resize (k);
    gt.resize (k);
  }
  if (grey) {
    /* No colour: the luma (BT.601, as videobalance saturation=0 keeps
     * it) in all three channels. */
    for (cv::Mat & m:frames) {
      cv::Mat g;
      cv::cvtColor (m, g, cv::COLOR_BGR2GRAY);
      cv::cvtColor (g, m, cv::COLOR_GRAY2BGR);
    }
  }
  if (dim != 1.0)
    for (cv::Mat & m:frames)
      m.convertTo (m, -1, dim, 0.0);    /* rounded, saturated */
  n = std::min (frames.size (), gt.size ());
  if (zoom != 1.0 && n > 1) {
    /* Frame i magnified by zoom^(i / (n - 1)) about the centre. */
    for (size_t i = 0; i < n; i++) {
      double z = std::pow (zoom, (double) i / (double) (n - 1));
      double cx = frames[i].cols * 0.5, cy = frames[i].rows * 0.5;
      cv::Mat a = (cv::Mat_ < double >(2, 3) << z, 0, (1 - z) * cx, 0, z,
          (1 - z) * cy);
      cv::Mat out;
      cv::warpAffine (frames[i], out, a, frames[i].size (),
          cv::INTER_LINEAR, cv::BORDER_REPLICATE);
      frames[i] = out;
      Box & b = gt[i];
      b = { z * b.x + (1 - z) * cx, z * b.y + (1 - z) * cy, z * b.w,
        z * b.h, b.present };
    }
  }
  if (upscale > 0.0 && upscale != 1.0) {
    for (cv::Mat & m:frames)
      cv::resize (m, m, cv::Size (), upscale, upscale, cv::INTER_LINEAR);
    for (Box & b:gt)
      b = { b.x * upscale, b.y * upscale, b.w * upscale, b.h * upscale,
        b.present };
  }
}

/* Each frame as packed I420 (a Mat of 3/2 its rows), its size made even
 * by repeating the last column or row, which no box of the ground truth
 * reaches past.  way 1 gives each 2 x 2 block the mean of its pixels'
 * chroma, as GStreamer's videoconvert and most encoders do; way 2 keeps
 * its top-left pixel's, as cvtColor's BGR -> I420 does (aliasing small,
 * sharp colours).  Both use cvtColor's BT.601 coefficients. */
static void
to_i420 (std::vector < cv::Mat > &frames, int way)
{
  for (cv::Mat & m:frames) {
    cv::Mat even, yuv;
    cv::copyMakeBorder (m, even, 0, m.rows & 1, 0, m.cols & 1,
        cv::BORDER_REPLICATE);
    cv::cvtColor (even, yuv, cv::COLOR_BGR2YUV_I420);
    if (way == 1) {
      /* Every pixel's own chroma: each pixel doubled, so each 2 x 2
       * block's top-left is that pixel; then each block's mean. */
      cv::Mat big, full;
      cv::resize (even, big, cv::Size (), 2, 2, cv::INTER_NEAREST);
      cv::cvtColor (big, full, cv::COLOR_BGR2YUV_I420);
      int w = even.cols, h = even.rows;
      for (int p = 0; p < 2; p++) {
        size_t at = (size_t) w * h + (size_t) p * (w / 2) * (h / 2);
        size_t big_at = (size_t) 4 * w * h + (size_t) p * w * h;
        cv::Mat plane (h, w, CV_8UC1, full.data + big_at);
        cv::Mat half (h / 2, w / 2, CV_8UC1, yuv.data + at);
        cv::resize (plane, half, half.size (), 0, 0, cv::INTER_AREA);
      }
    }
    m = yuv;
  }
}

static void
print_help (void)
{
  int n;
  const LspfParam *p = lspf_config_params (&n);

  printf ("lspf-core-eval [key=value ...] SEQUENCE_DIR ...\n\n"
      "  frames=N  verbose=1  upscale=F  every=K  grey=1  dim=F  zoom=F\n"
      "  i420=1|2 (1: chroma averaged per 2x2, 2: top-left, as cvtColor)\n"
      "  dsp=none|simd|opencl|auto  dump=1|2|3\n"
      "  paper=1 (the paper's tracker, " LSPF_PAPER_SETTINGS ";\n"
      "    the keys after it change it)\n"
      "\nTracker parameters (lspftracker's properties):\n");
  for (int i = 0; i < n; i++) {
    std::string range;
    char b[128];

    if (p[i].type == LSPF_PARAM_ENUM) {
      for (int k = 0; p[i].names[k].nick; k++)
        range += std::string (k ? "|" : "") + p[i].names[k].nick;
      snprintf (b, sizeof (b), " (default %s)",
          p[i].names[(int) p[i].def].nick);
    } else if (p[i].type == LSPF_PARAM_BOOLEAN) {
      range = "true|false";
      snprintf (b, sizeof (b), " (default %s)", p[i].def ? "true" : "false");
    } else if (p[i].type == LSPF_PARAM_UINT64) {
      range = "0..2^64-1";
      snprintf (b, sizeof (b), " (default %.0f)", p[i].def);
    } else {
      snprintf (b, sizeof (b), "%g..%g", p[i].min, p[i].max);
      range = b;
      snprintf (b, sizeof (b), " (default %g)", p[i].def);
    }
    printf ("  %s=%s%s\n      %s\n", p[i].name, range.c_str (), b,
        p[i].blurb);
  }
  printf ("\nOlder short keys:");
  for (const auto & a:aliases)
    printf (" %s=%s", a.key, a.name);
  printf ("\n");
}

/* The CPU time this process has used, in ms. */
static double
process_cpu_ms ()
{
  struct timespec ts;

  if (clock_gettime (CLOCK_PROCESS_CPUTIME_ID, &ts) != 0)
    return 0.0;
  return ts.tv_sec * 1e3 + ts.tv_nsec / 1e6;
}

/* dump=2 adds the confidence's parts (the line of dump=1 unchanged
 * before them, so that dumps of builds before them still compare);
 * dump=3 adds the update's wall and CPU times, @ms and @cpu_ms. */
static void
dump_result (const std::string & seq, size_t i, const LspfResult & r,
    int dump, double ms = -1.0, double cpu_ms = -1.0)
{
  printf ("%s %zu %d %d,%d %dx%d c=%.17g s=%.17g sp=%.17g ct=%.17g "
      "xy=%.17g,%.17g sc=%.17g it=%d ev=%d g=%d", seq.c_str (), i,
      r.state, r.box.x, r.box.y, r.box.width, r.box.height, r.confidence,
      r.score, r.spread, r.contrast, r.cx, r.cy, r.scale, r.iterations,
      r.evaluations, r.global);
  if (dump > 1)
    printf (" cc=%.17g psr=%.17g", r.colour_confidence, r.judge_psr);
  if (dump > 2)
    printf (" ms=%.4f cpu=%.4f", ms, cpu_ms);
  printf ("\n");
}

int
main (int argc, char **argv)
{
  LspfConfig cfg;
  int max_frames = 1 << 30, verbose = 0, dump = 0, every = 1, grey = 0;
  int i420 = 0;
  LspfDspPath dsp_path = LSPF_DSP_PATH_NONE;
  double upscale = 1.0, zoom = 1.0, dim = 1.0;
  std::vector < std::string > dirs;
  double sum_auc = 0, sum_p20 = 0;
  long absent = 0, absent_lost = 0, present = 0, present_lost = 0;
  long on = 0, on_lost = 0, off = 0, off_tracking = 0;

  lspf_config_init (&cfg);
  for (int i = 1; i < argc; i++) {
    if (!strcmp (argv[i], "--help") || !strcmp (argv[i], "-h")) {
      print_help ();
      return 0;
    }
    const char *eq = strchr (argv[i], '=');
    if (!eq) {
      dirs.push_back (argv[i]);
      continue;
    }
    std::string k (argv[i], eq - argv[i]);
    double v = atof (eq + 1);
    const LspfParam *prm = find_param (k);
    if (prm) {
      if (lspf_config_set (&cfg, prm, eq + 1) != LSPF_OK) {
        fprintf (stderr, "bad value %s for %s\n", eq + 1, prm->name);
        return 2;
      }
    } else if (k == "frames") max_frames = (int) v;
    else if (k == "verbose") verbose = (int) v;
    else if (k == "upscale") upscale = v;
    else if (k == "dump") dump = (int) v;
    else if (k == "grey") grey = (int) v;
    else if (k == "i420") {
      i420 = (int) v;
      if (i420 < 0 || i420 > 2 || v != i420) {
        fprintf (stderr, "bad value %s for i420 (0, 1 or 2)\n", eq + 1);
        return 2;
      }
    }
    else if (k == "dim") {
      dim = v;
      if (!(dim > 0.0 && dim <= 1.0)) {
        fprintf (stderr, "bad value %s for dim (0 < F <= 1)\n", eq + 1);
        return 2;
      }
    }
    else if (k == "zoom") {
      zoom = v;
      if (!(zoom >= 0.05 && zoom <= 20.0)) {
        fprintf (stderr, "bad value %s for zoom (0.05 .. 20)\n", eq + 1);
        return 2;
      }
    }
    else if (k == "every") {
      every = (int) v;
      if (every < 1) {
        fprintf (stderr, "bad value %s for every\n", eq + 1);
        return 2;
      }
    }
    else if (k == "paper") {
      /* The paper's tracker; the keys after it change it. */
      if (v != 0.0)
        lspf_config_paper (&cfg);
    }
    else if (k == "dsp") {
      int p = lspf_dsp_path_from_name (eq + 1);
      if (p < 0) {
        fprintf (stderr, "unknown dsp %s\n", eq + 1);
        return 2;
      }
      dsp_path = (LspfDspPath) p;
    } else {
      fprintf (stderr, "unknown key %s (see --help)\n", k.c_str ());
      return 2;
    }
  }
  const char *why;
  if (lspf_config_validate (&cfg, &why) != LSPF_OK) {
    fprintf (stderr, "bad configuration: %s\n", why);
    return 2;
  }

  if (!dump)
    printf ("%-12s %6s %6s %6s %8s %8s %7s %7s %7s\n", "sequence", "frames",
        "AUC", "P@20", "absLost", "presLost", "ms/f", "onLost", "offTrk");
  for (const std::string & d:dirs) {
    std::vector < cv::Mat > frames;
    std::vector < Box > gt;
    if (!load (d, frames, gt, max_frames)) {
      fprintf (stderr, "%s: cannot read\n", d.c_str ());
      continue;
    }
    change_conditions (frames, gt, every, grey, dim, zoom, upscale);
    if (i420)
      to_i420 (frames, i420);
    size_t n = std::min (frames.size (), gt.size ());
    LspfDspPath got;
    LspfDspOps *ops = lspf_dsp_new (dsp_path, &got, NULL);
    if (got != dsp_path) {
      fprintf (stderr, "dsp %s is not available\n",
          lspf_dsp_path_name (dsp_path));
      return 2;
    }
    LspfTracker *t = lspf_tracker_new (&cfg, ops);
    std::string seq = d.substr (d.find_last_of ('/') + 1);
    std::vector < double >ious;
    long hits20 = 0, a = 0, al = 0, p = 0, pl = 0, sn = 0, snl = 0, sf = 0,
        sft = 0;
    double ms = 0;
    for (size_t i = 0; i < n; i++) {
      const cv::Mat & m = frames[i];
      LspfFrame f;
      memset (&f, 0, sizeof (f));
      if (i420) {
        f.format = LSPF_FORMAT_I420;
        f.width = m.cols;
        f.height = m.rows * 2 / 3;
        f.planes[0] = m.data;
        f.planes[1] = m.data + (size_t) f.width * f.height;
        f.planes[2] = f.planes[1] + (size_t) (f.width / 2) * (f.height / 2);
        f.strides[0] = f.width;
        f.strides[1] = f.strides[2] = f.width / 2;
      } else {
        f.format = LSPF_FORMAT_BGR;
        f.width = m.cols;
        f.height = m.rows;
        f.planes[0] = m.data;
        f.strides[0] = (int) m.step;
      }
      LspfResult r;
      if (i == 0) {
        LspfRect b = { (int) lround (gt[0].x), (int) lround (gt[0].y),
          (int) lround (gt[0].w), (int) lround (gt[0].h)
        };
        lspf_tracker_set_target (t, &f, &b, &r);
        if (dump)
          dump_result (seq, i, r, dump);
        if (verbose)
          fprintf (stderr, "0: target %d,%d %dx%d contrast %.3f\n", r.box.x,
              r.box.y, r.box.width, r.box.height, r.contrast);
        continue;
      }
      auto t0 = std::chrono::steady_clock::now ();
      double c0 = process_cpu_ms ();
      lspf_tracker_update (t, &f, &r);
      double dc = process_cpu_ms () - c0;
      double dt = std::chrono::duration < double, std::milli >
          (std::chrono::steady_clock::now () - t0).count ();
      ms += dt;
      if (dump) {
        dump_result (seq, i, r, dump, dt, dc);
        continue;
      }
      bool lost = r.state != LSPF_STATE_TRACKING;
      if (!gt[i].present) {
        if (verbose)
          fprintf (stderr, "%zu: box %d,%d %dx%d absent score %.3f conf %.3f"
              " state %d spread %.3f\n", i, r.box.x, r.box.y, r.box.width,
              r.box.height, r.score, r.confidence, r.state, r.spread);
        a++;
        al += lost;
        continue;
      }
      p++;
      pl += lost;
      double ov = iou (r.box, gt[i]);
      if (verbose)
        fprintf (stderr, "%zu: box %d,%d %dx%d gt %.0f,%.0f %.0fx%.0f iou %.2f"
            " score %.3f conf %.3f state %d iters %d global %d spread %.3f\n", i,
            r.box.x, r.box.y, r.box.width, r.box.height, gt[i].x, gt[i].y,
            gt[i].w, gt[i].h, ov, r.score, r.confidence, r.state,
            r.iterations, r.global, r.spread);
      ious.push_back (ov);
      /* On the target: the box's centre inside the true box; off: no
       * overlap at all. */
      double bcx = r.box.x + r.box.width / 2.0, bcy = r.box.y + r.box.height / 2.0;
      if (bcx >= gt[i].x && bcx <= gt[i].x + gt[i].w && bcy >= gt[i].y
          && bcy <= gt[i].y + gt[i].h) {
        sn++;
        snl += lost;
      } else if (ov <= 0.0) {
        sf++;
        sft += !lost;
      }
      double dx = r.box.x + r.box.width / 2.0 - (gt[i].x + gt[i].w / 2);
      double dy = r.box.y + r.box.height / 2.0 - (gt[i].y + gt[i].h / 2);
      hits20 += std::hypot (dx, dy) <= 20.0;
    }
    lspf_tracker_free (t);
    lspf_dsp_free (ops);
    if (dump)
      continue;
    double auc = 0;
    for (int k = 0; k <= 20; k++) {
      double th = k * 0.05;
      long c = 0;
      for (double v:ious)
        c += v > th;
      auc += ious.empty ()? 0 : (double) c / ious.size ();
    }
    auc /= 21;
    double p20 = p ? (double) hits20 / p : 0;
    printf ("%-12s %6zu %6.3f %6.3f %8s %8.3f %7.3f %7.3f %7.3f\n",
        d.substr (d.find_last_of ('/') + 1).c_str (), n, auc, p20,
        a ? std::to_string ((double) al / a).substr (0, 5).c_str () : "-",
        p ? (double) pl / p : 0.0, ms / (n > 1 ? n - 1 : 1),
        sn ? (double) snl / sn : 0.0, sf ? (double) sft / sf : 0.0);
    fflush (stdout);
    sum_auc += auc;
    sum_p20 += p20;
    absent += a;
    absent_lost += al;
    present += p;
    present_lost += pl;
    on += sn;
    on_lost += snl;
    off += sf;
    off_tracking += sft;
  }
  if (!dirs.empty () && !dump)
    printf ("%-12s %6s %6.3f %6.3f %8.3f %8.3f %7s %7.3f %7.3f\n", "MEAN", "",
        sum_auc / dirs.size (), sum_p20 / dirs.size (),
        absent ? (double) absent_lost / absent : 0.0,
        present ? (double) present_lost / present : 0.0, "",
        on ? (double) on_lost / on : 0.0, off ? (double) off_tracking / off : 0.0);
  return 0;
}
