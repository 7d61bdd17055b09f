#!/usr/bin/python3
"""How well each part of the core's confidence tells a box on the target
from a box off it: the colour confidence (the colour and edge match and
the particles' spread), the template's judge's peak-to-sidelobe ratio
and the confidence they make, over the frames of lspf-core-eval dump=2.

A frame is "on" where the box's centre is inside the true box, "off"
where the box does not touch it or the target is absent (the two classes
of the state's measures in docs/accuracy.md); boxes that touch the target
off its centre are left out.  Each cue's separation is the area under its
ROC curve (1: every on frame above every off frame; 0.5: no better than
chance; under 0.5: backwards), on the frames searched around the estimate
(tracking) and those searched over the whole frame (lost), apart: a cue
can serve one search and not the other.  The PSR counts only where the
judge answered.

    /usr/bin/python3 tools/cue-separation.py              # the 8 shipped
    /usr/bin/python3 tools/cue-separation.py -d HELD --seeds 0 1 2

With --reacquisitions it also counts the re-acquisitions (a lost frame,
then a frame tracked from a whole-frame search), on the target (the box
touches it) or off it, by the judge's PSR there and by that PSR over its
mean on the last 30 frames tracked before (LMCF's relative test, Wang et
al., CVPR 2017): can either tell a look-alike taken back from the
target?

KEY=VALUE arguments go to lspf-core-eval (its --help lists them).
"""

import argparse
import concurrent.futures
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

from eval import coredump, metrics, sequences  # noqa: E402

CUES = (('cc', 'colour confidence'), ('psr', 'judge PSR'),
        ('c', 'confidence'))
# The PSRs a re-acquisition's is set against, and the tables' bins.
HISTORY = 30
RATIO_BINS = (0.35, 0.5, 0.7, 1.0)
PSR_BINS = (10, 15, 20, 30)


def roc_auc(pos, neg):
    """P(a random on value > a random off value), ties counted half."""
    if not pos or not neg:
        return float('nan')
    v = np.concatenate([np.asarray(pos, float), np.asarray(neg, float)])
    order = v.argsort(kind='mergesort')
    ranks = np.empty(len(v))
    ranks[order] = np.arange(1, len(v) + 1)
    # ties share their mean rank
    _, inv, counts = np.unique(v, return_inverse=True, return_counts=True)
    sums = np.bincount(inv, weights=ranks)
    ranks = (sums / counts)[inv]
    n = len(pos)
    return (ranks[:n].sum() - n * (n + 1) / 2.0) / (n * len(neg))


def label(g, b):
    """'on', 'off' or None (touching it off its centre) for box @b."""
    if g is None:
        return 'off'
    cx, cy = b[0] + b[2] / 2.0, b[1] + b[3] / 2.0
    if g[0] <= cx <= g[0] + g[2] and g[1] <= cy <= g[1] + g[3]:
        return 'on'
    return 'off' if metrics.iou(g, b) <= 0.0 else None


def reacquisitions(dump, gt, history=HISTORY):
    """(on the target, PSR, PSR over the mean of the last @history PSRs
    of tracked frames, or None) of each re-acquisition in @dump
    (coredump.frames()' tuples) against the ground truth @gt."""
    out, psrs, prev = [], [], None
    for i, state, box, kv in dump:
        psr, whole = float(kv['psr']), kv['g'] != '0'
        if (prev == coredump.LOST and state == coredump.TRACKING
                and whole and i < len(gt)):
            on = gt[i] is not None and metrics.iou(gt[i], box) > 0.0
            last = psrs[-history:]
            mean = sum(last) / len(last) if last else 0.0
            out.append((on, psr, psr / mean if psr >= 0 and mean > 0
                        else None))
        if state == coredump.TRACKING and not whole and psr >= 0:
            psrs.append(psr)
        prev = state
    return out


def frames(binary, keys, path, seed):
    """(search, label, {cue: value}) of each frame after the first, and
    the re-acquisitions (reacquisitions())."""
    gt = sequences.Sequence(path).boxes
    rows = []
    dump = list(coredump.frames(coredump.run(binary, keys, path, seed,
                                             dump=2)))
    for i, _, box, kv in dump:
        if i == 0 or i >= len(gt):
            continue
        if 'psr' not in kv:
            sys.exit('%s gives no psr=: a build before dump=2' % binary)
        lab = label(gt[i], box)
        if lab:
            rows.append(('lost' if kv['g'] != '0' else 'tracking', lab,
                         {k: float(kv[k]) for k, _ in CUES}))
    return rows, reacquisitions(dump, gt)


def binned(events, index, edges):
    """(label, on, off) of @events by their value at @index, in the bins
    that @edges bound (those without a value left out)."""
    bounds = [None] + list(edges) + [None]
    out = []
    for lo, hi in zip(bounds, bounds[1:]):
        sel = [e[0] for e in events if e[index] is not None
               and e[index] >= 0 and (lo is None or e[index] >= lo)
               and (hi is None or e[index] < hi)]
        name = ('under %g' % hi if lo is None else
                '%g or more' % lo if hi is None else '%g-%g' % (lo, hi))
        out.append((name, sum(sel), len(sel) - sum(sel)))
    return out


def print_reacquisitions(events):
    print()
    print('%d re-acquisitions, %d on the target' % (
        len(events), sum(e[0] for e in events)))
    for title, index, edges in (
            ('PSR / mean of its track\'s last %d' % HISTORY, 2, RATIO_BINS),
            ('judge PSR', 1, PSR_BINS)):
        bins = binned(events, index, edges)
        print()
        print('| %s | %s |' % (title, ' | '.join(b[0] for b in bins)))
        print('|---|' + '---|' * len(bins))
        print('| on / off | %s |' % ' | '.join(
            '%d / %d' % (b[1], b[2]) for b in bins))


def main():
    ap = argparse.ArgumentParser(description=__doc__.split('\n\n')[0])
    coredump.add_arguments(ap, 'names under --data (default: every folder)',
                           [0])
    ap.add_argument('--reacquisitions', action='store_true',
                    help='also count the re-acquisitions on and off the '
                    'target by PSR')
    a = coredump.parse_args(ap)

    binary = coredump.binary(a.build)
    if not os.path.isdir(a.data):
        print('no sequences in %s: nothing to measure' % a.data)
        return 0
    names = a.sequences or sequences.folder_names(a.data)
    keys = ['dsp=' + a.dsp] + a.keys
    with concurrent.futures.ThreadPoolExecutor(a.jobs) as ex:
        futs = [ex.submit(frames, binary, keys, os.path.join(a.data, n), s)
                for s in a.seeds for n in names]
        done = [f.result() for f in futs]
        rows = [r for d in done for r in d[0]]
        events = [e for d in done for e in d[1]]

    print('%d sequences, seeds %s; ROC area, on against off' % (
        len(names), ' '.join(map(str, a.seeds))))
    print('| search | on frames | off frames | %s |' % ' | '.join(
        name for _, name in CUES))
    print('|---|---:|---:|' + '---:|' * len(CUES))
    for search in ('tracking', 'lost'):
        part = [r for r in rows if r[0] == search]
        on = [r[2] for r in part if r[1] == 'on']
        off = [r[2] for r in part if r[1] == 'off']
        cells = []
        for k, _ in CUES:
            pos = [v[k] for v in on if k != 'psr' or v[k] >= 0]
            neg = [v[k] for v in off if k != 'psr' or v[k] >= 0]
            cells.append('%.3f' % roc_auc(pos, neg))
        print('| %s | %d | %d | %s |' % (search, len(on), len(off),
                                         ' | '.join(cells)))
    if a.reacquisitions:
        print_reacquisitions(events)
    return 0


if __name__ == '__main__':
    sys.exit(main())
