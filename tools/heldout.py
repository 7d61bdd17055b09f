#!/usr/bin/python3
"""Lays out the held-out sequences of docs/accuracy.md ("49 sequences never
shipped") from the public repositories that hold them.

Each is a public benchmark sequence as a tracker's repository keeps it for
its demo; tools/eval/heldout.json names the repository, the commit, the
first and last frame file and the ground-truth file of each.  This clones
those repositories (bare, into --repos), takes the frames at that commit
and writes every sequence under OUT in the layout lspf-eval.py and
core-halves.py read (OTB: img/0001.jpg ... and groundtruth_rect.txt; VOT:
color/00000001.jpg ... and groundtruth.txt).  The frames are copied as
they are; the ground truth loses its blank lines, line ends and any
rows past the last frame.  The data
belongs to its authors: evaluate on it, never commit it.

    /usr/bin/python3 tools/heldout.py OUT [--repos DIR] [-s NAME ...]
    /usr/bin/python3 tools/heldout.py --table    # the table of sources

Needs git, 2.7 GB of disk for the clones and 1.6 GB for the frames.
"""

import argparse
import json
import os
import shutil
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
MANIFEST = os.path.join(HERE, 'eval', 'heldout.json')


def load():
    with open(MANIFEST) as f:
        return json.load(f)


def git(repo_dir, *args, check=True, **kw):
    return subprocess.run(['git', '-C', repo_dir] + list(args), check=check,
                          **kw)


def clone(repos, url, repo, commit):
    """The bare clone of @repo under @repos holding @commit."""
    path = os.path.join(repos, repo.replace('/', '+'))
    if not os.path.isdir(path):
        owner, name = repo.split('/')
        subprocess.run(['git', 'clone', '--bare', '--quiet',
                        url.format(repo=repo, owner=owner, name=name),
                        path], check=True)
    have = git(path, 'cat-file', '-e', commit + '^{commit}', check=False,
               capture_output=True)
    if have.returncode != 0:
        git(path, 'fetch', '--quiet', 'origin', commit)
    return path


def extract(path, commit, paths, into):
    """@paths of @commit in the bare clone @path, written under @into."""
    arch = git(path, 'archive', commit, *paths, capture_output=True).stdout
    subprocess.run(['tar', '-x', '-C', into], input=arch, check=True)


def lay_out(e, repos, url, out):
    """Writes sequence @e under @out; returns its folder."""
    folder = os.path.dirname(e['first'])
    src = clone(repos, url, e['repo'], e['commit'])
    gt_src = src
    gt_commit = e['commit']
    if 'gt_repo' in e:
        gt_commit = e['gt_commit']
        gt_src = clone(repos, url, e['gt_repo'], gt_commit)
    tmp = tempfile.mkdtemp(prefix='heldout-')
    try:
        extract(src, e['commit'], [folder], tmp)
        extract(gt_src, gt_commit, [e['gt']], tmp)
        names = sorted(n for n in os.listdir(os.path.join(tmp, folder))
                       if n.lower().endswith('.jpg'))
        first, last = (os.path.basename(e[k]) for k in ('first', 'last'))
        if first not in names or last not in names:
            raise RuntimeError('%s: no %s or %s in %s at %s'
                               % (e['name'], first, last, folder,
                                  e['commit'][:12]))
        frames = names[names.index(first):names.index(last) + 1]
        if len(frames) != e['frames']:
            raise RuntimeError('%s: %d frames from %s to %s, expected %d'
                               % (e['name'], len(frames), first, last,
                                  e['frames']))
        with open(os.path.join(tmp, e['gt'])) as f:
            # one row a frame: car1's file goes on past its 252 frames
            rows = [r.strip() for r in f if r.strip()][:len(frames)]
        dest = os.path.join(out, e['name'])
        if os.path.exists(dest):
            shutil.rmtree(dest)
        vot = e['layout'] == 'vot'
        sub = os.path.join(dest, 'color' if vot else 'img')
        os.makedirs(sub)
        for i, n in enumerate(frames):
            shutil.copyfile(os.path.join(tmp, folder, n),
                            os.path.join(sub, ('%08d.jpg' if vot else
                                               '%04d.jpg') % (i + 1)))
        gt = 'groundtruth.txt' if vot else 'groundtruth_rect.txt'
        with open(os.path.join(dest, gt), 'w') as f:
            f.write('\n'.join(rows) + '\n')
        return dest
    finally:
        shutil.rmtree(tmp)


def table(entries):
    lines = ['| name | repository | commit | first frame | frames | '
             'ground truth |', '|---|---|---|---|---:|---|']
    for e in entries:
        gt = e['gt'] if 'gt_repo' not in e else '%s `%s` %s' % (
            e['gt_repo'], e['gt_commit'][:12], e['gt'])
        lines.append('| %s | %s | `%s` | %s | %d | %s |'
                     % (e['name'], e['repo'], e['commit'][:12], e['first'],
                        e['frames'], gt))
    return '\n'.join(lines)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split('\n\n')[0])
    ap.add_argument('out', nargs='?', help='folder to write the sequences in')
    ap.add_argument('--repos', help='folder for the bare clones '
                    '(default: OUT/.repos)')
    ap.add_argument('--url', default='https://github.com/{repo}.git',
                    help='where a repository is cloned from: {repo}, '
                    '{owner} and {name} are replaced (default: %(default)s)')
    ap.add_argument('-s', '--sequences', nargs='+', metavar='NAME',
                    help='only these (default: all)')
    ap.add_argument('--table', action='store_true',
                    help='print the sources as a Markdown table and stop')
    a = ap.parse_args()

    entries = load()
    if a.sequences:
        known = {e['name'] for e in entries}
        unknown = [n for n in a.sequences if n not in known]
        if unknown:
            sys.exit('no such held-out sequence: %s' % ', '.join(unknown))
        entries = [e for e in entries if e['name'] in a.sequences]
    if a.table:
        print(table(entries))
        return 0
    if not a.out:
        ap.error('OUT is needed (or --table)')
    repos = a.repos or os.path.join(a.out, '.repos')
    os.makedirs(repos, exist_ok=True)
    for e in entries:
        try:
            dest = lay_out(e, repos, a.url, a.out)
        except (RuntimeError, subprocess.CalledProcessError) as err:
            sys.exit('heldout: %s: %s' % (e['name'], err))
        print('%-16s %4d frames  %s' % (e['name'], e['frames'], dest),
              flush=True)
    return 0


if __name__ == '__main__':
    sys.exit(main())
