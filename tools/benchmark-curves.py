#!/usr/bin/python3
"""gst-lspf benchmark curves: lspftracker's time per frame against the
frame's size (at a fixed target) and against the particle count.

The frames of a sequence (david by default, 320x240) are decoded once into
memory as RGB and pasted, unscaled, into the centre of larger grey frames
(320x240 up to 3840x2160), so that the target, its motion and its
surroundings stay the same and only the frame grows.  Each configuration
goes through `appsrc ! lspftracker ! fakesink` (and `cvtracker` MOSSE for
reference), timed per buffer between the element's sink and src pad
probes, both in wall time and in the streaming thread's CPU time
(time.thread_time_ns(): both probes run in that thread).  OpenCV's own
threads are turned off (OPENCV_FOR_THREADS_NUM=1), so that every element
works on one core and that thread's CPU time is all its work, whatever
else the machine runs.

Usage: /usr/bin/python3 tools/benchmark-curves.py [--build DIR]
       [--frames N] [--sizes WxH,...] [--particles N,...] [--no-cv]
       [--out FILE.md] [--plot FILE.png]
"""
import argparse
import os
import statistics
import sys
import time

# before any OpenCV is loaded: one core for every element
os.environ["OPENCV_FOR_THREADS_NUM"] = "1"

import gi  # noqa: E402
import numpy as np  # noqa: E402

gi.require_version("Gst", "1.0")
from gi.repository import Gst  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(ROOT, "tools"))
from eval import machine  # noqa: E402
from eval.paper import PAPER_SETTINGS as PAPER  # noqa: E402
from benchmark import (decode, push_frames, rgb_pipeline,  # noqa: E402
                       timing_probes, tracker_states)

SEQ = os.path.join(ROOT, "..", "shared", "data", "sequences", "david")
SIZES = "320x240,640x480,1280x720,1920x1080,3840x2160"
PARTICLES = "50,100,250,500,1000,2000,5000"


def time_element(frames, w, h, element, repeat):
    """The lowest over @repeat runs of the median wall and CPU ms per frame
    (first frame left out), the least disturbed run, and the share (%) of
    frames lspftracker reported lost."""
    runs = [time_element_once(frames, w, h, element) for _ in range(repeat)]
    return (min(r[0] for r in runs), min(r[1] for r in runs), runs[0][2])


def time_element_once(frames, w, h, element):
    """Median wall and CPU ms per frame (first frame left out), % lost."""
    p = rgb_pipeline(w, h, f"{element} name=t")
    times = timing_probes(p.get_by_name("t"), cpu=True)
    p.set_state(Gst.State.PLAYING)
    push_frames(p.get_by_name("src"), frames)
    # lspftracker's messages on the way: the share of frames lost, whose
    # whole-frame search is the part that grows with the frame
    states = [st for _, st in tracker_states(p, element)]
    lost = (100.0 * states.count("lost") / len(states) if states
            else float("nan"))
    times = times[1:]
    return (statistics.median(x[0] for x in times),
            statistics.median(x[1] for x in times), lost)


def paste(frames, w, h, W, H):
    """@frames (w x h RGB) at the centre of W x H grey frames."""
    x0, y0 = (W - w) // 2, (H - h) // 2
    out = []
    for f in frames:
        canvas = np.full((H, W, 3), 128, np.uint8)
        canvas[y0:y0 + h, x0:x0 + w] = np.frombuffer(f, np.uint8).reshape(
            h, w, 3)
        out.append(canvas.tobytes())
    return out, x0, y0


def sizes_arg(s):
    return [tuple(int(v) for v in p.split("x")) for p in s.split(",")]


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--build", default=os.path.join(ROOT, "build"))
    ap.add_argument("--seq", default=SEQ)
    ap.add_argument("--frames", type=int, default=150)
    ap.add_argument("--sizes", default=SIZES)
    ap.add_argument("--particles", default=PARTICLES)
    ap.add_argument("--threads", default="1,2",
                    help="the particle sweep for each of these `threads`")
    ap.add_argument("--repeat", type=int, default=3,
                    help="runs of each configuration; the lowest median "
                    "counts")
    ap.add_argument("--no-cv", action="store_true")
    ap.add_argument("--out", metavar="FILE.md")
    ap.add_argument("--plot", metavar="FILE.png")
    args = ap.parse_args()
    repeat = max(1, args.repeat)

    os.environ["GST_PLUGIN_PATH"] = os.path.join(args.build, "gst")
    Gst.init(None)
    if Gst.ElementFactory.find("lspftracker") is None:
        print("lspftracker not found in", args.build)
        return 1
    name = os.path.basename(os.path.normpath(args.seq))
    video = os.path.join(args.seq, name + ".mpg")
    if not os.path.exists(video):
        print(f"SKIP: no sequence at {args.seq}")
        return 77
    with open(os.path.join(args.seq, "init.txt")) as f:
        x1, y1, x2, y2 = [float(v) for v in
                          f.read().replace(",", " ").split()[:4]]
    frames, w, h = decode(video, max_frames=args.frames)
    # the paper's 40x80 template on the first box's centre, as
    # tools/benchmark.py times it
    cx, cy = (x1 + x2) / 2, (y1 + y2) / 2
    box = (int(cx - 20), int(cy - 40), 40, 80)
    cv = not args.no_cv and Gst.ElementFactory.find("cvtracker") is not None

    def init(x0, y0):
        return (f"object-initial-x={box[0] + x0} object-initial-y="
                f"{box[1] + y0} object-initial-width={box[2]} "
                f"object-initial-height={box[3]}")

    by_size = []
    for W, H in sizes_arg(args.sizes):
        big, x0, y0 = paste(frames, w, h, W, H)
        el = f"lspftracker {init(x0, y0)} dsp=auto draw-rect=false"
        lw, lc, ll = time_element(big, W, H, el, repeat)
        pw, pc, pl = time_element(big, W, H, f"{el} {PAPER}", repeat)
        mw = mc = float("nan")
        if cv:
            mw, mc, _ = time_element(big, W, H, "cvtracker algorithm=MOSSE "
                                     f"{init(x0, y0)} draw-rect=false",
                                     repeat)
        by_size.append((W, H, lw, lc, mw, mc, pw, pc, ll, pl))
        print(f"{W}x{H}: lspftracker {lw:.3f} ms wall, {lc:.3f} ms CPU, "
              f"{ll:.0f} % lost; paper's model {pw:.3f} / {pc:.3f}, "
              f"{pl:.0f} % lost; MOSSE {mw:.3f} / {mc:.3f}", flush=True)
        del big

    threads = [int(v) for v in args.threads.split(",")]
    by_n = []
    for n in [int(v) for v in args.particles.split(",")]:
        row = [n]
        for th in threads:
            lw, lc, _ = time_element(frames, w, h,
                                     f"lspftracker {init(0, 0)} dsp=auto "
                                     f"draw-rect=false num-particles={n} "
                                     f"threads={th}", repeat)
            row += [lw, lc]
            print(f"{n} particles, {th} threads: {lw:.3f} ms wall, "
                  f"{lc:.3f} ms CPU (streaming thread)", flush=True)
        by_n.append(row)

    if args.plot:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        fig, ax = plt.subplots(1, 2, figsize=(8, 3.2), dpi=80)
        px = [r[0] * r[1] / 1e6 for r in by_size]
        ax[0].plot(px, [r[3] for r in by_size], "o-", label="lspftracker")
        ax[0].plot(px, [r[7] for r in by_size], "^-",
                   label="lspftracker, paper's model")
        if cv:
            ax[0].plot(px, [r[5] for r in by_size], "s--",
                       label="cvtracker MOSSE")
        ax[0].set_xscale("log")
        ax[0].set_xlabel("frame (megapixels), target fixed")
        ax[0].set_ylabel("CPU ms per frame")
        ax[0].legend()
        ax[0].grid(True, alpha=0.3)
        for i, th in enumerate(threads):
            # one thread: its CPU time; more: wall time (several CPUs)
            ax[1].plot([r[0] for r in by_n],
                       [r[2 + 2 * i] if th == 1 else r[1 + 2 * i]
                        for r in by_n], "o-",
                       label=f"threads={th}" + (" (CPU)" if th == 1
                                                else " (wall)"))
        ax[1].set_xscale("log")
        ax[1].set_yscale("log")
        ax[1].set_xlabel(f"particles ({w}x{h})")
        ax[1].set_ylabel("ms per frame")
        ax[1].legend()
        ax[1].grid(True, alpha=0.3)
        fig.tight_layout()
        fig.savefig(args.plot)
        print("wrote", args.plot)

    if args.out:
        cmd = " ".join(["/usr/bin/python3", "tools/benchmark-curves.py"]
                       + sys.argv[1:])
        with open(args.out, "w") as f:
            f.write(f"# Time per frame against frame size and particles\n\n"
                    f"- command: `{cmd}`\n"
                    f"- date: {time.strftime('%Y-%m-%d %H:%M UTC', time.gmtime())}\n"
                    f"- machine: {machine.cpu_name()}, {os.cpu_count()} "
                    f"cores, {Gst.version_string()}\n"
                    f"- frames: {len(frames)} of {name} ({w}x{h}, box "
                    f"{box[2]}x{box[3]}, the paper's template on the first "
                    "box's centre), pasted into the centre of grey "
                    "frames of each size; defaults, `dsp=auto`, "
                    "`draw-rect=false`; medians over the frames, the first "
                    f"left out, the lowest of {repeat} runs; CPU: the "
                    "streaming thread's CPU time between "
                    "the element's pad probes, OpenCV's threads off "
                    "(`OPENCV_FOR_THREADS_NUM=1`): one core\n\n")
            f.write(f"The paper's model: `{PAPER}`.\n\n")
            f.write("| frame | lspftracker wall ms | lspftracker CPU ms | "
                    "paper's model wall ms | paper's model CPU ms | "
                    "MOSSE wall ms | MOSSE CPU ms | lspftracker/MOSSE (CPU) "
                    "| paper's model/MOSSE (CPU) "
                    "| share of a core at 30 fps | frames lost % "
                    "(defaults / paper's model) |\n"
                    "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---|\n")
            for W, H, lw, lc, mw, mc, pw, pc, ll, pl in by_size:
                f.write(f"| {W}x{H} | {lw:.3f} | {lc:.3f} | {pw:.3f} | "
                        f"{pc:.3f} | {mw:.3f} | {mc:.3f} | {lc / mc:.2f}x | "
                        f"{pc / mc:.2f}x | {lc * 30 / 10:.1f} % | "
                        f"{ll:.0f} / {pl:.0f} |\n")
            f.write("\n| particles | " + " | ".join(
                f"threads={th} wall ms | threads={th} CPU ms (streaming "
                "thread)" for th in threads) + " |\n|---:|" +
                "---:|---:|" * len(threads) + "\n")
            for r in by_n:
                f.write(f"| {r[0]} | " + " | ".join(f"{v:.3f}" for v in r[1:])
                        + " |\n")
        print("wrote", args.out)
    return 0


if __name__ == "__main__":
    sys.exit(main())
