#!/usr/bin/python3
"""Accuracy regression test: lspftracker with its defaults on a few real
sequences, through tools/eval (the lspf-eval.py code), against floors.

The floors are the measured values (docs/accuracy.md) minus a margin:
equal frames and seed give equal boxes, so the margin is room for
deliberate algorithm changes, not noise.  Raise them when the tracker
gets better.

Exit codes follow meson: 0 pass, 1 fail, 77 skip (no data, no Debian
Python with GStreamer bindings, or no decoder).
"""

import argparse
import os
import sys

SKIP = 77

# sequence: (minimum success AUC, minimum precision@20, maximum share of
# present frames reported lost, minimum share of absent frames reported
# lost or None): the defaults' measurement in docs/accuracy.md ("Signed
# orientations in the template", seed 0) less about 0.06, the
# present-frame loss plus about 6 points and the absent-frame loss less
# about 12: crossing 0.781/1.000/0.0%, girl 0.585/0.820/21.2%, book
# 0.385/0.592/51.1%, car 0.842/0.990/0.5% with 40.0% of its 85 absent
# frames lost, panda 0.440/0.814/23.3% with 85.6% of its 270, bag
# 0.523/0.585/33.8%, david 0.320/0.391/60.9%.  Car's and panda's absent
# frames were 71.8% and 100% lost with the unsigned template: the signed
# one follows the car through the tree that hides most of it and the
# panda's first steps back into the frame, both labelled absent (the
# docs' section).  Crossing (0.484 with the colour model alone) and bag
# (0.447) hold the template term and its judge; david, a target of low
# contrast (0.089), its confidence from the judge alone (docs/accuracy.md,
# "A target of low contrast judged by the template"; 0.159/0.180/75.3%
# before).  With the global search's places (global-places, 16), panda
# and bag at seed 0 were measured at 0.359/0.756/28.2% with 100% of its
# 270 absent frames lost and 0.547/0.492/32.3% (docs/accuracy.md, "The
# global search's places"), and their floors follow that, as above; over
# ten seeds the two are where they were (panda 0.443 -> 0.432, bag 0.528
# -> 0.527), so seed 0 is the one that moved.
FLOORS = {
    'crossing': (0.72, 0.94, 0.06, None),
    'girl': (0.52, 0.76, 0.27, None),
    'book': (0.32, 0.53, 0.57, None),
    'car': (0.78, 0.93, 0.07, 0.28),
    'panda': (0.30, 0.70, 0.34, 0.88),
    'bag': (0.46, 0.43, 0.40, None),
    'david': (0.26, 0.33, 0.67, None),
}
# Changed conditions (lspf-eval's --every and --pre): every frame the
# tracker is given gets its message, and the box holds the walker at a
# third of the frame rate (frames 0, 3, 6, ...: 40 of 120; 0.773
# measured) and without colour (0.782 measured).  (sequence, every,
# chain, minimum AUC)
CONDITIONS = [
    ('crossing', 3, None, 0.70),
    ('crossing', 1, 'videobalance saturation=0', 0.71),
]
# TLD sequences are MPEG-1 video: without a decoder they are left out.
MPEG_DECODERS = ('avdec_mpegvideo', 'avdec_mpeg2video', 'mpeg2dec')
TRACKER = 'lspf'


def main():
    p = argparse.ArgumentParser(description=__doc__.split('\n\n')[0])
    p.add_argument('--tools', required=True, help="the project's tools/")
    p.add_argument('--data', required=True, help='folder of sequences')
    p.add_argument('--plugin-path', default=os.environ.get(
        'LSPF_PLUGIN_DIR'), help='folder with libgstlspf.so')
    p.add_argument('--jobs', type=int, default=2)
    args = p.parse_args()

    missing = [s for s in FLOORS
               if not os.path.isdir(os.path.join(args.data, s))]
    if missing:
        print('SKIP: sequences %s not found under %s (../shared/data is '
              'not part of a fresh clone)' % (', '.join(missing), args.data))
        return SKIP
    try:
        import gi
        import numpy  # noqa: F401
        gi.require_version('Gst', '1.0')
        gi.require_version('GstVideo', '1.0')
    except (ImportError, ValueError) as e:
        print('SKIP: needs python3-gi and python3-numpy (%s)' % e)
        return SKIP

    sys.path.insert(0, args.tools)
    from eval import driver, sequences

    if args.plugin_path:
        driver.setup_environment(args.plugin_path)
    from gi.repository import Gst
    Gst.init(None)
    for factory in ('multifilesrc', 'jpegdec', 'videoconvert', 'fakesink'):
        if not Gst.ElementFactory.find(factory):
            print('SKIP: no %s element' % factory)
            return SKIP
    if not Gst.ElementFactory.find('lspftracker'):
        print('FAIL: lspftracker not found (GST_PLUGIN_PATH=%s)'
              % os.environ.get('GST_PLUGIN_PATH'))
        return 1

    seqs = sequences.find_sequences(list(FLOORS), args.data)
    if not any(Gst.ElementFactory.find(d) for d in MPEG_DECODERS):
        videos = [q for q in seqs if q.video]
        print('no MPEG-1 decoder (%s): leaving out %s'
              % (', '.join(MPEG_DECODERS), ', '.join(q.name for q in videos)))
        seqs = [q for q in seqs if not q.video]
    scores = driver.run_all(seqs, [TRACKER], jobs=args.jobs, pixel=False)
    failures = []
    for q in seqs:
        s = scores[(q.name, TRACKER)]
        auc_min, p20_min, lost_max, absent_min = FLOORS[q.name]
        print('%-10s AUC %.3f (floor %.2f)  P@20 %.3f (floor %.2f)  '
              'present lost %.1f%% (max %.0f%%)  %d frames, %d without a '
              'message' % (q.name, s['auc'], auc_min, s['p20'], p20_min,
                           100 * s['lost_present'], 100 * lost_max,
                           s['run_frames'], s['run_missing']))
        if s['run_frames'] != q.n_frames:
            failures.append('%s: %d of %d frames came through'
                            % (q.name, s['run_frames'], q.n_frames))
        if s['run_missing'] or s['run_ts_mismatch']:
            failures.append('%s: %d frames without a message, %d messages '
                            'with another frame\'s timestamp' % (
                                q.name, s['run_missing'],
                                s['run_ts_mismatch']))
        if s['auc'] < auc_min:
            failures.append('%s: AUC %.3f < %.2f' % (q.name, s['auc'],
                                                     auc_min))
        if s['p20'] < p20_min:
            failures.append('%s: P@20 %.3f < %.2f' % (q.name, s['p20'],
                                                      p20_min))
        if s['lost_present'] > lost_max:
            failures.append('%s: %.1f%% of present frames lost > %.0f%%' % (
                q.name, 100 * s['lost_present'], 100 * lost_max))
        if absent_min is not None:
            print('%-10s absent lost %.1f%% (floor %.0f%%) of %d frames'
                  % ('', 100 * s['lost_absent'], 100 * absent_min,
                     s['absent']))
            if not s['absent'] or s['lost_absent'] < absent_min:
                failures.append('%s: %.1f%% of absent frames lost < %.0f%%'
                                % (q.name, 100 * s['lost_absent'],
                                   100 * absent_min))
    # A chain gst-launch cannot make is refused before any run.
    bad = driver.runner.chain_error('nosuchelement-lspf x=1')
    print('a chain with an unknown element: %s' % bad)
    if not bad or 'nosuchelement-lspf' not in bad:
        failures.append('--pre: an unknown element is not reported')
    for name, every, pre, auc_min in CONDITIONS:
        what = name + (' at 1/%d of its frame rate' % every
                       if every > 1 else '') + (' through %s' % pre
                                                if pre else '')
        why = pre and driver.runner.chain_error(pre)
        if why:
            print('%s: left out, %s' % (what, why))
            continue
        seq = sequences.find_sequences([name], args.data, every, pre)[0]
        s = driver.run_all([seq], [TRACKER], jobs=1, pixel=False,
                           progress=False)[(name, TRACKER)]
        print('%s: AUC %.3f (floor %.2f), %d of %d frames, %d without a '
              'message' % (what, s['auc'], auc_min, s['run_frames'],
                           seq.n_frames, s['run_missing']))
        if (s['run_frames'] != seq.n_frames or s['run_missing']
                or s['run_ts_mismatch']):
            failures.append('%s: %d of %d frames came through, %d without '
                            'a message, %d timestamp mismatches' % (
                                what, s['run_frames'], seq.n_frames,
                                s['run_missing'], s['run_ts_mismatch']))
        if s['auc'] < auc_min:
            failures.append('%s: AUC %.3f < %.2f' % (what, s['auc'],
                                                     auc_min))
    for f in failures:
        print('FAIL: ' + f)
    if not failures:
        print('PASS: %d sequences above their floors' % len(seqs))
    return 1 if failures else 0


if __name__ == '__main__':
    sys.exit(main())
