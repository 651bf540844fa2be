#!/usr/bin/env python3
"""rostest node: Preprocess's ~exclude (a point in base_link) makes it publish another
cluster than the largest; ~clear_exclusions brings the largest back."""
import unittest

import numpy as np
import rospy
import rostest
from geometry_msgs.msg import PointStamped
from sensor_msgs import point_cloud2
from sensor_msgs.msg import PointCloud2
from std_msgs.msg import Empty

from pose_matches_cli import camera_to_base

EXCLUDE_RADIUS = 0.06  # the nodelet's default ~exclude_radius


def centroid():
    msg = rospy.wait_for_message("preprocess/bag_cloud", PointCloud2, timeout=20.0)
    points = np.array(list(point_cloud2.read_points(msg, field_names=("x", "y", "z"), skip_nans=True)))
    return points.mean(axis=0), len(points)


def wait_for(condition, timeout=20.0):
    deadline = rospy.get_time() + timeout
    while rospy.get_time() < deadline:
        c, n = centroid()
        if condition(c):
            return c, n
    raise AssertionError("condition not met within %.0f s" % timeout)


class ExclusionPassesOver(unittest.TestCase):
    def test_exclude_then_clear(self):
        exclude = rospy.Publisher("preprocess/exclude", PointStamped, queue_size=1, latch=True)
        clear = rospy.Publisher("preprocess/clear_exclusions", Empty, queue_size=1, latch=True)
        largest, n_largest = centroid()
        rot, trans = camera_to_base()
        point = PointStamped()
        point.header.frame_id = "base_link"
        point.point.x, point.point.y, point.point.z = rot @ largest + trans
        exclude.publish(point)
        other, n_other = wait_for(lambda c: np.linalg.norm(c - largest) > EXCLUDE_RADIUS)
        self.assertLess(n_other, n_largest)  # the next largest
        clear.publish(Empty())
        back, n_back = wait_for(lambda c: np.linalg.norm(c - largest) < 1e-4)
        self.assertEqual(n_back, n_largest)


if __name__ == "__main__":
    rospy.init_node("exclusion_passes_over")
    rostest.rosrun("bag_perception", "exclusion_passes_over", ExclusionPassesOver)
