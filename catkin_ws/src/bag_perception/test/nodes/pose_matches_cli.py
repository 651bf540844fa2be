#!/usr/bin/env python3
"""rostest node: each Grasp nodelet's pose in base_link equals grasp_cli's camera-frame
result moved by the static camera TF (1 mm, 0.5 deg)."""
import json
import math
import subprocess
import unittest

import numpy as np
import rospy
import rostest
import tf2_ros
from geometry_msgs.msg import PoseStamped
from bag_msgs.msg import GraspCandidates

STRATEGY_OF = {"grasp_ne": "normal_error", "grasp_ze": "z_error", "grasp_ascc": "ascc"}


def quat_to_matrix(w, x, y, z):
    return np.array([
        [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
        [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
        [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
    ])


def rotation_angle_deg(a, b):
    cos = (np.trace(a.T @ b) - 1.0) / 2.0
    return math.degrees(math.acos(max(-1.0, min(1.0, cos))))


def camera_to_base(timeout=20.0):
    """(rotation, translation) of the static camera TF: camera-frame p -> R p + t in base_link."""
    buffer = tf2_ros.Buffer()
    tf2_ros.TransformListener(buffer)
    tf = buffer.lookup_transform("base_link", "camera_color_optical_frame", rospy.Time(0),
                                 rospy.Duration(timeout)).transform
    rot = quat_to_matrix(tf.rotation.w, tf.rotation.x, tf.rotation.y, tf.rotation.z)
    return rot, np.array([tf.translation.x, tf.translation.y, tf.translation.z])


def cli_result(cloud_path, strategy):
    out = subprocess.run(["rosrun", "bag_perception", "grasp_cli", "--strategy", strategy, cloud_path],
                         check=True, capture_output=True, text=True).stdout
    return json.loads(out)


class PoseMatchesCli(unittest.TestCase):
    def test_each_strategy_matches_cli(self):
        cloud_path = rospy.get_param("~cloud_path")
        nodes = rospy.get_param("~grasp_nodes")
        rot, trans = camera_to_base()
        for node in nodes:
            with self.subTest(node=node):
                pose = rospy.wait_for_message(node + "/grasp_pose", PoseStamped, timeout=40.0)
                candidates = rospy.wait_for_message(node + "/candidates", GraspCandidates, timeout=10.0)
                self.assertEqual(pose.header.frame_id, "base_link")
                self.assertEqual(candidates.strategy, STRATEGY_OF[node])
                self.assertGreater(len(candidates.candidates), 0)
                cli = cli_result(cloud_path, STRATEGY_OF[node])["grasp"]
                expected_p = rot @ np.array(cli["position"]) + trans
                q = cli["approach_quaternion"]
                expected_r = rot @ quat_to_matrix(q["w"], q["x"], q["y"], q["z"])
                p = pose.pose.position
                o = pose.pose.orientation
                err_mm = 1000.0 * np.linalg.norm(np.array([p.x, p.y, p.z]) - expected_p)
                err_deg = rotation_angle_deg(quat_to_matrix(o.w, o.x, o.y, o.z), expected_r)
                self.assertLess(err_mm, 1.0, f"{node}: position differs by {err_mm:.3f} mm")
                self.assertLess(err_deg, 0.5, f"{node}: orientation differs by {err_deg:.3f} deg")
                # The candidate normal, moved to base_link, is the tool's -z axis.
                n = candidates.candidates[0].normal
                tool_z = quat_to_matrix(o.w, o.x, o.y, o.z)[:, 2]
                self.assertAlmostEqual(float(np.dot(tool_z, [n.x, n.y, n.z])), -1.0, places=4)


if __name__ == "__main__":
    rospy.init_node("pose_matches_cli")
    rostest.rosrun("bag_perception", "pose_matches_cli", PoseMatchesCli)
