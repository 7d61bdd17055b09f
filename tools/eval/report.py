"""The report: Markdown tables, a JSON dump and success/precision plots."""

import json
import math
import os

import numpy as np

from . import metrics, paper


# No tuning on one number: the shipped sequences in two halves by name.
HALVES = (('A', ('bag', 'book', 'car', 'crossing')),
          ('B', ('david', 'girl', 'panda', 'pedestrian1')))

def _bad(v):
    return v is None or (isinstance(v, float) and math.isnan(v))


def _fmt(v, pct=False, digits=3):
    if _bad(v):
        return '-'
    if isinstance(v, float) and math.isinf(v):
        return 'inf' if v > 0 else '-inf'
    if pct:
        return '%.1f' % (100.0 * v)
    return '%.*f' % (digits, v)


def _pooled(rows, key, count):
    """The share @key over all frames counted by @count."""
    n = sum(r.get(count, 0) for r in rows)
    if not n:
        return float('nan')
    return sum(r[key] * r[count] for r in rows if r.get(count)) / n


def _mean(values):
    v = [x for x in values if not _bad(x)]
    return float(np.mean(v)) if v else float('nan')


def aggregate(rows):
    """The measures over several sequences' scores @rows (one tracker).

    AUC, P@20, PCC, PD, ms and the long-term Pr and Re are means of the
    per-sequence values, F is taken from the mean Pr and Re (VOT), F-max
    is the VOT threshold search over these sequences together, and the
    lost shares are pooled over frames (a sequence with more absent frames
    weighs more).
    """
    def mean(k):
        return _mean([r.get(k) for r in rows])
    pr, re = mean('lt_pr'), mean('lt_re')
    pr = None if math.isnan(pr) else pr
    re = None if math.isnan(re) else re
    fm = None
    if all('lt_frames' in r for r in rows):
        fm = metrics.f_max([(r['lt_frames']['iou'],
                             r['lt_frames']['confidence'], r['scored'])
                            for r in rows])
    return {
        'sequences': len(rows),
        'auc': mean('auc'), 'p20': mean('p20'),
        'iou_on': mean('iou_on'), 'iou_on_centred': mean('iou_on_centred'),
        'iou_on_sized': mean('iou_on_sized'),
        'iou_on_scaled': mean('iou_on_scaled'),
        'pcc': mean('pcc'), 'pd': mean('pd'), 'ms': mean('ms'),
        'lt_pr': pr, 'lt_re': re, 'lt_f': metrics.f_score(pr, re),
        'fmax': fm['f'] if fm else None,
        'fmax_pr': fm['pr'] if fm else None,
        'fmax_re': fm['re'] if fm else None,
        'fmax_threshold': fm['threshold'] if fm else None,
        'lost_absent': _pooled(rows, 'lost_absent', 'absent'),
        'lost_present': _pooled(rows, 'lost_present', 'scored'),
        'box_off': _pooled(rows, 'box_off', 'scored'),
        'lost_on_target': _pooled(rows, 'lost_on_target', 'on_target'),
        'tracking_off_target': _pooled(rows, 'tracking_off_target',
                                       'off_target'),
        'roi_taken': _pooled(rows, 'roi_taken', 'roi_frames'),
        'roi_frames': sum(r.get('roi_frames', 0) for r in rows),
        'absent': sum(r.get('absent', 0) for r in rows),
        'on_target': sum(r.get('on_target', 0) for r in rows),
        'off_target': sum(r.get('off_target', 0) for r in rows),
        'scored': sum(r.get('scored', 0) for r in rows),
    }


def mean_of(summaries):
    """The mean of several runs' summaries (or per-sequence scores), key
    by key: the figure of a spec over its seeds."""
    out = {}
    keys = [k for k, v in summaries[0].items()
            if isinstance(v, (int, float)) or v is None]
    for k in keys:
        vals = [s.get(k) for s in summaries]
        if k == 'fmax_threshold':
            # Infinite thresholds (none / every frame) do not average.
            vals = [v for v in vals if not _bad(v) and not math.isinf(v)]
        m = _mean(vals)
        out[k] = None if math.isnan(m) and all(_bad(v) for v in vals) \
            else m
    return out


def _mean_se(values):
    """(mean, standard error of the mean) of @values; the error is None
    for fewer than two."""
    v = [x for x in values if not _bad(x)]
    if not v:
        return None, None
    if len(v) < 2:
        return v[0], None
    return _mean(v), float(np.std(v, ddof=1) / math.sqrt(len(v)))


def paired(base, new, groups):
    """How the runs @new differ from the runs @base, both {(sequence,
    seed): scores}, on the pairs that both hold, per group of @groups
    ([(name, [sequence, ...])]).

    Two spreads, since a change is judged on both: over the seeds (the
    group's AUC and F at each seed, as the halves are read, differ by d_s;
    is the mean of d_s more than the seeds' noise?) and over the sequences
    (each sequence's AUC and F, mean over the seeds, differ by d_q; would
    another set of sequences see the same?).  Returns {group: {'seeds',
    'sequences', 'auc_seed', 'f_seed', 'auc_seq', 'f_seq', 'auc_up',
    'auc_down'}}, each *_seed and *_seq a (mean, standard error) pair.
    """
    out = {}
    for name, members in groups:
        pairs = {k for k in base if k[0] in members and k in new}
        if not pairs:
            continue
        seeds = sorted({s for _, s in pairs})
        seqs = [q for q in members if any((q, s) in pairs for s in seeds)]
        d_auc, d_f = [], []
        for s in seeds:
            qs = [q for q in seqs if (q, s) in pairs]
            b = aggregate([base[q, s] for q in qs])
            n = aggregate([new[q, s] for q in qs])
            d_auc.append(_diff(n['auc'], b['auc']))
            d_f.append(_diff(n['lt_f'], b['lt_f']))

        def per_sequence(q, key):
            return _mean([_diff(new[q, s].get(key), base[q, s].get(key))
                          for s in seeds if (q, s) in pairs])
        q_auc = [per_sequence(q, 'auc') for q in seqs]
        q_f = [per_sequence(q, 'lt_f') for q in seqs]
        out[name] = {
            'seeds': len(seeds), 'sequences': len(seqs),
            'auc_seed': _mean_se(d_auc), 'f_seed': _mean_se(d_f),
            'auc_seq': _mean_se(q_auc), 'f_seq': _mean_se(q_f),
            'auc_up': sum(1 for d in q_auc if not _bad(d) and d > 0),
            'auc_down': sum(1 for d in q_auc if not _bad(d) and d < 0)}
    return out


def _diff(a, b):
    return None if _bad(a) or _bad(b) else a - b


def summarise(scores, trackers, sequences=None):
    """@trackers' figures over the sequences (all, or only @sequences).

    Returns {tracker: aggregate(...)}.
    """
    out = {}
    for t in trackers:
        rows = [s for (seq, tr), s in scores.items() if tr == t
                and (sequences is None or seq in sequences)]
        if rows:
            out[t] = aggregate(rows)
    return out


def halves(sequences):
    """[(name, [sequence, ...])] of the halves with a sequence here."""
    out = []
    for name, members in HALVES:
        inside = [q for q in members if q in sequences]
        if inside:
            out.append((name, inside))
    return out


class _Table:
    """Rows of the report (tracker labels and seed groups) and their
    figures, per sequence and over sets of sequences."""

    def __init__(self, scores, sequences, trackers, groups):
        self.scores = scores
        self.sequences = list(sequences)
        self.trackers = list(trackers)
        self.groups = dict(groups or [])
        self.order = []               # (label, is a group)
        done = set()
        for t in self.trackers:
            for g, members in (groups or []):
                if t in members and g not in done:
                    done.add(g)
                    self.order.append((g, True))
            self.order.append((t, False))
        self._sum = {}

    def summary(self, label, seqs=None):
        key = (label, tuple(seqs) if seqs else None)
        if key not in self._sum:
            if label in self.groups:
                parts = [self.summary(m, seqs) for m in self.groups[label]]
                parts = [p for p in parts if p]
                self._sum[key] = mean_of(parts) if parts else None
            else:
                self._sum[key] = summarise(self.scores, [label],
                                           seqs).get(label)
        return self._sum[key]

    def cell(self, label, seq):
        if label in self.groups:
            parts = [self.scores.get((seq, m)) for m in self.groups[label]]
            parts = [p for p in parts if p]
            return mean_of(parts) if parts else None
        return self.scores.get((seq, label))

    def name(self, label, group):
        return ('**`%s`**' % label) if group else '`%s`' % label


SUMMARY_COLUMNS = (
    ('AUC', 'auc', False, 3), ('P@20', 'p20', False, 3),
    ('Pr', 'lt_pr', False, 3), ('Re', 'lt_re', False, 3),
    ('F', 'lt_f', False, 3), ('F-max', 'fmax', False, 3),
    ('F-max threshold', 'fmax_threshold', False, 3),
    ('absent→lost %', 'lost_absent', True, 1),
    ('on target→lost %', 'lost_on_target', True, 1),
    ('off target→tracking %', 'tracking_off_target', True, 1),
    ('present→lost %', 'lost_present', True, 1),
    ('box off target %', 'box_off', True, 1),
    ('PCC %', 'pcc', False, 1), ('PD %', 'pd', False, 1),
    ('ms/frame', 'ms', False, 2))


def _value(s, key, pct, digits):
    if s is None:
        return '-'
    v = s.get(key)
    if key in ('fmax', 'fmax_threshold') and v is None:
        return 'n/a'                  # no confidence (cvtracker)
    return _fmt(v, pct, digits)


def _summary_table(tab, seqs):
    lines = ['| tracker | ' + ' | '.join(c[0] for c in SUMMARY_COLUMNS)
             + ' |', '|---|' + '---|' * len(SUMMARY_COLUMNS)]
    for label, group in tab.order:
        s = tab.summary(label, seqs)
        if not s:
            continue
        lines.append('| %s | %s |' % (tab.name(label, group), ' | '.join(
            _value(s, k, pct, d) for _, k, pct, d in SUMMARY_COLUMNS)))
    return lines


def _halves_table(tab, hv):
    cols = [('AUC', 'auc', False, 3), ('F', 'lt_f', False, 3),
            ('F-max', 'fmax', False, 3),
            ('absent→lost %', 'lost_absent', True, 1),
            ('on target→lost %', 'lost_on_target', True, 1),
            ('off target→tracking %', 'tracking_off_target', True, 1)]
    sets = [(n, m) for n, m in hv] + [('all', None)]
    head = ['%s %s' % (c[0], n) for c in cols for n, _ in sets]
    lines = ['| tracker | ' + ' | '.join(head) + ' |',
             '|---|' + '---|' * len(head)]
    for label, group in tab.order:
        cells = []
        for _, k, pct, d in cols:
            for _, m in sets:
                cells.append(_value(tab.summary(label, m), k, pct, d))
        lines.append('| %s | %s |' % (tab.name(label, group),
                                      ' | '.join(cells)))
    return lines


def _roi_table(tab, rows, groups):
    """AUC against the ROI period: one line per (spec, K), with the
    metas given (per run) and the share of those frames whose reported
    box took the meta's box."""
    by_label = {r.label: r for r in rows}
    lines = []
    for label, group in tab.order:
        members = tab.groups.get(label, [label])
        r = by_label.get(members[0])
        if r is None or r.convention or (not group and r.group):
            continue
        base = r.spec if not group else label.split(' [')[0]
        base = base.split(' roi-every=')[0]
        lines.append((base, r.roi_every, label, group))
    if not any(k for _, k, _, _ in lines):
        return []
    hv = halves(tab.sequences)
    head = ['metas given', 'taken %'] + ['AUC %s' % n for n, _ in hv] + \
        ['AUC', 'P@20', 'F', 'absent→lost %', 'ms/frame']
    out = ['| tracker | metas every K frames | ' + ' | '.join(head) + ' |',
           '|---|---|' + '---|' * len(head)]
    specs = list(dict.fromkeys(b for b, _, _, _ in lines))
    for b in specs:
        for base, k, label, group in sorted(
                (x for x in lines if x[0] == b), key=lambda x: x[1] or 1e9):
            s = tab.summary(label)
            metas = []
            for m in tab.groups.get(label, [label]):
                metas += [tab.scores[(q, m)].get('run_roi_metas') or 0
                          for q in tab.sequences if (q, m) in tab.scores]
            cells = ['%d' % (sum(metas) / max(len(tab.groups.get(
                label, [label])), 1)), _fmt(s.get('roi_taken'), True)]
            cells += [_fmt(tab.summary(label, mm)['auc']) for _, mm in hv]
            cells += [_fmt(s['auc']), _fmt(s['p20']), _fmt(s['lt_f']),
                      _fmt(s['lost_absent'], True),
                      _fmt(s['ms'], digits=2)]
            out.append('| %s | %s | %s |' % (tab.name(label, group),
                                             k if k else 'none',
                                             ' | '.join(cells)))
    return out


PER_SEQUENCE = (
    ('Success AUC', 'auc', False, 3),
    ('Precision at 20 px', 'p20', False, 3),
    ('Long-term precision Pr (mean IoU over predictions)', 'lt_pr', False,
     3),
    ('Long-term recall Re (mean IoU over present frames)', 'lt_re', False,
     3),
    ('Long-term F at the element\'s own state (halves and mean: F of '
     'the mean Pr and Re)', 'lt_f', False, 3),
    ('F at the F-maximising confidence threshold (VOT; n/a: no '
     'confidence)', 'fmax', False, 3),
    ('The F-maximising confidence threshold', 'fmax_threshold', False, 3),
    ('Present frames reported lost (%)', 'lost_present', True, 1),
    ('Absent frames reported lost (%)', 'lost_absent', True, 1),
    ('Present frames with the box on the target (centre inside) reported '
     'lost (%)', 'lost_on_target', True, 1),
    ('Present frames with the box off the target (no overlap) reported '
     'tracking (%)', 'tracking_off_target', True, 1),
    ('Present frames with no overlap or no box (%): the least '
     'present→lost of a truthful lost state', 'box_off', True, 1),
    ('Mean IoU with the box on the target (centre inside), any state',
     'iou_on', False, 3),
    ('The same with the box moved to the true centre: what the centre '
     'costs', 'iou_on_centred', False, 3),
    ('The same with the box at the true size about its own centre: what '
     'the size costs', 'iou_on_sized', False, 3),
    ('The same with the box at the true area, its own aspect and centre: '
     'what the scale costs (the rest of the size\'s cost is the aspect\'s)',
     'iou_on_scaled', False, 3),
    ('Pixel cross-correlation (%)', 'pcc', False, 1),
    ('Pixel difference accuracy (%)', 'pd', False, 1),
    ('ms per frame (in the element)', 'ms', False, 2))


def markdown(scores, sequences, trackers, header='', groups=None,
             rows=None):
    """The report as Markdown: the summary (all sequences, both halves),
    the ROI table when there are ROI runs, then per-sequence tables with
    the halves and the mean.

    @trackers: row labels in order; @groups: [(label, [member labels])]
    whose mean is reported above the members (seeds); @rows: the
    driver's Row objects, for the ROI table.
    """
    tab = _Table(scores, sequences, trackers, groups)
    hv = halves(sequences)
    lines = [header] if header else []
    lines += ['## Summary (mean over %d sequences)' % len(sequences), '']
    lines += _summary_table(tab, None)
    if hv:
        lines += ['', '## Both halves', '', '; '.join(
            'half %s: %s' % (n, ', '.join(m)) for n, m in hv) + '.', '']
        lines += _halves_table(tab, hv)
        for n, m in hv:
            lines += ['', '### Half %s (%s)' % (n, ', '.join(m)), '']
            lines += _summary_table(tab, m)
    if rows:
        roi = _roi_table(tab, rows, groups)
        if roi:
            lines += ['', '## Ground truth as ROI metas every K frames '
                      '(roi-meta-input=update)', ''] + roi
    sets = [(n, m) for n, m in hv] + [('mean', None)]
    for title, key, pct, digits in PER_SEQUENCE:
        seqs = sequences
        if key == 'lost_absent':
            seqs = [q for q in sequences
                    if any(scores.get((q, t), {}).get('absent')
                           for t in trackers)]
            if not seqs:
                continue
        lines += ['', '## %s' % title, '',
                  '| tracker | ' + ' | '.join(seqs) + ' | '
                  + ' | '.join(n for n, _ in sets) + ' |',
                  '|---|' + '---|' * (len(seqs) + len(sets))]
        for label, group in tab.order:
            cells = [_value(tab.cell(label, q), key, pct, digits)
                     for q in seqs]
            cells += ['**%s**' % _value(tab.summary(label, m), key, pct,
                                        digits) for _, m in sets]
            lines.append('| %s | %s |' % (tab.name(label, group),
                                          ' | '.join(cells)))
    return '\n'.join(lines) + '\n'


def plots(scores, sequences, trackers, out_dir):
    """success.png and precision.png: one panel per sequence plus the mean.

    Returns the paths written.
    """
    import matplotlib
    matplotlib.use('Agg')
    import matplotlib.pyplot as plt

    written = []
    panels = list(sequences) + ['mean']
    cols = min(3, len(panels))
    rows = int(math.ceil(len(panels) / cols))
    cmap = plt.get_cmap('tab10' if len(trackers) <= 10 else 'tab20')
    for kind, xs, key, xlabel, ylabel in (
            ('success', metrics.IOU_THRESHOLDS, 'success_curve',
             'overlap threshold (IoU)', 'success rate'),
            ('precision', metrics.CLE_THRESHOLDS, 'precision_curve',
             'location error threshold (px)', 'precision')):
        fig, axes = plt.subplots(rows, cols, figsize=(5.2 * cols, 4 * rows),
                                 squeeze=False)
        for k, panel in enumerate(panels):
            ax = axes[k // cols][k % cols]
            ranked = []
            for j, t in enumerate(trackers):
                if panel == 'mean':
                    curves = [scores[(q, t)][key] for q in sequences
                              if (q, t) in scores]
                    if not curves:
                        continue
                    curve = np.mean(curves, axis=0)
                else:
                    if (panel, t) not in scores:
                        continue
                    curve = np.array(scores[(panel, t)][key])
                value = (curve.mean() if kind == 'success'
                         else curve[metrics.PRECISION_PX])
                ranked.append((value, j, t, curve))
            # Legend best first, as the OTB plots do.
            for value, j, t, curve in sorted(ranked, key=lambda r: -r[0]):
                ax.plot(xs, curve, color=cmap(j % cmap.N), lw=1.6,
                        label='%s [%.3f]' % (t, value))
            if kind == 'precision':
                ax.axvline(metrics.PRECISION_PX, color='grey', lw=0.6,
                           ls=':')
            ax.set_title(panel if panel != 'mean'
                         else 'mean over %d sequences' % len(sequences))
            ax.set_xlabel(xlabel)
            ax.set_ylabel(ylabel)
            ax.set_ylim(0, 1.02)
            ax.set_xlim(xs[0], xs[-1])
            ax.grid(alpha=0.3)
            # Where the curves are not: above a falling success curve,
            # above a rising precision curve.
            ax.legend(fontsize=6 if len(trackers) > 8 else 7,
                      loc='upper right' if kind == 'success'
                      else 'upper left', framealpha=0.7)
        for k in range(len(panels), rows * cols):
            axes[k // cols][k % cols].axis('off')
        fig.suptitle('%s plots (OTB one-pass evaluation; [%s])' % (
            kind.capitalize(), 'AUC' if kind == 'success' else 'P@20'))
        fig.tight_layout()
        path = os.path.join(out_dir, '%s.png' % kind)
        fig.savefig(path, dpi=90)
        plt.close(fig)
        written.append(path)
    return written


def _json_safe(v):
    """NaN and infinities as null: JSON has neither."""
    if isinstance(v, float) and (math.isnan(v) or math.isinf(v)):
        return None
    if isinstance(v, dict):
        return {k: _json_safe(x) for k, x in v.items()}
    if isinstance(v, (list, tuple)):
        return [_json_safe(x) for x in v]
    return v


def write_json(scores, path):
    """All scores, keyed 'sequence|tracker', without the per-frame lists;
    undefined figures (NaN, infinite thresholds) are null."""
    data = {}
    for (q, t), s in scores.items():
        data['%s|%s' % (q, t)] = _json_safe(
            {k: v for k, v in s.items()
             if k not in ('iou_per_frame', 'lt_frames')})
    _dump(data, path)


def _dump(data, path):
    """@data (JSON-safe already) to @path, keys sorted."""
    with open(path, 'w') as f:
        json.dump(data, f, indent=1, sort_keys=True, allow_nan=False)


def write_runs(runs, path, meta=None):
    """Runs {(sequence, seed): scores}, without the per-frame lists, as
    JSON keyed 'sequence|seed', beside @meta (what was run)."""
    data = {'meta': meta or {}, 'runs': {}}
    for (q, seed), s in runs.items():
        data['runs']['%s|%d' % (q, seed)] = _json_safe(
            {k: v for k, v in s.items()
             if isinstance(v, (int, float)) or v is None})
    _dump(data, path)


def read_runs(path):
    """(runs, meta) as write_runs() wrote them."""
    with open(path) as f:
        data = json.load(f)
    runs = {}
    for key, s in data['runs'].items():
        q, seed = key.rsplit('|', 1)
        runs[q, int(seed)] = s
    return runs, data.get('meta', {})


def write_summary_json(scores, sequences, trackers, groups, path):
    """The summaries over all sequences and over each half, per row and
    seed group: {'all' | 'A' | 'B': {label: figures}}."""
    tab = _Table(scores, sequences, trackers, groups)
    data = {}
    for n, m in [('all', None)] + halves(sequences):
        data[n] = {label: tab.summary(label, m) for label, _ in tab.order}
    _dump(_json_safe(data), path)


def paper_tables(scores, trackers):
    """The paper's Tables 2 (no local search) and 3 (local search) as
    Markdown, from lspf specs that differ only in distance and
    local-search: one pair of tables for each set of the other properties
    (none: the element's defaults; the paper's tracker,
    eval.paper.PAPER_SETTINGS, from --paper-tables), the seeds of a spec
    averaged; '' when the runs do not include such specs.
    """
    summary = summarise(scores, trackers)

    def spec_props(t):
        if not t.startswith('lspf') or ' ' in t:
            return None
        words = [p for p in t.partition(':')[2].split(',') if p]
        if any('=' not in p for p in words):
            return None
        props = dict(p.split('=', 1) for p in words)
        base = tuple(sorted((k, v) for k, v in props.items()
                            if k not in ('distance', 'local-search', 'seed')))
        return base, (props.get('distance', 'bhattacharyya'),
                      props.get('local-search', 'true') not in
                      ('false', '0', 'no'))

    # The seeds of one spec (--seeds) are averaged.
    runs = {}
    for t in trackers:
        key = spec_props(t)
        if key and t in summary:
            runs.setdefault(key[0], {}).setdefault(key[1], []).append(
                summary[t])
    cells = {b: {k: mean_of(v) for k, v in c.items()}
             for b, c in runs.items()}
    out = []
    for base in sorted(cells):
        # A base run alone (no other measure, no search switch) is no
        # table.
        if len(cells[base]) < 2:
            continue
        given = ' '.join('%s=%s' % kv for kv in base)
        if sorted(given.split()) == sorted(paper.PAPER_SETTINGS.split()):
            what = "the paper's tracker (`%s`)" % paper.PAPER_SETTINGS
        elif given:
            what = '`%s`' % given
        else:
            what = "the element's defaults"
        for ls, title in ((False, 'Table 2: particle filter without local '
                           'search (local-search=false)'),
                          (True, 'Table 3: with local search '
                           '(local-search=true)')):
            rows = [(m, cells[base][(m, ls)]) for m in paper.MEASURES
                    if (m, ls) in cells[base]]
            if not rows:
                continue
            out += ['### %s, %s' % (title, what), '',
                    '| distance | PCC % | PD % | ms/frame | AUC | P@20 '
                    '| present→lost % |', '|---|---|---|---|---|---|---|']
            for m, s in rows:
                out.append('| %s | %s | %s | %s | %s | %s | %s |' % (
                    m, _fmt(s['pcc'], digits=1), _fmt(s['pd'], digits=1),
                    _fmt(s['ms'], digits=2), _fmt(s['auc']), _fmt(s['p20']),
                    _fmt(s['lost_present'], True)))
            out.append('')
    return '\n'.join(out)
