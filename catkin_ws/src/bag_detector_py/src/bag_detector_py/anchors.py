"""Anchor boxes: IoU k-means on box sizes (as keras-yolo3's kmeans.py) and the anchors file."""
import numpy as np


def wh_iou(boxes_wh, clusters_wh):
    """IoU of (N,2) box sizes with (K,2) cluster sizes, both anchored at the same corner."""
    b = np.asarray(boxes_wh, np.float64)[:, None, :]
    c = np.asarray(clusters_wh, np.float64)[None, :, :]
    inter = np.minimum(b[..., 0], c[..., 0]) * np.minimum(b[..., 1], c[..., 1])
    return inter / (b[..., 0] * b[..., 1] + c[..., 0] * c[..., 1] - inter)


def kmeans_iou(boxes_wh, k, seed=0, iters=300, restarts=5):
    """k-means with distance 1 - IoU; k-means++ seeding, median update, best of
    ``restarts`` runs by mean IoU. Returns (k,2) anchors sorted by area."""
    wh = np.asarray(boxes_wh, np.float64).reshape(-1, 2)
    if len(wh) < k:
        raise ValueError("k-means needs at least k=%d boxes, got %d" % (k, len(wh)))
    if np.any(wh <= 0):
        raise ValueError("box sizes must be positive")
    rng = np.random.default_rng(seed)
    best, best_fit = None, -1.0
    for _ in range(restarts):
        centers = [wh[rng.integers(len(wh))]]
        for _ in range(1, k):
            d = 1.0 - wh_iou(wh, np.array(centers)).max(1)
            p = d ** 2
            p = p / p.sum() if p.sum() > 0 else np.full(len(wh), 1.0 / len(wh))
            centers.append(wh[rng.choice(len(wh), p=p)])
        centers = np.array(centers)
        last = None
        for _ in range(iters):
            assign = wh_iou(wh, centers).argmax(1)
            if last is not None and np.array_equal(assign, last):
                break
            for j in range(k):
                if np.any(assign == j):
                    centers[j] = np.median(wh[assign == j], axis=0)
            last = assign
        fit = avg_iou(wh, centers)
        if fit > best_fit:
            best, best_fit = centers.copy(), fit
    return best[np.argsort(best[:, 0] * best[:, 1])]


def avg_iou(boxes_wh, anchors):
    return float(wh_iou(boxes_wh, anchors).max(1).mean())


def write_anchors(path, anchors):
    """keras-yolo3 format: one line ``w1,h1, w2,h2, ...`` in input-image pixels."""
    a = np.asarray(anchors).reshape(-1, 2)
    with open(path, "w") as f:
        f.write(",  ".join("%d,%d" % (int(round(w)), int(round(h))) for w, h in a) + "\n")


def read_anchors(path):
    import os
    if not os.path.isfile(path):
        raise FileNotFoundError("anchors file %s does not exist" % path)
    with open(path) as f:
        text = f.read().replace("\n", ",")
    try:
        vals = [float(v) for v in text.split(",") if v.strip()]
    except ValueError:
        raise ValueError("anchors file %s: not a list of numbers" % path)
    if len(vals) == 0 or len(vals) % 2:
        raise ValueError("anchors file %s: need an even number of values, got %d" % (path, len(vals)))
    a = np.array(vals, np.float32).reshape(-1, 2)
    if np.any(a <= 0):
        raise ValueError("anchors file %s: sizes must be positive" % path)
    return a


def kmeans_main(argv=None):
    """CLI: anchors from a LabelImg folder, in the letterboxed input size's pixels."""
    import argparse
    from .voc import load_voc_folder
    p = argparse.ArgumentParser(description="IoU k-means anchors from LabelImg boxes.")
    p.add_argument("folder")
    p.add_argument("--out", required=True)
    p.add_argument("--k", type=int, default=6)
    p.add_argument("--input-size", type=int, default=320)
    p.add_argument("--seed", type=int, default=0)
    a = p.parse_args(argv)
    anns = load_voc_folder(a.folder)
    wh = boxes_wh_at_input(anns, a.input_size)
    anchors = kmeans_iou(wh, a.k, seed=a.seed)
    write_anchors(a.out, anchors)
    print("anchors %s  mean IoU %.3f  (%d boxes)" % (np.round(anchors).astype(int).tolist(), avg_iou(wh, anchors), len(wh)))
    return 0


def boxes_wh_at_input(anns, input_size):
    """Box sizes after letterboxing each image to ``input_size`` (what the net sees)."""
    out = []
    for a in anns:
        s = input_size / max(a.width, a.height)
        out.append((a.boxes[:, 2:4] - a.boxes[:, 0:2]) * s)
    return np.concatenate(out, 0) if out else np.zeros((0, 2))
