import json
import os

import numpy as np
import pytest
import torch

from bag_detector_py import train
from bag_detector_py.anchors import read_anchors
from bag_detector_py.yolo import YOLO

from fixtures import write_folder


def test_train_checkpoints_resume_curves(tmp_path):
    data = write_folder(str(tmp_path / "data"), 14, seed=1, width=160, height=120, sizes=((30, 20), (45, 30)))
    test = write_folder(str(tmp_path / "test"), 4, seed=2, width=160, height=120, sizes=((30, 20), (45, 30)))
    (tmp_path / "classes.txt").write_text("bag\n")
    log = str(tmp_path / "log")
    args = ["--data", data, "--test", test, "--classes", str(tmp_path / "classes.txt"),
            "--anchors", str(tmp_path / "anchors.txt"), "--weights-out", str(tmp_path / "best.pt"),
            "--log-dir", log, "--input-size", "128", "--width", "0.25", "--batch-size", "8",
            "--save-every", "2", "--eval-every", "2", "--lr", "1e-3", "--threads", "2"]
    assert train.main(args + ["--epochs", "2"]) == 0
    assert read_anchors(str(tmp_path / "anchors.txt")).shape == (6, 2)
    for f in ("last.pt", "ep002.pt", "loss_curves.png", "summary.json", "history.json", "split.json"):
        assert os.path.isfile(os.path.join(log, f)), f
    split = json.load(open(os.path.join(log, "split.json")))
    assert len(split["train"]) == 12 and len(split["val"]) == 2
    assert not set(split["train"]) & set(split["val"])
    # resume continues at epoch 3 and keeps the history
    assert train.main(args + ["--epochs", "3", "--resume"]) == 0
    hist = json.load(open(os.path.join(log, "history.json")))
    assert [h["epoch"] for h in hist] == [1, 2, 3]
    assert hist[-1]["val_map50"] is not None  # last epoch is evaluated
    s = json.load(open(os.path.join(log, "summary.json")))
    assert s["n_test"] == 4 and 0.0 <= s["test"]["map50"] <= 1.0
    y = YOLO(str(tmp_path / "best.pt"), str(tmp_path / "anchors.txt"), str(tmp_path / "classes.txt"))
    assert y.input_size == 128
    assert isinstance(y.detect_image(np.zeros((120, 160, 3), np.uint8)), list)


def test_init_weights_starts_from_the_exported_model_and_refuses_another_width(tmp_path):
    data = write_folder(str(tmp_path / "data"), 10, seed=3, width=160, height=120, sizes=((30, 20), (45, 30)))
    (tmp_path / "classes.txt").write_text("bag\n")

    def args(name, *extra):
        return ["--data", data, "--classes", str(tmp_path / "classes.txt"), "--anchors", str(tmp_path / (name + ".txt")),
                "--weights-out", str(tmp_path / (name + ".pt")), "--log-dir", str(tmp_path / name),
                "--input-size", "128", "--width", "0.25", "--batch-size", "8", "--threads", "2", *extra]
    assert train.main(args("first", "--epochs", "2", "--lr", "1e-3")) == 0
    first = torch.load(str(tmp_path / "first.pt"), weights_only=True)
    # lr 0: the fine-tuned run cannot move the weights, so what it exports is the initial model
    assert train.main(args("tuned", "--epochs", "1", "--lr", "0", "--init-weights", str(tmp_path / "first.pt"))) == 0
    tuned = torch.load(str(tmp_path / "tuned.pt"), weights_only=True)
    for k, v in first["model"].items():
        if v.is_floating_point() and "running" not in k:
            assert torch.equal(tuned["model"][k], v), k
    assert np.allclose(read_anchors(str(tmp_path / "tuned.txt")), np.asarray(first["config"]["anchors"]), atol=0.51)
    with pytest.raises(SystemExit, match="do not match"):
        train.main(args("wide", "--epochs", "1", "--width", "0.5", "--init-weights", str(tmp_path / "first.pt")))
    with pytest.raises(SystemExit, match="exclude"):
        train.main(args("tuned", "--epochs", "2", "--resume", "--init-weights", str(tmp_path / "first.pt")))
