import numpy as np
import torch

from bag_detector_py.metrics import average_precision, evaluate, iou_matrix, recall
from bag_detector_py.postprocess import decode, filter_detections, nms_numpy, unletterbox


def test_nms_keeps_best_of_overlapping():
    boxes = np.array([[0, 0, 100, 100], [5, 5, 105, 105], [200, 200, 260, 260], [0, 0, 100, 100.0]])
    scores = np.array([0.8, 0.9, 0.7, 0.3])
    assert nms_numpy(boxes, scores, 0.45).tolist() == [1, 2]
    assert nms_numpy(boxes, scores, 0.95).tolist() == [1, 0, 2]


def test_filter_detections_scores_and_classes():
    pred = np.array([[0, 0, 10, 10, 0.9, 0.9, 0.1],
                     [1, 1, 11, 11, 0.8, 0.2, 0.9],   # other class: survives NMS
                     [0, 0, 10, 10, 0.2, 0.9, 0.1]])  # score 0.18 < 0.3
    d = filter_detections(pred, 0.3, 0.45)
    np.testing.assert_allclose(d[:, 4], [0.81, 0.72])
    assert d[:, 5].tolist() == [0, 1]


def test_decode_zero_head_gives_anchor_boxes_at_cell_centres():
    anchors = np.array([[10, 10], [20, 20], [30, 30], [40, 40], [50, 50], [60, 60]], np.float32)
    outs = [torch.zeros(1, 18, 2, 2), torch.zeros(1, 18, 4, 4)]
    p = decode(outs, anchors, 1).numpy()[0]
    assert p.shape == (3 * 4 + 3 * 16, 6)
    # first row: coarse scale, anchor 3 (40x40), cell (0,0): centre (16, 16)
    np.testing.assert_allclose(p[0, :4], [-4, -4, 36, 36])
    np.testing.assert_allclose(p[0, 4:], [0.5, 0.5])


def test_unletterbox_inverts_the_letterbox():
    det = np.array([[10.0, 60.0, 110.0, 160.0, 0.9, 0]])
    d = unletterbox(det, 0.5, (0, 40), 640, 480)
    np.testing.assert_allclose(d[0, :4], [20, 40, 220, 240])


def test_map_perfect_and_shifted():
    gt = [(np.array([[0, 0, 100, 100.0]]), np.array([0])), (np.array([[50, 50, 150, 120.0]]), np.array([0]))]
    perfect = [np.array([[0, 0, 100, 100, 0.9, 0]]), np.array([[50, 50, 150, 120, 0.8, 0]])]
    r = evaluate(perfect, gt, 1)
    assert r["map50"] == 1.0 and r["map50_95"] == 1.0
    # shift of 10 px on a 100 px box: IoU = 90*100/(110*100) = 0.818 -> TP at 0.50..0.80 (7 of 10)
    shifted = [np.array([[10, 0, 110, 100, 0.9, 0]]), np.array([[50, 50, 150, 120, 0.8, 0]])]
    r = evaluate(shifted, gt, 1)
    assert r["map50"] == 1.0
    # at thresholds > 0.818 only the second image's box is a TP: AP = 0.5 (recall 0.5, precision...)
    ap = r["ap"][0]
    np.testing.assert_allclose(ap[:7], 1.0)
    np.testing.assert_allclose(ap[7:], 0.5 * 0.5)  # second-ranked TP: precision 1/2 at recall 1/2
    # a false positive ranked first: precisions 0, 1/2, 2/3 at recalls 0, 1/2, 1; the
    # interpolated (monotone) curve is 2/3 everywhere -> AP = 2/3
    fp = [np.array([[0, 0, 100, 100, 0.5, 0], [300, 300, 400, 400, 0.95, 0]]), np.array([[50, 50, 150, 120, 0.8, 0]])]
    r = evaluate(fp, gt, 1)
    np.testing.assert_allclose(r["map50"], 2 / 3)
    assert evaluate([np.zeros((0, 6)), np.zeros((0, 6))], gt, 1)["map50"] == 0.0


def test_iou_and_ap_helpers():
    np.testing.assert_allclose(iou_matrix([[0, 0, 10, 10]], [[5, 0, 15, 10]]), [[50 / 150]])
    assert average_precision(np.array([0.5, 1.0]), np.array([1.0, 1.0])) == 1.0


def test_recall_counts_boxes_found_above_the_score_threshold():
    gts = [(np.array([[0, 0, 100, 100], [200, 0, 300, 100.0]]), np.array([0, 0])), (np.array([[0, 0, 50, 50.0]]), np.array([0]))]
    dets = [np.array([[0, 0, 100, 100, 0.9, 0],        # first box found
                      [2, 2, 100, 100, 0.8, 0],        # a duplicate of it: finds nothing more
                      [200, 0, 300, 100, 0.2, 0]]),    # second box, but below 0.3
            np.array([[0, 0, 50, 90, 0.95, 0]])]      # IoU 0.56 with the third box: found
    assert recall(dets, gts, 0.3) == 2 / 3
    assert recall(dets, gts, 0.1) == 1.0
    assert recall(dets, gts, 0.3, iou_threshold=0.6) == 1 / 3
    assert recall([np.zeros((0, 6))] * 2, gts, 0.3) == 0.0
    wrong_class = [np.array([[0, 0, 100, 100, 0.9, 1]]), np.zeros((0, 6))]
    assert recall(wrong_class, gts, 0.3) == 0.0
