#!/usr/bin/env python3
"""rostest node: malformed and unusable clouds give an error and no pose; the nodelets
stay up and answer the next good cloud; a missing TF never yields a pose; a bad
parameter or preset stops a nodelet with a message naming it, and the manager serves on."""
import os
import shutil
import subprocess
import tempfile
import threading
import time
import unittest
from xmlrpc.client import ServerProxy

import numpy as np
import rosgraph
import rospy
import rostest
from geometry_msgs.msg import PoseStamped
from rosgraph_msgs.msg import Log
from sensor_msgs.msg import PointCloud2, PointField
from std_msgs.msg import Header

FRAME = "camera_color_optical_frame"


def xyz_cloud(points, fields=("x", "y", "z")):
    points = np.asarray(points, dtype=np.float32).reshape(-1, 3)
    msg = PointCloud2()
    msg.header = Header(stamp=rospy.Time.now(), frame_id=FRAME)
    msg.height, msg.width = 1, len(points)
    msg.fields = [PointField(name, 4 * i, PointField.FLOAT32, 1) for i, name in enumerate(fields)]
    msg.is_bigendian, msg.is_dense = False, False
    msg.point_step, msg.row_step = 12, 12 * len(points)
    msg.data = points.tobytes()
    return msg


def table_with_box(rng, box=True):
    """A 1 m table at 0.8 m in front of the camera, and a 20x12 cm box top 5 cm above it."""
    g = np.arange(-0.4, 0.4, 0.004)
    xx, yy = np.meshgrid(g, g)
    table = np.stack([xx.ravel(), yy.ravel(), np.full(xx.size, 0.8)], axis=1)
    if box:
        inside = (np.abs(table[:, 0]) < 0.10) & (np.abs(table[:, 1]) < 0.06)
        table[inside, 2] = 0.75
    return table + rng.normal(0.0, 0.0005, table.shape)


class BadInputThenGood(unittest.TestCase):
    def setUp(self):
        self.poses, self.no_tf_poses, self.errors, self.fatal = [], [], [], []
        self.lock = threading.Lock()
        rospy.Subscriber("grasp/grasp_pose", PoseStamped, lambda m: self._add(self.poses, m))
        rospy.Subscriber("grasp_no_tf/grasp_pose", PoseStamped, lambda m: self._add(self.no_tf_poses, m))
        rospy.Subscriber("/rosout", Log, self._on_log)
        self.pub = rospy.Publisher("camera/depth/color/points", PointCloud2, queue_size=5)
        deadline = time.time() + 30.0
        while self.pub.get_num_connections() < 1 and time.time() < deadline:
            time.sleep(0.1)
        self.rng = np.random.default_rng(3)

    def _add(self, bucket, msg):
        with self.lock:
            bucket.append(msg)

    def _on_log(self, msg):
        if msg.level >= Log.ERROR:
            self._add(self.errors, msg.msg)
        if msg.level >= Log.FATAL:
            self._add(self.fatal, msg.msg)

    def _send_and_wait(self, msg, seconds=1.5):
        self.pub.publish(msg)
        time.sleep(seconds)

    def _error_mentions(self, text):
        with self.lock:
            return any(text in e for e in self.errors)

    def test_bad_then_good(self):
        nan = np.full((200, 3), np.nan)
        table_only = table_with_box(self.rng, box=False)
        volume = self.rng.uniform(-0.5, 0.5, (20000, 3)) + [0, 0, 1.0]
        no_xyz = xyz_cloud(table_only, fields=("a", "b", "c"))
        truncated = xyz_cloud(table_only)
        truncated.data = truncated.data[: len(truncated.data) // 2]
        cases = [
            ("empty_input", xyz_cloud(np.zeros((0, 3)))),
            ("no_valid_points", xyz_cloud(nan)),
            ("no_plane", xyz_cloud(volume)),
            ("no_cluster", xyz_cloud(table_only)),
            ("malformed_cloud", no_xyz),
            ("malformed_cloud", truncated),
        ]
        for cause, msg in cases:
            self._send_and_wait(msg)
            with self.lock:
                self.assertEqual(self.poses, [], f"a pose was published after a {cause} cloud")
            self.assertTrue(self._error_mentions(cause), f"no ROS error mentioning {cause}: {self.errors}")

        for _ in range(3):  # the nodelets are still alive and answer a good cloud
            self._send_and_wait(xyz_cloud(table_with_box(self.rng)), 2.0)
        with self.lock:
            self.assertGreaterEqual(len(self.poses), 1, f"no pose after a good cloud; errors: {self.errors}")
            p = self.poses[-1].pose.position
        # The camera TF is a half turn about x at (0.5, 0.2, 0.85): camera (x, y, z) is
        # base (0.5 + x, 0.2 - y, 0.85 - z). The grasp lies on the box top (z_cam 0.75).
        self.assertAlmostEqual(p.z, 0.85 - 0.75, delta=0.003)
        self.assertLess(abs(p.x - 0.5), 0.10)
        self.assertLess(abs(p.y - 0.2), 0.06)
        with self.lock:
            self.assertEqual(self.no_tf_poses, [])
        self.assertTrue(self._error_mentions("missing_tf"), f"no missing_tf error: {self.errors}")

    def test_bad_parameter_stops_nodelet_naming_it(self):
        # A parameter of the wrong type is refused too, not silently left at its default.
        # (A name each: `_name:=value` stays on the parameter server after the process.)
        for name, param, expected in (
                ("bad_grasp", "_query_radius:=-0.01", "query_radius"),
                ("bad_preset_type", "_preset:=5", "/bad_preset_type/preset must be a non-empty string"),
                ("bad_detector_type", "_use_detector:=yes", "/bad_detector_type/use_detector must be true or false"),
                ("bad_queue_type", "_sync_queue_size:=ten", "/bad_queue_type/sync_queue_size must be an integer")):
            proc = subprocess.run(
                ["rosrun", "nodelet", "nodelet", "standalone", "bag_perception/Grasp", f"__name:={name}", param],
                capture_output=True, text=True, timeout=60, env=dict(os.environ))
            self.assertNotEqual(proc.returncode, 0, param)
            self.assertIn(expected, proc.stdout + proc.stderr, param)

    def test_unknown_preset_stops_nodelet_naming_the_file(self):
        for nodelet in ("bag_perception/Grasp", "bag_perception/Preprocess"):
            proc = subprocess.run(
                ["rosrun", "nodelet", "nodelet", "standalone", nodelet, "__name:=bad_preset", "_preset:=no_such_preset"],
                capture_output=True, text=True, timeout=60, env=dict(os.environ))
            self.assertNotEqual(proc.returncode, 0, nodelet)
            self.assertIn("config/no_such_preset.yaml: cannot be read", proc.stdout + proc.stderr, nodelet)

    def test_extra_output_of_another_table_or_fusion_is_refused(self):
        proc = subprocess.run(
            ["rosrun", "nodelet", "nodelet", "standalone", "bag_perception/Preprocess", "__name:=bad_extra",
             "_extra_outputs:=[seal_aware+fusion]"],
            capture_output=True, text=True, timeout=60, env=dict(os.environ))
        self.assertNotEqual(proc.returncode, 0)
        self.assertIn("preset seal_aware+fusion fuses or fits the table or voxel grid differently",
                      proc.stdout + proc.stderr)

    def _advertised_by(self, name, *params):
        """Topics a standalone Grasp nodelet advertises under its name once it is up: its
        inputs are subscribed after every output is advertised, so their subscription
        marks the end of its start-up."""
        proc = subprocess.Popen(["rosrun", "nodelet", "nodelet", "standalone", "bag_perception/Grasp",
                                 f"__name:={name}", *params],
                                stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, env=dict(os.environ))
        master = rosgraph.Master(rospy.get_name())
        try:
            deadline = time.time() + 30.0
            while time.time() < deadline:
                published, subscribed, _ = master.getSystemState()
                inputs = {t for t, nodes in subscribed if f"/{name}" in nodes}
                if {"/preprocess/bag_cloud", "/preprocess/table"} <= inputs:
                    return {t for t, _ in published if t.startswith(f"/{name}/")}
                self.assertIsNone(proc.poll(), f"{name} exited")
                time.sleep(0.2)
            self.fail(f"{name} never subscribed its inputs (start-up not finished)")
        finally:
            proc.terminate()
            proc.wait(timeout=20)

    def _fatal_mentions(self, text, seconds=10.0):
        deadline = time.time() + seconds
        while time.time() < deadline:
            with self.lock:
                if any(text in m for m in self.fatal):
                    return True
            time.sleep(0.1)
        return False

    def _manager_peak_rss_mb(self):
        """The manager process's peak resident size (VmHWM), through its node API's getPid."""
        master = rosgraph.Master(rospy.get_name())
        pid = ServerProxy(master.lookupNode("/manager")).getPid(rospy.get_name())[2]
        with open(f"/proc/{pid}/status") as f:
            return next(int(line.split()[1]) for line in f if line.startswith("VmHWM:")) / 1024.0

    def test_bad_preset_in_the_manager_is_refused_by_name_and_the_manager_serves_on(self):
        """A fifo, /dev/zero, a duplicate key and a key that is not a name as ~preset, loaded
        into the running manager: each load is answered at once, refused with a FATAL naming
        the file and the key, nothing is advertised, the manager's peak memory stays where it
        was, and it loads a good nodelet afterwards."""
        tmp = tempfile.mkdtemp(prefix="bad_presets_")
        self.addCleanup(shutil.rmtree, tmp)
        fifo, dup, key = (os.path.join(tmp, n) for n in ("fifo.yaml", "dup.yaml", "key.yaml"))
        os.mkfifo(fifo)
        with open(dup, "w") as f:
            f.write("voxel_leaf_size: 0.005\nvoxel_leaf_size: 0.01\n")
        with open(key, "w") as f:
            f.write("{voxel_leaf_size: 0.005}: 1\n")
        cases = [("bag_perception/Grasp", "bad_fifo", fifo, f"preset {fifo}: is a fifo, not a regular file"),
                 ("bag_perception/Preprocess", "bad_zero", "/dev/zero",
                  "preset /dev/zero: is a character device, not a regular file"),
                 ("bag_perception/Preprocess", "bad_dup", dup,
                  f"preset {dup}: key 'voxel_leaf_size' given twice (line 2)"),
                 ("bag_perception/Grasp", "bad_key", key,
                  f"preset {key}: key {{voxel_leaf_size: 0.005}} is a mapping, not a parameter name (line 1)")]
        peak_before = self._manager_peak_rss_mb()
        for nodelet, name, path, reason in cases:
            start = time.time()
            proc = subprocess.run(["rosrun", "nodelet", "nodelet", "load", nodelet, "manager", f"__name:={name}",
                                   f"_preset:={path}"], capture_output=True, text=True, timeout=30,
                                  env=dict(os.environ))
            self.assertNotEqual(proc.returncode, 0, f"{name}: the load of a bad preset succeeded")
            self.assertLess(time.time() - start, 20.0, f"{name}: the load took {time.time() - start:.1f} s")
            self.assertTrue(self._fatal_mentions(f"parameter /{name}/preset: {reason}"),
                            f"no FATAL naming {reason}: {self.fatal}")
        published, _, _ = rosgraph.Master(rospy.get_name()).getSystemState()
        self.assertEqual([t for t, _ in published if t.startswith("/bad_")], [])
        self.assertLess(self._manager_peak_rss_mb() - peak_before, 20.0, "the manager's peak memory grew")
        self.assertIn("/preset_after/candidates", self._advertised_by_loaded("preset_after", "_preset:=ascc"))

    def _advertised_by_loaded(self, name, *params):
        """Topics a Grasp nodelet loaded into the test's manager advertises under its name."""
        proc = subprocess.Popen(["rosrun", "nodelet", "nodelet", "load", "bag_perception/Grasp", "manager",
                                 f"__name:={name}", *params],
                                stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, env=dict(os.environ))
        master = rosgraph.Master(rospy.get_name())
        try:
            deadline = time.time() + 30.0
            while time.time() < deadline:
                published, _, _ = master.getSystemState()
                topics = {t for t, _ in published if t.startswith(f"/{name}/")}
                if topics:
                    return topics
                self.assertIsNone(proc.poll(), f"the load of {name} ended")
                time.sleep(0.2)
            self.fail(f"{name} advertised nothing in 30 s: the manager no longer loads")
        finally:
            proc.terminate()
            proc.wait(timeout=20)

    def test_explicit_strategy_applies_over_the_preset(self):
        # seal_aware's preset advertises ~seal_terms; with ~strategy ascc over it, it does not.
        self.assertIn("/preset_sa/seal_terms", self._advertised_by("preset_sa", "_preset:=seal_aware"))
        self.assertNotIn("/preset_ascc/seal_terms",
                         self._advertised_by("preset_ascc", "_preset:=seal_aware", "_strategy:=ascc"))

if __name__ == "__main__":
    rospy.init_node("bad_input_then_good")
    rostest.rosrun("bag_perception", "bad_input_then_good", BadInputThenGood)
