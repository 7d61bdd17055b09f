"""The core's evaluation program (build/tools/lspf-core-eval) run on
sequences, and its per-frame dumps read: what tools/core-halves.py and
tools/cue-separation.py share."""

import os
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(
    os.path.abspath(__file__))))
DATA = os.path.join(ROOT, '..', 'shared', 'data', 'sequences')
# A dump's states, as LspfState numbers them.
TRACKING, LOST = 1, 2


def add_arguments(ap, sequences_help, seeds):
    """The arguments every such tool takes, KEY=VALUE last."""
    ap.add_argument('--build', default=os.path.join(ROOT, 'build'))
    ap.add_argument('-d', '--data', default=DATA)
    ap.add_argument('-s', '--sequences', nargs='+', help=sequences_help)
    ap.add_argument('--seeds', nargs='+', type=int, default=seeds)
    ap.add_argument('--dsp', default='simd')
    ap.add_argument('-j', '--jobs', type=int, default=os.cpu_count() or 1)
    ap.add_argument('keys', nargs='*', metavar='KEY=VALUE')


def parse_args(ap):
    """@ap's arguments, with KEY=VALUE anywhere, even after the lists of
    --seeds or -s."""
    argv = sys.argv[1:]
    keys = [x for x in argv if '=' in x and not x.startswith('-')]
    a = ap.parse_args([x for x in argv if x not in keys])
    a.keys += keys
    return a


def binary(build):
    """lspf-core-eval in @build, or exits saying to build it."""
    path = os.path.join(build, 'tools', 'lspf-core-eval')
    if not os.access(path, os.X_OK):
        sys.exit('no %s: build the project first' % path)
    return path


def run(binary, keys, path, seed, dump=1):
    """The dump (dump=@dump) of sequence folder @path at @seed."""
    return subprocess.run([binary, 'dump=%d' % dump, 'seed=%d' % seed]
                          + keys + [path], capture_output=True, text=True,
                          check=True).stdout


def frames(text):
    """(index, state, (x, y, w, h), {key: value}) of each frame of a dump."""
    for line in text.splitlines():
        f = line.split()
        if len(f) < 6 or not f[5].startswith('c='):
            continue
        x, y = map(int, f[3].split(','))
        w, h = map(int, f[4].split('x'))
        yield (int(f[1]), int(f[2]), (x, y, w, h),
               dict(t.split('=', 1) for t in f[5:] if '=' in t))


def hold_lost(boxes, lost):
    """@boxes with each lost frame's box replaced by the last box of a
    frame not lost before it (kept where there is none): what a lost
    state that held its box would report."""
    out, last = list(boxes), None
    for i, box in enumerate(boxes):
        if not lost[i]:
            last = box
        elif last is not None:
            out[i] = last
    return out
