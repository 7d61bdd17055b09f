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
    from eval import metrics, report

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
    # Success: IoU 1 is above all 21 thresholds but 1.0, IoU 0.6 above
    # 0, 0.05, ..., 0.55 (12 of them), IoU 0 above none.
    check('success AUC (20 + 12) / 21 / 5',
          close(s['auc'], (20 + 12) / 21.0 / 5))
    # Centre errors 0, 5, 141, 141, inf: 2 of 5 within 20 px.
    check('precision at 20 px 2/5', close(s['p20'], 0.4))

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

    # The paper's pixel measures.
    import numpy as np
    tpl = np.arange(64, dtype=np.float64).reshape(8, 8)
    pcc, pd = metrics.pixel_accuracies(tpl, tpl * 2 + 10)
    check('PCC is 100 under gain and offset', close(pcc, 100.0, 1e-6))
    pcc, pd = metrics.pixel_accuracies(tpl, tpl.copy())
    check('PD of the same patch is 100', close(pd, 100.0))
    check('no patch gives no pixel measures',
          metrics.pixel_accuracies(tpl, None) == (None, None))

    if failures:
        print('%d check(s) failed' % len(failures))
        return 1
    return 0


if __name__ == '__main__':
    sys.exit(main())
