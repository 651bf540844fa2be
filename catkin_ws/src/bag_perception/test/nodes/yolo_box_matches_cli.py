#!/usr/bin/env python3
"""rostest node: stands in for the detector and checks the yolo_box Grasp nodelet."""
import copy
import json
import subprocess
import threading
import time
import unittest

import numpy as np
import rospy
import rostest
from bag_msgs.msg import BoundingBox, BoundingBoxes
from geometry_msgs.msg import PoseStamped
from rosgraph_msgs.msg import Log
from sensor_msgs.msg import PointCloud2

from pose_matches_cli import camera_to_base, quat_to_matrix, rotation_angle_deg

BOX = (250, 150, 390, 300)
# The box's stamp after its cloud's: within the nodelet's sync_tolerance (15 ms) or not.
BOX_DELAY_S = {"near": 0.005, "far": 0.040}


class YoloBoxMatchesCli(unittest.TestCase):
    def setUp(self):
        self.mode = "empty"
        self.poses, self.errors, self.before_next_cloud = [], [], []
        self.last_cloud_stamp = None
        self.mode_of_stamp = {}  # cloud stamp -> the mode its box was sent in
        self.lock = threading.Lock()
        self.pub = rospy.Publisher("bag_detector/bounding_boxes", BoundingBoxes, queue_size=5)
        rospy.Subscriber("camera/depth/color/points", PointCloud2, self._on_cloud, queue_size=1, buff_size=2**24)
        rospy.Subscriber("grasp_yolo/grasp_pose", PoseStamped, self._on_pose)
        rospy.Subscriber("/rosout", Log, self._on_log)

    def _on_cloud(self, cloud):
        mode = self.mode
        with self.lock:
            self.last_cloud_stamp = cloud.header.stamp
            self.mode_of_stamp[cloud.header.stamp] = mode
        header = copy.deepcopy(cloud.header)
        header.stamp += rospy.Duration(BOX_DELAY_S.get(mode, 0.0))  # a colour frame's own stamp
        msg = BoundingBoxes(header=header, image_header=header)
        if mode in ("good", "near", "far"):
            msg.bounding_boxes = [BoundingBox(0.9, *BOX, 0, "blood_bag"),
                                  BoundingBox(0.3, 0, 0, 40, 40, 0, "blood_bag")]  # weaker box is ignored
        elif mode == "outside":
            msg.bounding_boxes = [BoundingBox(0.9, 700, 500, 800, 600, 0, "blood_bag")]
        self.pub.publish(msg)

    def _on_pose(self, msg):
        with self.lock:
            # Tagged by the box its cloud was answered with: a pose can arrive after the mode changed.
            self.poses.append((self.mode_of_stamp.get(msg.header.stamp, "unknown"), msg))
            # Answered before the next cloud came: the pair was not held for a later frame.
            self.before_next_cloud.append(msg.header.stamp == self.last_cloud_stamp)

    def _on_log(self, msg):
        if msg.level >= Log.ERROR:
            with self.lock:
                self.errors.append(msg.msg)

    def _run_mode(self, mode, seconds):
        self.mode = mode
        time.sleep(seconds)

    def test_box_modes(self):
        self._run_mode("empty", 4.0)
        self._run_mode("outside", 3.0)
        with self.lock:
            self.assertEqual(self.poses, [], "pose published without a usable box")
            self.assertTrue(any("box_outside_image" in e for e in self.errors), self.errors)
        self._run_mode("good", 4.0)
        with self.lock:
            good = [p for mode, p in self.poses if mode == "good"]
        self.assertGreater(len(good), 0, f"no pose for a good box; errors {self.errors}")
        # A colour frame's stamp is not its cloud's: the pair must still not wait for the next cloud.
        self._run_mode("near", 3.0)
        with self.lock:
            near = [prompt for (mode, _), prompt in zip(self.poses, self.before_next_cloud) if mode == "near"]
        self.assertGreater(len(near), 0, "a box 5 ms after its cloud was not paired")
        self.assertGreater(sum(near), len(near) / 2,
                           f"{len(near) - sum(near)} of {len(near)} poses waited for the next cloud (clouds come every 0.3 s)")
        self._run_mode("far", 2.0)
        with self.lock:
            far = [p for mode, p in self.poses if mode == "far"]
        self.assertEqual([p.header.stamp.to_sec() for p in far], [], "a box 40 ms from every cloud was paired")

        cli = json.loads(subprocess.run(
            ["rosrun", "bag_perception", "grasp_cli", "--strategy", "yolo_box", "--box",
             ",".join(map(str, BOX)), rospy.get_param("~cloud_path")],
            check=True, capture_output=True, text=True).stdout)["grasp"]
        rot, trans = camera_to_base(10.0)
        expected_p = rot @ np.array(cli["position"]) + trans
        q = cli["approach_quaternion"]
        expected_r = rot @ quat_to_matrix(q["w"], q["x"], q["y"], q["z"])
        pose = good[-1].pose
        got_p = np.array([pose.position.x, pose.position.y, pose.position.z])
        o = pose.orientation
        self.assertLess(1000.0 * np.linalg.norm(got_p - expected_p), 1.0)
        self.assertLess(rotation_angle_deg(quat_to_matrix(o.w, o.x, o.y, o.z), expected_r), 0.5)


if __name__ == "__main__":
    rospy.init_node("yolo_box_matches_cli")
    rostest.rosrun("bag_perception", "yolo_box_matches_cli", YoloBoxMatchesCli)
