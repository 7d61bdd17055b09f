#!/usr/bin/python3
"""gst-lspf benchmark: lspftracker (each dsp path) against cvtracker.

Decodes a sequence once into memory (RGB, at its size and upscaled), then
pushes the same frames through `appsrc ! lspftracker ! fakesink` and
`appsrc ! cvtracker ! fakesink`, timing the element alone with buffer
probes on its sink and src pads (a GstVideoFilter transforms inside the
chain call, so the interval is its processing time).  Also runs the
core-level benchmark (tools/benchmark-core).  Prints the results; writes
them as a Markdown page only when asked: --out FILE, or --write-docs to
rewrite docs/benchmarks.md.

With --goals ROUNDS it times only the trackers of the speed goals'
ratios (the defaults and the paper's tracker on dsp=auto and dsp=none,
cvtracker MOSSE) at 320x240, once each a round in a turning order, by
the streaming thread's CPU time, and prints each ratio's median and range
over the rounds, each taken within its round.  --format I420 (or YUY2,
NV12, ...) pushes the frames in that format, as a camera or a decoder
gives them; cvtracker, which takes RGB only, then gets them through a
videoconvert, outside its timed interval.

With --lost ROUNDS it times the frames of a lost target in large frames
(issue 14's 1920x1080 and 3840x2160 goals, the defaults with dsp=auto):
at each of --lost-sizes, the sequence's first frames upscaled, the
target selected on frame 0 (its box scaled with the frame, and at its
size in the sequence: a small target in a large frame), then the
frames of --lost-seq at that size, where the target is absent.  A frame
after one the element reported `lost` is a whole-frame search (or held,
with lost-search-interval); their median and mean CPU time (the
streaming thread's) are reported a round, with cvtracker MOSSE on the
same frames for reference, and over the rounds the median of each.
--frames N sets the absent frames (default 40).

Usage: /usr/bin/python3 tools/benchmark.py [--build DIR] [--frames N]
       [--big-frames N] [--no-core] [--out FILE | --write-docs]
       [--goals ROUNDS [--format FMT]]
       [--lost ROUNDS [--lost-sizes WxH,...] [--lost-seq DIR]
       [--lost-props 'KEY=VALUE ...']]
"""
import argparse
import os
import statistics
import subprocess
import sys
import time

import gi

gi.require_version("Gst", "1.0")
from gi.repository import Gst  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(ROOT, "tools"))
from eval import machine, paper  # noqa: E402
SEQ = os.path.join(ROOT, "..", "shared", "data", "sequences", "david")
CV_ALGOS = ["MOSSE", "KCF", "CSRT", "MedianFlow"]


def decode(path, width=0, height=0, max_frames=0, fmt="RGB"):
    size = f",width={width},height={height}" if width else ""
    p = Gst.parse_launch(
        f'filesrc location="{path}" ! decodebin ! videoconvert ! '
        f"videoscale method=bilinear ! video/x-raw,format={fmt}{size} ! "
        "appsink name=s sync=false")
    sink = p.get_by_name("s")
    p.set_state(Gst.State.PLAYING)
    frames, caps = [], None
    while not max_frames or len(frames) < max_frames:
        s = sink.emit("pull-sample")
        if s is None:
            break
        caps = caps or s.get_caps()
        buf = s.get_buffer()
        ok, m = buf.map(Gst.MapFlags.READ)
        frames.append(bytes(m.data))
        buf.unmap(m)
    p.set_state(Gst.State.NULL)
    st = caps.get_structure(0)
    return frames, st.get_value("width"), st.get_value("height")


def timing_probes(element, cpu=False, pts=None):
    """Times each buffer from @element's sink pad to its src pad: returns
    the list the milliseconds are appended to; with @cpu, (wall ms, CPU ms
    of the streaming thread) pairs (both probes run in that thread).  Each
    timed buffer's timestamp goes to the list @pts, when given."""
    start, times = {}, []

    def now():
        return (time.perf_counter_ns(), time.thread_time_ns())

    def on_sink(pad, info):
        start[info.get_buffer().pts] = now()
        return Gst.PadProbeReturn.OK

    def on_src(pad, info):
        t0 = start.pop(info.get_buffer().pts, None)
        if t0 is not None:
            t1 = now()
            wall, th = (t1[0] - t0[0]) / 1e6, (t1[1] - t0[1]) / 1e6
            times.append((wall, th) if cpu else wall)
            if pts is not None:
                pts.append(info.get_buffer().pts)
        return Gst.PadProbeReturn.OK

    element.get_static_pad("sink").add_probe(Gst.PadProbeType.BUFFER, on_sink)
    element.get_static_pad("src").add_probe(Gst.PadProbeType.BUFFER, on_src)
    return times


def rgb_pipeline(w, h, element, fmt="RGB"):
    """`appsrc name=src ! @element ! fakesink` for @w x @h frames at 30
    fps (RGB, or @fmt), as push_frames() stamps them."""
    return Gst.parse_launch(
        f"appsrc name=src format=time caps=video/x-raw,format={fmt},"
        f"width={w},height={h},framerate=30/1 ! {element} ! "
        "fakesink sync=false")


def push_frames(src, frames, fps=30):
    """Pushes @frames (bytes) into appsrc @src at @fps, then EOS."""
    for i, f in enumerate(frames):
        b = Gst.Buffer.new_wrapped(f)
        b.pts = i * Gst.SECOND // fps
        b.duration = Gst.SECOND // fps
        src.emit("push-buffer", b)
    src.emit("end-of-stream")


def time_element(frames, w, h, element, cpu=False, fmt="RGB"):
    """Per-frame processing times (ms) of @element (the last of a chain),
    first frame excluded; with @cpu, (wall ms, CPU ms) pairs."""
    p = rgb_pipeline(w, h, f"{element} name=t", fmt)
    t = p.get_by_name("t")
    src = p.get_by_name("src")
    times = timing_probes(t, cpu)
    p.set_state(Gst.State.PLAYING)
    push_frames(src, frames)
    p.get_bus().timed_pop_filtered(Gst.CLOCK_TIME_NONE,
                                   Gst.MessageType.EOS | Gst.MessageType.ERROR)
    in_use = None
    if t.find_property("dsp-in-use"):
        in_use = t.get_property("dsp-in-use")
    p.set_state(Gst.State.NULL)
    return times[1:], in_use


def tracker_states(p, element):
    """Runs the playing pipeline @p (@element's) to its end, then stops
    it: the (timestamp, state) of lspftracker's messages on the way, in
    order.  Raises on an error message."""
    bus, states = p.get_bus(), []
    while True:
        msg = bus.timed_pop(Gst.CLOCK_TIME_NONE)
        if msg.type in (Gst.MessageType.EOS, Gst.MessageType.ERROR):
            break
        st = msg.get_structure()
        if (msg.type == Gst.MessageType.ELEMENT and st is not None
                and st.get_name() == "lspftracker"):
            states.append((st.get_value("timestamp"),
                           st.get_string("state")))
    p.set_state(Gst.State.NULL)
    if msg.type == Gst.MessageType.ERROR:
        raise RuntimeError(f"{element}: {msg.parse_error()[0].message}")
    return states


def time_states(frames, w, h, element):
    """(CPU ms, previous frame's state) for each frame of @element but
    the first, the state from lspftracker's messages (None for other
    elements, or where no message came)."""
    p = rgb_pipeline(w, h, f"{element} name=t")
    timed = []
    times = timing_probes(p.get_by_name("t"), cpu=True, pts=timed)
    p.set_state(Gst.State.PLAYING)
    push_frames(p.get_by_name("src"), frames)
    states = dict(tracker_states(p, element))
    cpu = {t: c for t, (_, c) in zip(timed, times)}
    # the timestamps push_frames() gave
    pts = [k * Gst.SECOND // 30 for k in range(len(frames))]
    return [(cpu[pts[k]], states.get(pts[k - 1]))
            for k in range(1, len(frames)) if pts[k] in cpu]


def run_lost(seq, video, box, sizes, other, rounds, n_init, n_absent,
             props=""):
    """Issue 14's large-frame goals on a lost target's frames: see the
    module's comment; @props: more of lspftracker's properties.  Returns
    {(size, target): [(median, mean ms) a round]}."""
    name = os.path.basename(os.path.normpath(other))
    absent_video = os.path.join(other, name + ".mpg")
    if not os.path.exists(absent_video):
        print(f"SKIP: no sequence at {other}")
        return {}
    _, w0, h0 = decode(video, max_frames=1)
    ms = {}
    print(f"\n## a lost target's frames: {n_init} frames of "
          f"{os.path.basename(seq)}, then {n_absent} of {name} (the target "
          f"absent), {rounds} rounds, CPU ms a frame")
    for size in sizes:
        W, H = (int(v) for v in size.split("x"))
        init, _, _ = decode(video, W, H, n_init)
        absent, _, _ = decode(absent_video, W, H, n_absent)
        frames = init + absent
        sx, sy = W / w0, H / h0
        x, y, bw, bh = box
        cx, cy = (x + bw / 2) * sx, (y + bh / 2) * sy
        targets = [("box scaled", (int(x * sx), int(y * sy),
                                   int(bw * sx), int(bh * sy))),
                   ("box at its size", (int(cx - bw / 2), int(cy - bh / 2),
                                        bw, bh))]
        els = [(f"lspf, {lbl} {b[2]}x{b[3]}",
                f"lspftracker {box_props(b)} dsp=auto {props}", True)
               for lbl, b in targets]
        if Gst.ElementFactory.find("cvtracker") is not None:
            els += [(f"MOSSE, {lbl}", cv_element("MOSSE", b), False)
                    for lbl, b in targets]
        for k in range(rounds):
            line = []
            for label, el, lspf in els[k % len(els):] + els[:k % len(els)]:
                res = time_states(frames, W, H, el)
                sel = [c for c, st in res if st == "lost"] if lspf else \
                    [c for c, _ in res]
                med = statistics.median(sel) if sel else float("nan")
                mean = statistics.mean(sel) if sel else float("nan")
                ms.setdefault((size, label), []).append((med, mean))
                line.append(f"{label} {med:.2f} ({len(sel)} frames, mean "
                            f"{mean:.2f})")
            print(f"{size} round {k + 1}: " + ", ".join(line))
        del init, absent, frames
    # the median says what a search costs; the mean, over every frame
    # after a loss (lost-search-interval may hold some), a core's share
    for (size, label), v in ms.items():
        med = statistics.median(m for m, _ in v)
        mean = statistics.median(m for _, m in v)
        print(f"{size} {label:32s}: median {med:.2f} ms, "
              f"{min(m for m, _ in v):.2f}-{max(m for m, _ in v):.2f}; "
              f"mean {mean:.2f} ms, {100 * mean / (1000 / 30):.0f} % of a "
              "core at 30 fps")
    return ms


def enum_values(prop):
    """The value nicks of one of lspftracker's enum properties."""
    f = Gst.ElementFactory.make("lspftracker")
    if f is None:
        return None
    klass = f.find_property(prop).enum_class
    return [v.value_nick for _, v in sorted(klass.__enum_values__.items())]


def dsp_values():
    return enum_values("dsp")


def box_props(box):
    """lspftracker's properties that select the target @box."""
    x, y, bw, bh = box
    return (f"object-initial-x={x} object-initial-y={y} "
            f"object-initial-width={bw} object-initial-height={bh}")


def init_props(box, scale):
    """lspftracker's properties for the target @box, the particles and
    their spread at @scale times the paper's sizes."""
    return (f"{box_props(box)} num-particles=250 spread={8 * scale:.1f} "
            f"search-step={max(1, round(2 * scale))}")


def cv_element(algo, box):
    x, y, bw, bh = box
    return (f"cvtracker algorithm={algo} object-initial-x={x} "
            f"object-initial-y={y} object-initial-width={bw} "
            f"object-initial-height={bh} draw-rect=false")


def run_size(label, frames, w, h, box, scale, rows):
    x, y, bw, bh = box
    out = []
    print(f"\n## {label}: {w}x{h}, {len(frames)} frames, box {bw}x{bh}")
    paths = dsp_values()
    if paths is None:
        print("lspftracker not found (GST_PLUGIN_PATH?)")
        paths = []
    init = init_props(box, scale)

    def timed(props, name, ls, d):
        ts, in_use = time_element(frames, w, h, f"lspftracker {init} "
                                  f"{props} dsp={d}")
        med = statistics.median(ts)
        out.append((label, f"lspftracker {name}", f"ls={ls}",
                    f"{d} ({in_use})", med, statistics.mean(ts)))
        print(f"lspftracker {name:14s} ls={ls:5s} dsp={d}"
              f" ({in_use}): median {med:.3f} ms/frame")
        return med

    results = {}
    for m in enum_values("distance") or []:
        for ls in ("false", "true"):
            for d in paths:
                results[(m, ls, d)] = timed(
                    f"distance={m} local-search={ls}", m, ls, d)
    # The paper's tracker (Bhattacharyya, local search on): each path.
    paper_ms = {d: timed(paper.PAPER_SETTINGS, "the paper's", "true", d)
                for d in paths}
    cv = {}
    for a in CV_ALGOS:
        ts, _ = time_element(frames, w, h, cv_element(a, box))
        med = statistics.median(ts)
        cv[a] = med
        out.append((label, f"cvtracker {a}", "", "", med,
                    statistics.mean(ts)))
        print(f"cvtracker {a:10s}: median {med:.3f} ms/frame")
    rows.extend(out)
    if results and "MOSSE" in cv:
        best = min(results.values())
        print(f"fastest lspftracker / cvtracker MOSSE: "
              f"{best / cv['MOSSE']:.2f}")
        dflt = {d: results.get(("bhattacharyya", "true", d))
                for d in ("auto", "none")}
        for what, r in (("defaults", dflt), ("the paper's", paper_ms)):
            auto, none = r.get("auto"), r.get("none")
            if auto and none:
                print(f"{what}, dsp=auto: {auto / cv['MOSSE']:.2f}x "
                      f"cvtracker MOSSE's time, dsp=none / dsp=auto "
                      f"{none / auto:.2f}x")
    return results, cv


# Issue 14's ratios: what each is of (numerator, denominator).
GOAL_RATIOS = [
    ("defaults auto / MOSSE", "defaults auto", "MOSSE"),
    ("defaults none / auto", "defaults none", "defaults auto"),
    ("paper's auto / MOSSE", "paper's auto", "MOSSE"),
    ("paper's none / auto", "paper's none", "paper's auto"),
]


def run_goals(frames, w, h, box, rounds, fmt="RGB"):
    """The trackers of issue 14's ratios, each once a round in an order
    that turns by one every round, timed by the streaming thread's CPU
    time: the ratios are taken within each round (the same minutes of
    the machine) and reported as their median and range over rounds.
    Returns {ratio: [per round]} and {tracker: [median CPU ms a round]}."""
    init = init_props(box, 1.0)
    trackers = [
        ("defaults auto", f"lspftracker {init} dsp=auto"),
        ("defaults none", f"lspftracker {init} dsp=none"),
        ("paper's auto", f"lspftracker {init} {paper.PAPER_SETTINGS} "
         "dsp=auto"),
        ("paper's none", f"lspftracker {init} {paper.PAPER_SETTINGS} "
         "dsp=none"),
        ("MOSSE", ("" if fmt == "RGB" else "videoconvert ! ") +
         cv_element("MOSSE", box)),
    ]
    ratio_list = GOAL_RATIOS
    if Gst.ElementFactory.find("cvtracker") is None:
        print("cvtracker not found (gstreamer1.0-opencv): no ratios to "
              "MOSSE")
        trackers = trackers[:-1]
        ratio_list = [r for r in GOAL_RATIOS if "MOSSE" not in r]
    print(f"\n## issue 14's ratios: {w}x{h} {fmt}, {len(frames)} frames, "
          f"{rounds} rounds, CPU ms a frame")
    ms = {name: [] for name, _ in trackers}
    ratios = {r[0]: [] for r in ratio_list}
    for k in range(rounds):
        now = {}
        for name, el in trackers[k % len(trackers):] + \
                trackers[:k % len(trackers)]:
            ts, _ = time_element(frames, w, h, el, cpu=True, fmt=fmt)
            now[name] = statistics.median(t[1] for t in ts)
            ms[name].append(now[name])
        for label, a, b in ratio_list:
            ratios[label].append(now[a] / now[b])
        print(f"round {k + 1}: " + ", ".join(
            f"{n} {now[n]:.3f}" for n, _ in trackers))
    for name, _ in trackers:
        print(f"{name:14s}: median {statistics.median(ms[name]):.3f} ms, "
              f"{min(ms[name]):.3f}-{max(ms[name]):.3f}")
    for label, _, _ in ratio_list:
        r = ratios[label]
        print(f"{label:22s}: median {statistics.median(r):.2f}x, "
              f"{min(r):.2f}-{max(r):.2f}x over {rounds} rounds")
    return ratios, ms


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--build", default=os.path.join(ROOT, "build"))
    ap.add_argument("--seq", default=SEQ)
    ap.add_argument("--frames", type=int, default=0)
    ap.add_argument("--big-frames", type=int, default=60)
    ap.add_argument("--no-core", action="store_true")
    ap.add_argument("--goals", type=int, metavar="ROUNDS", default=0,
                    help="only issue 14's ratios at 320x240, the trackers "
                    "interleaved over ROUNDS rounds (CPU time)")
    ap.add_argument("--format", default="RGB",
                    help="--goals: the frames' format (default RGB)")
    out = ap.add_mutually_exclusive_group()
    out.add_argument("--out", metavar="FILE",
                     help="write the results as a Markdown page to FILE")
    out.add_argument("--write-docs", action="store_true",
                     help="rewrite docs/benchmarks.md with the results")
    ap.add_argument("--lost", type=int, metavar="ROUNDS", default=0,
                    help="only a lost target's frames at --lost-sizes, "
                    "over ROUNDS rounds (CPU time)")
    ap.add_argument("--lost-sizes", default="1920x1080,3840x2160")
    ap.add_argument("--lost-seq", default=os.path.join(
        os.path.dirname(SEQ), "car"),
        help="the frames where the target is absent")
    ap.add_argument("--lost-props", default="", metavar="'KEY=VALUE ...'",
                    help="more lspftracker properties for --lost")
    args = ap.parse_args()
    if args.write_docs:
        args.out = os.path.join(ROOT, "docs", "benchmarks.md")

    os.environ["GST_PLUGIN_PATH"] = os.path.join(args.build, "gst")
    Gst.init(None)
    name = os.path.basename(os.path.normpath(args.seq))
    video = os.path.join(args.seq, name + ".mpg")
    if not os.path.exists(video):
        print(f"SKIP: no sequence at {args.seq}")
        return 77
    with open(os.path.join(args.seq, "init.txt")) as f:
        x1, y1, x2, y2 = [float(v) for v in
                          f.read().replace(",", " ").split()[:4]]
    cx, cy = (x1 + x2) / 2, (y1 + y2) / 2

    if args.lost:
        run_lost(args.seq, video, (int(x1), int(y1), int(x2 - x1),
                                   int(y2 - y1)),
                 args.lost_sizes.split(","), args.lost_seq, args.lost,
                 10, args.frames or 40, args.lost_props)
        return 0

    if args.goals:
        frames, w, h = decode(video, max_frames=args.frames, fmt=args.format)
        run_goals(frames, w, h, (int(cx - 20), int(cy - 40), 40, 80),
                  args.goals, args.format)
        return 0

    core_md = ""
    core = os.path.join(args.build, "tools", "benchmark-core")
    if not args.no_core and os.path.exists(core):
        cmd = [core, "--seq", args.seq]
        if args.frames:
            cmd += ["--frames", str(args.frames)]
        print("running", " ".join(cmd))
        core_md = subprocess.run(cmd, capture_output=True, text=True).stdout
        print(core_md)

    rows = []
    frames, w, h = decode(video, max_frames=args.frames)
    box = (int(cx - 20), int(cy - 40), 40, 80)
    run_size("the paper's sizes", frames, w, h, box, 1.0, rows)
    del frames
    big, bw, bh = decode(video, 1920, 1080, args.big_frames)
    sx, sy = bw / w, bh / h
    bbox = (int(box[0] * sx), int(box[1] * sy), int(40 * sx), int(80 * sy))
    run_size("upscaled", big, bw, bh, bbox, (sx * sy) ** 0.5, rows)
    del big

    if not args.out:
        print("not written to a file (--out FILE or --write-docs)")
        return 0
    cpu = machine.cpu_name()
    with open(args.out, "w") as f:
        f.write(BENCH_HEADER.format(
            cmd=" ".join(["/usr/bin/python3", "tools/benchmark.py"]
                         + sys.argv[1:]),
            cpu=cpu, cores=os.cpu_count(), date=time.strftime("%Y-%m-%d"),
            gst=Gst.version_string()))
        f.write(BENCH_NOTES.format(paper=paper.PAPER_SETTINGS))
        f.write("\n## Core level (tools/benchmark-core)\n\n")
        f.write(core_md or "(not run)\n")
        f.write("\n## Element level (pipelines, median ms per frame)\n\n")
        f.write("| size | element | local search | dsp (in use) | median ms "
                "| mean ms |\n|---|---|---|---|---:|---:|\n")
        for r in rows:
            f.write(f"| {r[0]} | {r[1]} | {r[2]} | {r[3]} | {r[4]:.3f} | "
                    f"{r[5]:.3f} |\n")
    print("wrote", args.out)
    return 0


BENCH_HEADER = """# Benchmarks

Generated by `{cmd}` on {date}: {cpu}, {cores} cores, {gst}.
Other jobs were running on the machine: compare ratios within one run.
"""

BENCH_NOTES = """
What is timed: the core level times `lspf_tracker_update` alone on frames
decoded into memory once (I420), per kernel table from `lspf_dsp_new`;
the element level times the element between its sink and src pad probes
on the same in-memory RGB frames, for each value of its `dsp` property
(the `dsp (in use)` column is its `dsp-in-use`), and cvtracker the same
way.  The paper's sizes are 320x240, a 40x80 template centred on the
sequence's first box, 250 particles: each measure with and without local
search at the element's defaults, then the paper's tracker
(`{paper}`, Bhattacharyya,
local search on); the upscaled run scales the frames, the template,
`spread` and `search-step` by the same factor.

How to run it: build (`meson setup build && ninja -C build`), then
`/usr/bin/python3 tools/benchmark.py --build build --write-docs` (about
10 minutes on 2 cores; `--frames N` and `--big-frames N` shorten it;
without `--write-docs` or `--out FILE` it only prints).  The core-level
table alone: `build/tools/benchmark-core [--big 0x0]`.
"""

if __name__ == "__main__":
    sys.exit(main())
