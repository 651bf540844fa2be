"""The committed model (model_data/bag_yolo.pt) on two held-out bag_sim test images."""
import os

import cv2
import numpy as np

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
