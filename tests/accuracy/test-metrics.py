#!/usr/bin/python3
"""Unit test of tools/eval's measures on hand-made runs: the numbers in
docs/accuracy.md come from these functions, so each is checked against
values worked out by hand.  Needs numpy only (no GStreamer, no data).

Exit codes follow meson: 0 pass, 1 fail, 77 skip (no numpy).
"""

import argparse
import math
import sys

SKIP = 77


def close(a, b, eps=1e-9):
    return abs(a - b) <= eps


def check_heldout_layout(heldout, check):
    """tools/heldout.py's layout of one sequence from a repository made
    here."""
    import os
    import subprocess
    import tempfile

    with tempfile.TemporaryDirectory() as d:
        src = os.path.join(d, 'src')
        os.makedirs(os.path.join(src, 'seq', 'img'))
        for i in range(4):
            with open(os.path.join(src, 'seq', 'img', '%03d.jpg' % i),
                      'wb') as f:
                f.write(b'frame %d' % i)
        with open(os.path.join(src, 'seq', 'gt.txt'), 'w') as f:
            f.write('1,2,3,4\r\n\r\n5,6,7,8\r\n9,9,9,9\r\n')
        git = ['git', '-C', src, '-c', 'user.name=t', '-c', 'user.email=t@t']
        subprocess.run(['git', 'init', '-q', src], check=True)
        subprocess.run(git + ['add', '.'], check=True)
        subprocess.run(git + ['commit', '-q', '-m', 'seq'], check=True)
        commit = subprocess.run(git + ['rev-parse', 'HEAD'], check=True,
                                capture_output=True, text=True).stdout.strip()
        e = {'name': 'one', 'repo': 'o/n', 'commit': commit,
             'first': 'seq/img/001.jpg', 'last': 'seq/img/002.jpg',
             'frames': 2, 'gt': 'seq/gt.txt', 'layout': 'otb'}
        out = heldout.lay_out(e, os.path.join(d, 'repos'), src,
                              os.path.join(d, 'out'))
        got = sorted(os.listdir(os.path.join(out, 'img')))
        with open(os.path.join(out, 'groundtruth_rect.txt')) as f:
            gt = f.read()
        with open(os.path.join(out, 'img', '0001.jpg'), 'rb') as f:
            first = f.read()
        check('heldout: frames first to last, renumbered, copied as they are',
              got == ['0001.jpg', '0002.jpg'] and first == b'frame 1')
        check('heldout: ground truth without blank rows, CRLF or rows past '
              'the frames', gt == '1,2,3,4\n5,6,7,8\n')
        try:
            heldout.lay_out(dict(e, frames=3), os.path.join(d, 'repos'),
                            src, os.path.join(d, 'out'))
            check('heldout: a frame count that differs is refused', False)
        except RuntimeError:
            check('heldout: a frame count that differs is refused', True)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument('--tools', required=True, help='the tools/ folder')
    args = ap.parse_args()
    try:
        import numpy  # noqa: F401
    except ImportError:
        print('SKIP: numpy is not installed (apt install python3-numpy)')
        return SKIP
    sys.path.insert(0, args.tools)
    from eval import coredump, driver, metrics, report

    failures = []

    def check(what, ok):
        if not ok:
            failures.append(what)
        print('%s: %s' % ('ok' if ok else 'FAIL', what))

    # iou and centre error.
    check('iou of a box with itself is 1',
          close(metrics.iou((0, 0, 10, 10), (0, 0, 10, 10)), 1.0))
    check('iou of half-shifted boxes is 1/3',
          close(metrics.iou((0, 0, 10, 10), (5, 0, 10, 10)), 50 / 150))
    check('iou of touching boxes is 0',
          metrics.iou((0, 0, 10, 10), (10, 0, 10, 10)) == 0.0)
    check('iou with no box is 0', metrics.iou((0, 0, 10, 10), None) == 0.0)
    check('centre error 3-4-5',
          close(metrics.centre_error((0, 0, 10, 10), (3, 4, 10, 10)), 5.0))
    check('centre error with no box is infinite',
          math.isinf(metrics.centre_error((0, 0, 10, 10), None)))

    # One run of 8 frames; frame 0 initialises and is not scored.
    g = (100, 100, 20, 20)
    gt = [g, g, g, g, g, g, None, None]
    res = {
        'boxes': [g,
                  g,                      # IoU 1, tracking
                  (105, 100, 20, 20),     # IoU 15*20/500 = 0.6, lost: on
                  (200, 200, 20, 20),     # IoU 0, lost: off
                  (200, 200, 20, 20),     # IoU 0, tracking: off
                  None,                   # no box, lost
                  (0, 0, 20, 20),         # absent, lost
                  (0, 0, 20, 20)],        # absent, tracking
        'lost': [False, False, True, True, False, True, True, False],
        'confidence': [None, 0.9, 0.4, 0.3, 0.8, None, 0.2, 0.6],
        'pcc': [None] * 8, 'pd': [None] * 8, 'ms': [1.0] * 8,
    }
    s = metrics.evaluate(gt, res)
    check('5 present frames scored, 2 absent',
          s['scored'] == 5 and s['absent'] == 2)
    check('absent→lost 1/2', close(s['lost_absent'], 0.5))
    check('present→lost 3/5', close(s['lost_present'], 0.6))
    check('2 frames on the target, 1 of them lost',
          s['on_target'] == 2 and close(s['lost_on_target'], 0.5))
    check('2 boxes off the target, 1 of them tracking',
          s['off_target'] == 2 and close(s['tracking_off_target'], 0.5))
    check('box off target (or none) on 3/5', close(s['box_off'], 0.6))
    # On target: frame 1 (IoU 1) and frame 2, 5 px to the right (0.6);
    # at the true centre both would be 1, at the true size they are.
    check('IoU on target (1 + 0.6) / 2', close(s['iou_on'], 0.8))
    check('IoU on target at the true centre 1',
          close(s['iou_on_centred'], 1.0))
    check('IoU on target at the true size (1 + 0.6) / 2',
          close(s['iou_on_sized'], 0.8))
    check('IoU on target at the true area (1 + 0.6) / 2',
          close(s['iou_on_scaled'], 0.8))
    # A box of the true centre, twice as wide as tall (30 x 15): IoU
    # 300 / 550; at the true area (400) with its aspect, 20 x 10 sqrt 2
    # px of overlap; at the true size, 1.
    w = (95, 102.5, 30, 15)
    s2 = metrics.evaluate([g, g], {'boxes': [g, w], 'lost': [False] * 2,
                                   'confidence': [None] * 2,
                                   'pcc': [None] * 2, 'pd': [None] * 2,
                                   'ms': [1.0] * 2})
    a = 200 * math.sqrt(2)
    check('IoU of the wide box 300 / 550', close(s2['iou_on'], 300 / 550.0))
    check('its IoU at the true area, its own aspect',
          close(s2['iou_on_scaled'], a / (800 - a)))
    check('its IoU at the true size 1', close(s2['iou_on_sized'], 1.0))
    # Success: IoU 1 is above all 21 thresholds but 1.0, IoU 0.6 above
    # 0, 0.05, ..., 0.55 (12 of them), IoU 0 above none.
    check('success AUC (20 + 12) / 21 / 5',
          close(s['auc'], (20 + 12) / 21.0 / 5))
    # Centre errors 0, 5, 141, 141, inf: 2 of 5 within 20 px.
    check('precision at 20 px 2/5', close(s['p20'], 0.4))


    # Long-term precision, recall and F (VOT) on the same run.  The
    # predictions (a box, not lost) are frames 1 (IoU 1), 4 (IoU 0) and 7
    # (absent: IoU 0): Pr = 1/3; Re = 1 / 5 present frames; F = 2 Pr Re /
    # (Pr + Re) = (2/15) / (8/15) = 1/4.
    check('3 predictions', s['predictions'] == 3)
    check('long-term Pr 1/3', close(s['lt_pr'], 1 / 3.0))
    check('long-term Re 1/5', close(s['lt_re'], 0.2))
    check('long-term F 1/4', close(s['lt_f'], 0.25))
    check('F of Pr 1, Re 0 is 0', metrics.f_score(1.0, 0.0) == 0.0)
    check('F of 0.5 and 1 is 2/3', close(metrics.f_score(0.5, 1.0), 2 / 3.0))
    check('no prediction: Pr 1, Re 0 (the VOT toolkit\'s rule)',
          metrics.longterm_pr_re([0.5, 0.7], [False, False], 2) == (1.0,
                                                                    0.0))
    # F-max: thresholds [inf, 0.9, 0.8, 0.6, 0.4, 0.3, 0.2, -inf] (frame 5
    # has no box, so no confidence).  At 0.4 the predictions are frames 1,
    # 2, 4, 7: IoU 1 + 0.6 over 4 frames, Pr 0.4, Re 1.6 / 5 = 0.32, F =
    # 0.256 / 0.72 = 0.3556, the highest (0.9: 1/3; 0.8: 0.286; 0.6: 0.25;
    # 0.3: 0.32; 0.2 and -inf: 0.291; inf: 0).
    check('thresholds are the confidences, highest first, between +-inf',
          metrics.determine_thresholds(res['confidence'][1:]) ==
          [math.inf, 0.9, 0.8, 0.6, 0.4, 0.3, 0.2, -math.inf])
    check('F-max 0.256 / 0.72 at threshold 0.4, Pr 0.4, Re 0.32',
          close(s['fmax'], 0.256 / 0.72) and s['fmax_threshold'] == 0.4
          and close(s['fmax_pr'], 0.4) and close(s['fmax_re'], 0.32))
    # Over two sequences: the second's 2 present frames have IoU 0 at
    # confidence 0.1, so it has no prediction above 0.1 and counts Pr 1,
    # Re 0 there.  At 0.4: Pr (0.4 + 1) / 2 = 0.7, Re (0.32 + 0) / 2 =
    # 0.16, F = 0.224 / 0.86 = 0.2605, the highest (0.9: 0.182, 0.8:
    # 0.176, 0.6: 0.174, 0.3: 0.258, 0.2: 0.255, 0.1: 0.145).  Counting
    # such a sequence Pr 0 would give 0.178, leaving it out 1/3 at 0.9.
    lt1 = (s['lt_frames']['iou'], s['lt_frames']['confidence'], 5)
    lt2 = ([0.0, 0.0], [0.1, 0.1], 2)
    fm = metrics.f_max([lt1, lt2])
    check('F-max over sequences 0.224 / 0.86 at 0.4 (no prediction: Pr 1)',
          close(fm['f'], 0.224 / 0.86) and fm['threshold'] == 0.4
          and close(fm['pr'], 0.7) and close(fm['re'], 0.16))
    # Ties go to the first (highest) threshold, as the toolkit's
    # f_curve.index(max(f_curve)): 0.8 and -inf both give F 0.5 here.
    fm = metrics.f_max([([0.5, 0.5], [0.8, 0.8], 2)])
    check('F-max tie: the first threshold',
          fm['threshold'] == 0.8 and close(fm['f'], 0.5))
    check('F-max without confidences (cvtracker) is n/a (None)',
          metrics.f_max([([1.0, 0.5], [None, None], 2)]) is None)
    # More scores than the resolution: 200 scores 199..0, delta = 200 //
    # 98 = 2, ranks round(linspace(2, 198, 98)): the first 197, the 51st
    # rank 2 + 50 * 196 / 97 = 103.03 -> 103, score 96, the last 1.
    th = metrics.determine_thresholds(list(range(200)) + [float('nan')])
    check('100 thresholds from 200 scores: 197, ..., 96, ..., 1',
          len(th) == 100 and th[0] == math.inf and th[-1] == -math.inf
          and th[1] == 197 and th[51] == 96 and th[-2] == 1)

    # The long-term IoU of boxes cut to the frame (the toolkit's bounded
    # overlap): a true box half outside the frame and the tracker's box
    # on its inside half give IoU 0.5 (AUC) but 1 once both are cut.
    gtb = [(0, 0, 10, 10), (-10, 0, 20, 20)]
    rb = {'boxes': [(0, 0, 10, 10), (0, 0, 10, 20)], 'lost': [False] * 2,
          'confidence': [1.0, 1.0], 'pcc': [None] * 2, 'pd': [None] * 2,
          'ms': [1.0] * 2, 'width': 100, 'height': 100}
    sb = metrics.evaluate(gtb, rb)
    check('bounded long-term IoU 1 where the OTB IoU is 1/2',
          close(sb['mean_iou'], 0.5) and close(sb['lt_pr'], 1.0)
          and close(sb['lt_re'], 1.0))

    # The two state goals are separate tests of each frame: an empty box
    # with its centre inside the true box is on the target (its centre is)
    # and off it (it overlaps nothing).
    se = metrics.evaluate([g, g], {'boxes': [g, (110, 110, 0, 0)],
                                   'lost': [False, False],
                                   'pcc': [None] * 2, 'pd': [None] * 2,
                                   'ms': [1.0] * 2})
    check('an empty box inside the target: on target and off it',
          se['on_target'] == 1 and se['off_target'] == 1
          and close(se['tracking_off_target'], 1.0))

    # cvtracker's failed frames both ways.  Frames 2, 3 and 5 have no
    # message (no box, lost), frame 4's box is off the target, frame 5 is
    # absent.
    gc = [g, g, g, g, g, None]
    off = (200, 200, 20, 20)
    cv = {'boxes': [g, g, None, None, off, None],
          'lost': [False, False, True, True, False, True],
          'confidence': [None] * 6, 'pcc': [None] * 6, 'pd': [None] * 6,
          'ms': [1.0] * 6}
    sbv = metrics.evaluate(gc, cv)
    # (b): IoU 1, 0, 0, 0 on the 4 present frames; predictions 1 and 4:
    # Pr 1/2, Re 1/4, F 1/3; the absent frame lost.
    check('(b) AUC 20 / 21 / 4', close(sbv['auc'], 20 / 21.0 / 4))
    check('(b) Pr 1/2, Re 1/4, F 1/3',
          close(sbv['lt_pr'], 0.5) and close(sbv['lt_re'], 0.25)
          and close(sbv['lt_f'], 1 / 3.0))
    check('(b) the absent frame lost, the off-target box tracking',
          close(sbv['lost_absent'], 1.0)
          and close(sbv['tracking_off_target'], 1.0)
          and sbv['off_target'] == 1)
    held = metrics.held(cv)
    check('(a) holds the last box and never says lost',
          held['boxes'] == [g, g, g, g, off, off] and not any(held['lost'])
          and cv['boxes'][2] is None)
    sa = metrics.evaluate(gc, held)
    # (a): IoU 1, 1, 1, 0 on the present frames, a box on the absent one:
    # Pr 3/5, Re 3/4, F 0.9 / 1.35 = 2/3.
    check('(a) AUC 60 / 21 / 4', close(sa['auc'], 60 / 21.0 / 4))
    check('(a) Pr 3/5, Re 3/4, F 2/3',
          close(sa['lt_pr'], 0.6) and close(sa['lt_re'], 0.75)
          and close(sa['lt_f'], 2 / 3.0))
    check('(a) the absent frame not lost, 3 boxes on target none lost',
          close(sa['lost_absent'], 0.0) and sa['on_target'] == 3
          and close(sa['lost_on_target'], 0.0))

    # ROI mode: metas on frames 2 and 4 (K = 2; frame 6 is absent): the
    # box took the meta on frame 2 (IoU 1), not on frame 4 (IoU 0).
    sr = metrics.evaluate(gc + [None], dict(
        cv, boxes=[g, g, g, None, off, None, None], roi_every=2,
        lost=[False] * 7, confidence=[None] * 7, pcc=[None] * 7,
        pd=[None] * 7, ms=[1.0] * 7))
    check('ROI mode: 2 meta frames, 1 of them taken',
          sr['roi_frames'] == 2 and close(sr['roi_taken'], 0.5))
    check('no ROI mode: no meta frames',
          s['roi_frames'] == 0 and math.isnan(s['roi_taken']))

    # The driver's rows: cvtracker in both conventions, seeds, ROI runs.
    rows, groups = driver.plan(['lspf', 'lspf:spread=4', 'cv:CSRT'],
                               seeds=[0, 2], roi_every=[10])
    labels = [r.label for r in rows]
    check('rows: seeds per lspf spec, ROI runs, cv (a) and (b)',
          labels == ['lspf:seed=0', 'lspf:seed=2', 'lspf:seed=0 roi-every=10',
                     'lspf:seed=2 roi-every=10', 'lspf:spread=4,seed=0',
                     'lspf:spread=4,seed=2', 'lspf:spread=4,seed=0 '
                     'roi-every=10', 'lspf:spread=4,seed=2 roi-every=10',
                     'cv:CSRT (a)', 'cv:CSRT (b)'])
    check('seed groups', [g_[1] for g_ in groups] == [
        ['lspf:seed=0', 'lspf:seed=2'],
        ['lspf:seed=0 roi-every=10', 'lspf:seed=2 roi-every=10'],
        ['lspf:spread=4,seed=0', 'lspf:spread=4,seed=2'],
        ['lspf:spread=4,seed=0 roi-every=10',
         'lspf:spread=4,seed=2 roi-every=10']])
    check('cv rows share one run, in conventions a and b',
          [(r.run, r.convention) for r in rows[-2:]] ==
          [(('cv:CSRT', 0), 'a'), (('cv:CSRT', 0), 'b')])
    try:
        driver.plan(['lspf:seed=3'], seeds=[0])
        check('a spec with its own seed is refused with --seeds', False)
    except ValueError:
        check('a spec with its own seed is refused with --seeds', True)

    class Seq:
        name, boxes = 'q', gc
    sc = driver.score_rows([Seq], driver.plan(['cv:KCF'])[0],
                           {('q', ('cv:KCF', 0)): cv})
    check('score_rows scores (a) held and (b) as run',
          close(sc[('q', 'cv:KCF (a)')]['auc'], sa['auc'])
          and close(sc[('q', 'cv:KCF (b)')]['auc'], sbv['auc']))

    # Halves and means over sequences: F is taken from the mean Pr and Re,
    # not the mean of the sequences' F: (Pr, Re) = (1, 0.2) and (0.2, 1)
    # have F 1/3 each, but their means (0.6, 0.6) give F 0.6.
    check('the halves by name',
          report.halves(['bag', 'david', 'other', 'car']) ==
          [('A', ['bag', 'car']), ('B', ['david'])])
    r1 = dict(s, lt_pr=1.0, lt_re=0.2, lt_f=1 / 3.0, auc=0.5)
    r2 = dict(s, lt_pr=0.2, lt_re=1.0, lt_f=1 / 3.0, auc=0.1)
    r3 = dict(s, lt_pr=0.5, lt_re=0.5, lt_f=0.5, auc=0.9)
    hs = {('bag', 't'): r1, ('car', 't'): r2, ('david', 't'): r3}
    sa_ = report.summarise(hs, ['t'], ['bag', 'car'])['t']
    check('half A: F 0.6 of the mean Pr and Re, AUC 0.3',
          close(sa_['lt_f'], 0.6) and close(sa_['auc'], 0.3))
    sall = report.summarise(hs, ['t'])['t']
    check('all: Pr 17/30, Re 17/30, F 17/30, AUC 0.5',
          close(sall['lt_pr'], 1.7 / 3) and close(sall['lt_f'], 1.7 / 3)
          and close(sall['auc'], 0.5))
    md = report.markdown(hs, ['bag', 'car', 'david'], ['t'])
    check('the report has both halves and the per-sequence F',
          '## Both halves' in md and 'half A: bag, car; half B: david' in md
          and '| `t` | 0.333 | 0.333 | 0.500 | **0.600** | **0.500** | '
          '**0.567** |' in md)

    # Seeds: a group's figure is the mean of its members' figures.
    hs2 = dict(hs)
    hs2.update({(q, 'u'): dict(v, auc=v['auc'] + 0.1)
                for (q, _), v in hs.items()})
    md = report.markdown(hs2, ['bag', 'car', 'david'], ['t', 'u'],
                         groups=[('t+u', ['t', 'u'])])
    check('the seed mean above its seeds',
          md.index('**`t+u`**') < md.index('| `t` |')
          and '| **`t+u`** | 0.550 | 0.150 | 0.950 | **0.350** | **0.950** | '
          '**0.550** |' in md)

    # The report's header counts absent frames over the frames evaluated.
    import importlib.util
    import os
    spec = importlib.util.spec_from_file_location(
        'lspf_eval', os.path.join(args.tools, 'lspf-eval.py'))
    tool = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(tool)

    class Q:
        name, boxes, n_frames = 'q', [g, None, g, None, None], 5
    check('absent frames counted over -n frames',
          tool._sequence_note(Q, 3) == 'q (3 frames, 1 absent)'
          and tool._sequence_note(Q, 0) == 'q (5 frames, 3 absent)')

    # scores.json: undefined figures are null, not NaN.
    import json
    import tempfile
    with tempfile.TemporaryDirectory() as d:
        path = os.path.join(d, 'scores.json')
        report.write_json({('a', 't'): dict(s, pcc=float('nan'),
                                            fmax_threshold=-math.inf)}, path)
        text = open(path).read()
        data = json.loads(text)
    check('scores.json: null for NaN and infinity, no NaN token',
          'NaN' not in text and 'Infinity' not in text
          and data['a|t']['pcc'] is None
          and data['a|t']['fmax_threshold'] is None
          and close(data['a|t']['lt_f'], 0.25))

    # core-halves --hold-lost: a lost frame shows the last tracked box;
    # lost frames before any tracked one keep their own.
    held = coredump.hold_lost(['a', 'b', 'c', 'd', 'e', 'f'],
                              [True, False, True, True, False, True])
    check('hold_lost: lost frames hold the last tracked box',
          held == ['a', 'b', 'b', 'b', 'e', 'e'])

    # core-halves --save / --against: runs kept, then compared in pairs.
    def run_(auc, pr, re):
        return {'auc': auc, 'lt_pr': pr, 'lt_re': re,
                'lt_f': metrics.f_score(pr, re), 'lost_absent': None}
    base = {('p', 0): run_(0.5, 0.5, 0.5), ('q', 0): run_(0.3, 0.5, 0.5),
            ('p', 1): run_(0.4, 0.5, 0.5), ('q', 1): run_(0.2, 0.5, 0.5),
            ('r', 0): run_(0.9, 0.9, 0.9)}
    new = {('p', 0): run_(0.6, 0.7, 0.7), ('q', 0): run_(0.3, 0.5, 0.5),
           ('p', 1): run_(0.4, 0.5, 0.5), ('q', 1): run_(0.1, 0.3, 0.3)}
    with tempfile.TemporaryDirectory() as d:
        path = os.path.join(d, 'runs.json')
        kept = dict(base)
        kept['n', 0] = dict(run_(0.1, 0.1, 0.1), iou_per_frame=[1.0],
                            pcc=float('nan'))
        report.write_runs(kept, path, {'keys': ['k=1']})
        back, meta = report.read_runs(path)
    check('runs saved: keyed by sequence and seed, lists dropped, NaN '
          'as null',
          meta == {'keys': ['k=1']} and back[('p', 1)] == base[('p', 1)]
          and 'iou_per_frame' not in back[('n', 0)]
          and back[('n', 0)]['pcc'] is None and len(back) == 6)
    pd_ = report.paired(back, new, [('G', ['p', 'q', 'r'])])['G']
    # Seed 0: AUC (0.6 + 0.3) / 2 - (0.5 + 0.3) / 2 = +0.05, F 0.6 - 0.5;
    # seed 1: -0.05, F -0.1.  Sequences: p +0.05, q -0.05 (AUC), p +0.1,
    # q -0.1 (F).  r is in base alone: left out.
    check('paired: the seeds\' mean change and its standard error',
          pd_['seeds'] == 2 and pd_['sequences'] == 2
          and close(pd_['auc_seed'][0], 0.0)
          and close(pd_['auc_seed'][1], 0.05)
          and close(pd_['f_seed'][0], 0.0)
          and close(pd_['f_seed'][1], 0.1))
    check('paired: per sequence, mean over its seeds, counted up and down',
          close(pd_['auc_seq'][0], 0.0) and close(pd_['auc_seq'][1], 0.05)
          and close(pd_['f_seq'][1], 0.1)
          and pd_['auc_up'] == 1 and pd_['auc_down'] == 1)
    one = report.paired({('p', 0): base[('p', 0)]},
                        {('p', 0): new[('p', 0)]}, [('G', ['p'])])['G']
    check('paired: one seed has no standard error',
          close(one['auc_seed'][0], 0.1) and one['auc_seed'][1] is None
          and report.paired(base, new, [('H', ['x'])]) == {})

    # Pooling over sequences: by frames for the shares, plain means else.
    s2 = dict(s, scored=15, box_off=0.2, lost_present=0.0, auc=0.0)
    summ = report.summarise({('a', 't'): s, ('b', 't'): s2}, ['t'])['t']
    check('box off target pooled over frames (3 + 3) / 20',
          close(summ['box_off'], 6 / 20.0))
    check('present→lost pooled over frames 3 / 20',
          close(summ['lost_present'], 3 / 20.0))
    check('AUC a mean of the sequences',
          close(summ['auc'], s['auc'] / 2))
    md = report.markdown({('a', 't'): s, ('b', 't'): s2}, ['a', 'b'], ['t'])
    check('the report has the box-off column and table',
          'box off target %' in md and '| `t` | 60.0 | 20.0 |' in md)

    # The paper's Tables 2-3: the paper's tracker and the defaults apart,
    # seeds averaged, a lone spec no table.
    from eval import paper
    specs = paper.paper_specs()
    check("eight specs of the paper's tracker, each measure, search off "
          "and on", len(set(specs)) == 8 and all(
              ','.join(paper.PAPER_SETTINGS.split()) in t for t in specs))
    tab = {}
    for k, t in enumerate(specs):
        for d in (0, 1):
            tab[('a', driver.with_property(t, 'seed', d))] = dict(
                s, auc=0.1 * k + 0.05 * d)
    tab[('a', 'lspf:distance=chi-square')] = dict(s, auc=0.9)
    tab[('a', 'lspf:local-search=false')] = dict(s, auc=0.8)
    tab[('a', 'lspf:spread=3')] = dict(s, auc=0.7)
    md = report.paper_tables(tab, [t for _, t in tab])
    check("paper tables: the paper's tracker's and the defaults' apart",
          md.count('### Table 2') == 2 and md.count('### Table 3') == 2
          and "the paper's tracker" in md and "the element's defaults" in md)
    check('paper tables: seeds averaged (chi-square, search off: '
          '0.1 + 0.025)', '| chi-square | ' in md and '| 0.125 |' in md)
    check('paper tables: a lone spec makes none', '0.700' not in md
          and 'spread=3' not in md)

    # The paper's pixel measures.
    import numpy as np
    tpl = np.arange(64, dtype=np.float64).reshape(8, 8)
    pcc, pd = metrics.pixel_accuracies(tpl, tpl * 2 + 10)
    check('PCC is 100 under gain and offset', close(pcc, 100.0, 1e-6))
    pcc, pd = metrics.pixel_accuracies(tpl, tpl.copy())
    check('PD of the same patch is 100', close(pd, 100.0))
    check('no patch gives no pixel measures',
          metrics.pixel_accuracies(tpl, None) == (None, None))

    # A sequence at a lower frame rate: frames 0, K, 2K, ... and their
    # boxes, from a hand-made OTB folder (the files are never decoded).
    import os
    import tempfile
    from eval import sequences
    with tempfile.TemporaryDirectory() as d:
        os.mkdir(os.path.join(d, 'img'))
        rows = []
        for i in range(10):
            open(os.path.join(d, 'img', '%04d.jpg' % (i + 1)), 'w').close()
            rows.append('NaN,NaN,NaN,NaN' if i == 3 else
                        '%d,5,10,20' % i)
        with open(os.path.join(d, 'groundtruth_rect.txt'), 'w') as f:
            f.write('\n'.join(rows) + '\n')
        full = sequences.Sequence(d)
        low = sequences.Sequence(d, 3)
        check('every=1 keeps all 10 frames', full.n_frames == 10
              and full.every == 1)
        check('every=3 keeps frames 0, 3, 6, 9 and their boxes',
              low.n_frames == 4 and low.every == 3
              and low.boxes == [full.boxes[i] for i in (0, 3, 6, 9)]
              and low.boxes[1] is None
              and [os.path.basename(f) for f in low.frame_files]
              == ['0001.jpg', '0004.jpg', '0007.jpg', '0010.jpg'])
        try:
            sequences.Sequence(d, 0)
            check('every=0 is refused', False)
        except sequences.SequenceError:
            check('every=0 is refused', True)
        # Changed conditions: the chain between two conversions, before
        # the tracker; none without one.
        from eval import runner
        grey = sequences.Sequence(d, pre='videobalance saturation=0')
        desc = runner.pipeline_description(grey, 'lspftracker')
        check('the frames pass through --pre before the tracker',
              'videoconvert ! videobalance saturation=0 ! videoconvert ! '
              'video/x-raw,format=RGB ! lspftracker name=trk' in desc)
        check('no chain without --pre', 'videobalance' not in
              runner.pipeline_description(full, 'lspftracker'))

        # Grey JPEG frames: told by their frame header, and sent past
        # jpegdec, which drops them.
        def jpeg(path, components):
            app0 = b'\xff\xe0\x00\x10JFIF\x00\x01\x01\x00\x00\x01' \
                b'\x00\x01\x00\x00'
            sof = bytes([0xff, 0xc0, 0, 8 + 3 * components, 8, 0, 16, 0, 16,
                         components]) + b'\x01\x11\x00' * components
            with open(path, 'wb') as f:
                f.write(b'\xff\xd8' + app0 + sof + b'\xff\xd9')
        first = os.path.join(d, 'img', '0001.jpg')
        jpeg(first, 3)
        colour = runner.jpeg_components(first)
        desc_colour = runner.pipeline_description(full, 'lspftracker')
        jpeg(first, 1)
        check('a JPEG frame header gives its components (3, 1)',
              colour == 3 and runner.jpeg_components(first) == 1)
        check('colour JPEG frames go to jpegdec',
              '! jpegdec ! videoconvert' in desc_colour)
        try:
            desc_grey = runner.pipeline_description(full, 'lspftracker')
            check('grey JPEG frames go to avdec_mjpeg',
                  'jpegparse ! avdec_mjpeg ! videoconvert' in desc_grey)
        except RuntimeError as e:
            check('without avdec_mjpeg, grey JPEG frames are refused',
                  'avdec_mjpeg' in str(e))

    # The held-out set's list, and its layout from a repository.
    import importlib.util
    spec = importlib.util.spec_from_file_location(
        'heldout', os.path.join(args.tools, 'heldout.py'))
    heldout = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(heldout)
    entries = heldout.load()
    names = [e['name'] for e in entries]
    shipped = {q for _, m in report.HALVES for q in m}
    check('heldout.json: 49 sequences, each once, none of the shipped 8',
          len(names) == 49 and len(set(names)) == 49
          and not shipped & set(names))
    check('heldout.json: first and last frame in one folder, a commit each',
          all(os.path.dirname(e['first']) == os.path.dirname(e['last'])
              and len(e['commit']) == 40 and e['frames'] > 0
              and e['layout'] in ('otb', 'vot') for e in entries))
    import shutil
    if not shutil.which('git'):
        print('skip: no git, so no layout of a held-out sequence')
    else:
        check_heldout_layout(heldout, check)

    # cue-separation.py: the ROC area and the frames' classes.
    spec = importlib.util.spec_from_file_location(
        'cue_separation', os.path.join(args.tools, 'cue-separation.py'))
    cues = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(cues)
    check('ROC area: 1 when every on value is above, 0 below, ties half',
          cues.roc_auc([3, 4], [1, 2]) == 1.0
          and cues.roc_auc([1, 2], [3, 4]) == 0.0
          and cues.roc_auc([1, 1], [1]) == 0.5
          and close(cues.roc_auc([1, 3], [2]), 0.5)
          and math.isnan(cues.roc_auc([], [1])))
    check('on: centre in the true box; off: apart or absent; else none',
          cues.label((0, 0, 10, 10), (2, 2, 4, 4)) == 'on'
          and cues.label((0, 0, 10, 10), (20, 0, 4, 4)) == 'off'
          and cues.label(None, (2, 2, 4, 4)) == 'off'
          and cues.label((0, 0, 10, 10), (8, 8, 6, 6)) is None)
    # Tracked at PSR 20 and 40, lost, then taken back at 15 by a
    # whole-frame search on the target and, after a second loss, at 60
    # off it (the target absent).
    dump = [(0, 1, (0, 0, 4, 4), {'psr': '-1', 'g': '0'}),
            (1, 1, (0, 0, 4, 4), {'psr': '20', 'g': '0'}),
            (2, 1, (0, 0, 4, 4), {'psr': '40', 'g': '0'}),
            (3, 2, (9, 9, 4, 4), {'psr': '5', 'g': '0'}),
            (4, 1, (1, 1, 4, 4), {'psr': '15', 'g': '1'}),
            (5, 2, (9, 9, 4, 4), {'psr': '3', 'g': '1'}),
            (6, 1, (9, 9, 4, 4), {'psr': '60', 'g': '1'})]
    gt = [(0, 0, 4, 4)] * 6 + [None]
    ev = cues.reacquisitions(dump, gt, history=30)
    check('re-acquisitions: on or off, their PSR and its ratio to the '
          'track\'s mean PSR',
          len(ev) == 2 and ev[0][0] and not ev[1][0]
          and ev[0][1] == 15.0 and close(ev[0][2], 0.5)
          and close(ev[1][2], 2.0)
          and close(cues.reacquisitions(dump, gt, history=1)[0][2],
                    15.0 / 40.0))
    check('re-acquisitions binned: bounds below included, no value left '
          'out',
          cues.binned(ev, 2, (0.5, 1.0)) == [('under 0.5', 0, 0),
                                             ('0.5-1', 1, 0),
                                             ('1 or more', 0, 1)]
          and cues.binned([(True, 5.0, None)], 2, (1.0,))
          == [('under 1', 0, 0), ('1 or more', 0, 0)])

    if failures:
        print('%d check(s) failed' % len(failures))
        return 1
    return 0


if __name__ == '__main__':
    sys.exit(main())
