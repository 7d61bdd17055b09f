#!/usr/bin/python3
"""Scores the core (build/tools/lspf-core-eval) on tracking sequences at
several seeds, without pipelines: the quick check of a change against the
two halves that docs/accuracy.md keeps a change by.

Each run's per-frame dump (dump=1) is scored with tools/eval's metrics
(success AUC, the long-term F at the core's own state, and the state's
shares), then, per seed, averaged over each half (A: bag, book, car,
crossing; B: david, girl, panda, pedestrian1) as lspf-eval.py does: the
AUC is the mean of the sequences', F the F of their mean Pr and Re.  The
state's shares pool the frames of every run.

    /usr/bin/python3 tools/core-halves.py --seeds 0 1 2
    /usr/bin/python3 tools/core-halves.py --build OTHER/build \\
        --seeds 0 1 2 --per model-update=0.04
    /usr/bin/python3 tools/core-halves.py -d HELD -s ball1 car1
    /usr/bin/python3 tools/core-halves.py -d HELD      # every sequence in HELD
    /usr/bin/python3 tools/core-halves.py --save base.json
    /usr/bin/python3 tools/core-halves.py --against base.json KEY=VALUE
    /usr/bin/python3 tools/core-halves.py --hold-lost --against base.json

--save keeps every run's scores; --against compares this run with such a
file on the sequences and seeds both hold: per group, the change of AUC
and F with its standard error over the seeds and over the sequences, and
how many sequences rose and fell.

--hold-lost scores each lost frame with the last box tracked before it:
what the same run would score had the core held its box while lost.

KEY=VALUE arguments go to lspf-core-eval (its --help lists them);
with upscale=F the core's boxes are scored at the sequences' own size.
Sequences outside the two halves are scored as one group, "all".
"""

import argparse
import concurrent.futures
import math
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

from eval import coredump, metrics, report, sequences  # noqa: E402


def upscale_of(keys):
    """The factor of an upscale=F among @keys (1 without one)."""
    f = [float(k.split('=', 1)[1]) for k in keys if k.startswith('upscale=')]
    return f[-1] if f and f[-1] > 0 else 1.0


def run_one(binary, keys, path, seed, hold=False):
    rows = list(coredump.frames(coredump.run(binary, keys, path, seed)))
    # upscale=F: the core's boxes are on frames F times the sequence's
    # size; the ground truth is at its own size
    f = upscale_of(keys)
    boxes = [tuple(v / f for v in box) if f != 1.0 else box
             for _, _, box, _ in rows]
    lost = [state != coredump.TRACKING for _, state, _, _ in rows]
    if hold:
        boxes = coredump.hold_lost(boxes, lost)
    conf = [float(kv['c']) for _, _, _, kv in rows]
    n = len(boxes)
    seq = sequences.Sequence(path)
    return metrics.evaluate(seq.boxes, {
        'boxes': boxes, 'lost': lost, 'confidence': conf,
        'pcc': [None] * n, 'pd': [None] * n, 'ms': [None] * n})


def share(v):
    """A pooled share from report.aggregate, in %."""
    return 'n/a' if v is None or math.isnan(v) else '%.1f %%' % (100.0 * v)


def pm(pair):
    """'+0.012 +- 0.004' of a (mean, standard error) pair."""
    m, se = pair
    if m is None:
        return 'n/a'
    return '%+.3f +- %s' % (m, 'n/a' if se is None else '%.3f' % se)


def print_against(res, path, groups):
    base, meta = report.read_runs(path)
    print('against %s (run with %s):' % (
        path, ' '.join(meta.get('keys', [])) or 'no keys'))
    diff = report.paired(base, res, groups)
    if not diff:
        print('  no sequence and seed in common')
        return
    for h, d in diff.items():
        print('  %s  AUC %s (seeds)  %s (sequences: %d up, %d down)   '
              'F %s (seeds)  %s (sequences)' % (
                  h, pm(d['auc_seed']), pm(d['auc_seq']), d['auc_up'],
                  d['auc_down'], pm(d['f_seed']), pm(d['f_seq'])))
    print('  (over %s; +- one standard error)' % ', '.join(
        '%s: %d sequences x %d seeds' % (h, d['sequences'], d['seeds'])
        for h, d in diff.items()))


def main():
    ap = argparse.ArgumentParser(description=__doc__.split('\n\n')[0])
    coredump.add_arguments(ap, 'names under --data (default: the halves; '
                           'with another --data, every folder in it)',
                           [0, 1, 2])
    ap.add_argument('--hold-lost', action='store_true',
                    help='score each lost frame with the last box tracked '
                    'before it, as if the core held its box while lost')
    ap.add_argument('--per', action='store_true',
                    help='also print each sequence: AUC / F per seed')
    ap.add_argument('--save', metavar='FILE',
                    help='write every run\'s scores to FILE (JSON)')
    ap.add_argument('--against', metavar='FILE',
                    help='compare with the runs that --save wrote to FILE')
    a = coredump.parse_args(ap)

    binary = coredump.binary(a.build)
    if not os.path.isdir(a.data):
        print('no sequences in %s: nothing to score' % a.data)
        return 0
    if not a.sequences:
        if a.data == ap.get_default('data'):
            a.sequences = [q for _, m in report.HALVES for q in m]
        else:
            a.sequences = sequences.folder_names(a.data)
    keys = ['dsp=' + a.dsp] + a.keys
    jobs = [(name, seed) for seed in a.seeds for name in a.sequences]
    with concurrent.futures.ThreadPoolExecutor(a.jobs) as ex:
        futs = {job: ex.submit(run_one, binary, keys,
                               os.path.join(a.data, job[0]), job[1],
                               a.hold_lost)
                for job in jobs}
        res = {job: f.result() for job, f in futs.items()}

    groups = report.halves(a.sequences)
    rest = [n for n in a.sequences
            if not any(n in names for _, names in groups)]
    if rest:
        groups.append(('all', rest))
    sums = {h: ([], []) for h, _ in groups}
    for seed in a.seeds:
        cols = []
        for h, names in groups:
            g = report.aggregate([res[n, seed] for n in names])
            sums[h][0].append(g['auc'])
            sums[h][1].append(g['lt_f'])
            cols.append('%s %.3f / %.3f' % (h, g['auc'], g['lt_f']))
        print('seed %d   %s' % (seed, '   '.join(cols)))
    print('mean     %s   (AUC / F)' % '   '.join(
        '%s %.3f / %.3f' % (h, sum(sums[h][0]) / len(sums[h][0]),
                            sum(sums[h][1]) / len(sums[h][1]))
        for h, _ in groups))
    every = report.aggregate(list(res.values()))
    print('absent->lost %s   on target->lost %s   '
          'off target->tracking %s' % (
              share(every['lost_absent']), share(every['lost_on_target']),
              share(every['tracking_off_target'])))
    if a.save:
        report.write_runs(res, a.save, {'data': a.data, 'keys': keys,
                                        'build': a.build,
                                        'hold_lost': a.hold_lost})
    if a.against:
        print_against(res, a.against, groups)
    if a.per:
        for n in a.sequences:
            print('%-12s %s' % (n, '  '.join(
                '%.3f / %.3f' % (res[n, s]['auc'], res[n, s]['lt_f'])
                for s in a.seeds)))
    return 0


if __name__ == '__main__':
    sys.exit(main())
