"""Detection metrics: per-class AP (all-point interpolation, VOC 2010+), mAP50 and
mAP50-95 (mean over IoU thresholds 0.50:0.05:0.95, COCO-style thresholds)."""
import numpy as np

IOU_THRESHOLDS = np.round(np.arange(0.5, 0.96, 0.05), 2)


def iou_matrix(a, b):
    a, b = np.asarray(a, np.float64).reshape(-1, 4), np.asarray(b, np.float64).reshape(-1, 4)
    tl = np.maximum(a[:, None, :2], b[None, :, :2])
    br = np.minimum(a[:, None, 2:], b[None, :, 2:])
    inter = (br - tl).clip(0).prod(-1)
    aa = (a[:, 2:] - a[:, :2]).clip(0).prod(-1)
    ab = (b[:, 2:] - b[:, :2]).clip(0).prod(-1)
    return inter / (aa[:, None] + ab[None, :] - inter + 1e-12)


def average_precision(recall, precision):
    r = np.concatenate([[0.0], recall, [1.0]])
    p = np.concatenate([[0.0], precision, [0.0]])
    p = np.maximum.accumulate(p[::-1])[::-1]
    i = np.where(r[1:] != r[:-1])[0]
    return float(np.sum((r[i + 1] - r[i]) * p[i + 1]))


def evaluate(detections, ground_truths, num_classes, iou_thresholds=IOU_THRESHOLDS):
    """detections: per image (M,6) ``x1 y1 x2 y2 score cls``; ground_truths: per image
    ((G,4) boxes, (G,) cls). Returns dict with map50, map50_95, ap per (class, thr)."""
    ap = np.zeros((num_classes, len(iou_thresholds)))
    present = np.zeros(num_classes, bool)
    for c in range(num_classes):
        n_gt = sum(int(np.sum(np.asarray(g[1]) == c)) for g in ground_truths)
        present[c] = n_gt > 0
        recs = []  # (score, image, det boxes)
        for i, d in enumerate(detections):
            d = np.asarray(d).reshape(-1, 6)
            for row in d[d[:, 5] == c]:
                recs.append((row[4], i, row[:4]))
        if n_gt == 0:
            continue
        recs.sort(key=lambda r: -r[0])
        for ti, thr in enumerate(iou_thresholds):
            used = [np.zeros(int(np.sum(np.asarray(g[1]) == c)), bool) for g in ground_truths]
            tp = np.zeros(len(recs))
            for k, (_, i, box) in enumerate(recs):
                gb = np.asarray(ground_truths[i][0]).reshape(-1, 4)[np.asarray(ground_truths[i][1]) == c]
                if len(gb) == 0:
                    continue
                ious = iou_matrix(box[None], gb)[0]
                j = int(np.argmax(ious))
                if ious[j] >= thr and not used[i][j]:
                    used[i][j] = True
                    tp[k] = 1
            ctp = np.cumsum(tp)
            recall = ctp / n_gt
            precision = ctp / np.arange(1, len(recs) + 1)
            ap[c, ti] = average_precision(recall, precision) if len(recs) else 0.0
    if not present.any():
        return {"map50": 0.0, "map50_95": 0.0, "ap": ap}
    apc = ap[present]
    i50 = int(np.argmin(np.abs(np.asarray(iou_thresholds) - 0.5)))
    return {"map50": float(apc[:, i50].mean()), "map50_95": float(apc.mean()), "ap": ap}


def recall(detections, ground_truths, score_threshold, iou_threshold=0.5):
    """Share of ground-truth boxes found by a detection of the same class scoring at least
    `score_threshold` with IoU >= `iou_threshold` (each detection matches one box, best score
    first, as in evaluate). The deployed detector's hit rate: 1 - recall of the bags are missed."""
    found = total = 0
    for d, (boxes, cls) in zip(detections, ground_truths):
        d = np.asarray(d).reshape(-1, 6)
        d = d[d[:, 4] >= score_threshold]
        d = d[np.argsort(-d[:, 4], kind="stable")]
        boxes, cls = np.asarray(boxes).reshape(-1, 4), np.asarray(cls).reshape(-1)
        total += len(boxes)
        if not len(boxes):
            continue
        used = np.zeros(len(boxes), bool)
        for row in d:
            ious = np.where((cls == row[5]) & ~used, iou_matrix(row[None, :4], boxes)[0], -1.0)
            if ious.max() >= iou_threshold:
                used[int(np.argmax(ious))] = True
        found += int(used.sum())
    return found / total if total else float("nan")
