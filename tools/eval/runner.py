"""Runs one tracker over one sequence in a real GStreamer pipeline.

    source ! decoder ! videoconvert ! video/x-raw,format=RGB ! TRACKER
           ! fakesink sync=false

The tracker is initialised from the first ground-truth box through its
``object-initial-*`` properties.  With ``roi_every`` K (lspftracker only),
the ground-truth box is also given as a GstVideoRegionOfInterestMeta
(roi_type "object") on every K-th frame where the target is present, added
by the probe on the tracker's sink pad, with ``roi-meta-input=update``.

The tracker's per-frame element messages are taken by a bus sync handler,
which runs in the streaming thread while the frame is inside the element:
so each message belongs to the frame in flight and none can be lost to a
full queue.  Pad probes on the tracker's sink and
src pads time each buffer.

GStreamer is imported inside the functions: worker processes must first
see GST_PLUGIN_PATH set by the parent.
"""

import os
import sys
import time

import numpy as np

from . import metrics

# cvtracker's algorithm names (its GstOpenCVTrackerAlgorithm enum nicks).
CV_ALGORITHMS = ('Boosting', 'CSRT', 'KCF', 'MedianFlow', 'MIL', 'MOSSE',
                 'TLD')


class TrackerSpec:
    """A tracker named on the command line.

    ``lspf`` or ``lspf:PROP=VALUE,PROP=VALUE`` (lspftracker properties, as
    gst-launch writes them), or ``cv:ALGORITHM`` (gst-plugins-bad's
    cvtracker with that algorithm).
    """

    def __init__(self, spec):
        self.spec = spec.strip()
        kind, _, rest = self.spec.partition(':')
        self.props = {}
        if kind == 'lspf':
            self.kind = 'lspf'
            self.factory = 'lspftracker'
            for item in filter(None, (p.strip() for p in rest.split(','))):
                key, eq, value = item.partition('=')
                if not eq:
                    raise ValueError('%s: expected PROP=VALUE, got %r'
                                     % (spec, item))
                self.props[key.strip()] = value.strip()
        elif kind == 'cv':
            self.kind = 'cv'
            self.factory = 'cvtracker'
            names = {a.lower(): a for a in CV_ALGORITHMS}
            if rest.lower() not in names:
                raise ValueError('%s: cvtracker algorithm must be one of %s'
                                 % (spec, ', '.join(CV_ALGORITHMS)))
            self.props['algorithm'] = names[rest.lower()]
        else:
            raise ValueError('%s: a tracker is lspf[:PROP=VALUE,...] or '
                             'cv:ALGORITHM' % spec)

    @property
    def label(self):
        return self.spec

    def __repr__(self):
        return self.spec


# The ground-truth box as whole pixels inside the frame (the initial box
# and the ROI metas); in metrics, where the ROI mode's scoring needs it too.
_initial_box = metrics.pixel_box


def jpeg_components(path):
    """How many colour components the JPEG file @path holds (1: grey),
    from its first frame header (SOF marker), or None if it has none."""
    with open(path, 'rb') as f:
        data = f.read(1 << 16)
    i = 2
    while i + 9 < len(data) and data[i] == 0xFF:
        marker, size = data[i + 1], (data[i + 2] << 8) | data[i + 3]
        # SOF0-SOF15 but DHT (C4), JPG (C8) and DAC (CC)
        if 0xC0 <= marker <= 0xCF and marker not in (0xC4, 0xC8, 0xCC):
            return data[i + 9]
        i += 2 + size
    return None


def _jpeg_decoder(seq):
    """jpegdec, but for grey JPEG frames: Debian 12's jpegdec (GStreamer
    1.22.0) fails on every one-component frame ("Buffer passed to JPEG
    library is too small") and drops it, so those go to libav's decoder."""
    import gi
    gi.require_version('Gst', '1.0')
    from gi.repository import Gst

    if not Gst.is_initialized():
        Gst.init(None)
    first = seq.frame_pattern % seq.first_index
    if jpeg_components(first) != 1:
        return 'jpegdec'
    if not Gst.ElementFactory.find('avdec_mjpeg'):
        raise RuntimeError('%s: grey JPEG frames need avdec_mjpeg '
                           '(gstreamer1.0-libav)' % seq.name)
    return 'jpegparse ! avdec_mjpeg'


def _source_description(seq):
    """The pipeline's source part; locations are set as properties later."""
    if seq.video:
        return 'filesrc name=src ! decodebin'
    png = seq.frame_pattern.lower().endswith('.png')
    return ('multifilesrc name=src caps="image/%s,framerate=30/1" ! %s'
            % ('png' if png else 'jpeg',
               'pngdec' if png else _jpeg_decoder(seq)))


def pipeline_description(seq, factory):
    """The gst-launch description of a run of @factory on @seq: its
    frames as RGB, through seq.pre first when it has one."""
    pre = ' ! %s ! videoconvert' % seq.pre if seq.pre else ''
    return ('%s ! videoconvert%s ! video/x-raw,format=RGB ! %s name=trk '
            '! fakesink name=sink sync=false async=false'
            % (_source_description(seq), pre, factory))


def chain_error(chain):
    """Why @chain is not a chain of elements gst-launch can make (a
    syntax error, an element not installed), or None."""
    import gi
    gi.require_version('Gst', '1.0')
    from gi.repository import GLib, Gst

    if not Gst.is_initialized():
        Gst.init(None)
    try:
        Gst.parse_bin_from_description(chain, True)
    except GLib.Error as e:
        return '%r: %s' % (chain, e.message)
    return None


ROI_PROPERTY = 'roi-meta-input'


def roi_support_error():
    """Why lspftracker cannot take ROI metas (no ``roi-meta-input``
    property with an ``update`` value), or None when it can."""
    import gi
    gi.require_version('Gst', '1.0')
    from gi.repository import Gst

    if not Gst.is_initialized():
        Gst.init(None)
    trk = Gst.ElementFactory.make('lspftracker', None)
    if trk is None:
        return ('no lspftracker element (GST_PLUGIN_PATH=%s)'
                % os.environ.get('GST_PLUGIN_PATH', 'unset'))
    pspec = trk.find_property(ROI_PROPERTY)
    if pspec is None:
        return ('this lspftracker (%s) has no %s property: the ROI mode '
                'needs a build with it (issue 15, branch multi); pass '
                'that build\'s gst/ folder with -p' % (
                    trk.get_factory().get_plugin().get_filename(),
                    ROI_PROPERTY))
    Gst.util_set_object_arg(trk, ROI_PROPERTY, 'update')
    value = trk.get_property(ROI_PROPERTY)
    if getattr(value, 'value_nick', None) != 'update':
        return 'lspftracker\'s %s does not take the value "update"' % (
            ROI_PROPERTY)
    return None


def run_job(seq, spec_text, max_frames=0, pixel=True, progress=True,
            roi_every=0):
    """Runs tracker @spec_text over @seq; returns per-frame outputs.

    The result dict holds, per frame: 'boxes' ((x, y, w, h) or None),
    'lost' (bool), 'confidence' (or None), 'ms' (time in the element),
    'pcc' and 'pd' (pixel accuracies against frame 1's target, or None);
    and 'frames', 'missing' (frames without a message), 'ts_mismatch'
    (messages whose timestamp is not the frame's), 'width' and 'height'
    (of the frames), 'roi_metas' (frames given a ground-truth meta) and
    'wall_s'.

    With @roi_every K > 0, frames K, 2K, ... (counting the first as 0)
    where the target is present carry their ground-truth box as a
    GstVideoRegionOfInterestMeta, and the tracker gets
    roi-meta-input=update.

    A sequence taken at a lower rate (seq.every K > 1) has its other
    frames dropped before the tracker; the frames above count the ones
    it sees.  A sequence with seq.pre has its frames pass through that
    chain of elements first.
    """
    import gi
    gi.require_version('Gst', '1.0')
    gi.require_version('GstVideo', '1.0')
    from gi.repository import Gst, GstVideo

    if not Gst.is_initialized():
        Gst.init(None)
    spec = TrackerSpec(spec_text)
    n_frames = seq.n_frames
    if max_frames and max_frames > 0:
        n_frames = min(n_frames, max_frames)
    if roi_every and spec.kind != 'lspf':
        raise ValueError('%s: ground truth as ROI metas is for lspftracker '
                         'only' % spec.label)
    if progress:
        print('  start %-12s %-40s %5d frames%s' % (
            seq.name, spec.label, n_frames,
            ', roi-every %d' % roi_every if roi_every else ''),
            file=sys.stderr, flush=True)

    if not Gst.ElementFactory.find(spec.factory):
        raise RuntimeError('no %s element: is GST_PLUGIN_PATH right? (%s)'
                           % (spec.factory,
                              os.environ.get('GST_PLUGIN_PATH', 'unset')))
    pipeline = Gst.parse_launch(pipeline_description(seq, spec.factory))
    src = pipeline.get_by_name('src')
    trk = pipeline.get_by_name('trk')
    if seq.video:
        src.set_property('location', seq.video)
    else:
        src.set_property('location', seq.frame_pattern)
        src.set_property('index', seq.first_index)
        src.set_property('stop-index', seq.first_index
                         + (n_frames - 1) * seq.every)

    # Settings first, the target last: lspftracker takes a box when its
    # width and height are set.
    trk.set_property('draw-rect', False)   # drawn pixels would skew PCC/PD
    for key, value in spec.props.items():
        if not trk.find_property(key):
            raise ValueError('%s has no property %r' % (spec.factory, key))
        Gst.util_set_object_arg(trk, key, value)
    if roi_every:
        if not trk.find_property(ROI_PROPERTY):
            raise RuntimeError(roi_support_error())
        Gst.util_set_object_arg(trk, ROI_PROPERTY, 'update')
    x, y, w, h = _initial_box(seq.boxes[0])
    for key, value in (('x', x), ('y', y), ('width', w), ('height', h)):
        trk.set_property('object-initial-' + key, value)

    boxes = [None] * n_frames
    lost = [True] * n_frames
    conf = [None] * n_frames
    ms = [None] * n_frames
    pcc = [None] * n_frames
    pd = [None] * n_frames
    pts = [None] * n_frames
    state = {'cur': -1, 'count': 0, 'raw': 0, 't_in': 0, 'template': None,
             'ts_mismatch': 0, 'messages': 0, 'done_posted': False,
             'width': None, 'height': None, 'inner': False, 'roi_metas': 0,
             'roi_flow': None}
    is_lspf = spec.kind == 'lspf'

    def with_roi_meta(pad, info, i):
        """Frame @i again, carrying its ground-truth box as a meta.

        A probe's buffer is not writable from Python (the bindings hold
        references), so a new buffer shares the frame's memory, takes its
        timestamps, flags and metas, gets the ROI meta and is chained to
        the pad in place of the frame, which is then dropped.
        """
        buf = info.get_buffer()
        nb = Gst.Buffer.new()
        nb.copy_into(buf, Gst.BufferCopyFlags.FLAGS
                     | Gst.BufferCopyFlags.TIMESTAMPS
                     | Gst.BufferCopyFlags.META
                     | Gst.BufferCopyFlags.MEMORY, 0, buf.get_size())
        rx, ry, rw, rh = _initial_box(seq.boxes[i], state['width'],
                                      state['height'])
        GstVideo.buffer_add_video_region_of_interest_meta(
            nb, 'object', rx, ry, rw, rh)
        state['roi_metas'] += 1
        state['inner'] = True
        try:
            ret = pad.chain(nb)
        finally:
            state['inner'] = False
        if ret not in (Gst.FlowReturn.OK, Gst.FlowReturn.EOS,
                       Gst.FlowReturn.FLUSHING) and not state['roi_flow']:
            state['roi_flow'] = ret
        return Gst.PadProbeReturn.DROP

    def sink_probe(pad, info):
        if state['width'] is None:
            caps = pad.get_current_caps()
            if caps is not None:
                st = caps.get_structure(0)
                state['width'] = st.get_value('width')
                state['height'] = st.get_value('height')
        if not state['inner']:
            # Frames between those of the lower rate never reach the
            # tracker.
            raw = state['raw']
            state['raw'] = raw + 1
            if raw % seq.every:
                return Gst.PadProbeReturn.DROP
        i = state['count']
        if (roi_every and not state['inner'] and 0 < i < n_frames
                and i % roi_every == 0 and seq.boxes[i] is not None):
            return with_roi_meta(pad, info, i)
        if i >= n_frames:
            # --max-frames reached (videos): stop feeding, tell the loop.
            if not state['done_posted']:
                state['done_posted'] = True
                pipeline.post_message(Gst.Message.new_application(
                    pipeline, Gst.Structure.new_empty('lspf-eval-done')))
            return Gst.PadProbeReturn.DROP
        state['count'] = i + 1
        state['cur'] = i
        buf = info.get_buffer()
        pts[i] = buf.pts
        state['t_in'] = time.perf_counter()
        return Gst.PadProbeReturn.OK

    def src_probe(pad, info):
        t_out = time.perf_counter()
        i = state['cur']
        if i < 0 or i >= n_frames:
            return Gst.PadProbeReturn.OK
        ms[i] = (t_out - state['t_in']) * 1000.0
        if pixel and (i == 0 or boxes[i] is not None):
            _pixel_step(pad, info, i)
        return Gst.PadProbeReturn.OK

    def _pixel_step(pad, info, i):
        """Template on frame 1; PCC and PD of the reported box after."""
        caps = pad.get_current_caps()
        vinfo = GstVideo.VideoInfo.new_from_caps(caps)
        buf = info.get_buffer()
        ok, mapinfo = buf.map(Gst.MapFlags.READ)
        if not ok:
            return
        try:
            stride = vinfo.stride[0]
            fh, fw = vinfo.height, vinfo.width
            data = np.frombuffer(mapinfo.data, dtype=np.uint8)
            rgb = data[:fh * stride].reshape(fh, stride)[:, :fw * 3]
            rgb = rgb.reshape(fh, fw, 3)
            if i == 0:
                patch = metrics.crop(rgb, seq.boxes[0])
                if patch is not None:
                    state['template'] = metrics.grey(patch)
            elif state['template'] is not None:
                patch = metrics.crop(rgb, boxes[i])
                if patch is not None:
                    pcc[i], pd[i] = metrics.pixel_accuracies(
                        state['template'], metrics.grey(patch))
        finally:
            buf.unmap(mapinfo)

    def on_sync(bus, msg):
        if msg.type != Gst.MessageType.ELEMENT or msg.src != trk:
            return Gst.BusSyncReply.PASS
        s = msg.get_structure()
        if s is None or s.get_name() not in ('lspftracker', 'object'):
            return Gst.BusSyncReply.PASS
        i = state['cur']
        if is_lspf:
            ok, ts = s.get_uint64('timestamp')
            if ok and pts[i] is not None and ts != pts[i]:
                # Not the frame in flight: find the frame it names.
                state['ts_mismatch'] += 1
                if ts in pts:
                    i = pts.index(ts)
        if 0 <= i < n_frames:
            state['messages'] += 1
            bx = (s.get_value('x'), s.get_value('y'), s.get_value('width'),
                  s.get_value('height'))
            boxes[i] = tuple(float(v) for v in bx)
            if is_lspf:
                lost[i] = s.get_string('state') == 'lost'
                conf[i] = s.get_value('confidence')
            else:
                # cvtracker posts only when its update succeeded: a frame
                # without a message is its only failure signal.
                lost[i] = False
        return Gst.BusSyncReply.DROP

    trk.get_static_pad('sink').add_probe(Gst.PadProbeType.BUFFER, sink_probe)
    trk.get_static_pad('src').add_probe(Gst.PadProbeType.BUFFER, src_probe)
    bus = pipeline.get_bus()
    bus.set_sync_handler(on_sync)

    t0 = time.perf_counter()
    error = None
    if pipeline.set_state(Gst.State.PLAYING) == Gst.StateChangeReturn.FAILURE:
        error = 'pipeline refused to start'
    while error is None:
        msg = bus.timed_pop_filtered(
            Gst.SECOND, Gst.MessageType.EOS | Gst.MessageType.ERROR
            | Gst.MessageType.APPLICATION)
        if msg is None:
            continue
        if msg.type == Gst.MessageType.ERROR:
            err, dbg = msg.parse_error()
            error = '%s (%s)' % (err.message, dbg)
        break
    pipeline.set_state(Gst.State.NULL)
    bus.set_sync_handler(None)
    wall = time.perf_counter() - t0
    if error is None and state['roi_flow'] is not None:
        error = 'a frame with its ROI meta was refused: %s' % (
            state['roi_flow'].value_nick)
    if error:
        raise RuntimeError('%s / %s: %s' % (seq.name, spec.label, error))

    frames = state['count']
    if frames < n_frames and (not seq.video or frames == 0):
        # A decoder drops the frames it cannot decode with a warning only.
        # (A video may end before its ground truth does.)
        raise RuntimeError('%s / %s: %d of its %d frames reached the tracker'
                           % (seq.name, spec.label, frames, n_frames))
    # The first frame only initialises cvtracker: give it the initial box.
    if frames and boxes[0] is None:
        boxes[0] = tuple(float(v) for v in (x, y, w, h))
        lost[0] = False
    missing = sum(1 for b in boxes[:frames] if b is None)
    return {
        'sequence': seq.name,
        'tracker': spec.label,
        'frames': frames,
        'boxes': boxes[:frames],
        'lost': lost[:frames],
        'confidence': conf[:frames],
        'ms': ms[:frames],
        'pcc': pcc[:frames],
        'pd': pd[:frames],
        'missing': missing,
        'messages': state['messages'],
        'ts_mismatch': state['ts_mismatch'],
        'width': state['width'],
        'height': state['height'],
        'roi_every': roi_every,
        'roi_metas': state['roi_metas'],
        'wall_s': wall,
    }
