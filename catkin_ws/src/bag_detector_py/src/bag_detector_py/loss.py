"""YOLOv3 loss as in keras-yolo3 (``yolo_loss``), vectorised in PyTorch.

Targets: each ground-truth box is assigned to the anchor (over all scales) whose size
has the highest IoU with it, in the grid cell holding its centre. Per responsible
anchor: BCE on the sigmoid x/y offsets and squared error on log(w/anchor), both
weighted by (2 - w*h) (small boxes count more); BCE on the objectness; BCE on the
classes. Anchors that are not responsible but whose predicted box has IoU > 0.5 with
any ground truth are ignored in the no-object term. The sum is divided by the batch size.
"""
import torch
import torch.nn.functional as F

# coarse (stride 32) head uses the three largest anchors, as keras-yolo3 tiny
ANCHOR_MASK = ((3, 4, 5), (0, 1, 2))


def box_iou_xyxy(a, b):
    """(N,4) x (M,4) -> (N,M) IoU."""
    tl = torch.max(a[:, None, :2], b[None, :, :2])
    br = torch.min(a[:, None, 2:], b[None, :, 2:])
    inter = (br - tl).clamp(min=0).prod(-1)
    area_a = (a[:, 2:] - a[:, :2]).clamp(min=0).prod(-1)
    area_b = (b[:, 2:] - b[:, :2]).clamp(min=0).prod(-1)
    return inter / (area_a[:, None] + area_b[None, :] - inter + 1e-9)


def head_view(out, num_anchors, num_classes):
    b, _, h, w = out.shape
    return out.view(b, num_anchors, 5 + num_classes, h, w).permute(0, 1, 3, 4, 2)  # B,A,H,W,5+C


def grid_xy(h, w, device):
    gy, gx = torch.meshgrid(torch.arange(h, device=device), torch.arange(w, device=device), indexing="ij")
    return torch.stack([gx, gy], -1).float()  # H,W,2


class YoloLoss:
    def __init__(self, anchors, num_classes, input_size, strides=(32, 16), anchor_mask=ANCHOR_MASK,
                 ignore_thresh=0.5):
        self.anchors = torch.as_tensor(anchors, dtype=torch.float32).reshape(-1, 2)
        self.num_classes = num_classes
        self.input_size = input_size
        self.strides = strides
        self.mask = anchor_mask
        self.ignore_thresh = ignore_thresh

    def __call__(self, outputs, targets):
        """outputs: list of raw head tensors; targets: (T,6) rows ``[img, cls, x1, y1, x2, y2]``
        in input pixels. Returns (total, dict of parts), each divided by the batch size."""
        device = outputs[0].device
        bsz = outputs[0].shape[0]
        anchors = self.anchors.to(device)
        targets = targets.to(device)
        t_wh = targets[:, 4:6] - targets[:, 2:4]
        t_cxy = (targets[:, 2:4] + targets[:, 4:6]) / 2
        # best anchor over all scales by size IoU
        if len(targets):
            inter = torch.min(t_wh[:, None], anchors[None]).prod(-1)
            iou = inter / (t_wh.prod(-1)[:, None] + anchors.prod(-1)[None] - inter)
            best = iou.argmax(1)
        parts = {"xy": 0.0, "wh": 0.0, "obj": 0.0, "noobj": 0.0, "cls": 0.0}
        for li, (out, stride) in enumerate(zip(outputs, self.strides)):
            na = len(self.mask[li])
            p = head_view(out, na, self.num_classes)
            _, _, gh, gw, _ = p.shape
            la = anchors[list(self.mask[li])]  # na,2
            obj_mask = torch.zeros(p.shape[:4], dtype=torch.bool, device=device)
            tgt_xy = torch.zeros(p.shape[:4] + (2,), device=device)
            tgt_wh = torch.zeros(p.shape[:4] + (2,), device=device)
            scale = torch.zeros(p.shape[:4], device=device)
            tgt_cls = torch.zeros(p.shape[:4] + (self.num_classes,), device=device)
            if len(targets):
                for k, a_idx in enumerate(self.mask[li]):
                    sel = best == a_idx
                    if not sel.any():
                        continue
                    tb = targets[sel]
                    cxy = t_cxy[sel] / stride
                    gxy = cxy.floor().long()
                    gx, gy = gxy[:, 0].clamp(0, gw - 1), gxy[:, 1].clamp(0, gh - 1)
                    bi = tb[:, 0].long()
                    obj_mask[bi, k, gy, gx] = True
                    tgt_xy[bi, k, gy, gx] = (cxy - gxy.float()).clamp(0, 1)
                    tgt_wh[bi, k, gy, gx] = torch.log(t_wh[sel] / la[k] + 1e-9)
                    scale[bi, k, gy, gx] = 2.0 - t_wh[sel].prod(-1) / float(self.input_size) ** 2
                    tgt_cls[bi, k, gy, gx] = F.one_hot(tb[:, 1].long(), self.num_classes).float()
            # decoded predictions for the ignore mask
            with torch.no_grad():
                g = grid_xy(gh, gw, device)
                pxy = (torch.sigmoid(p[..., 0:2]) + g) * stride
                pwh = torch.exp(p[..., 2:4].clamp(max=8)) * la.view(1, na, 1, 1, 2)
                pbox = torch.cat([pxy - pwh / 2, pxy + pwh / 2], -1)
                ignore = torch.zeros(p.shape[:4], dtype=torch.bool, device=device)
                for b in range(bsz):
                    tb = targets[targets[:, 0] == b]
                    if len(tb):
                        ious = box_iou_xyxy(pbox[b].reshape(-1, 4), tb[:, 2:6]).max(1).values
                        ignore[b] = (ious > self.ignore_thresh).view(na, gh, gw)
            obj_logit = p[..., 4]
            om = obj_mask
            noobj = (~om) & (~ignore)
            if om.any():
                s = scale[om]
                parts["xy"] = parts["xy"] + (s[:, None] * F.binary_cross_entropy_with_logits(
                    p[..., 0:2][om], tgt_xy[om], reduction="none")).sum()
                parts["wh"] = parts["wh"] + (s[:, None] * 0.5 * (p[..., 2:4][om] - tgt_wh[om]) ** 2).sum()
                parts["obj"] = parts["obj"] + F.binary_cross_entropy_with_logits(
                    obj_logit[om], torch.ones_like(obj_logit[om]), reduction="sum")
                parts["cls"] = parts["cls"] + F.binary_cross_entropy_with_logits(
                    p[..., 5:][om], tgt_cls[om], reduction="sum")
            parts["noobj"] = parts["noobj"] + F.binary_cross_entropy_with_logits(
                obj_logit[noobj], torch.zeros_like(obj_logit[noobj]), reduction="sum")
        parts = {k: (v if torch.is_tensor(v) else torch.zeros((), device=device)) / bsz for k, v in parts.items()}
        total = sum(parts.values())
        return total, {k: float(v.detach()) for k, v in parts.items()}
