#!/usr/bin/python3
"""gst-lspf: two targets at once on two shipped sequences side by side.

Decodes two TLD sequences (default car and david, both 320x240) into
memory, puts each frame pair side by side (640x240), and tracks each
sequence's target through `appsrc ! lspftracker ! fakesink`: each alone
(max-targets=1) and both at once (max-targets=2, two add-target calls).
Scores each target against its ground truth (shifted for the right-hand
sequence) over frames 2..N where it is visible: mean IoU and the share of
frames with IoU > 0.5.  Prints a markdown table; writes nothing.

Usage: GST_PLUGIN_PATH=build/gst /usr/bin/python3 tools/two-targets.py
       [--left car] [--right david] [--frames N] [--seed S]
"""
import argparse
import math
import os
import sys

import gi
import numpy as np

gi.require_version("Gst", "1.0")
from gi.repository import Gst  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(ROOT, "tools"))
from benchmark import decode, push_frames, rgb_pipeline  # noqa: E402

SEQS = os.path.join(ROOT, "..", "shared", "data", "sequences")


def read_gt(name, dx):
    """TLD gt.txt: corners x1,y1,x2,y2, NaN where absent -> (x, y, w, h)."""
    out = []
    with open(os.path.join(SEQS, name, "gt.txt")) as f:
        for line in f:
            v = [float(x) for x in line.replace(",", " ").split()[:4]]
            if len(v) < 4 or any(math.isnan(x) for x in v):
                out.append(None)
            else:
                out.append((v[0] + dx, v[1], v[2] - v[0], v[3] - v[1]))
    return out


def iou(a, b):
    x0, y0 = max(a[0], b[0]), max(a[1], b[1])
    x1 = min(a[0] + a[2], b[0] + b[2])
    y1 = min(a[1] + a[3], b[1] + b[3])
    if x1 <= x0 or y1 <= y0:
        return 0.0
    inter = (x1 - x0) * (y1 - y0)
    return inter / (a[2] * a[3] + b[2] * b[3] - inter)


def track(frames, w, h, boxes, seed):
    """Boxes per frame for each of @boxes' targets, tracked at once."""
    p = rgb_pipeline(w, h, f"lspftracker name=t max-targets={len(boxes)} "
                     f"draw-rect=false seed={seed}")
    t = p.get_by_name("t")
    src = p.get_by_name("src")
    bus = p.get_bus()
    p.set_state(Gst.State.PAUSED)
    ids = [t.emit("add-target", *[int(round(v)) for v in b]) for b in boxes]
    p.set_state(Gst.State.PLAYING)
    push_frames(src, frames)
    res = {i: [] for i in ids}
    while True:
        msg = bus.timed_pop_filtered(
            Gst.CLOCK_TIME_NONE, Gst.MessageType.EOS | Gst.MessageType.ERROR
            | Gst.MessageType.ELEMENT)
        if msg.type == Gst.MessageType.ERROR:
            raise SystemExit(msg.parse_error()[0].message)
        if msg.type == Gst.MessageType.EOS:
            break
        s = msg.get_structure()
        if s.get_name() != "lspftracker":
            continue
        seen = {}
        for tgt in s.get_value("targets"):
            seen[tgt.get_value("id")] = tuple(
                tgt.get_value(k) for k in ("x", "y", "width", "height"))
        for i in ids:
            res[i].append(seen.get(i))
    p.set_state(Gst.State.NULL)
    return [res[i] for i in ids]


def score(boxes, gt, n):
    ious = [iou(boxes[i], gt[i]) if boxes[i] else 0.0
            for i in range(1, n) if gt[i] is not None]
    return (sum(ious) / len(ious), sum(v > 0.5 for v in ious) / len(ious),
            len(ious))


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--left", default="car")
    ap.add_argument("--right", default="david")
    ap.add_argument("--frames", type=int, default=0)
    ap.add_argument("--seed", type=int, default=1)
    a = ap.parse_args()

    Gst.init(None)
    for name in (a.left, a.right):
        if not os.path.isdir(os.path.join(SEQS, name)):
            print(f"no sequence {name} in {SEQS}: skipped")
            return 0
    left, lw, lh = decode(os.path.join(SEQS, a.left, a.left + ".mpg"),
                          max_frames=a.frames)
    right, rw, rh = decode(os.path.join(SEQS, a.right, a.right + ".mpg"),
                           max_frames=a.frames)
    if lh != rh:
        raise SystemExit("the two sequences differ in height")
    n = min(len(left), len(right))
    w = lw + rw
    frames = []
    for i in range(n):
        lf = np.frombuffer(left[i], np.uint8).reshape(lh, lw, 3)
        rf = np.frombuffer(right[i], np.uint8).reshape(rh, rw, 3)
        frames.append(np.ascontiguousarray(np.hstack([lf, rf])).tobytes())
    gts = [read_gt(a.left, 0), read_gt(a.right, lw)]
    first = [gts[0][0], gts[1][0]]

    alone = [track(frames, w, lh, [first[k]], a.seed)[0] for k in range(2)]
    both = track(frames, w, lh, first, a.seed)

    print(f"{a.left} | {a.right} side by side, {w}x{lh}, {n} frames, "
          f"seed {a.seed}")
    print()
    print("| target | frames scored | mean IoU alone | mean IoU together |"
          " IoU > 0.5 alone | IoU > 0.5 together | boxes identical |")
    print("|---|---:|---:|---:|---:|---:|---:|")
    for k, name in enumerate((a.left, a.right)):
        sa = score(alone[k], gts[k], n)
        st = score(both[k], gts[k], n)
        same = sum(alone[k][i] == both[k][i] for i in range(n))
        print(f"| {name} | {sa[2]} | {sa[0]:.3f} | {st[0]:.3f} | "
              f"{sa[1]:.3f} | {st[1]:.3f} | {same}/{n} |")
    return 0


if __name__ == "__main__":
    sys.exit(main())
