import numpy as np
import pytest

from bag_detector_py.anchors import avg_iou, kmeans_iou, read_anchors, wh_iou, write_anchors

TRUE = np.array([[20, 30], [45, 25], [60, 90], [110, 70], [150, 160], [240, 120]], float)


def test_kmeans_recovers_known_sizes():
    rng = np.random.default_rng(3)
    wh = np.concatenate([t * rng.uniform(0.95, 1.05, (200, 2)) for t in TRUE])
    got = kmeans_iou(wh, 6, seed=0)
    # every true size has a recovered anchor with IoU > 0.95, one-to-one
    iou = wh_iou(TRUE, got)
    assert sorted(iou.argmax(1).tolist()) == list(range(6))
    assert iou.max(1).min() > 0.95
    assert avg_iou(wh, got) > 0.93
    # sorted by area
    area = got[:, 0] * got[:, 1]
    assert np.all(np.diff(area) > 0)


def test_kmeans_needs_enough_boxes():
    with pytest.raises(ValueError, match="at least"):
        kmeans_iou(np.ones((3, 2)), 6)


def test_anchor_file_roundtrip(tmp_path):
    p = str(tmp_path / "a.txt")
    write_anchors(p, TRUE)
    assert open(p).read().strip() == "20,30,  45,25,  60,90,  110,70,  150,160,  240,120"
    np.testing.assert_array_equal(read_anchors(p), TRUE)
    (tmp_path / "b.txt").write_text("1,2,3")
    with pytest.raises(ValueError, match="even"):
        read_anchors(str(tmp_path / "b.txt"))
    with pytest.raises(FileNotFoundError):
        read_anchors(str(tmp_path / "c.txt"))
