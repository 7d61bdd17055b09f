"""Runs trackers x sequences, in parallel worker processes, and scores them."""

import concurrent.futures
import glob
import hashlib
import json
import multiprocessing
import os
import sys
import tempfile
import time

from . import metrics, runner, sequences


def find_plugin_dir(root):
    """The gst/ folder of the newest build under @root that has the plugin."""
    found = glob.glob(os.path.join(root, 'build*', 'gst', 'libgstlspf.so'))
    if not found:
        return None
    return os.path.dirname(max(found, key=os.path.getmtime))


def setup_environment(plugin_dir):
    """Points GStreamer at @plugin_dir with a registry of our own.

    Set before any worker starts (they inherit the environment) and before
    GStreamer is initialised here.  Our own registry file keeps the scans
    of this build away from everyone else's cache.
    """
    if plugin_dir:
        plugin_dir = os.path.abspath(plugin_dir)
        # GStreamer reads GST_PLUGIN_PATH_1_0 instead when it is set.
        for var in ('GST_PLUGIN_PATH', 'GST_PLUGIN_PATH_1_0'):
            old = os.environ.get(var)
            if var == 'GST_PLUGIN_PATH' or old is not None:
                os.environ[var] = (plugin_dir if not old
                                   else plugin_dir + os.pathsep + old)
        tag = hashlib.sha1(plugin_dir.encode()).hexdigest()[:10]
        os.environ.setdefault('GST_REGISTRY', os.path.join(
            tempfile.gettempdir(), 'lspf-eval-registry-%d-%s.bin'
            % (os.getuid(), tag)))
    return plugin_dir


def _plugin_fingerprint():
    """Size and mtime of every libgstlspf.so on GST_PLUGIN_PATH."""
    parts = []
    for d in os.environ.get('GST_PLUGIN_PATH', '').split(os.pathsep):
        p = os.path.join(d, 'libgstlspf.so')
        if os.path.exists(p):
            st = os.stat(p)
            parts.append('%s:%d:%d' % (p, st.st_size, st.st_mtime_ns))
    return ';'.join(parts)


def _cache_key(seq, spec, max_frames, pixel, roi_every=0):
    kind = runner.TrackerSpec(spec).kind
    parts = [seq.path, str(seq.n_frames), spec, str(max_frames),
             str(pixel), _plugin_fingerprint() if kind == 'lspf'
             else 'cvtracker']
    if roi_every:
        # Plain runs keep the keys they always had.
        parts.append('roi-every=%d' % roi_every)
    if seq.every > 1:
        parts.append('every=%d' % seq.every)
    if seq.pre:
        parts.append('pre=%s' % seq.pre)
    return hashlib.sha1('|'.join(parts).encode()).hexdigest()


def _job(seq_path, spec, max_frames, pixel, roi_every=0, every=1,
         pre=None):
    """One worker's job: re-read the sequence (cheap) and run it."""
    seq = sequences.Sequence(seq_path, every, pre)
    return runner.run_job(seq, spec, max_frames=max_frames, pixel=pixel,
                          roi_every=roi_every)


class Row:
    """One line of the report: a run (spec and ROI period) scored under
    one convention.

    label: the name in the report; spec: the tracker spec that runs;
    roi_every: ground-truth ROI metas every that many frames (0: none);
    convention: for cvtracker, 'a' (last box held, always tracking) or 'b'
    (no box on a failed frame, which counts as lost), else None; group:
    the label of the seed mean this row belongs to, or None.
    """

    def __init__(self, label, spec, roi_every=0, convention=None,
                 group=None, seed=None):
        self.label = label
        self.spec = spec
        self.roi_every = roi_every
        self.convention = convention
        self.group = group
        self.seed = seed

    @property
    def run(self):
        return (self.spec, self.roi_every)

    def __repr__(self):
        return '<Row %s>' % self.label


def with_property(spec, key, value):
    """@spec with PROP=VALUE added: lspf -> lspf:KEY=VALUE."""
    kind, colon, rest = spec.partition(':')
    rest = rest.strip().strip(',')
    return '%s:%s%s=%s' % (kind, rest + ',' if rest else '', key, value)


def plan(specs, seeds=None, roi_every=()):
    """The report's rows and seed groups for tracker @specs.

    cvtracker specs give two rows, 'SPEC (a)' and 'SPEC (b)' (the two
    conventions for its failed frames).  Each lspf spec runs as given and,
    for each K in @roi_every, with ground-truth ROI metas every K frames
    (label 'SPEC roi-every=K').  With @seeds, every lspf run is made once
    per seed (its seed property set; label 'SPEC,seed=N ...') and the
    seeds of one spec form a group, reported as their mean.

    Returns (rows, groups): groups is a list of (group label, [member
    labels]).
    """
    rows, groups = [], []
    for spec in specs:
        ts = runner.TrackerSpec(spec)  # fails early on a bad spec
        if ts.kind == 'cv':
            rows.append(Row(spec + ' (a)', spec, convention='a'))
            rows.append(Row(spec + ' (b)', spec, convention='b'))
            continue
        if seeds is not None and 'seed' in ts.props:
            raise ValueError('%s: sets seed itself; leave it out with '
                             '--seeds' % spec)
        for k in [0] + [k for k in roi_every if k]:
            suffix = ' roi-every=%d' % k if k else ''
            if seeds is None:
                rows.append(Row(spec + suffix, spec, k))
                continue
            name = '%s%s [mean of seeds %s]' % (
                spec, suffix, ' '.join(str(d) for d in seeds))
            members = []
            for d in seeds:
                run_spec = with_property(spec, 'seed', d)
                rows.append(Row(run_spec + suffix, run_spec, k, group=name,
                                seed=d))
                members.append(run_spec + suffix)
            groups.append((name, members))
    labels = [r.label for r in rows]
    dup = sorted(set(x for x in labels if labels.count(x) > 1))
    if dup:
        raise ValueError('trackers given twice: %s' % ', '.join(dup))
    return rows, groups


def score_rows(seqs, rows, results):
    """Scores each row on each sequence from the runs' @results
    ({(sequence name, (spec, roi_every)): run_job result}).

    Returns {(sequence name, row label): metrics.evaluate(...) dict} with
    the run's 'missing', 'ts_mismatch', 'wall_s', 'frames' and
    'roi_metas' added as 'run_*'.
    """
    scores = {}
    for r in rows:
        for q in seqs:
            res = results[(q.name, r.run)]
            if r.convention == 'a':
                res = metrics.held(res)
            sc = metrics.evaluate(q.boxes, res)
            for k in ('missing', 'ts_mismatch', 'wall_s', 'frames',
                      'roi_metas'):
                sc['run_' + k] = res.get(k)
            scores[(q.name, r.label)] = sc
    return scores


def run_all(seqs, specs, jobs=2, max_frames=0, pixel=True, cache_dir=None,
            progress=True):
    """Runs every tracker spec over every sequence; returns scores.

    Returns {(sequence name, spec): metrics.evaluate(...) dict} with the
    run's 'missing', 'ts_mismatch' and 'wall_s' added; a cvtracker spec is
    scored with no box on its failed frames (convention (b)).  With
    @cache_dir, results of identical runs (same frames, spec and plugin
    build) are reused, which makes parameter sweeps cheaper.
    """
    for s in specs:
        runner.TrackerSpec(s)          # fail early on a bad spec
    results = run_results(seqs, [(s, 0) for s in specs], jobs=jobs,
                          max_frames=max_frames, pixel=pixel,
                          cache_dir=cache_dir, progress=progress)
    rows = [Row(s, s) for s in specs]
    return score_rows(seqs, rows, results)


def run_results(seqs, runs, jobs=2, max_frames=0, pixel=True,
                cache_dir=None, progress=True):
    """Runs each (spec, roi_every) of @runs over every sequence.

    Returns {(sequence name, (spec, roi_every)): run_job result}.  With
    @cache_dir, results of identical runs (same frames, spec, ROI period
    and plugin build) are reused.
    """
    runs = list(dict.fromkeys(runs))   # once each, in order
    work = [(q, r) for r in runs for q in seqs]
    results = {}
    todo = []
    for q, s in work:
        path = None
        if cache_dir:
            os.makedirs(cache_dir, exist_ok=True)
            path = os.path.join(cache_dir, _cache_key(
                q, s[0], max_frames, pixel, s[1]) + '.json')
            if os.path.exists(path):
                with open(path) as f:
                    results[(q.name, s)] = json.load(f)
                continue
        todo.append((q, s, path))
    if progress:
        print('lspf-eval: %d runs (%d cached), %d jobs' % (
            len(work), len(work) - len(todo), jobs), file=sys.stderr,
            flush=True)

    t0 = time.perf_counter()
    done = 0

    def finished(q, s, path, res):
        nonlocal done
        done += 1
        results[(q.name, s)] = res
        if path:
            with open(path, 'w') as f:
                json.dump(res, f)
        if progress:
            sc = metrics.evaluate(q.boxes, res)
            print('[%d/%d %5.0fs] %-12s %-40s AUC %.3f P@20 %.3f '
                  'lost(pres) %4.1f%% %6.2f ms/f' % (
                      done, len(todo), time.perf_counter() - t0, q.name,
                      s[0] + (' roi-every=%d' % s[1] if s[1] else ''),
                      sc['auc'], sc['p20'], 100 * sc['lost_present'],
                      sc['ms']), file=sys.stderr, flush=True)

    if jobs <= 1:
        for q, s, path in todo:
            finished(q, s, path, runner.run_job(q, s[0], max_frames, pixel,
                                                roi_every=s[1]))
    elif todo:
        # spawn: a fresh interpreter per worker, no forked GStreamer state.
        ctx = multiprocessing.get_context('spawn')
        with concurrent.futures.ProcessPoolExecutor(jobs, mp_context=ctx) \
                as pool:
            # Longest first so that the last job does not run alone.
            todo.sort(key=lambda t: -t[0].n_frames)
            futs = {pool.submit(_job, q.path, s[0], max_frames, pixel, s[1],
                                q.every, q.pre):
                    (q, s, path) for q, s, path in todo}
            for fut in concurrent.futures.as_completed(futs):
                q, s, path = futs[fut]
                finished(q, s, path, fut.result())
    return results
