"""Accuracy measures: OTB success and precision, loss handling, and the
paper's pixel accuracies (Pixel Cross-Correlation, Pixel Difference).

All functions take plain lists; a missing box is None.
"""

import math

import numpy as np

# OTB one-pass evaluation: IoU thresholds 0, 0.05, ..., 1 and centre error
# thresholds 0..50 px; precision is read at 20 px.
IOU_THRESHOLDS = np.linspace(0.0, 1.0, 21)
CLE_THRESHOLDS = np.arange(0, 51)
PRECISION_PX = 20


def iou(a, b):
    """Intersection over union of two (x, y, w, h) boxes; 0 if one is None."""
    if a is None or b is None:
        return 0.0
    ax2, ay2 = a[0] + a[2], a[1] + a[3]
    bx2, by2 = b[0] + b[2], b[1] + b[3]
    iw = min(ax2, bx2) - max(a[0], b[0])
    ih = min(ay2, by2) - max(a[1], b[1])
    if iw <= 0 or ih <= 0:
        return 0.0
    inter = iw * ih
    union = a[2] * a[3] + b[2] * b[3] - inter
    return inter / union if union > 0 else 0.0


def centre_error(a, b):
    """Distance between box centres in pixels; inf if one is None."""
    if a is None or b is None:
        return math.inf
    return math.hypot(a[0] + a[2] / 2.0 - b[0] - b[2] / 2.0,
                      a[1] + a[3] / 2.0 - b[1] - b[3] / 2.0)


def grey(rgb):
    """ITU-R BT.601 luma of an HxWx3 uint8 array, as float64."""
    return rgb[..., 0] * 0.299 + rgb[..., 1] * 0.587 + rgb[..., 2] * 0.114


def crop(img, box):
    """The part of @img (HxW) inside @box (x, y, w, h), or None if empty.

    The box is rounded to whole pixels and clipped to the image, as the
    trackers clip theirs.
    """
    h, w = img.shape[:2]
    x0 = max(int(round(box[0])), 0)
    y0 = max(int(round(box[1])), 0)
    x1 = min(int(round(box[0] + box[2])), w)
    y1 = min(int(round(box[1] + box[3])), h)
    if x1 <= x0 or y1 <= y0:
        return None
    return img[y0:y1, x0:x1]


def resize_nearest(patch, shape):
    """Nearest-neighbour resize of a 2-D array to @shape (rows, cols)."""
    rows = (np.arange(shape[0]) * patch.shape[0] // shape[0])
    cols = (np.arange(shape[1]) * patch.shape[1] // shape[1])
    return patch[rows][:, cols]


def pixel_accuracies(template, patch):
    """(PCC, PD) of a grey @patch against the grey @template, in percent.

    PCC: normalised cross-correlation of the pixels, after resizing the
    patch to the template's size, times 100 (100 = same up to gain and
    offset).  PD: 100 * (1 - mean absolute difference / 255).  A flat
    patch or template has no defined correlation: PCC is then 0.
    """
    if patch is None:
        return None, None
    p = resize_nearest(patch, template.shape)
    a = template - template.mean()
    b = p - p.mean()
    den = math.sqrt(float((a * a).sum()) * float((b * b).sum()))
    pcc = 100.0 * float((a * b).sum()) / den if den > 0 else 0.0
    pd = 100.0 * (1.0 - float(np.abs(template - p).mean()) / 255.0)
    return pcc, pd


def evaluate(gt, result):
    """Scores one run against the ground truth.

    @gt: boxes (or None) per frame; @result: dict with per-frame lists
    'boxes' (or None), 'lost' (bool), 'pcc', 'pd' (or None) and 'ms'.
    Frame 1 initialises the tracker and is not scored (OTB protocol).

    Returns a dict of summary numbers and the curves for the plots.
    """
    n = min(len(gt), len(result['boxes']))
    ious, cles, lost_present, lost_absent = [], [], [], []
    lost_on, tracking_off, box_off = [], [], []
    pccs, pds = [], []
    for i in range(1, n):
        g, b, lost = gt[i], result['boxes'][i], result['lost'][i]
        if g is None:
            lost_absent.append(lost)
            continue
        # A box reported while lost still counts: the tracker's output is
        # what it is, and OTB scores every visible frame.
        overlap = iou(g, b)
        ious.append(overlap)
        cles.append(centre_error(g, b))
        lost_present.append(lost)
        # No overlap (or no box): a lost state that tells the truth says
        # "lost" here, so this share is the least present→lost it can show.
        box_off.append(overlap <= 0.0)
        # Present frames split by where the box is: with its centre inside
        # the true box, "lost" is wrong; not touching it, "tracking" is.
        if b is not None:
            cx, cy = b[0] + b[2] / 2.0, b[1] + b[3] / 2.0
            if g[0] <= cx <= g[0] + g[2] and g[1] <= cy <= g[1] + g[3]:
                lost_on.append(lost)
            elif overlap <= 0.0:
                tracking_off.append(not lost)
        if result['pcc'][i] is not None:
            pccs.append(result['pcc'][i])
            pds.append(result['pd'][i])
    ious = np.array(ious)
    cles = np.array(cles)
    success = np.array([(ious > t).mean() if len(ious) else 0.0
                        for t in IOU_THRESHOLDS])
    precision = np.array([(cles <= t).mean() if len(cles) else 0.0
                          for t in CLE_THRESHOLDS])
    ms = [m for m in result['ms'][1:n] if m is not None]
    mean = lambda v: float(np.mean(v)) if len(v) else float('nan')  # noqa
    return {
        'frames': n,
        'scored': len(ious),
        'absent': len(lost_absent),
        'auc': float(success.mean()),
        'p20': float(precision[PRECISION_PX]),
        'mean_iou': mean(ious),
        'lost_absent': mean(lost_absent),      # share right to say lost
        'lost_present': mean(lost_present),    # share wrongly lost
        'on_target': len(lost_on),
        'lost_on_target': mean(lost_on),       # lost, box on the target
        'off_target': len(tracking_off),
        'tracking_off_target': mean(tracking_off),  # tracking, box off it
        'box_off': mean(box_off),              # no overlap or no box
        'pcc': mean(pccs),
        'pd': mean(pds),
        'ms': mean(ms),
        'ms_median': float(np.median(ms)) if ms else float('nan'),
        'success_curve': success.tolist(),
        'precision_curve': precision.tolist(),
        'iou_per_frame': [None if gt[i] is None else iou(gt[i],
                          result['boxes'][i]) for i in range(n)],
    }
