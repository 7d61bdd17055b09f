"""Tracking sequences on disk: layout detection and ground-truth parsing.

Three layouts are understood (see ../shared/data/README.md):

* OTB: ``img/NNNN.jpg`` + ``groundtruth_rect.txt`` with ``x,y,w,h``;
* VOT: ``color/NNNNNNNN.jpg`` + ``groundtruth.txt`` with ``x,y,w,h`` or an
  8-value polygon (its bounding box is taken, as the VOT toolkit does);
* TLD: one video (``*.mpg``, ``*.avi``, ...) + ``gt.txt`` with corners
  ``x1,y1,x2,y2``, where a NaN row means the target is absent.

Any other folder is searched for a ground-truth file and a frame folder or
video, and the box format is inferred from the number of values per row.
"""

import math
import os
import re

# Frame files and video files we can feed to a pipeline.
IMAGE_EXTS = ('.jpg', '.jpeg', '.png')
VIDEO_EXTS = ('.mpg', '.mpeg', '.avi', '.mp4', '.mkv', '.mov', '.webm',
              '.ogv', '.m4v')
# Ground-truth file names in the order we try them.
GT_NAMES = ('groundtruth_rect.txt', 'groundtruth.txt', 'gt.txt')
FRAME_DIRS = ('img', 'color', 'frames', 'images', '.')


class SequenceError(Exception):
    """A folder that cannot be read as a tracking sequence."""


class Sequence:
    """One sequence: where its frames are and one box (or None) per frame.

    Attributes:
        name: the folder's base name.
        path: the folder.
        layout: 'otb', 'vot', 'tld' or 'generic'.
        boxes: list of (x, y, w, h) floats, or None where the target is
            absent, one per frame, frame 1 first.
        video: path of the video file, or None for image frames.
        frame_pattern: printf pattern of the frame files (multifilesrc
            ``location``), or None for a video.
        first_index: number of the first frame file.
        frame_files: the frame files, in order (image layouts only).
        every: K when the sequence is taken at 1/K of its frame rate
            (frames 0, K, 2K, ...; @boxes and @frame_files are those
            frames'), else 1.
        pre: a gst-launch chain of elements the frames pass through
            before the tracker (changed conditions on the same frames and
            ground truth: ``videobalance saturation=0``), or None.
    """

    def __init__(self, path, every=1, pre=None):
        if every < 1:
            raise SequenceError('%s: every must be at least 1' % path)
        self.every = every
        self.pre = pre or None
        self.path = os.path.abspath(path)
        self.name = os.path.basename(self.path.rstrip('/'))
        self.video = None
        self.frame_pattern = None
        self.first_index = 1
        self.frame_files = []
        self.layout, gt_path = _detect(self.path)
        corners = self.layout == 'tld'
        self.boxes = parse_groundtruth(gt_path, corners=corners)
        if self.layout == 'tld' or (self.layout == 'generic'
                                    and _find_video(self.path)):
            self.video = _find_video(self.path)
            if not self.video:
                raise SequenceError('%s: no video file' % self.path)
        else:
            self._find_frames()
        if not self.boxes or self.boxes[0] is None:
            raise SequenceError('%s: the first frame has no target box'
                                % self.path)
        # A lower frame rate: K times the motion between frames, the same
        # scenes and ground truth.
        self.boxes = self.boxes[::every]
        self.frame_files = self.frame_files[::every]

    def _find_frames(self):
        """Finds the frame folder and a printf pattern for its files."""
        for d in FRAME_DIRS:
            folder = os.path.join(self.path, d)
            if not os.path.isdir(folder):
                continue
            files = sorted(f for f in os.listdir(folder)
                           if f.lower().endswith(IMAGE_EXTS))
            if not files:
                continue
            m = re.fullmatch(r'(.*?)(\d+)(\.[A-Za-z]+)', files[0])
            if not m:
                raise SequenceError('%s: frame names are not numbered: %s'
                                    % (folder, files[0]))
            prefix, digits, ext = m.groups()
            width = len(digits)
            numbered = [f for f in files
                        if re.fullmatch(re.escape(prefix) + r'\d{%d}' % width
                                        + re.escape(ext), f)]
            self.first_index = int(digits)
            self.frame_pattern = os.path.join(
                folder, '%s%%0%dd%s' % (prefix.replace('%', '%%'), width, ext))
            self.frame_files = [os.path.join(folder, f) for f in numbered]
            if ext.lower() not in ('.jpg', '.jpeg', '.png'):
                raise SequenceError('%s: unsupported frame type %s'
                                    % (folder, ext))
            return
        raise SequenceError('%s: no frame folder (img/, color/) or video'
                            % self.path)

    @property
    def n_frames(self):
        """Frames with ground truth (for image layouts: and a file)."""
        if self.frame_files:
            return min(len(self.boxes), len(self.frame_files))
        return len(self.boxes)

    @property
    def absent_frames(self):
        return sum(1 for b in self.boxes[:self.n_frames] if b is None)

    def __repr__(self):
        return '<Sequence %s %s %d frames>' % (self.name, self.layout,
                                               self.n_frames)


def _find_video(path):
    for f in sorted(os.listdir(path)):
        if f.lower().endswith(VIDEO_EXTS):
            return os.path.join(path, f)
    return None


def _detect(path):
    """Returns (layout, ground-truth path) for the folder @path."""
    if not os.path.isdir(path):
        raise SequenceError('%s: not a folder' % path)
    has = lambda *p: os.path.exists(os.path.join(path, *p))  # noqa: E731
    if has('groundtruth_rect.txt') and has('img'):
        return 'otb', os.path.join(path, 'groundtruth_rect.txt')
    if has('groundtruth.txt') and has('color'):
        return 'vot', os.path.join(path, 'groundtruth.txt')
    if has('gt.txt') and _find_video(path):
        return 'tld', os.path.join(path, 'gt.txt')
    # Anything else: the first ground-truth-like file next to frames/video.
    for name in GT_NAMES:
        if has(name):
            return 'generic', os.path.join(path, name)
    txts = [f for f in sorted(os.listdir(path))
            if f.endswith('.txt') and 'init' not in f]
    if txts:
        return 'generic', os.path.join(path, txts[0])
    raise SequenceError('%s: no ground-truth file' % path)


def _numbers(line):
    """The numbers of one ground-truth row (commas, tabs or spaces)."""
    parts = [p for p in re.split(r'[,\s;]+', line.strip()) if p]
    return [float(p) for p in parts]


def parse_groundtruth(path, corners=False):
    """Reads one box per line: a list of (x, y, w, h) or None (absent).

    Rows of 4 values are ``x,y,w,h`` or, with @corners, ``x1,y1,x2,y2``
    (TLD); rows of 8 values are polygons, reduced to their bounding box.
    A row with NaN, or with no area, means the target is not visible.
    """
    boxes = []
    with open(path, 'r', newline=None) as f:  # universal newlines: CRLF
        for lineno, line in enumerate(f, 1):
            if not line.strip():
                continue
            try:
                v = _numbers(line)
            except ValueError:
                raise SequenceError('%s:%d: not numbers: %r'
                                    % (path, lineno, line.strip()))
            if any(math.isnan(x) for x in v):
                boxes.append(None)
                continue
            if len(v) == 4:
                if corners:
                    x1, y1, x2, y2 = v
                    box = (x1, y1, x2 - x1, y2 - y1)
                else:
                    box = tuple(v)
            elif len(v) == 8 or (len(v) >= 6 and len(v) % 2 == 0):
                xs, ys = v[0::2], v[1::2]
                box = (min(xs), min(ys), max(xs) - min(xs), max(ys) - min(ys))
            else:
                raise SequenceError('%s:%d: %d values per row'
                                    % (path, lineno, len(v)))
            boxes.append(box if box[2] > 0 and box[3] > 0 else None)
    return boxes


def folder_names(data_dir):
    """The sequence folders' names in @data_dir, sorted: its folders but
    hidden ones (tools/heldout.py keeps its clones in .repos)."""
    return sorted(d for d in os.listdir(data_dir) if not d.startswith('.')
                  and os.path.isdir(os.path.join(data_dir, d)))


def find_sequences(specs, data_dir, every=1, pre=None):
    """Resolves names (under @data_dir) or paths to Sequence objects,
    taken at 1/@every of their frame rate, their frames through @pre.

    With no @specs, every folder in @data_dir (folder_names()).
    """
    if not specs:
        if not os.path.isdir(data_dir):
            raise SequenceError('%s: no such folder' % data_dir)
        specs = folder_names(data_dir)
    out = []
    for s in specs:
        path = s if os.path.isdir(s) else os.path.join(data_dir, s)
        out.append(Sequence(path, every, pre))
    return out
