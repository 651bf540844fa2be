"""The Python side runs every method on bag_perception's preset of its name: the session's
nodelet lines and the offline path name the preset, the fused frame count is read from it,
and the README's rosrun session shows the same perception lines."""
from pathlib import Path

import pytest

from bag_experiment.offline import CLI_ARGS
from bag_experiment.presets import PRESET_DIR, fusion_frames, load_preset, parse_preset, scene_parameters
from bag_experiment.session import FUSION_FRAMES, STRATEGY_NODES, session_commands

REPO = Path(__file__).resolve().parents[2]


def test_every_method_has_a_preset_of_its_strategy():
    for method in STRATEGY_NODES:
        assert load_preset(method)["strategy"] == method.replace("_fused", "")
    with pytest.raises(KeyError, match="no bag_perception preset"):
        load_preset("no_such_method")


def test_fused_frames_come_from_the_preset():
    assert FUSION_FRAMES == fusion_frames("seal_aware_fused") == 5
    assert fusion_frames("seal_aware") == 1 and fusion_frames("normal_error") == 1


def test_nodelets_and_offline_path_load_the_method_preset():
    cmds = dict(session_commands(list(STRATEGY_NODES), 1.0))
    for method, node in STRATEGY_NODES.items():
        assert f"_preset:={method}" in cmds[node], node
        assert not any(a.startswith(("_strategy:=", "_keep_nearest_fraction:=")) for a in cmds[node])
        scene = [a for k, v in scene_parameters(method).items() for a in ("--set", f"{k}={v}")]
        assert CLI_ARGS[method] == ["--preset", method] + scene
        assert all(f"_{k}:={v}" in cmds[node] for k, v in scene_parameters(method).items())
    assert "_extra_outputs:=[seal_aware]" in cmds["preprocess"]
    assert "preprocess/bag_cloud:=/preprocess/seal_aware/bag_cloud" in cmds["grasp_sa"]
    assert "_preset:=seal_aware_fused" in cmds["preprocess_sa_fu"]
    assert PRESET_DIR == REPO / "catkin_ws" / "src" / "bag_perception" / "config"


def test_a_key_given_twice_is_refused_naming_the_file_and_key():
    assert parse_preset("voxel_leaf_size: 0.005\nstrategy: ascc\n") == {"voxel_leaf_size": 0.005, "strategy": "ascc"}
    with pytest.raises(ValueError, match=r"my.yaml: key 'voxel_leaf_size' given twice \(line 3\)"):
        parse_preset("voxel_leaf_size: 0.005\nstrategy: ascc\nvoxel_leaf_size: 0.01\n", "my.yaml")
