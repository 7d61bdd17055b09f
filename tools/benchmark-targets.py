#!/usr/bin/python3
"""gst-lspf benchmark: lspftracker's cost against the number of targets.

Decodes david once into memory (RGB, 320x240), then pushes the same frames
through `appsrc ! lspftracker max-targets=K ! fakesink` with K targets
(K = 1, 2, 4, 8, 16) added by `add-target` before the first frame, timing
the element alone between buffer probes on its pads (as tools/benchmark.py
does).  Target 1 is david's first box; the others are boxes of the same
size on a grid over the frame, or with --same all on david's box (the same
work K times: what the count alone costs).  Each K runs --repeats times, interleaved,
and the median of each run's median is printed, with the states the
targets ended in.  Prints a markdown table; writes nothing.

Usage: GST_PLUGIN_PATH=build/gst /usr/bin/python3 tools/benchmark-targets.py
       [--frames N] [--repeats R] [--dsp auto|none|simd] [--targets 1,2,4]
       [--same]
"""
import argparse
import os
import statistics
import sys

import gi

gi.require_version("Gst", "1.0")
from gi.repository import Gst  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(ROOT, "tools"))
from benchmark import (decode, push_frames, rgb_pipeline,  # noqa: E402
                       timing_probes)

SEQ = os.path.join(ROOT, "..", "shared", "data", "sequences", "david")


def boxes(k, first, w, h):
    """@first, then boxes of its size on a grid over a @w x @h frame."""
    x0, y0, bw, bh = first
    out = [first]
    cols, rows = max(1, w // bw), max(1, h // bh)
    i = 0
    while len(out) < k:
        c, r = i % cols, (i // cols) % rows
        b = (c * bw, r * bh, bw, bh)
        i += 1
        # apart from the first: a new object
        if abs(b[0] - x0) < bw and abs(b[1] - y0) < bh:
            continue
        out.append(b)
        if i > 4 * cols * rows:
            break
    return out[:k]


def run(frames, w, h, k, first, dsp, same):
    p = rgb_pipeline(w, h, f"lspftracker name=t max-targets={k} "
                     f"draw-rect=false dsp={dsp}")
    t = p.get_by_name("t")
    src = p.get_by_name("src")
    bus = p.get_bus()
    times = timing_probes(t)
    p.set_state(Gst.State.PAUSED)
    for b in [first] * k if same else boxes(k, first, w, h):
        if t.emit("add-target", *b) < 1:
            raise SystemExit(f"add-target {b} refused")
    p.set_state(Gst.State.PLAYING)
    push_frames(src, frames)
    last = None
    while True:
        msg = bus.timed_pop_filtered(
            Gst.CLOCK_TIME_NONE, Gst.MessageType.EOS | Gst.MessageType.ERROR
            | Gst.MessageType.ELEMENT)
        if msg.type == Gst.MessageType.ERROR:
            raise SystemExit(msg.parse_error()[0].message)
        if msg.type == Gst.MessageType.EOS:
            break
        s = msg.get_structure()
        if s.get_name() == "lspftracker":
            last = s
    in_use = t.get_property("dsp-in-use")
    p.set_state(Gst.State.NULL)
    states = {}
    if last is not None:
        for tgt in last.get_value("targets"):
            st = tgt.get_value("state")
            states[st] = states.get(st, 0) + 1
    return statistics.median(times[1:]), in_use, states


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--frames", type=int, default=150)
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--dsp", default="auto")
    ap.add_argument("--targets", default="1,2,4,8,16")
    ap.add_argument("--same", action="store_true")
    a = ap.parse_args()

    Gst.init(None)
    if not os.path.isdir(SEQ):
        print(f"no sequence at {SEQ}: skipped")
        return 0
    frames, w, h = decode(os.path.join(SEQ, "david.mpg"), max_frames=a.frames)
    with open(os.path.join(SEQ, "init.txt")) as f:
        v = [int(float(x)) for x in f.read().replace(",", " ").split()[:4]]
    first = (v[0], v[1], v[2] - v[0], v[3] - v[1])
    ks = [int(k) for k in a.targets.split(",")]
    meds = {k: [] for k in ks}
    info = {}
    for _ in range(a.repeats):
        for k in ks:
            med, in_use, states = run(frames, w, h, k, first, a.dsp, a.same)
            meds[k].append(med)
            info[k] = (in_use, states)
    base = statistics.median(meds[ks[0]])
    print(f"david {w}x{h}, {len(frames)} frames, box {first[2]}x{first[3]},"
          f" dsp={a.dsp} ({info[ks[0]][0]}), median of {a.repeats} runs'"
          f" medians, {'all on that box' if a.same else 'a grid of boxes'}")
    print()
    print("| targets | ms per frame | per target | vs 1 target |"
          " targets at the end |")
    print("|---:|---:|---:|---:|---|")
    for k in ks:
        m = statistics.median(meds[k])
        st = ", ".join(f"{n} {s}" for s, n in sorted(info[k][1].items()))
        print(f"| {k} | {m:.3f} | {m / k:.3f} | {m / base:.2f}x | {st} |")
    return 0


if __name__ == "__main__":
    sys.exit(main())
