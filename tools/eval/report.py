"""The report: Markdown tables, a JSON dump and success/precision plots."""

import json
import math
import os

import numpy as np

from . import metrics


def _fmt(v, pct=False, digits=3):
    if v is None or (isinstance(v, float) and math.isnan(v)):
        return '-'
    if pct:
        return '%.1f' % (100.0 * v)
    return '%.*f' % (digits, v)


def _pooled(rows, key, count):
    """The share @key over all frames counted by @count."""
    n = sum(r.get(count, 0) for r in rows)
    if not n:
        return float('nan')
    return sum(r[key] * r[count] for r in rows if r.get(count)) / n


def summarise(scores, trackers):
    """Mean of each measure over the sequences, per tracker.

    The lost shares are pooled over frames (a sequence with more absent
    frames weighs more), the rest are means of the per-sequence values.
    """
    out = {}
    for t in trackers:
        rows = [s for (seq, tr), s in scores.items() if tr == t]
        if not rows:
            continue
        def mean(k):
            v = [r[k] for r in rows if not math.isnan(r[k])]
            return float(np.mean(v)) if v else float('nan')
        out[t] = {
            'sequences': len(rows),
            'auc': mean('auc'), 'p20': mean('p20'),
            'pcc': mean('pcc'), 'pd': mean('pd'), 'ms': mean('ms'),
            'lost_absent': _pooled(rows, 'lost_absent', 'absent'),
            'lost_present': _pooled(rows, 'lost_present', 'scored'),
            'box_off': _pooled(rows, 'box_off', 'scored'),
            'lost_on_target': _pooled(rows, 'lost_on_target', 'on_target'),
            'tracking_off_target': _pooled(rows, 'tracking_off_target',
                                           'off_target'),
        }
    return out


def markdown(scores, sequences, trackers, header=''):
    """The report as Markdown: the summary, then per-sequence tables."""
    summary = summarise(scores, trackers)
    lines = [header] if header else []
    lines += ['## Summary (mean over %d sequences)' % len(sequences), '',
              '| tracker | AUC | P@20 | absent→lost % | present→lost % '
              '| on target→lost % | off target→tracking % '
              '| box off target % | PCC % | PD % | ms/frame |',
              '|---|---|---|---|---|---|---|---|---|---|---|']
    for t in trackers:
        s = summary.get(t)
        if not s:
            continue
        lines.append('| `%s` | %s | %s | %s | %s | %s | %s | %s | %s | %s '
                     '| %s |'
                     % (t, _fmt(s['auc']), _fmt(s['p20']),
                        _fmt(s['lost_absent'], True),
                        _fmt(s['lost_present'], True),
                        _fmt(s['lost_on_target'], True),
                        _fmt(s['tracking_off_target'], True),
                        _fmt(s['box_off'], True),
                        _fmt(s['pcc'], digits=1), _fmt(s['pd'], digits=1),
                        _fmt(s['ms'], digits=2)))
    for title, key, pct in (('Success AUC', 'auc', False),
                            ('Precision at 20 px', 'p20', False),
                            ('Present frames reported lost (%)',
                             'lost_present', True),
                            ('Absent frames reported lost (%)',
                             'lost_absent', True),
                            ('Present frames with the box on the target '
                             '(centre inside) reported lost (%)',
                             'lost_on_target', True),
                            ('Present frames with the box off the target '
                             '(no overlap) reported tracking (%)',
                             'tracking_off_target', True),
                            ('Present frames with no overlap or no box '
                             '(%): the least present→lost of a truthful '
                             'lost state', 'box_off', True),
                            ('Pixel cross-correlation (%)', 'pcc', False),
                            ('Pixel difference accuracy (%)', 'pd', False),
                            ('ms per frame (in the element)', 'ms', False)):
        seqs = sequences
        if key == 'lost_absent':
            seqs = [q for q in sequences
                    if any(scores.get((q, t), {}).get('absent')
                           for t in trackers)]
            if not seqs:
                continue
        lines += ['', '## %s' % title, '',
                  '| tracker | ' + ' | '.join(seqs) + ' |',
                  '|---|' + '---|' * len(seqs)]
        for t in trackers:
            cells = []
            for q in seqs:
                r = scores.get((q, t))
                v = r[key] if r else None
                digits = 1 if key in ('pcc', 'pd') else (2 if key == 'ms'
                                                          else 3)
                cells.append(_fmt(v, pct, digits))
            lines.append('| `%s` | %s |' % (t, ' | '.join(cells)))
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


def write_json(scores, path):
    """All scores, keyed 'sequence|tracker', without the per-frame lists."""
    data = {}
    for (q, t), s in scores.items():
        data['%s|%s' % (q, t)] = {k: v for k, v in s.items()
                                  if k != 'iou_per_frame'}
    with open(path, 'w') as f:
        json.dump(data, f, indent=1, sort_keys=True)


def paper_tables(scores, trackers):
    """The paper's Tables 2 (no local search) and 3 (local search) as
    Markdown, from lspf specs that differ only in distance and
    local-search; '' when the runs do not include them.
    """
    summary = summarise(scores, trackers)
    measures = ('bhattacharyya', 'chi-square', 'correlation', 'intersection')

    def spec_props(t):
        if not t.startswith('lspf'):
            return None
        props = dict(p.split('=', 1) for p in t.partition(':')[2].split(',')
                     if '=' in p)
        if set(props) - {'distance', 'local-search'}:
            return None
        return (props.get('distance', 'bhattacharyya'),
                props.get('local-search', 'true') not in ('false', '0',
                                                          'no'))

    cells = {}
    for t in trackers:
        key = spec_props(t)
        if key and t in summary:
            cells[key] = summary[t]
    out = []
    for ls, title in ((False, 'Table 2: particle filter without local '
                       'search (local-search=false)'),
                      (True, 'Table 3: with local search '
                       '(local-search=true)')):
        rows = [(m, cells[(m, ls)]) for m in measures if (m, ls) in cells]
        if not rows:
            continue
        out += ['### %s' % title, '',
                '| distance | PCC % | PD % | ms/frame | AUC | P@20 '
                '| present→lost % |', '|---|---|---|---|---|---|---|']
        for m, s in rows:
            out.append('| %s | %s | %s | %s | %s | %s | %s |' % (
                m, _fmt(s['pcc'], digits=1), _fmt(s['pd'], digits=1),
                _fmt(s['ms'], digits=2), _fmt(s['auc']), _fmt(s['p20']),
                _fmt(s['lost_present'], True)))
        out.append('')
    return '\n'.join(out)
