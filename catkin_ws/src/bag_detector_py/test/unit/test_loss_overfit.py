import numpy as np
import torch

from bag_detector_py.data import make_batch
from bag_detector_py.loss import YoloLoss
from bag_detector_py.metrics import iou_matrix
from bag_detector_py.model import TinyYolo
from bag_detector_py.postprocess import decode, filter_detections

from fixtures import draw_scene

ANCHORS = np.array([[20, 14], [14, 20], [30, 20], [20, 30], [45, 30], [30, 45]], np.float32)


def tiny_set():
    rng = np.random.default_rng(5)
    items = []
    for _ in range(4):
        img, boxes = draw_scene(rng, width=160, height=160, n=(1, 2), sizes=((30, 20), (45, 30)))
        items.append((img, boxes, np.zeros(len(boxes), np.int64)))
    return items


def test_loss_falls_and_overfit_set_is_detected():
    torch.manual_seed(0)
    torch.set_num_threads(2)
    items = tiny_set()
    x, t = make_batch(items)
    model = TinyYolo(1, 3, width=0.25)
    loss_fn = YoloLoss(ANCHORS, 1, 160)
    opt = torch.optim.Adam(model.parameters(), lr=2e-3)
    losses = []
    for _ in range(120):
        model.train()
        loss, parts = loss_fn(model(x), t)
        opt.zero_grad()
        loss.backward()
        opt.step()
        losses.append(loss.item())
    assert np.isfinite(losses).all()
    # the x/y BCE on soft targets has a floor (their entropy), so not 0
    assert np.mean(losses[-5:]) < 0.25 * np.mean(losses[:3]), (losses[:3], losses[-5:])
    # in eval mode (BN running statistics) the memorised boxes come back
    model.eval()
    with torch.no_grad():
        pred = decode(model(x), ANCHORS, 1).numpy()
    for (img, boxes, _), p in zip(items, pred):
        det = filter_detections(p, 0.3, 0.45)
        assert len(det) == len(boxes)
        assert iou_matrix(boxes, det[:, :4]).max(1).min() > 0.6


def test_loss_is_lower_for_the_right_answer():
    """A head that predicts the target exactly has a lower loss than one that does not."""
    loss_fn = YoloLoss(ANCHORS, 1, 160)
    t = torch.tensor([[0, 0, 40.0, 50.0, 85.0, 80.0]])  # 45x30 box -> anchor 4 (coarse scale), cell (1,2)
    good = [torch.full((1, 18, 5, 5), -8.0), torch.full((1, 18, 10, 10), -8.0)]
    # coarse head uses anchors 3,4,5: anchor 4 is slot 1 -> channels 6..11
    cx, cy = 62.5 / 32, 65.0 / 32
    good[0][0, 6 + 0, 2, 1] = float(np.log((cx - 1) / (1 - (cx - 1))))
    good[0][0, 6 + 1, 2, 1] = float(np.log((cy - 2) / (1 - (cy - 2))))
    good[0][0, 6 + 2, 2, 1] = 0.0
    good[0][0, 6 + 3, 2, 1] = 0.0
    good[0][0, 6 + 4, 2, 1] = 8.0
    good[0][0, 6 + 5, 2, 1] = 8.0
    bad = [g.clone() for g in good]
    bad[0][0, 6 + 4, 2, 1] = -8.0   # misses the object
    lg, pg = loss_fn(good, t)
    lb, pb = loss_fn(bad, t)
    assert pg["wh"] < 1e-6 and pg["obj"] < 1e-3
    assert lb > lg + 7.0
