#!/usr/bin/env python3
"""rostest: the detector node on bag_sim images (test/data, written by
``rosrun bag_sim make_dataset``; see test/data/README.md)."""
import os
import sys
import time
import unittest

import cv2
import numpy as np
import rospy
import rostest
from bag_msgs.msg import BoundingBoxes
from sensor_msgs.msg import Image

from bag_detector_py.metrics import iou_matrix
from bag_detector_py.voc import parse_voc_xml


def make_image(rgb, stamp, encoding="rgb8", frame="camera_color_optical_frame"):
    msg = Image()
    msg.header.stamp = stamp
    msg.header.frame_id = frame
    msg.height, msg.width = rgb.shape[:2]
    msg.encoding = encoding
    arr = rgb[..., ::-1] if encoding == "bgr8" else rgb
    msg.step = msg.width * 3
    msg.data = np.ascontiguousarray(arr).tobytes()
    return msg


class DetectorNodeTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("test_detector_node")
        cls.data_dir = rospy.get_param("~data_dir")
        cls.replies = []
        cls.images = []
        cls.pub = rospy.Publisher("/camera/color/image_raw", Image, queue_size=1)
        rospy.Subscriber("/bag_detector/bounding_boxes", BoundingBoxes, cls.replies.append)
        rospy.Subscriber("/bag_detector/detection_image", Image, cls.images.append)
        deadline = time.time() + 60.0
        while cls.pub.get_num_connections() == 0 and time.time() < deadline:
            time.sleep(0.1)
        assert cls.pub.get_num_connections() > 0, "detector node never subscribed to /camera/color/image_raw"

    def load(self, stem):
        img = cv2.imread(os.path.join(self.data_dir, stem + ".jpg"), cv2.IMREAD_COLOR)
        self.assertIsNotNone(img, "fixture %s.jpg missing" % stem)
        return cv2.cvtColor(img, cv2.COLOR_BGR2RGB)

    def ask(self, msg, timeout=15.0):
        """Publish until the reply for this stamp arrives (or timeout); returns it or None."""
        stamp = msg.header.stamp
        deadline = time.time() + timeout
        next_pub = 0.0
        while time.time() < deadline:
            if time.time() >= next_pub:
                self.pub.publish(msg)
                next_pub = time.time() + 1.0
            for r in list(self.replies):
                if r.header.stamp == stamp:
                    return r
            time.sleep(0.02)
        return None

    def test_1_bag_image_gives_one_box_on_the_bag(self):
        rgb = self.load("one_bag")
        gt = parse_voc_xml(os.path.join(self.data_dir, "one_bag.xml"))
        self.assertEqual(len(gt.boxes), 1)
        for i, enc in enumerate(("rgb8", "bgr8")):
            msg = make_image(rgb, rospy.Time(100 + i, 5), enc)
            r = self.ask(msg)
            self.assertIsNotNone(r, "no BoundingBoxes for the %s bag image" % enc)
            self.assertEqual(r.header.frame_id, "camera_color_optical_frame")
            self.assertEqual(r.image_header.stamp, msg.header.stamp)
            self.assertEqual(r.image_header.frame_id, msg.header.frame_id)
            self.assertEqual(len(r.bounding_boxes), 1, [(b.xmin, b.ymin, b.xmax, b.ymax, b.probability)
                                                        for b in r.bounding_boxes])
            b = r.bounding_boxes[0]
            iou = iou_matrix([[b.xmin, b.ymin, b.xmax, b.ymax]], gt.boxes)[0, 0]
            self.assertGreaterEqual(iou, 0.7, "IoU %.3f of %s with ground truth %s" % (iou, b, gt.boxes[0]))
            self.assertEqual(b.Class, "bag")
            self.assertEqual(b.id, 0)
            self.assertGreater(b.probability, 0.3)
        # the optional annotated image was published with the image's header
        deadline = time.time() + 5.0
        while not self.images and time.time() < deadline:
            time.sleep(0.05)
        self.assertTrue(self.images)
        self.assertEqual((self.images[-1].width, self.images[-1].height), (rgb.shape[1], rgb.shape[0]))

    def test_2_image_without_bags_gives_empty_array(self):
        rgb = self.load("no_bag")
        msg = make_image(rgb, rospy.Time(200, 0))
        r = self.ask(msg)
        self.assertIsNotNone(r, "no BoundingBoxes for the empty scene")
        self.assertEqual(len(r.bounding_boxes), 0, [(b.xmin, b.ymin, b.xmax, b.ymax, b.probability)
                                                    for b in r.bounding_boxes])
        self.assertEqual(r.header.stamp, msg.header.stamp)

    def test_3_bad_images_publish_nothing_and_node_survives(self):
        bad = Image()
        bad.header.stamp = rospy.Time(300, 0)
        bad.height, bad.width, bad.encoding, bad.step = 4, 4, "16UC1", 8
        bad.data = bytes(32)
        self.assertIsNone(self.ask(bad, timeout=3.0))
        empty = Image()
        empty.header.stamp = rospy.Time(301, 0)
        empty.encoding = "rgb8"
        self.assertIsNone(self.ask(empty, timeout=3.0))
        r = self.ask(make_image(self.load("no_bag"), rospy.Time(302, 0)))
        self.assertIsNotNone(r, "node stopped answering after bad frames")


if __name__ == "__main__":
    rostest.rosrun("bag_detector_py", "detector_node", DetectorNodeTest, sys.argv)
