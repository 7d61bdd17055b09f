#!/usr/bin/python3
"""Tracks a target with lspftracker in a file or a camera and prints the
boxes that the element posts on the bus.

  examples/track.py video.mp4 --init 160,90,50,60      # a file, box given
  examples/track.py camera                             # click in the window
  examples/track.py video.mp4 --init 160,90,50,60 --headless
  examples/track.py --test-source --headless --frames 100  # videotestsrc

Exits 1 when the pipeline posts an error, 2 on bad arguments.
Uninstalled: meson devenv -C build /usr/bin/python3 examples/track.py ...
"""
import argparse
import sys

import gi

gi.require_version("Gst", "1.0")
from gi.repository import GLib, Gst  # noqa: E402


def parse_box(text):
    try:
        x, y, w, h = (int(v) for v in text.split(","))
    except ValueError:
        raise argparse.ArgumentTypeError("expected x,y,w,h")
    if w <= 0 or h <= 0:
        raise argparse.ArgumentTypeError("width and height must be > 0")
    return x, y, w, h


# An orange ball on dark blue, as tools/demo.sh: at frame 0 it lies in
# 141..179 x 101..139.
TEST_SOURCE = ("videotestsrc pattern=ball foreground-color=0xffff8000 "
               "background-color=0xff1e3c78 ! video/x-raw,format=I420,"
               "width=320,height=240,framerate=30/1")
TEST_BOX = (140, 100, 40, 40)


def build_pipeline(args):
    if args.test_source:
        src = TEST_SOURCE
    elif args.source == "camera":
        src = "v4l2src ! videoconvert"
    else:
        uri = args.source if Gst.uri_is_valid(args.source) else \
            Gst.filename_to_uri(args.source)
        src = f"uridecodebin uri={uri} ! videoconvert"
    sink = "fakesink sync=false" if args.headless else \
        "videoconvert ! autovideosink"
    # identity sends EOS after N buffers, whatever the source.
    stop = f"identity eos-after={args.frames} ! " if args.frames else ""
    desc = f"{src} ! lspftracker name=tracker ! {stop}{sink}"
    pipeline = Gst.parse_launch(desc)
    tracker = pipeline.get_by_name("tracker")
    if args.init:
        x, y, w, h = args.init
        tracker.set_property("object-initial-x", x)
        tracker.set_property("object-initial-y", y)
        tracker.set_property("object-initial-width", w)
        tracker.set_property("object-initial-height", h)
    return pipeline


def on_message(bus, msg, loop, status):
    if msg.type == Gst.MessageType.ELEMENT:
        s = msg.get_structure()
        if s is not None and s.get_name() == "lspftracker":
            ts = s.get_value("timestamp")
            try:
                print(f"{ts / Gst.SECOND:9.3f} x={s.get_value('x')} "
                      f"y={s.get_value('y')} w={s.get_value('width')} "
                      f"h={s.get_value('height')} "
                      f"confidence={s.get_value('confidence'):.3f} "
                      f"{s.get_value('state')}", flush=True)
            except BrokenPipeError:  # e.g. piped into head
                loop.quit()
    elif msg.type == Gst.MessageType.ERROR:
        err, dbg = msg.parse_error()
        print(f"error: {err.message} ({dbg})", file=sys.stderr)
        status["failed"] = True
        loop.quit()
    elif msg.type == Gst.MessageType.EOS:
        loop.quit()
    return True


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("source", nargs="?",
                   help="a file, a URI, or 'camera' (not with --test-source)")
    p.add_argument("--init", type=parse_box, metavar="x,y,w,h",
                   help="box to track from the first frame (else click)")
    p.add_argument("--headless", action="store_true",
                   help="no window: fakesink, as fast as possible")
    p.add_argument("--frames", type=int, default=0, metavar="N",
                   help="stop after N frames (0: at the end of the stream)")
    p.add_argument("--test-source", action="store_true",
                   help="track videotestsrc's ball (from the box "
                   "140,100 40x40 unless --init says otherwise)")
    args = p.parse_args()
    if args.frames < 0:
        p.error("--frames wants N >= 0")
    if args.test_source == (args.source is not None):
        p.error("give one FILE, URI or 'camera', or --test-source")
    if args.test_source and not args.init:
        args.init = TEST_BOX

    Gst.init(None)
    try:
        pipeline = build_pipeline(args)
    except GLib.Error as e:
        sys.exit(f"cannot build the pipeline: {e.message}")

    loop = GLib.MainLoop()
    status = {"failed": False}
    bus = pipeline.get_bus()
    bus.add_signal_watch()
    bus.connect("message", on_message, loop, status)
    if pipeline.set_state(Gst.State.PLAYING) == Gst.StateChangeReturn.FAILURE:
        status["failed"] = True  # the error that says why is on the bus
    try:
        loop.run()
    except KeyboardInterrupt:
        pass
    pipeline.set_state(Gst.State.NULL)
    return 1 if status["failed"] else 0


if __name__ == "__main__":
    sys.exit(main())
