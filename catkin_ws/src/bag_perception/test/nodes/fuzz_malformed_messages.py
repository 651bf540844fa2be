#!/usr/bin/env python3
"""rostest node: >= 10,000 malformed messages to each input of the Preprocess and Grasp
nodelets in one manager. Each is a message that would work, with one defect (a header
field, a field table entry, the data length, a plane, a box), so "nothing published" is
meaningful. Before and after: a good message gives output, and the manager's pid is
unchanged."""
import math
import threading
import time
import unittest
import xmlrpc.client

import numpy as np
import rosgraph
import rosnode
import rospy
import rostest
from bag_msgs.msg import BoundingBox, BoundingBoxes, PlaneCoefficients
from geometry_msgs.msg import PointStamped, PoseStamped
from sensor_msgs.msg import PointCloud2, PointField
from std_msgs.msg import Header

FRAME = "camera_color_optical_frame"
MANAGER = "/manager"
FLOAT32 = PointField.FLOAT32
U32_MAX = 2 ** 32 - 1


def cloud_msg(points, width, height, stamp):
    points = np.asarray(points, dtype=np.float32).reshape(-1, 3)
    msg = PointCloud2()
    msg.header = Header(stamp=stamp, frame_id=FRAME)
    msg.height, msg.width = height, width
    msg.fields = [PointField(n, 4 * i, FLOAT32, 1) for i, n in enumerate("xyz")]
    msg.is_bigendian, msg.is_dense = False, False
    msg.point_step, msg.row_step = 12, 12 * width
    msg.data = points.tobytes()
    return msg


def table_scene(rng):
    """A 0.3 m table 0.8 m in front of the camera, a 12x8 cm box top 5 cm above it (5 mm grid)."""
    g = np.arange(-0.15, 0.15, 0.005)
    xx, yy = np.meshgrid(g, g)
    pts = np.stack([xx.ravel(), yy.ravel(), np.full(xx.size, 0.8)], axis=1)
    pts[(np.abs(pts[:, 0]) < 0.06) & (np.abs(pts[:, 1]) < 0.04), 2] = 0.75
    return pts + rng.normal(0.0, 0.0005, pts.shape)


def organized_scene(rng, width=64, height=48, f=375.0):
    """The same scene as an organized cloud seen through a pinhole (2 mm pixels at 0.75 m)."""
    u, v = np.meshgrid(np.arange(width) - width / 2, np.arange(height) - height / 2)
    z = np.where((np.abs(u) < 15) & (np.abs(v) < 10), 0.75, 0.8) + rng.normal(0.0, 0.0003, u.shape)
    pts = np.stack([u * z / f, v * z / f, z], axis=-1).reshape(-1, 3)
    return pts, width, height


def good_box(stamp, width=64, height=48):
    msg = BoundingBoxes(header=Header(stamp=stamp, frame_id=FRAME))
    msg.image_header = msg.header
    msg.bounding_boxes = [BoundingBox(probability=0.9, xmin=width // 2 - 12, ymin=height // 2 - 8,
                                      xmax=width // 2 + 12, ymax=height // 2 + 8, id=0, Class="bag")]
    return msg


def copy_cloud(msg):
    out = PointCloud2()
    out.header = Header(stamp=msg.header.stamp, frame_id=msg.header.frame_id)
    out.height, out.width = msg.height, msg.width
    out.fields = [PointField(f.name, f.offset, f.datatype, f.count) for f in msg.fields]
    out.is_bigendian, out.is_dense = msg.is_bigendian, msg.is_dense
    out.point_step, out.row_step = msg.point_step, msg.row_step
    out.data = msg.data
    return out


# Each mutation makes a valid cloud malformed in one way (bag_perception/input_checks.h).
def big_endian(m, rng):
    m.is_bigendian = True


def offset_past_point_step(m, rng):
    m.fields[rng.integers(3)].offset = int(rng.integers(m.point_step - 3, U32_MAX + 1))


def offset_wraps_32_bits(m, rng):
    m.fields[rng.integers(3)].offset = int(rng.choice([U32_MAX - 3, U32_MAX - 1, U32_MAX]))


def axis_missing(m, rng):
    m.fields[rng.integers(3)].name = ["", "X", "a", "xyz", "z "][rng.integers(5)]


def axis_twice(m, rng):
    i, j = rng.choice(3, 2, replace=False)
    m.fields[j].name = m.fields[i].name


def axis_wrong_type(m, rng):
    m.fields[rng.integers(3)].datatype = int(rng.choice([1, 2, 3, 4, 5, 6, 8]))


def axis_wrong_count(m, rng):
    m.fields[rng.integers(3)].count = int(rng.choice([0, 2, 3, int(rng.integers(4, U32_MAX + 1))]))


def extra_field_unknown_type(m, rng):
    m.fields.append(PointField("rgb", 0, int(rng.choice([0, 9, 13, 255])), 1))


def extra_field_too_large(m, rng):
    m.fields.append(PointField("normal", int(rng.integers(0, 12)), int(rng.integers(1, 9)),
                               int(rng.integers(13, U32_MAX + 1))))


def row_step_short(m, rng):
    m.row_step = int(rng.integers(0, m.width * m.point_step))
    m.data = m.data[: m.row_step * m.height]


def data_truncated(m, rng):
    m.data = m.data[: int(rng.integers(0, len(m.data)))]


def data_too_long(m, rng):
    m.data = m.data + bytes(int(rng.integers(1, 64)))


def huge_size_small_data(m, rng):
    which = rng.integers(3)
    if which == 0:
        m.width = int(rng.integers(m.width + 1, U32_MAX + 1))
    elif which == 1:
        m.height = int(rng.integers(m.height + 1, U32_MAX + 1))
    else:
        m.point_step = m.row_step = U32_MAX


def point_step_too_small(m, rng):
    m.point_step = int(rng.integers(0, 12))
    m.row_step = m.point_step * m.width
    m.data = m.data[: m.row_step * m.height]


CLOUD_MUTATIONS = [big_endian, offset_past_point_step, offset_wraps_32_bits, axis_missing, axis_twice,
                   axis_wrong_type, axis_wrong_count, extra_field_unknown_type, extra_field_too_large,
                   row_step_short, data_truncated, data_too_long, huge_size_small_data, point_step_too_small]


def bad_plane(rng, header):
    nan, inf = float("nan"), float("inf")
    k = list(rng.choice([
        [nan, 0, 1, 0], [0, nan, 1, -0.8], [0, 0, 1, nan], [inf, 0, 1, 0], [0, 0, -inf, 0.8], [0, 0, 1, inf],
        [0, 0, 0, 0], [0, 0, 0, -0.8], [1e-12, 0, 0, 0.8], [1e-5, 0, 0, 1e300]]))
    return PlaneCoefficients(header=header, coefficients=k, inliers=int(rng.integers(-5, 10 ** 6)))


def bad_boxes(rng, header):
    msg = good_box(header.stamp)
    b = msg.bounding_boxes[0]
    kind = rng.integers(4)
    if kind == 0:
        b.probability = float(rng.choice([float("nan"), -0.5, 1.5, float("inf")]))
    elif kind == 1:
        b.xmin, b.xmax = b.xmax + 1, b.xmin
    elif kind == 2:
        b.ymin, b.ymax = b.ymax + int(rng.integers(1, 1000)), b.ymin
    else:  # beyond int: a cast would wrap it into the image
        setattr(b, str(rng.choice(["xmin", "ymin", "xmax", "ymax"])), int(rng.choice([2 ** 32 + 10, -2 ** 40, 2 ** 62])))
        if b.xmin > b.xmax or b.ymin > b.ymax:
            b.xmin, b.ymin, b.xmax, b.ymax = -2 ** 40, 0, 2 ** 32 + 10, 10
    return msg


def bad_exclude(rng, stamp):
    p = PointStamped(header=Header(stamp=stamp, frame_id=str(rng.choice([FRAME, ""]))))
    p.point.x, p.point.y, p.point.z = 0.0, 0.0, 0.75
    if p.header.frame_id:
        setattr(p.point, str(rng.choice(["x", "y", "z"])), float(rng.choice([float("nan"), float("inf"), -float("inf")])))
    return p


class FuzzNodelets(unittest.TestCase):
    def setUp(self):
        self.rng = np.random.default_rng(13)
        self.lock = threading.Lock()
        self.outputs = {}
        for topic, kind in [("/preprocess/bag_cloud", PointCloud2), ("/preprocess/table", PlaneCoefficients),
                            ("/grasp_ze/grasp_pose", PoseStamped), ("/grasp_ze/candidates", rospy.AnyMsg),
                            ("/grasp_yolo/grasp_pose", PoseStamped), ("/grasp_yolo/candidates", rospy.AnyMsg)]:
            self.outputs[topic] = []
            rospy.Subscriber(topic, kind, self._on_output, callback_args=topic)
        self.pubs = {t: rospy.Publisher(t, k, queue_size=100) for t, k in [
            ("/camera/depth/color/points", PointCloud2), ("/preprocess/bag_cloud", PointCloud2),
            ("/preprocess/table", PlaneCoefficients), ("/yolo/points", PointCloud2),
            ("/yolo/boxes", BoundingBoxes), ("/preprocess/exclude", PointStamped)]}
        deadline = time.time() + 30.0
        while time.time() < deadline and any(p.get_num_connections() < 1 for p in self.pubs.values()):
            time.sleep(0.1)
        self.stamp_ns = rospy.Time.now().to_nsec()
        self.defect_by_stamp = {}

    def _on_output(self, msg, topic):
        # The test publishes on /preprocess/* itself: count only what the manager sends.
        if msg._connection_header.get("callerid") == MANAGER:
            with self.lock:
                self.outputs[topic].append(msg)

    def _next_stamp(self):
        self.stamp_ns += 1000000
        return rospy.Time(nsecs=self.stamp_ns)

    def _counts(self):
        with self.lock:
            return {t: len(v) for t, v in self.outputs.items()}

    def _wait_for(self, topic, at_least, seconds):
        deadline = time.time() + seconds
        while time.time() < deadline:
            if self._counts()[topic] >= at_least:
                return True
            time.sleep(0.05)
        return False

    def _manager_pid(self):
        uri = rosnode.get_api_uri(rosgraph.Master("/fuzz"), MANAGER)
        return xmlrpc.client.ServerProxy(uri).getPid("/fuzz")[2]

    def _good_scene(self):
        return cloud_msg(self.scene, len(self.scene), 1, self._next_stamp())

    def _good_organized(self):
        pts, w, h = self.organized
        return cloud_msg(pts, w, h, self._next_stamp())

    def _good_outputs(self):
        """A good scene through Preprocess + z_error, a good organized cloud + box through yolo_box."""
        before = self._counts()
        for _ in range(5):
            self.pubs["/camera/depth/color/points"].publish(self._good_scene())
            if self._wait_for("/grasp_ze/grasp_pose", before["/grasp_ze/grasp_pose"] + 1, 3.0):
                break
        for _ in range(5):
            cloud = self._good_organized()
            self.pubs["/yolo/points"].publish(cloud)
            self.pubs["/yolo/boxes"].publish(good_box(cloud.header.stamp))
            if self._wait_for("/grasp_yolo/grasp_pose", before["/grasp_yolo/grasp_pose"] + 1, 3.0):
                break
        after = self._counts()
        return {t: after[t] - before[t] for t in after}

    def _mutated(self, good):
        msg = copy_cloud(good)
        mutation = CLOUD_MUTATIONS[self.rng.integers(len(CLOUD_MUTATIONS))]
        mutation(msg, self.rng)
        self.defect_by_stamp[msg.header.stamp.to_nsec()] = mutation.__name__
        return msg

    def _published_since(self, before):
        """topic -> defects (by input stamp) of what the manager published after `before`."""
        with self.lock:
            return {t: [self.defect_by_stamp.get(m.header.stamp.to_nsec(), "other") for m in v[before[t]:]
                        if hasattr(m, "header")] or len(v) - before[t]
                    for t, v in self.outputs.items() if len(v) > before[t]}

    def _send_named_giants(self):
        """The reported crash (640x480, z at 0xFFFFFFFE) and header sizes far past the data."""
        big = cloud_msg(np.zeros((640 * 480, 3)), 640, 480, self._next_stamp())
        big.fields[2].offset = 0xFFFFFFFE
        self.pubs["/camera/depth/color/points"].publish(big)
        for width, height in [(U32_MAX, 1), (1, U32_MAX), (65536, 65536), (U32_MAX, U32_MAX)]:
            m = self._good_scene()
            m.width, m.height = width, height
            m.row_step = min(U32_MAX, width * 12)
            self.pubs["/camera/depth/color/points"].publish(m)
        return 5

    def _fuzz_preprocess_and_z_error(self, rounds):
        """Per round: a bad camera cloud, a bad bag cloud with a good table, a good bag cloud
        with a bad table, a bad exclude point. Returns the malformed messages per topic."""
        for _ in range(rounds):
            self.pubs["/camera/depth/color/points"].publish(self._mutated(self._good_scene()))
            bag = copy_cloud(self.bag_cloud)
            bag.header.stamp = self._next_stamp()
            table = PlaneCoefficients(header=bag.header, coefficients=self.table.coefficients, inliers=self.table.inliers)
            self.pubs["/preprocess/table"].publish(table)
            self.pubs["/preprocess/bag_cloud"].publish(self._mutated(bag))
            bag.header.stamp = self._next_stamp()
            self.pubs["/preprocess/table"].publish(bad_plane(self.rng, bag.header))
            self.pubs["/preprocess/bag_cloud"].publish(bag)
            self.pubs["/preprocess/exclude"].publish(bad_exclude(self.rng, self._next_stamp()))
            time.sleep(0.004)  # keep the subscriber queues (depth 1-2) mostly drained
        return {t: rounds for t in ("/camera/depth/color/points", "/preprocess/bag_cloud", "/preprocess/table",
                                    "/preprocess/exclude")}

    def _fuzz_yolo_box(self, rounds):
        """Bad organized clouds with good boxes, then good clouds with bad boxes. In two phases,
        so the approximate-time sync can never pair a good box with a good cloud."""
        for _ in range(rounds):
            organized = self._good_organized()
            self.pubs["/yolo/boxes"].publish(good_box(organized.header.stamp))
            self.pubs["/yolo/points"].publish(self._mutated(organized))
            time.sleep(0.002)
        for _ in range(3):  # unpaired good boxes left in the sync queue pair with these
            time.sleep(0.3)
            self.pubs["/yolo/points"].publish(self._mutated(self._good_organized()))
        time.sleep(0.5)
        for _ in range(rounds):
            organized = self._good_organized()
            self.pubs["/yolo/points"].publish(organized)
            self.pubs["/yolo/boxes"].publish(bad_boxes(self.rng, organized.header))
            time.sleep(0.002)
        return {"/yolo/points": rounds + 3, "/yolo/boxes": rounds}

    def test_malformed_messages_publish_nothing_and_manager_survives(self):
        self.scene = table_scene(self.rng)
        self.organized = organized_scene(self.rng)
        pid = self._manager_pid()
        first = self._good_outputs()
        self.assertGreaterEqual(first["/grasp_ze/grasp_pose"], 1, "no z_error pose from the good scene")
        self.assertGreaterEqual(first["/grasp_yolo/grasp_pose"], 1, "no yolo_box pose from the good cloud + box")
        with self.lock:
            self.bag_cloud = self.outputs["/preprocess/bag_cloud"][-1]
            self.table = self.outputs["/preprocess/table"][-1]
        time.sleep(1.0)  # late duplicates of the good frames settle
        before = self._counts()

        t0 = time.time()
        giants = self._send_named_giants()
        per_topic = dict(self._fuzz_preprocess_and_z_error(10000), **self._fuzz_yolo_box(10000))
        time.sleep(2.0)
        rospy.loginfo("fuzz: %d named giants and %s malformed messages per input topic in %.1f s", giants,
                      per_topic, time.time() - t0)
        for topic, count in per_topic.items():
            self.assertGreaterEqual(count, 10000, topic)
        self.assertEqual(self._published_since(before), {}, "something was published for a malformed message")

        self.assertEqual(self._manager_pid(), pid, "the manager was restarted")
        last = self._good_outputs()
        self.assertGreaterEqual(last["/grasp_ze/grasp_pose"], 1, "no z_error pose after the fuzz")
        self.assertGreaterEqual(last["/grasp_yolo/grasp_pose"], 1, "no yolo_box pose after the fuzz")
        with self.lock:
            p = self.outputs["/grasp_ze/grasp_pose"][-1].pose.position
        self.assertTrue(all(math.isfinite(v) for v in (p.x, p.y, p.z)))
        # Camera TF: half turn about x at (0.5, 0.2, 0.85); the box top is at z_cam 0.75.
        self.assertAlmostEqual(p.z, 0.85 - 0.75, delta=0.003)


if __name__ == "__main__":
    rospy.init_node("fuzz")
    rostest.rosrun("bag_perception", "fuzz_malformed_messages", FuzzNodelets)
