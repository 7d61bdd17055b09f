"""Accuracy measures: OTB success and precision, loss handling, the VOT
long-term tracking precision, recall and F, and the paper's pixel
accuracies (Pixel Cross-Correlation, Pixel Difference).

All functions take plain lists; a missing box is None.
"""

import math

import numpy as np

# OTB one-pass evaluation: IoU thresholds 0, 0.05, ..., 1 and centre error
# thresholds 0..50 px; precision is read at 20 px.
IOU_THRESHOLDS = np.linspace(0.0, 1.0, 21)
CLE_THRESHOLDS = np.arange(0, 51)
PRECISION_PX = 20
# VOT long-term analysis: the number of confidence thresholds of the
# precision/recall curve (the toolkit's default resolution).
THRESHOLD_RESOLUTION = 100
# ROI mode: a frame given a meta took it when the reported box is the
# meta's box (to rounding).
ROI_TAKEN = 0.99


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


def centred_box(cx, cy, w, h):
    """The w x h box (x, y, w, h) centred on (cx, cy)."""
    return (cx - w / 2.0, cy - h / 2.0, w, h)


def clip_box(box, size):
    """@box (x, y, w, h) cut to the frame @size (width, height); None when
    nothing of it is inside.  @size None leaves the box as it is."""
    if box is None or size is None:
        return box
    x0, y0 = max(box[0], 0.0), max(box[1], 0.0)
    x1 = min(box[0] + box[2], float(size[0]))
    y1 = min(box[1] + box[3], float(size[1]))
    if x1 <= x0 or y1 <= y0:
        return None
    return (x0, y0, x1 - x0, y1 - y0)


def pixel_box(box, width=None, height=None):
    """The box as whole pixels inside the frame: x, y, w, h (the initial
    box and the ROI metas the trackers are given)."""
    x0, y0 = int(round(box[0])), int(round(box[1]))
    x1, y1 = int(round(box[0] + box[2])), int(round(box[1] + box[3]))
    x0, y0 = max(x0, 0), max(y0, 0)
    if width:
        x1 = min(x1, width)
    if height:
        y1 = min(y1, height)
    return x0, y0, max(x1 - x0, 1), max(y1 - y0, 1)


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


def f_score(pr, re):
    """F = 2 Pr Re / (Pr + Re); 0 when both are 0, None when one is."""
    if pr is None or re is None:
        return None
    return 2.0 * pr * re / (pr + re) if pr + re > 0 else 0.0


def _is_number(v):
    return v is not None and not (isinstance(v, float) and math.isnan(v))


def longterm_pr_re(ious, predicted, n_present):
    """Long-term tracking precision and recall of one sequence.

    @ious: IoU per scored frame (0 where the target is absent or there is
    no box); @predicted: whether the tracker made a prediction on that
    frame; @n_present: frames where the target is present.  Pr is the mean
    IoU over the predictions, Re the IoU summed over the predictions over
    the present frames (a present frame without a prediction scores 0).  A
    sequence without a prediction has Pr 1 and Re 0, as in the VOT
    toolkit's compute_tpr_curves().  Re is None without present frames.
    """
    picked = [o for o, p in zip(ious, predicted) if p]
    if not picked:
        return 1.0, (0.0 if n_present else None)
    return (float(np.mean(picked)),
            float(np.sum(picked)) / n_present if n_present else None)


def determine_thresholds(scores, resolution=THRESHOLD_RESOLUTION):
    """The confidence thresholds of the VOT toolkit's long-term analysis.

    The scores of every frame of every sequence (NaN and None left out),
    highest first; when there are more than @resolution - 2 of them,
    @resolution - 2 of them evenly spaced by rank (from the delta-th to the
    (n - delta)-th, delta = n // (resolution - 2)); then +inf first and
    -inf last.
    """
    scores = sorted((float(v) for v in scores if _is_number(v)),
                    reverse=True)
    if len(scores) > resolution - 2:
        delta = len(scores) // (resolution - 2)
        idxs = np.round(np.linspace(delta, len(scores) - delta,
                                    num=resolution - 2)).astype(int)
        thresholds = [scores[i] for i in idxs]
    else:
        thresholds = scores
    return [math.inf] + thresholds + [-math.inf]


def tpr_curve(ious, confidences, n_present, thresholds):
    """Pr and Re of one sequence at each threshold: a prediction is a
    frame whose confidence is at least the threshold (frames without a
    confidence never are).  Returns [(Pr, Re), ...]."""
    o = np.asarray(ious, dtype=np.float64)
    c = np.array([float(v) if _is_number(v) else np.nan
                  for v in confidences], dtype=np.float64)
    out = []
    with np.errstate(invalid='ignore'):
        for t in thresholds:
            pred = c >= t           # NaN (no confidence) is never >= t
            if not pred.any():
                out.append((1.0, 0.0 if n_present else None))
            else:
                picked = o[pred]
                out.append((float(picked.mean()),
                            float(picked.sum()) / n_present if n_present
                            else None))
    return out


def f_max(runs, resolution=THRESHOLD_RESOLUTION):
    """The F-maximising confidence threshold over sequences, as the VOT
    toolkit's long-term analysis finds it.

    @runs: per sequence, (ious, confidences, n_present) over its scored
    frames.  The thresholds come from the confidences of all the runs
    (determine_thresholds); at each, Pr and Re are averaged over the
    sequences (a sequence without a prediction there counts Pr 1, Re 0)
    and F is taken from the averages; the first threshold with the
    highest F wins.  Returns a dict with 'f', 'pr', 're', 'threshold', or
    None when no run has a confidence (cvtracker) or a present frame.
    """
    runs = [r for r in runs if r[2]]
    if not runs or not any(_is_number(c) for r in runs for c in r[1]):
        return None
    thresholds = determine_thresholds(
        [c for r in runs for c in r[1]], resolution)
    curves = [tpr_curve(r[0], r[1], r[2], thresholds) for r in runs]
    best = None
    for k, t in enumerate(thresholds):
        pr = float(np.mean([c[k][0] for c in curves]))
        re = float(np.mean([c[k][1] for c in curves]))
        f = f_score(pr, re)
        if best is None or f > best['f']:
            best = {'f': f, 'pr': pr, 're': re, 'threshold': t}
    return best


def held(result):
    """Convention (a) for a tracker without a lost state (cvtracker): the
    last box is held on a frame without one, as a viewer sees it and as
    OTB scores a box on every frame, and every frame with a box counts as
    tracking.  Returns a new result dict; @result is not changed."""
    boxes, last = [], None
    for b in result['boxes']:
        last = b if b is not None else last
        boxes.append(last)
    out = dict(result)
    out['boxes'] = boxes
    out['lost'] = [b is None for b in boxes]
    return out


def evaluate(gt, result):
    """Scores one run against the ground truth.

    @gt: boxes (or None) per frame; @result: dict with per-frame lists
    'boxes' (or None), 'lost' (bool), 'confidence' (or None), 'pcc', 'pd'
    (or None) and 'ms', and the frame's 'width' and 'height' where known.
    Frame 1 initialises the tracker and is not scored (OTB protocol).

    Returns a dict of summary numbers and the curves for the plots.
    """
    n = min(len(gt), len(result['boxes']))
    size = None
    if result.get('width') and result.get('height'):
        size = (result['width'], result['height'])
    confs = result.get('confidence') or [None] * n
    ious, cles, lost_present, lost_absent = [], [], [], []
    lost_on, tracking_off, box_off = [], [], []
    # On target: the overlap, and what it would be with the true centre
    # (our size), with the true size (our centre), and with the true
    # area (our centre and aspect): the size's cost split into scale and
    # aspect.
    on_iou, on_centred, on_sized, on_scaled = [], [], [], []
    lt_iou, lt_pred, lt_conf = [], [], []
    pccs, pds = [], []
    for i in range(1, n):
        g, b, lost = gt[i], result['boxes'][i], result['lost'][i]
        # Long-term measures (VOT): every scored frame; IoU of the boxes
        # cut to the frame (the toolkit's bounded overlap), 0 where the
        # target is absent; a prediction is a box not reported lost.
        lt_iou.append(iou(clip_box(g, size), clip_box(b, size))
                      if g is not None else 0.0)
        lt_pred.append(b is not None and not lost)
        lt_conf.append(confs[i] if b is not None else None)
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
        # Present frames with a box, by where it is: with its centre
        # inside the true box, "lost" is wrong; not touching it,
        # "tracking" is.
        if b is not None:
            cx, cy = b[0] + b[2] / 2.0, b[1] + b[3] / 2.0
            if g[0] <= cx <= g[0] + g[2] and g[1] <= cy <= g[1] + g[3]:
                lost_on.append(lost)
                gcx, gcy = g[0] + g[2] / 2.0, g[1] + g[3] / 2.0
                k = math.sqrt(g[2] * g[3] / (b[2] * b[3])) \
                    if b[2] > 0 and b[3] > 0 else 0.0
                on_iou.append(overlap)
                on_centred.append(iou(g, centred_box(gcx, gcy, b[2], b[3])))
                on_sized.append(iou(g, centred_box(cx, cy, g[2], g[3])))
                on_scaled.append(iou(g, centred_box(cx, cy, k * b[2],
                                                    k * b[3])))
            if overlap <= 0.0:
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
    # ROI mode: on the frames given the true box as a meta, did the
    # reported box take the meta's box (the true box in whole pixels)?
    roi_taken = []
    k = result.get('roi_every') or 0
    if k:
        roi_taken = [iou(pixel_box(gt[i], result.get('width'),
                                   result.get('height')),
                         result['boxes'][i]) >= ROI_TAKEN
                     for i in range(k, n, k) if gt[i] is not None]
    pr, re = longterm_pr_re(lt_iou, lt_pred, len(ious))
    fm = f_max([(lt_iou, lt_conf, len(ious))])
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
        'iou_on': mean(on_iou),                # IoU, box on the target
        'iou_on_centred': mean(on_centred),    # the same, true centre
        'iou_on_sized': mean(on_sized),        # the same, true size
        'iou_on_scaled': mean(on_scaled),      # the same, true area
        'predictions': int(sum(lt_pred)),
        'lt_pr': pr,                           # long-term precision
        'lt_re': re,                           # long-term recall
        'lt_f': f_score(pr, re),
        'fmax': fm['f'] if fm else None,       # at the best threshold
        'fmax_pr': fm['pr'] if fm else None,
        'fmax_re': fm['re'] if fm else None,
        'fmax_threshold': fm['threshold'] if fm else None,
        'roi_frames': len(roi_taken),
        'roi_taken': mean(roi_taken),          # meta frames on the meta
        'pcc': mean(pccs),
        'pd': mean(pds),
        'ms': mean(ms),
        'ms_median': float(np.median(ms)) if ms else float('nan'),
        'success_curve': success.tolist(),
        'precision_curve': precision.tolist(),
        'iou_per_frame': [None if gt[i] is None else iou(gt[i],
                          result['boxes'][i]) for i in range(n)],
        # Per scored frame, for the long-term measures over sequences.
        'lt_frames': {'iou': lt_iou, 'confidence': lt_conf},
    }
