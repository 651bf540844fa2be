"""Decoding of the YOLO heads and non-maximum suppression (no torchvision needed)."""
import numpy as np
import torch

from .loss import ANCHOR_MASK, grid_xy, head_view


def decode(outputs, anchors, num_classes, strides=(32, 16), anchor_mask=ANCHOR_MASK):
    """Raw heads -> (B, N, 4 + 1 + C): boxes xyxy in input pixels, objectness, class probs."""
    anchors = torch.as_tensor(anchors, dtype=torch.float32, device=outputs[0].device).reshape(-1, 2)
    res = []
    for li, (out, stride) in enumerate(zip(outputs, strides)):
        na = len(anchor_mask[li])
        p = head_view(out, na, num_classes)
        b, _, gh, gw, _ = p.shape
        la = anchors[list(anchor_mask[li])].view(1, na, 1, 1, 2)
        xy = (torch.sigmoid(p[..., 0:2]) + grid_xy(gh, gw, out.device)) * stride
        wh = torch.exp(p[..., 2:4].clamp(max=8)) * la
        res.append(torch.cat([xy - wh / 2, xy + wh / 2, torch.sigmoid(p[..., 4:])], -1).reshape(b, -1, 5 + num_classes))
    return torch.cat(res, 1)


def nms_numpy(boxes, scores, iou_thresh):
    """Greedy NMS; returns kept indices sorted by descending score."""
    order = np.argsort(-scores, kind="stable")
    x1, y1, x2, y2 = boxes.T
    areas = (x2 - x1).clip(0) * (y2 - y1).clip(0)
    keep = []
    while order.size:
        i = order[0]
        keep.append(i)
        if order.size == 1:
            break
        rest = order[1:]
        xx1, yy1 = np.maximum(x1[i], x1[rest]), np.maximum(y1[i], y1[rest])
        xx2, yy2 = np.minimum(x2[i], x2[rest]), np.minimum(y2[i], y2[rest])
        inter = (xx2 - xx1).clip(0) * (yy2 - yy1).clip(0)
        iou = inter / (areas[i] + areas[rest] - inter + 1e-9)
        order = rest[iou <= iou_thresh]
    return np.array(keep, np.int64)


def filter_detections(pred, score_thresh, nms_thresh, max_det=100):
    """One image's decoded predictions (N, 5+C) numpy -> (M, 6) ``x1 y1 x2 y2 score cls``,
    per-class NMS, sorted by score."""
    scores_all = pred[:, 4:5] * pred[:, 5:]
    cls = scores_all.argmax(1)
    scores = scores_all[np.arange(len(pred)), cls]
    m = scores >= score_thresh
    boxes, scores, cls = pred[m, :4], scores[m], cls[m]
    out = []
    for c in np.unique(cls):
        idx = np.where(cls == c)[0]
        k = idx[nms_numpy(boxes[idx], scores[idx], nms_thresh)]
        out.append(np.concatenate([boxes[k], scores[k, None], cls[k, None].astype(np.float64)], 1))
    if not out:
        return np.zeros((0, 6))
    det = np.concatenate(out, 0)
    return det[np.argsort(-det[:, 4], kind="stable")][:max_det]


def unletterbox(det, scale, pad, width, height):
    """Map boxes from letterboxed input pixels back to the original image, clipped."""
    d = det.copy()
    d[:, [0, 2]] = ((d[:, [0, 2]] - pad[0]) / scale).clip(0, width)
    d[:, [1, 3]] = ((d[:, [1, 3]] - pad[1]) / scale).clip(0, height)
    return d
