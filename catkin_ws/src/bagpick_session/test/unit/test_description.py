"""The session description expands into the rosrun lines a session starts: one Grasp
nodelet per perception unit, a Preprocess of its own where a method reads one, an extra
output of the shared Preprocess where a shared method selects its own points, and the
nodes a condition asks for only when a method needs them."""
from pathlib import Path
from types import SimpleNamespace

import pytest
import yaml

from bagpick_session.description import DEFAULT_PATH, DescriptionError, expand, load, rosrun_session


def method(name, label, strategy, reads="shared", fusion_frames=1, seal_attempts=1, **parameters):
    return SimpleNamespace(name=name, label=label, group="test", seal_attempts=seal_attempts, reads=reads,
                           fusion_frames=fusion_frames, parameters={"strategy": strategy, **parameters},
                           path=Path(f"/methods/{name}.yaml"))


NE = method("normal_error", "NE", "normal_error")
YG = method("yolo_box", "YG", "yolo_box")
SA = method("seal_aware", "SA", "seal_aware", keep_nearest_fraction=1.0)
SA_FB = method("seal_aware", "SA+FB", "seal_aware", seal_attempts=3, keep_nearest_fraction=1.0)
SA_FU = method("seal_aware_fused", "SA+FU", "seal_aware", reads="fused", fusion_frames=5, keep_nearest_fraction=1.0)


def lines(methods, **kw):
    return {n.name: n.line() for n in expand(methods, **kw)}


def test_the_paper_method_runs_on_the_shared_preprocess_without_remaps():
    got = lines([NE], time_scale=20.0)
    assert list(got) == ["oracle", "perception_manager", "preprocess", "grasp_ne", "controller"]
    assert got["preprocess"] == ("rosrun nodelet nodelet load bag_perception/Preprocess perception_manager "
                                 "__name:=preprocess")
    assert got["grasp_ne"] == ("rosrun nodelet nodelet load bag_perception/Grasp perception_manager "
                               "__name:=grasp_ne _preset:=normal_error")
    assert got["controller"] == ("rosrun ur5_suction_control controller_node __ns:=ur5 _backend:=sim "
                                 "_time_scale:=20.0 _oracle_service:=/check_grasp _oracle_timeout:=30.0")


def test_a_shared_method_with_its_own_selection_reads_an_extra_output():
    got = lines([NE, SA])
    assert got["preprocess"].endswith("__name:=preprocess _extra_outputs:=[seal_aware]")
    assert got["grasp_sa"].endswith("_preset:=seal_aware preprocess/bag_cloud:=/preprocess/seal_aware/bag_cloud "
                                    "preprocess/table:=/preprocess/seal_aware/table")


def test_a_fused_method_gets_a_preprocess_of_its_own_started_before_its_grasp():
    nodes = expand([NE, SA_FU], scene_parameters=lambda name: {"seal_bag_priors": 1} if "seal" in name else {})
    names = [n.name for n in nodes]
    assert names.index("preprocess_sa_fu") == names.index("grasp_sa_fu") - 1
    fused = {n.name: n for n in nodes}
    assert fused["preprocess_sa_fu"].line().endswith("__name:=preprocess_sa_fu _preset:=seal_aware_fused")
    assert fused["grasp_sa_fu"].line().endswith(
        "_preset:=seal_aware_fused _seal_bag_priors:=1 preprocess/bag_cloud:=/preprocess_sa_fu/bag_cloud "
        "preprocess/table:=/preprocess_sa_fu/table")
    assert fused["grasp_sa_fu"].preprocess == "preprocess_sa_fu" and fused["grasp_ne"].preprocess == "preprocess"
    assert "_extra_outputs" not in fused["preprocess"].line()


def test_methods_with_the_same_perception_share_one_nodelet():
    nodes = expand([SA, SA_FB])
    grasps = [n for n in nodes if n.nodelet == "bag_perception/Grasp"]
    assert [(n.name, n.methods) for n in grasps] == [("grasp_sa", ("seal_aware", "seal_aware"))]


def test_the_detector_starts_only_for_a_method_that_takes_boxes():
    assert "detector" not in lines([NE, SA])
    assert lines([YG])["detector"] == ("rosrun bag_detector_py detector_node __ns:=bag_detector "
                                      "camera/color/image_raw:=/camera/color/image_raw")


def test_a_method_added_from_a_file_joins_the_session(tmp_path):
    (tmp_path / "flat_first.yaml").write_text("label: FF\nstrategy: z_error\nvoxel_leaf_size: 0.004\n")
    data = yaml.safe_load((tmp_path / "flat_first.yaml").read_text())
    added = method("flat_first", data.pop("label"), data.pop("strategy"), **data)
    got = lines([NE, added])
    assert got["grasp_ff"] == ("rosrun nodelet nodelet load bag_perception/Grasp perception_manager "
                               "__name:=grasp_ff _preset:=flat_first")
    assert [n.manager for n in expand([NE, added]) if n.name.startswith("grasp_")] == ["perception_manager"] * 2


def test_a_method_on_the_camera_cloud_needs_no_preprocess():
    assert [n.name for n in expand([YG])] == ["oracle", "perception_manager", "grasp_yg", "detector", "controller"]
    alone = method("yolo_box", "YG", "yolo_box", reads="own")
    assert "preprocess_yg" not in lines([alone]) and "preprocess" in lines([alone, NE])
    assert lines([YG, NE])["grasp_yg"].endswith("__name:=grasp_yg _preset:=yolo_box")


def test_the_nodelets_of_a_manager_name_it():
    nodes = expand([NE, SA])
    assert [n.name for n in nodes if n.manager == "perception_manager"] == ["preprocess", "grasp_ne", "grasp_sa"]


def test_rosrun_session_starts_with_roscore_and_keeps_notes_as_comments():
    text = rosrun_session(expand([NE]))
    assert text[0] == "roscore"
    assert text[1] == "rosrun bag_sim oracle_node  # sim only: the seal-and-hold oracle"


def test_two_units_with_one_label_are_refused():
    other = method("normal_error_fine", "NE", "normal_error", voxel_leaf_size=0.003)
    with pytest.raises(DescriptionError, match=r"share the label slug \['ne'\]"):
        expand([NE, other])


def _description(tmp_path, change):
    data = yaml.safe_load(DEFAULT_PATH.read_text())
    change(data)
    path = tmp_path / "session.yaml"
    path.write_text(yaml.safe_dump(data))
    return path


def test_a_bad_description_is_refused_naming_the_node(tmp_path):
    def unknown_key(d):
        d["nodes"][0]["parms"] = {}

    def unknown_condition(d):
        d["nodes"][0]["when"] = "always"

    def two_kinds(d):
        d["nodes"][0]["nodelet"] = "bag_perception/Grasp"

    with pytest.raises(DescriptionError, match=r"node oracle: unknown keys \['parms'\]"):
        load(_description(tmp_path, unknown_key))
    with pytest.raises(DescriptionError, match="node oracle: unknown condition 'always'"):
        load(_description(tmp_path, unknown_condition))
    with pytest.raises(DescriptionError, match="node oracle: needs a name and exactly one of"):
        load(_description(tmp_path, two_kinds))


def test_a_placeholder_without_a_value_is_refused(tmp_path):
    def typo(d):
        d["nodes"][-1]["params"]["time_scale"] = "{timescale}"

    with pytest.raises(DescriptionError, match=r"no value for \{timescale\}"):
        expand([NE], description=load(_description(tmp_path, typo)))
