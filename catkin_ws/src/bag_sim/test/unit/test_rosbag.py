"""The written rosbag carries realsense-ros topic names and types (read back with the
rosbag API and `rosbag info`; no ROS master needed)."""
import json
import subprocess

import numpy as np
import pytest

import rosbag

from bag_sim.camera import d435
from bag_sim.ros_io import write_rosbag, cloud_to_arrays, TOPICS
from bag_sim.scene import make_scene, build_scene


def test_rosbag_realsense_topics(tmp_path):
    path = str(tmp_path / "s.bag")
    sc = make_scene(0, size="small", tilt_deg=20)
    cam = d435()
    write_rosbag(path, [("small_s0", sc)], cam, frames_per_scene=2, progress=False)
    info = subprocess.run(["rosbag", "info", "--yaml", path], capture_output=True, text=True, check=True).stdout
    for topic, typ in ((TOPICS["color"], "sensor_msgs/Image"), (TOPICS["info"], "sensor_msgs/CameraInfo"),
                       (TOPICS["points"], "sensor_msgs/PointCloud2"), (TOPICS["depth"], "sensor_msgs/Image"),
                       (TOPICS["tf_static"], "tf2_msgs/TFMessage"), (TOPICS["truth"], "bag_msgs/SceneTruth")):
        assert topic in info and typ in info
    with rosbag.Bag(path) as b:
        msgs = {}
        for topic, msg, t in b.read_messages():
            msgs.setdefault(topic, []).append(msg)
        conns = {c.topic: c.header for c in b._get_connections()}
    assert len(msgs[TOPICS["color"]]) == 2
    img = msgs[TOPICS["color"]][0]
    assert (img.encoding, img.width, img.height, img.step) == ("rgb8", 848, 480, 848 * 3)
    dep = msgs[TOPICS["depth"]][0]
    assert dep.encoding == "16UC1"
    cl = msgs[TOPICS["points"]][0]
    assert (cl.height, cl.width, cl.is_dense) == (480, 848, False)
    assert [f.name for f in cl.fields] == ["x", "y", "z", "rgb"]
    assert cl.header.frame_id == "camera_color_optical_frame" == img.header.frame_id
    pts, rgb = cloud_to_arrays(cl)
    d_mm = np.frombuffer(dep.data, "<u2").reshape(480, 848)
    ok = d_mm > 0
    assert np.allclose(pts[..., 2][ok] * 1000, d_mm[ok], atol=0.51)
    info_m = msgs[TOPICS["info"]][0]
    assert info_m.K[0] == pytest.approx(cam.fx) and info_m.K[2] == pytest.approx(cam.cx)
    tf = msgs[TOPICS["tf_static"]][0]
    frames = {(t.header.frame_id, t.child_frame_id) for t in tf.transforms}
    assert ("base_link", "camera_link") in frames and ("camera_link", "camera_color_optical_frame") in frames
    assert conns[TOPICS["tf_static"]].get("latching") in (b"1", "1")
    tr = msgs[TOPICS["truth"]][0]
    assert tr.scene_id == "small_s0"
    assert np.array_equal(build_scene(json.loads(tr.spec_json)).V, sc.V)
