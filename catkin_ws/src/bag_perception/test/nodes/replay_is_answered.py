#!/usr/bin/env python3
"""rostest node: renders two bag_sim frames into a folder, loads CloudReplay into the
manager (20 frames at 5 Hz) and checks the frames' count and rate, and that the Grasp
nodelet answered every one of them with a pose (its perception_trace and grasp_pose)."""
import shutil
import subprocess
import tempfile
import threading
import time
import unittest

import rospy
import rostest
from bag_msgs.msg import StageTrace
from geometry_msgs.msg import PoseStamped
from sensor_msgs.msg import CameraInfo, Image, PointCloud2

FRAMES, RATE = 20, 5.0


def write_frames(out_dir):
    from bag_sim.camera import d435, render
    from bag_sim.io import write_frame
    from bag_sim.scene import make_scene
    cam = d435(424, 240)
    for k, (size, tilt) in enumerate((("big", 0), ("small", 20))):
        scene = make_scene(7 + k, size=size, tilt_deg=tilt)
        write_frame(out_dir, f"{size}_{tilt}", scene, render(scene, cam, seed=7 + k))


class ReplayIsAnswered(unittest.TestCase):
    def setUp(self):
        self.lock = threading.Lock()
        self.clouds, self.images, self.infos, self.poses, self.traces = [], [], [], [], []
        self.dir = tempfile.mkdtemp(prefix="replay_frames_")
        write_frames(self.dir)

    def tearDown(self):
        if getattr(self, "loader", None) is not None and self.loader.poll() is None:
            self.loader.terminate()
            self.loader.wait(10)
        shutil.rmtree(self.dir, ignore_errors=True)

    def keep(self, store):
        def cb(msg):
            with self.lock:
                store.append((rospy.Time.now(), msg))
        return cb

    def test_frames_at_rate_each_answered(self):
        subs = [rospy.Subscriber("/camera/depth/color/points", PointCloud2, self.keep(self.clouds)),
                rospy.Subscriber("/camera/color/image_raw", Image, self.keep(self.images)),
                rospy.Subscriber("/camera/color/camera_info", CameraInfo, self.keep(self.infos)),
                rospy.Subscriber("/grasp/grasp_pose", PoseStamped, self.keep(self.poses)),
                rospy.Subscriber("/perception_trace", StageTrace, self.keep(self.traces), queue_size=100)]
        rospy.wait_for_service("/perception_manager/load_nodelet", 30)
        # Debian has no Python nodelet service module: load it as a user would.
        self.loader = subprocess.Popen(["rosrun", "nodelet", "nodelet", "load", "bag_perception/CloudReplay",
                                        "perception_manager", "__name:=replay", f"_frames_dir:={self.dir}",
                                        f"_rate:={RATE}", f"_max_frames:={FRAMES}", "_start_delay:=1.0"])
        deadline = time.monotonic() + 60
        while time.monotonic() < deadline and len(self.clouds) < FRAMES:
            time.sleep(0.1)
        time.sleep(3.0)  # the last frame's pose
        with self.lock:
            clouds, poses, traces = list(self.clouds), list(self.poses), list(self.traces)
            images, infos = list(self.images), list(self.infos)
        self.assertEqual(len(clouds), FRAMES)  # max_frames, then it stops
        self.assertEqual(len(images), FRAMES)
        self.assertEqual(len(infos), FRAMES)
        first = clouds[0][1]
        self.assertEqual((first.width, first.height), (424, 240))
        self.assertEqual(first.header.frame_id, "camera_color_optical_frame")
        self.assertGreater(infos[0][1].K[0], 100.0)  # fx from the frame's JSON
        stamps = [m.header.stamp.to_sec() for _, m in clouds]
        gaps = sorted(b - a for a, b in zip(stamps, stamps[1:]))
        self.assertAlmostEqual(gaps[len(gaps) // 2], 1.0 / RATE, delta=0.01)  # median period
        self.assertAlmostEqual(stamps[-1] - stamps[0], (FRAMES - 1) / RATE, delta=0.05)  # no drift
        self.assertEqual([m.header.stamp for _, m in clouds], [m.header.stamp for _, m in images])
        grasp = {m.header.stamp: m.outcome for _, m in traces if m.stage == "/grasp"}
        replay = [m.header.stamp for _, m in traces if m.stage == "replay"]
        self.assertEqual(replay, [m.header.stamp for _, m in clouds])
        self.assertEqual([grasp.get(m.header.stamp) for _, m in clouds], ["pose"] * FRAMES)
        self.assertEqual(sorted(p.header.stamp for _, p in poses), sorted(m.header.stamp for _, m in clouds))
        for s in subs:
            s.unregister()


if __name__ == "__main__":
    rospy.init_node("replay_is_answered")
    rostest.rosrun("bag_perception", "replay_is_answered", ReplayIsAnswered)
