"""detector_check: YG alone on dev scenes, perceived and judged as the offline path does."""
import os

import pytest

from bag_experiment.detector_check import dev_trials, summary_markdown, yolo_box_outcomes
from bag_experiment.grid import SEED_RANGES, scene_spec
from bag_experiment.offline import default_grasp_cli
from bag_sim.camera import render
from bag_sim.camera_pose import scene_camera
from bag_sim.scene import build_scene



class TruthBox:
    """A detector that answers the rendered bag's true box (what a perfect YOLO would)."""

    def __init__(self, trial, model):
        scene = build_scene(scene_spec(trial))
        frame = render(scene, scene_camera(scene.spec["seed"], 848, 480, model=model), seed=trial.seed)
        b = frame.boxes[0]
        self.box = dict(xmin=b["xmin"], ymin=b["ymin"], xmax=b["xmax"] + 1, ymax=b["ymax"] + 1, probability=1.0)

    def detect_image(self, rgb):
        return [self.box]


class Blind:
    def detect_image(self, rgb):
        return []


def test_dev_trials_are_ensemble_devs_grid_on_dev_seeds():
    trials = dev_trials()
    assert len(trials) == 116 and len(dev_trials(2)) == 232 and len(dev_trials(scenes=5)) == 5
    lo, hi = SEED_RANGES["dev"]
    assert all(lo <= t.seed < hi for t in trials)


@pytest.mark.parametrize("model", ["fixed", "drawn"])
def test_a_true_box_on_a_flat_bag_succeeds_and_no_box_fails_with_no_grasp(model):
    assert os.path.exists(default_grasp_cli()), f"{default_grasp_cli()}: build bag_perception first (make build)"
    trial = dev_trials(scenes=1)[0]
    assert trial.tilt_deg == 0 and not trial.random
    out = yolo_box_outcomes([trial], {"truth": TruthBox(trial, model), "blind": Blind()}, model)
    assert out["truth"] == [(trial, True, "")]
    assert out["blind"] == [(trial, False, "no_grasp")]
    table = summary_markdown(out, model)
    assert "| truth | 100.0 (1/1) |" in table and "| blind | 0.0 (0/1) |" in table and "no_grasp 1" in table
