#!/usr/bin/python3
"""Evaluate lspftracker (and OpenCV's trackers through cvtracker) on
tracking sequences with ground truth, through real GStreamer pipelines.

Run it with Debian's /usr/bin/python3, which has python3-gi, numpy and
matplotlib.  Examples:

    /usr/bin/python3 tools/lspf-eval.py -o out/eval
    /usr/bin/python3 tools/lspf-eval.py -s david girl \\
        -t lspf 'lspf:distance=chi-square,local-search=false' cv:KCF

    /usr/bin/python3 tools/lspf-eval.py --seeds 0 1 2 --no-pixel --cache \\
        -t lspf cv:CSRT

Each sequence is initialised from its first ground-truth box and scored
by the OTB one-pass evaluation (success AUC, precision at 20 px), the VOT
long-term tracking precision, recall and F (at the element's own state
and at the F-maximising confidence threshold), loss handling (absent
frames reported lost, boxes on the target reported lost, boxes off it
reported tracking), the paper's pixel accuracies (PCC, pixel difference)
and ms per frame spent in the element; over all sequences and over two
halves of them.  cvtracker is scored both ways: (a) its last box held
on a failed frame, (b) no box there.  See docs/accuracy.md.
"""

import argparse
import datetime
import os
import platform
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
sys.path.insert(0, HERE)

from eval import driver, machine, paper, report, sequences  # noqa: E402

DEFAULT_TRACKERS = ['lspf', 'lspf:local-search=false', 'cv:MOSSE', 'cv:KCF',
                    'cv:CSRT', 'cv:MedianFlow', 'cv:MIL']


def _machine():
    """One line about this machine for the report."""
    return '%s, %d cores, %s' % (machine.cpu_name(), os.cpu_count() or 0,
                                 platform.platform())


def _plugin_id(plugin_dir):
    """sha1 prefix and date of the plugin file: which build was measured."""
    import hashlib
    path = os.path.join(plugin_dir, 'libgstlspf.so')
    try:
        with open(path, 'rb') as f:
            digest = hashlib.sha1(f.read()).hexdigest()[:12]
        built = datetime.datetime.fromtimestamp(os.path.getmtime(path))
        return 'sha1 %s, built %s' % (digest, built.strftime('%Y-%m-%d %H:%M'))
    except OSError:
        return 'unreadable'


def _git_describe():
    try:
        return subprocess.run(
            ['git', '-C', ROOT, 'describe', '--always', '--dirty'],
            capture_output=True, text=True, check=True).stdout.strip()
    except (OSError, subprocess.CalledProcessError):
        return 'unknown'


def _sequence_note(q, max_frames):
    """'name (N frames, M absent)', counted over the frames evaluated."""
    n = min(q.n_frames, max_frames or q.n_frames)
    absent = sum(1 for b in q.boxes[:n] if b is None)
    return '%s (%d frames%s)' % (q.name, n,
                                 ', %d absent' % absent if absent else '')


def _conditions(args):
    """How the frames differ from the sequences' own."""
    out = []
    if args.every > 1:
        out.append('one frame in %d (1/%d of the frame rate)'
                   % (args.every, args.every))
    if args.pre:
        out.append('through `%s` before every tracker' % args.pre)
    return '; '.join(out) or 'as recorded'


def parse_args(argv=None):
    p = argparse.ArgumentParser(
        description=__doc__.split('\n\n')[0],
        formatter_class=argparse.RawDescriptionHelpFormatter,
        epilog='Trackers: lspf[:PROP=VALUE,...] (lspftracker properties) or '
               'cv:ALGORITHM (cvtracker: %s).'
               % ', '.join(driver.runner.CV_ALGORITHMS))
    p.add_argument('-s', '--sequences', nargs='+', metavar='SEQ',
                   help='names under --data or paths of sequence folders '
                        '(default: every sequence under --data)')
    p.add_argument('-t', '--trackers', nargs='+', metavar='SPEC',
                   default=DEFAULT_TRACKERS,
                   help='trackers to run (default: %(default)s)')
    p.add_argument('-d', '--data', metavar='DIR',
                   default=os.path.join(ROOT, '..', 'shared', 'data',
                                        'sequences'),
                   help='folder of sequences (default: %(default)s)')
    p.add_argument('-o', '--output', metavar='DIR',
                   default=os.path.join(ROOT, 'out', 'eval'),
                   help='report folder (default: %(default)s)')
    p.add_argument('-p', '--plugin-path', metavar='DIR',
                   help="folder with libgstlspf.so (default: the newest "
                        "build*/gst/ of this checkout)")
    p.add_argument('-n', '--max-frames', type=int, default=0, metavar='N',
                   help='use at most N frames of each sequence (0: all)')
    p.add_argument('-j', '--jobs', type=int, default=2,
                   help='pipelines run at once (default: %(default)s)')
    p.add_argument('--no-pixel', action='store_true',
                   help='skip the PCC and pixel difference measures '
                        '(saves mapping every frame)')
    p.add_argument('--cache', action='store_true',
                   help='reuse results of identical runs kept in '
                        'OUTPUT/cache (same frames, spec and plugin build)')
    p.add_argument('--seeds', type=int, nargs='+', metavar='SEED',
                   help='run every lspf spec once per seed (its seed '
                        'property) and report each seed and their mean')
    p.add_argument('--roi-every', type=int, nargs='+', default=[],
                   metavar='K',
                   help='also run every lspf spec with the ground-truth box '
                        'given as a GstVideoRegionOfInterestMeta every K '
                        'frames (roi-meta-input=update; needs an element '
                        'with that property)')
    p.add_argument('--every', type=int, default=1, metavar='K',
                   help='take every sequence at 1/K of its frame rate: '
                        'frames 0, K, 2K, ... only, their ground truth '
                        'likewise (K times the motion between frames; '
                        '--max-frames counts the frames kept)')
    p.add_argument('--pre', metavar='CHAIN',
                   help='gst-launch elements the frames pass through before '
                        'every tracker, on the same ground truth: changed '
                        "conditions, e.g. 'videobalance saturation=0' (no "
                        'colour); the chain must keep the frame size')
    p.add_argument('--paper-tables', action='store_true',
                   help="also run the paper's tracker with each measure, "
                        "without and with local search, for its Tables 2 "
                        "and 3 (" + paper.PAPER_SETTINGS + ")")
    p.add_argument('--title', default='lspf-eval report',
                   help='heading of report.md')
    args = p.parse_args(argv)
    if args.paper_tables:
        args.trackers = list(args.trackers) + [
            t for t in paper.paper_specs() if t not in args.trackers]
    if any(k < 1 for k in args.roi_every):
        p.error('--roi-every: K must be at least 1')
    if args.every < 1:
        p.error('--every: K must be at least 1')
    if args.seeds is not None and len(set(args.seeds)) != len(args.seeds):
        p.error('--seeds: a seed is given twice')
    return args


def main(argv=None):
    args = parse_args(argv)
    plugin_dir = args.plugin_path or driver.find_plugin_dir(ROOT)
    if not plugin_dir:
        print('lspf-eval: no build*/gst/libgstlspf.so: build first or pass '
              '--plugin-path', file=sys.stderr)
        return 2
    driver.setup_environment(plugin_dir)
    try:
        seqs = sequences.find_sequences(args.sequences, args.data,
                                        args.every, args.pre)
        rows, groups = driver.plan(args.trackers, seeds=args.seeds,
                                   roi_every=args.roi_every)
    except (sequences.SequenceError, ValueError) as e:
        print('lspf-eval: %s' % e, file=sys.stderr)
        return 2
    if args.pre:
        why = driver.runner.chain_error(args.pre)
        if why:
            print('lspf-eval: --pre: %s' % why, file=sys.stderr)
            return 2
    if args.roi_every and any(r.roi_every for r in rows):
        why = driver.runner.roi_support_error()
        if why:
            print('lspf-eval: --roi-every: %s' % why, file=sys.stderr)
            return 2
    os.makedirs(args.output, exist_ok=True)
    cache = os.path.join(args.output, 'cache') if args.cache else None
    started = datetime.datetime.now().astimezone()
    results = driver.run_results(seqs, [r.run for r in rows],
                                 jobs=args.jobs, max_frames=args.max_frames,
                                 pixel=not args.no_pixel, cache_dir=cache)
    scores = driver.score_rows(seqs, rows, results)
    labels = [r.label for r in rows]

    names = [q.name for q in seqs]
    header = '\n'.join([
        '# %s' % args.title, '',
        '- command: `%s`' % ' '.join(
            ['tools/lspf-eval.py'] + [a if a.replace('-', '').replace(
                '_', '').replace('.', '').replace('/', '').isalnum()
                else "'%s'" % a for a in (argv or sys.argv[1:])]),
        '- date: %s' % started.strftime('%Y-%m-%d %H:%M %Z'),
        '- machine: %s' % _machine(),
        '- plugin: %s/libgstlspf.so (%s; checkout now %s)' % (
            plugin_dir, _plugin_id(plugin_dir), _git_describe()),
        '- sequences: %s' % ', '.join(_sequence_note(q, args.max_frames)
                                      for q in seqs),
        '- conditions: %s' % _conditions(args),
        '- ms/frame: time from the tracker\'s sink pad to its src pad, '
        'with %d pipelines at once' % args.jobs,
        '- cvtracker: (a) its last box held on a frame where its update '
        'failed (no message), every frame tracking: what a viewer sees, '
        'the OTB convention of a box on every frame; (b) no box there, '
        'the frame lost. lspftracker reports a box on every frame: (a) = '
        '(b). cvtracker has no confidence: F-max n/a.',
        '- long-term (VOT): a prediction is a frame with a box not '
        'reported lost; Pr = mean IoU over predictions, Re = mean IoU over '
        'present frames (0 without a prediction), per sequence; F = 2 Pr '
        'Re / (Pr + Re) of their means. F-max: the best F over the '
        'confidence thresholds, as the VOT toolkit finds it.',
        '- plots: [success](success.png), [precision](precision.png)',
        ''])
    md = report.markdown(scores, names, labels, header, groups=groups,
                         rows=rows)
    tables = report.paper_tables(scores, labels)
    if tables:
        md += ('\n## The paper\'s Tables 2 and 3 (means over the '
               'sequences)\n\n' + tables)
    problems = ['%s / %s: %d frames without a message, %d timestamp '
                'mismatches' % (q, t, s['run_missing'], s['run_ts_mismatch'])
                for (q, t), s in scores.items() if t.startswith('lspf')
                and (s['run_missing'] or s['run_ts_mismatch'])]
    if problems:
        md += '\n## Message problems\n\n' + '\n'.join(
            '- ' + p for p in problems) + '\n'
    with open(os.path.join(args.output, 'report.md'), 'w') as f:
        f.write(md)
    report.write_json(scores, os.path.join(args.output, 'scores.json'))
    report.write_summary_json(scores, names, labels, groups,
                              os.path.join(args.output, 'summary.json'))
    pngs = report.plots(scores, names, labels, args.output)
    print(md)
    print('lspf-eval: wrote %s' % ', '.join(
        [os.path.join(args.output, n) for n in ('report.md', 'scores.json',
                                                'summary.json')] + pngs),
        file=sys.stderr)
    return 0


if __name__ == '__main__':
    sys.exit(main())
