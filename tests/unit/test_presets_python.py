"""The Python side runs every method on bag_perception's preset of its name: the session's
nodelets read the preset (and nothing else but the scene's parameters), as the offline path
does, every Grasp nodelet reads a bag cloud a Preprocess of the session publishes, and the
fused frame count is read from the preset."""
from pathlib import Path

import pytest

from bag_experiment.offline import CLI_ARGS
from bag_experiment.presets import PRESET_DIR, fusion_frames, load_preset, parse_preset, scene_parameters
from bag_experiment.session import FUSION_FRAMES, STRATEGY_NODES, session_nodes

REPO = Path(__file__).resolve().parents[2]


def test_every_method_has_a_preset_of_its_strategy():
    for method in STRATEGY_NODES:
        assert load_preset(method)["strategy"] == method.replace("_fused", "")
    with pytest.raises(KeyError, match="no bag_perception preset"):
        load_preset("no_such_method")


def test_fused_frames_come_from_the_preset():
    assert FUSION_FRAMES == fusion_frames("seal_aware_fused") == 5
    assert fusion_frames("seal_aware") == 1 and fusion_frames("normal_error") == 1


def published_bag_clouds(nodes):
    """The bag-cloud topics the session's Preprocess nodelets publish: each its own and one
    per extra output (~NAME/bag_cloud)."""
    out = set()
    for n in nodes:
        if n.nodelet == "bag_perception/Preprocess":
            out.add(f"/{n.name}/bag_cloud")
            out |= {f"/{n.name}/{extra}/bag_cloud" for extra in n.parameters().get("extra_outputs", [])}
    return out


def test_nodelets_and_offline_path_load_the_method_preset():
    nodes = {n.name: n for n in session_nodes(list(STRATEGY_NODES), 1.0)}
    for method, node in STRATEGY_NODES.items():
        # What the nodelet reads: the method's preset and the experiment's scene parameters, nothing else.
        assert nodes[node].parameters() == {"preset": method, **scene_parameters(method)}, node
        scene = [a for k, v in scene_parameters(method).items() for a in ("--set", f"{k}={v}")]
        assert CLI_ARGS[method] == ["--preset", method] + scene  # the offline path reads the same
    fused = nodes[STRATEGY_NODES["seal_aware_fused"]]
    assert nodes[fused.preprocess].parameters() == {"preset": "seal_aware_fused"}
    assert PRESET_DIR == REPO / "catkin_ws" / "src" / "bag_perception" / "config"


def test_every_grasp_nodelet_reads_a_bag_cloud_the_session_publishes():
    nodes = session_nodes(list(STRATEGY_NODES), 1.0)
    published = published_bag_clouds(nodes)
    for n in nodes:
        if n.nodelet == "bag_perception/Grasp" and not n.camera_cloud:
            read = n.remapped("preprocess/bag_cloud")
            assert ("/" + read if not read.startswith("/") else read) in published, n.name
    # seal_aware keeps every above-table voxel: it reads the shared Preprocess' extra output of its name.
    sa = next(n for n in nodes if n.name == STRATEGY_NODES["seal_aware"])
    assert sa.remapped("preprocess/bag_cloud") == "/preprocess/seal_aware/bag_cloud"


def test_a_key_given_twice_is_refused_naming_the_file_and_key():
    assert parse_preset("voxel_leaf_size: 0.005\nstrategy: ascc\n") == {"voxel_leaf_size": 0.005, "strategy": "ascc"}
    with pytest.raises(ValueError, match=r"my.yaml: key 'voxel_leaf_size' given twice \(line 3\)"):
        parse_preset("voxel_leaf_size: 0.005\nstrategy: ascc\nvoxel_leaf_size: 0.01\n", "my.yaml")
