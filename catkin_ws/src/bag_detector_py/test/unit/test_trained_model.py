"""The committed model (model_data/bag_yolo.pt) on two held-out bag_sim test images."""
import os

import cv2
import numpy as np
import torch

from bag_detector_py.metrics import iou_matrix
from bag_detector_py.voc import parse_voc_xml
from bag_detector_py.yolo import YOLO

PKG = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
MD = os.path.join(PKG, "model_data")
DATA = os.path.join(PKG, "test", "data")


def load(stem):
    return cv2.cvtColor(cv2.imread(os.path.join(DATA, stem + ".jpg")), cv2.COLOR_BGR2RGB)


def test_committed_model_files():
    w = os.path.join(MD, "bag_yolo.pt")
    assert os.path.getsize(w) <= 20 * 1024 * 1024
    y = YOLO(w, os.path.join(MD, "bag_anchors.txt"), os.path.join(MD, "bag_classes.txt"), num_threads=1)
    assert y.class_names == ["bag"]


def test_one_bag_and_no_bag():
    y = YOLO(os.path.join(MD, "bag_yolo.pt"), os.path.join(MD, "bag_anchors.txt"),
             os.path.join(MD, "bag_classes.txt"), score_threshold=0.3, num_threads=1)
    gt = parse_voc_xml(os.path.join(DATA, "one_bag.xml"))
    d = y.detect_image(load("one_bag"))
    assert len(d) == 1, d
    iou = iou_matrix([[d[0]["xmin"], d[0]["ymin"], d[0]["xmax"], d[0]["ymax"]]], gt.boxes)[0, 0]
    assert iou >= 0.7, (d, gt.boxes)
    assert y.detect_image(load("no_bag")) == []


def test_a_bag_seen_by_an_oblique_drawn_camera():
    """bag_sim's drawn camera (50.9 deg elevation, camera_pose's spans): one box on the bag."""
    y = YOLO(os.path.join(MD, "bag_yolo.pt"), score_threshold=0.3, num_threads=1)
    gt = parse_voc_xml(os.path.join(DATA, "oblique_bag.xml"))
    d = y.detect_image(load("oblique_bag"))
    assert len(d) == 1, d
    iou = iou_matrix([[d[0]["xmin"], d[0]["ymin"], d[0]["xmax"], d[0]["ymax"]]], gt.boxes)[0, 0]
    assert iou >= 0.7, (d, gt.boxes)


def test_channels_last_gives_the_nchw_detections():
    """The deployed channels-last layout (faster CPU kernels) changes no detection."""
    files = (os.path.join(MD, "bag_yolo.pt"), os.path.join(MD, "bag_anchors.txt"), os.path.join(MD, "bag_classes.txt"))
    fast = YOLO(*files, score_threshold=0.01, num_threads=1)
    nchw = YOLO(*files, score_threshold=0.01, num_threads=1, memory_format=torch.contiguous_format)
    assert fast.memory_format == torch.channels_last
    for stem in ("one_bag", "no_bag"):
        a, b = fast.detect_array(load(stem)), nchw.detect_array(load(stem))
        assert a.shape == b.shape, (stem, a, b)
        assert a.shape[0] > 0 or stem == "no_bag", a  # the low threshold keeps weak boxes of the bag
        np.testing.assert_allclose(a, b, atol=1e-3)
