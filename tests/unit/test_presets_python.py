"""The Python side runs every method on its method file (bag_perception/config/<name>.yaml):
the session's nodelet lines and the offline path name the file of the method's perception,
the fused frame count is read from it, and the README's rosrun session shows the same
perception lines."""
from pathlib import Path

import pytest

from bag_experiment.offline import cli_args, perception_plan
from bag_experiment.methods import experiment_methods, method_table
from bag_experiment.presets import fusion_frames, method_named, scene_parameters
from bag_experiment.session import FUSION_FRAMES, STRATEGY_NODES, session_commands
from bag_perception.methods import PACKAGE_CONFIG

REPO = Path(__file__).resolve().parents[2]


def test_every_session_perception_is_a_method_file_of_its_strategy():
    for name in STRATEGY_NODES:
        assert method_named(name).perception == name
        assert name.startswith(method_named(name).strategy)
    with pytest.raises(KeyError, match="no method 'no_such_method'"):
        method_named("no_such_method")


def test_fused_frames_come_from_the_method_file():
    assert FUSION_FRAMES == fusion_frames("seal_aware+fusion") == fusion_frames("seal_aware+fusion+feedback") == 5
    assert fusion_frames("seal_aware") == 1 and fusion_frames("normal_error") == 1


def test_nodelets_and_offline_path_load_the_method_file():
    cmds = dict(session_commands(list(STRATEGY_NODES), 1.0))
    for method, node in STRATEGY_NODES.items():
        assert f"_preset:={method}" in cmds[node], node
        assert not any(a.startswith(("_strategy:=", "_keep_nearest_fraction:=")) for a in cmds[node])
        scene = [a for k, v in scene_parameters(method).items() for a in ("--set", f"{k}={v}")]
        assert cli_args(method) == ["--preset", str(PACKAGE_CONFIG / f"{method}.yaml")] + scene
        assert all(f"_{k}:={v}" in cmds[node] for k, v in scene_parameters(method).items())
    assert "_extra_outputs:=[seal_aware]" in cmds["preprocess"]
    assert "preprocess/bag_cloud:=/preprocess/seal_aware/bag_cloud" in cmds["grasp_sa"]
    assert "_preset:=seal_aware+fusion" in cmds["preprocess_fused"]


def test_methods_sharing_a_perception_are_perceived_once():
    plan = perception_plan(method_table(experiment_methods()))
    assert list(plan) == ["yolo_box", "normal_error", "z_error", "ascc", "seal_aware", "seal_aware+fusion"]
    assert [p["frames"] for p in plan.values()] == [1, 1, 1, 1, 1, 5]
    assert [n for n, p in plan.items() if p["box"]] == ["yolo_box"]


def test_readme_session_shows_the_session_perception_lines():
    readme = (REPO / "README.md").read_text()
    for name, argv in session_commands(list(STRATEGY_NODES), 1.0):
        if "bag_perception/" in " ".join(argv):
            assert " ".join(argv) in readme, name
