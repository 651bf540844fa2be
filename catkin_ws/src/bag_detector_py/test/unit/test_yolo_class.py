import numpy as np
import pytest
import torch

from bag_detector_py.anchors import write_anchors
from bag_detector_py.imgconv import image_to_rgb
from bag_detector_py.model import TinyYolo
from bag_detector_py.yolo import YOLO, InputImageError, WeightsError, draw_detections, save_model

ANCHORS = np.array([[20, 14], [14, 20], [30, 20], [20, 30], [45, 30], [30, 45]], np.float32)


@pytest.fixture
def model_file(tmp_path):
    torch.manual_seed(0)
    m = TinyYolo(1, 3, 0.25)
    p = str(tmp_path / "m.pt")
    save_model(p, m, ANCHORS, ["bag"], 160)
    return p


def test_detect_image_runs_and_reports_timing(model_file, tmp_path):
    write_anchors(str(tmp_path / "a.txt"), ANCHORS)
    (tmp_path / "c.txt").write_text("bag\n")
    y = YOLO(model_file, str(tmp_path / "a.txt"), str(tmp_path / "c.txt"), score_threshold=0.0, num_threads=1)
    assert y.input_size == 160 and y.class_names == ["bag"]
    img = np.full((120, 200, 3), 100, np.uint8)
    d = y.detect_image(img)
    assert len(d) > 0
    for b in d:
        assert set(b) == {"xmin", "ymin", "xmax", "ymax", "probability", "id", "Class"}
        assert 0 <= b["xmin"] <= b["xmax"] <= 200 and 0 <= b["ymin"] <= b["ymax"] <= 120
        assert b["Class"] == "bag"
    assert [d[i]["probability"] >= d[i + 1]["probability"] for i in range(len(d) - 1)] == [True] * (len(d) - 1)
    assert set(y.last_timing) == {"preprocess", "network", "nms"}
    assert all(v > 0 for v in y.last_timing.values())
    assert draw_detections(img, d[:1]).shape == img.shape
    # a fresh untrained net has the 1 % objectness prior: nothing at the default threshold
    assert YOLO(model_file).detect_image(img) == []


def test_bad_images_raise(model_file):
    y = YOLO(model_file)
    for bad, msg in [(np.zeros((0, 10, 3), np.uint8), "empty"), (np.zeros((10, 10), np.uint8), "HxWx3"),
                     (np.zeros((10, 10, 3), np.float32), "uint8"), ([1, 2], "numpy")]:
        with pytest.raises(InputImageError, match=msg):
            y.detect_image(bad)


def test_missing_corrupt_and_mismatched_weights(model_file, tmp_path):
    with pytest.raises(WeightsError, match="does not exist"):
        YOLO(str(tmp_path / "none.pt"))
    (tmp_path / "bad.pt").write_bytes(b"this is not a torch file")
    with pytest.raises(WeightsError, match="corrupt"):
        YOLO(str(tmp_path / "bad.pt"))
    torch.save({"something": 1}, str(tmp_path / "other.pt"))
    with pytest.raises(WeightsError, match="not written by bag_detector_py"):
        YOLO(str(tmp_path / "other.pt"))
    (tmp_path / "c.txt").write_text("box\n")
    with pytest.raises(WeightsError, match="does not match"):
        YOLO(model_file, classes_path=str(tmp_path / "c.txt"))
    write_anchors(str(tmp_path / "a.txt"), ANCHORS * 2)
    with pytest.raises(WeightsError, match="anchors"):
        YOLO(model_file, anchors_path=str(tmp_path / "a.txt"))
    with pytest.raises(ValueError, match="score_threshold"):
        YOLO(model_file, score_threshold=1.5)
    with pytest.raises(ValueError, match="input_size"):
        YOLO(model_file, input_size=100)


def test_image_conversion_encodings():
    rgb = np.arange(2 * 3 * 3, dtype=np.uint8).reshape(2, 3, 3)
    np.testing.assert_array_equal(image_to_rgb(rgb.tobytes(), 3, 2, "rgb8", 9), rgb)
    np.testing.assert_array_equal(image_to_rgb(rgb[..., ::-1].tobytes(), 3, 2, "bgr8", 9), rgb)
    padded = np.zeros((2, 12), np.uint8)
    padded[:, :9] = rgb.reshape(2, 9)
    np.testing.assert_array_equal(image_to_rgb(padded.tobytes(), 3, 2, "rgb8", 12), rgb)
    rgba = np.concatenate([rgb, np.full((2, 3, 1), 255, np.uint8)], 2)
    np.testing.assert_array_equal(image_to_rgb(rgba.tobytes(), 3, 2, "rgba8", 12), rgb)
    np.testing.assert_array_equal(image_to_rgb(rgba[..., [2, 1, 0, 3]].tobytes(), 3, 2, "bgra8", 12), rgb)
    mono = image_to_rgb(bytes([7, 8]), 2, 1, "mono8", 2)
    assert mono.shape == (1, 2, 3) and mono[0, 1].tolist() == [8, 8, 8]
    with pytest.raises(InputImageError, match="unsupported image encoding '16UC1'"):
        image_to_rgb(b"\0" * 8, 2, 2, "16UC1", 4)
    with pytest.raises(InputImageError, match="empty"):
        image_to_rgb(b"", 0, 0, "rgb8", 0)
    with pytest.raises(InputImageError, match="bytes"):
        image_to_rgb(b"\0" * 5, 3, 2, "rgb8", 9)


def test_fused_batchnorm_gives_the_same_output():
    import copy
    from bag_detector_py.model import fuse_conv_bn
    torch.manual_seed(1)
    m = TinyYolo(1, 3, 0.25)
    m.train()
    with torch.no_grad():  # non-trivial running statistics
        for _ in range(3):
            m(torch.rand(2, 3, 96, 96))
    m.eval()
    f = fuse_conv_bn(copy.deepcopy(m)).eval()
    assert not any(isinstance(x, torch.nn.BatchNorm2d) for x in f.modules())
    x = torch.rand(1, 3, 96, 96)
    with torch.no_grad():
        for a, b in zip(m(x), f(x)):
            torch.testing.assert_close(a, b, rtol=1e-4, atol=1e-4)
