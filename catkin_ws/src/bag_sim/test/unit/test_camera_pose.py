"""The camera pose as a declared uncertainty: `fixed` is camera_extrinsics.yaml for every
scene, `drawn` one pose per scene inside physics.yaml's spans, deterministic from the scene
seed, seeing the whole bag, and carried to perception on /tf_static in the one format."""
import itertools

import numpy as np
import pytest
import rosbag
import yaml

from bag_sim.bag import PART_TUBE
from bag_sim.camera import d435, render
from bag_sim.camera_pose import (POSE_KEYS, draw_pose, optical_pose, pose_model, scene_camera,
                                 scene_extrinsics)
from bag_sim.config import CONFIG_DIR, extrinsics_with_optical, load_extrinsics, load_physics, write_extrinsics
from bag_sim.geometry import quat_to_R, make_T
from bag_sim.ros_io import TOPICS, tf_static_msg, write_rosbag
from bag_sim.scene import build_scene, make_scene, random_spec

SPANS = load_physics()["camera"]


def tf_chain(transforms, parent="base_link", child="camera_color_optical_frame"):
    """parent -> child (4x4) composed from TransformStamped messages, as a tf listener would."""
    by_child = {t.child_frame_id: t for t in transforms}
    T, frame = np.eye(4), child
    while frame != parent:
        t = by_child[frame].transform
        step = make_T(quat_to_R([t.rotation.x, t.rotation.y, t.rotation.z, t.rotation.w]),
                      [t.translation.x, t.translation.y, t.translation.z])
        T, frame = step @ T, by_child[frame].header.frame_id
    return T


def test_physics_yaml_declares_the_pose_model_and_its_spans():
    assert SPANS["pose_model"] == "drawn" == pose_model()
    assert pose_model(override="fixed") == "fixed"
    assert pose_model(override="drawn") == "drawn"
    with pytest.raises(ValueError, match="pose model"):
        pose_model(override="tilted")
    for key in POSE_KEYS:
        lo, hi = SPANS[key]
        assert lo < hi


def test_the_draw_is_deterministic_per_seed_and_inside_the_spans():
    poses = [draw_pose(seed) for seed in range(200)]
    assert draw_pose(7) == poses[7] and draw_pose(8) != poses[7]
    for key in POSE_KEYS:
        values = np.array([p[key] for p in poses])
        lo, hi = SPANS[key]
        assert values.min() >= lo and values.max() <= hi
        assert values.max() - values.min() > 0.8 * (hi - lo)       # the whole span is used
    offsets = np.array([p["look_at"][:2] for p in poses]) - [0.5, 0.0]
    assert np.abs(offsets).max() <= SPANS["look_at_offset"] and np.abs(offsets).max() > 0.8 * SPANS["look_at_offset"]


def test_the_drawn_camera_looks_at_the_drawn_point_from_the_drawn_pose():
    pose = draw_pose(5)
    T = scene_extrinsics(5, "drawn")["T_base_opt"]
    axis = T[:3, 2]
    assert np.degrees(np.arcsin(-axis[2])) == pytest.approx(pose["elevation_deg"], abs=1e-9)
    assert np.linalg.norm(T[:3, 3] - pose["look_at"]) == pytest.approx(pose["distance"], abs=1e-12)
    assert np.cross(T[:3, 3] - pose["look_at"], axis) == pytest.approx(np.zeros(3), abs=1e-12)
    assert abs(T[2, 0]) < 1e-12                                      # level: image x parallel to the table


def test_fixed_reproduces_todays_extrinsics_and_frames_exactly():
    committed = yaml.safe_load((CONFIG_DIR / "camera_extrinsics.yaml").read_text())
    assert committed["camera_link"]["translation"] == [0.50, 0.0, 0.65]
    today = load_extrinsics()
    for seed in (0, 3, 123456):
        fixed = scene_extrinsics(seed, "fixed")
        for key in ("T_base_link", "T_link_opt", "T_base_opt"):
            assert np.array_equal(fixed[key], today[key])
    scene = make_scene(2, size="small", tilt_deg=10)
    a, b = render(scene, d435(424, 240), seed=4), render(scene, scene_camera(2, 424, 240, model="fixed"), seed=4)
    assert np.array_equal(a.rgb, b.rgb) and np.array_equal(a.depth, b.depth, equal_nan=True)
    # the look-at construction at 90 deg / 0.65 m / yaw 0 is that very pose
    assert optical_pose(90.0, 0.65, 0.0, [0.5, 0.0, 0.0]) == pytest.approx(today["T_base_opt"], abs=1e-12)


def test_drawn_extrinsics_round_trip_through_the_one_reader(tmp_path):
    drawn = scene_extrinsics(11, "drawn")
    assert not np.allclose(drawn["T_base_opt"], load_extrinsics()["T_base_opt"])
    back = load_extrinsics(write_extrinsics(tmp_path / "drawn.yaml", drawn, comment="scene 11"))
    for key in ("T_base_link", "T_link_opt", "T_base_opt"):
        assert back[key] == pytest.approx(drawn[key], abs=1e-12)
    assert {k: back[k] for k in ("parent_frame", "camera_frame", "optical_frame")} == \
        {k: drawn[k] for k in ("parent_frame", "camera_frame", "optical_frame")}


def _big_bag_at_30_deg(orientation, dx, dy, seed):
    """World vertices of a 30 deg tilted big bag (its free tubing aside) moved to a corner of
    its placement jitter (+-5 cm about the workspace centre)."""
    spec = random_spec(seed, size="big", tilt_deg=30, orientation_deg=orientation)
    spec["bags"][0].update(x=0.5 + dx, y=dy)
    bag = build_scene(spec).bags[0]
    V = bag.mesh.V[np.unique(bag.mesh.F[bag.mesh.parts != PART_TUBE])]
    return V @ bag.T[:3, :3].T + bag.T[:3, 3]


def test_a_drawn_camera_sees_the_whole_tilted_big_bag_at_every_corner_of_the_spans():
    bags = [_big_bag_at_30_deg(o, dx, dy, s) for o in (0, 90, 180, 270)
            for dx in (-0.05, 0.05) for dy in (-0.05, 0.05) for s in (0, 1)]
    template, off = load_extrinsics(), SPANS["look_at_offset"]
    yaws = np.linspace(*SPANS["yaw_deg"], 5)
    phys = load_physics()["d435"]
    for e, d, yaw, ox, oy in itertools.product(SPANS["elevation_deg"], SPANS["distance"], yaws, (-off, off), (-off, off)):
        cam = d435(848, 480, extrinsics=extrinsics_with_optical(template, optical_pose(e, d, yaw, [0.5 + ox, oy, 0.0])))
        for V in bags:
            uv, z = cam.project(V)
            where = (e, d, yaw, ox, oy)
            assert uv[:, 0].min() >= 0 and uv[:, 0].max() <= cam.width - 1, where
            assert uv[:, 1].min() >= 0 and uv[:, 1].max() <= cam.height - 1, where
            assert z.min() > 1.5 * phys["min_depth"], where


def test_the_rosbag_carries_each_scenes_drawn_camera_on_tf_static(tmp_path):
    path = str(tmp_path / "drawn.bag")
    scenes = [("a", make_scene(3, size="small")), ("b", make_scene(4, size="small"))]

    def camera_for(scene):
        return scene_camera(scene.spec["seed"], 212, 120, model="drawn")

    write_rosbag(path, scenes, camera_for(scenes[0][1]), frames_per_scene=1, progress=False, camera_for=camera_for)
    with rosbag.Bag(path) as bag:
        order = [(topic, msg) for topic, msg, _ in bag.read_messages(topics=[TOPICS["tf_static"], TOPICS["points"]])]
    assert [topic for topic, _ in order] == [TOPICS["tf_static"], TOPICS["points"]] * 2
    for (_, tf), (_, sc) in zip(order[::2], scenes):
        assert tf_chain(tf.transforms) == pytest.approx(scene_extrinsics(sc.spec["seed"], "drawn")["T_base_opt"], abs=1e-9)
    # the fixed camera is written once, as before
    fixed = str(tmp_path / "fixed.bag")
    write_rosbag(fixed, scenes, d435(212, 120), frames_per_scene=1, progress=False)
    with rosbag.Bag(fixed) as bag:
        tfs = [m for _, m, _ in bag.read_messages(topics=[TOPICS["tf_static"]])]
    assert len(tfs) == 1 and tf_chain(tfs[0].transforms) == pytest.approx(load_extrinsics()["T_base_opt"], abs=1e-9)


def test_the_published_tf_is_the_drawn_camera():
    cam = scene_camera(9, 212, 120, model="drawn")
    assert tf_chain(tf_static_msg(cam, 0.0).transforms) == pytest.approx(cam.T_base_opt, abs=1e-9)


def test_the_published_tf_reads_back_into_the_extrinsics_layout():
    from bag_sim.ros_io import extrinsics_from_tf
    cam = scene_camera(12, 212, 120, model="drawn")
    msg = tf_static_msg(cam, 0.0)
    back = extrinsics_from_tf(msg.transforms, load_extrinsics())
    for key in ("T_base_link", "T_link_opt", "T_base_opt"):
        assert back[key] == pytest.approx(getattr(cam, key), abs=1e-9)
    with pytest.raises(ValueError, match="base_link -> camera_link"):
        extrinsics_from_tf([t for t in msg.transforms if t.child_frame_id != "camera_link"], load_extrinsics())
