#!/usr/bin/env python3
"""rostest: controller_node on the sim backend with the fake oracle."""
import math
import os
import threading
import time
import unittest

import rospkg
import rospy
import rostest
import yaml
import tf2_ros
from geometry_msgs.msg import TransformStamped
from bag_msgs.msg import PickCause, PickResult
from bag_msgs.srv import Pick, PickRequest, PickRanked, PickRankedRequest, ReleaseVacuum
from geometry_msgs.msg import PointStamped, PoseStamped
from sensor_msgs.msg import JointState
from std_msgs.msg import Bool, Int32

ORACLE_TIMEOUT = 3.0  # the node's ~oracle_timeout in controller_sim.test


def config_home():
    """pick.home_joints of the controller's config (where every pick ends)."""
    path = os.path.join(rospkg.RosPack().get_path("ur5_suction_control"), "config", "controller.yaml")
    with open(path) as f:
        return [float(v) for v in yaml.safe_load(f)["pick"]["home_joints"]]


HOME = config_home()


def pose(frame, x, y, z, q=(1.0, 0.0, 0.0, 0.0)):
    p = PoseStamped()
    p.header.frame_id = frame
    p.pose.position.x, p.pose.position.y, p.pose.position.z = x, y, z
    p.pose.orientation.x, p.pose.orientation.y, p.pose.orientation.z, p.pose.orientation.w = q
    return p


def seg_dist(p, a, b):
    ab = [b[i] - a[i] for i in range(3)]
    ap = [p[i] - a[i] for i in range(3)]
    L = sum(v * v for v in ab)
    t = 0.0 if L < 1e-18 else max(0.0, min(1.0, sum(ab[i] * ap[i] for i in range(3)) / L))
    return math.sqrt(sum((a[i] + t * ab[i] - p[i]) ** 2 for i in range(3)))


class ControllerSimTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("test_controller_sim")
        # table_frame = base_link shifted +0.1 m in x (Debian has no static_transform_publisher binary).
        cls.static_tf = tf2_ros.StaticTransformBroadcaster()
        t = TransformStamped()
        t.header.stamp = rospy.Time.now()
        t.header.frame_id, t.child_frame_id = "base_link", "table_frame"
        t.transform.translation.x = 0.1
        t.transform.rotation.w = 1.0
        cls.static_tf.sendTransform(t)
        cls.lock = threading.Lock()
        cls.tcp, cls.js, cls.results = [], [], []
        rospy.Subscriber("tcp_pose", PoseStamped, cls.on_tcp, queue_size=1000)
        rospy.Subscriber("joint_states", JointState, cls.on_js, queue_size=1000)
        rospy.Subscriber("pick_result", PickResult, cls.on_result, queue_size=10)
        cls.grasp_pub = rospy.Publisher("grasp_pose", PoseStamped, queue_size=10)
        cls.oracle_calls = []
        rospy.Subscriber("fake_oracle/calls", PointStamped, cls.on_oracle_call, queue_size=100)
        cls.carry_samples = []
        rospy.Subscriber("fake_oracle/carry_samples", Int32, cls.on_carry_samples, queue_size=100)
        cls.suction = []
        rospy.Subscriber("suction_command", Bool, cls.on_suction, queue_size=100)
        rospy.wait_for_service("check_grasp", timeout=30.0)
        rospy.wait_for_service("pick", timeout=30.0)
        cls.pick = rospy.ServiceProxy("pick", Pick)
        rospy.wait_for_service("pick_ranked", timeout=30.0)
        cls.pick_ranked = rospy.ServiceProxy("pick_ranked", PickRanked)
        time.sleep(1.0)

    @classmethod
    def on_tcp(cls, m):
        with cls.lock:
            cls.tcp.append((m.pose.position.x, m.pose.position.y, m.pose.position.z))

    @classmethod
    def on_oracle_call(cls, m):
        with cls.lock:
            cls.oracle_calls.append((m.point.x, m.point.y, m.point.z))

    @classmethod
    def on_carry_samples(cls, m):
        with cls.lock:
            cls.carry_samples.append(m.data)

    @classmethod
    def on_suction(cls, m):
        with cls.lock:
            cls.suction.append(m.data)

    @classmethod
    def on_js(cls, m):
        with cls.lock:
            cls.js.append(list(m.position))

    @classmethod
    def on_result(cls, m):
        with cls.lock:
            cls.results.append(m)

    def run_pick(self, grasp, fallbacks=(), bag_mass=0.0):
        time.sleep(0.2)
        with self.lock:
            self.tcp, self.js = [], []
            type(self).tcp, type(self).js = self.tcp, self.js
        req = PickRequest(grasp=grasp, fallbacks=list(fallbacks), bag_mass=bag_mass)
        res = self.pick(req).result
        time.sleep(0.3)
        with self.lock:
            return res, list(type(self).tcp), list(type(self).js)

    def test_a_success_in_another_frame(self):
        # table_frame = base_link shifted by +0.1 m in x (static TF sent in setUpClass).
        res, tcp, js = self.run_pick(pose("table_frame", 0.40, 0.05, 0.05))
        self.assertTrue(res.success, res.cause + ": " + res.detail)
        self.assertEqual(res.cause, "")
        self.assertEqual(res.grasp_pose.header.frame_id, "base_link")
        self.assertAlmostEqual(res.grasp_pose.pose.position.x, 0.50, places=6)
        self.assertGreater(res.cycle_time, 3.0)
        grasp, pushed = (0.50, 0.05, 0.05), (0.50, 0.05, 0.04)
        # The TCP went through the grasp point and rested 1 cm past it (vacuum on).
        self.assertLess(min(seg_dist(grasp, tcp[i], tcp[i + 1]) for i in range(len(tcp) - 1)), 1e-3)
        self.assertLess(min(math.dist(pushed, p) for p in tcp), 1e-3)
        self.assertLess(max(abs(a - b) for a, b in zip(js[-1], HOME)), 1e-6)
        # no bag_mass given: the carry was checked for the heaviest bag, and the result says so
        self.assertTrue(res.bag_mass_worst_case)
        self.assertAlmostEqual(res.bag_mass_used, 1.1)
        self.assertGreater(res.carry_speed_scale, 0.0)
        self.assertGreaterEqual(res.hold_margin, 0.0)

    def test_ab_carry_fields_and_the_carry_sent_to_the_oracle(self):
        with self.lock:
            type(self).carry_samples = []
        res, _, _ = self.run_pick(pose("base_link", 0.50, 0.05, 0.05), bag_mass=0.4)
        self.assertTrue(res.success, res.detail)
        self.assertEqual((res.bag_mass_worst_case, res.carry_speed_scale), (False, 1.0))
        self.assertAlmostEqual(res.bag_mass_used, 0.4)
        self.assertGreater(res.hold_margin, 0.5)
        with self.lock:
            sent = list(type(self).carry_samples)
        self.assertEqual(len(sent), 1)
        self.assertGreater(sent[0], 100)  # lift + place at 8 ms, the same number of each field
        # an estimate heavier than any bag of the cell: carried for hold.max_bag_mass, said so
        # (a bag no carry speed holds is refused before any motion: test_carry_hold)
        res, _, _ = self.run_pick(pose("base_link", 0.50, 0.05, 0.05), bag_mass=5.0)
        self.assertTrue(res.success, res.detail)
        self.assertTrue(res.bag_mass_worst_case)
        self.assertAlmostEqual(res.bag_mass_used, 1.1)

    def test_b_no_seal(self):
        res, _, js = self.run_pick(pose("base_link", 0.50, 0.25, 0.05))
        self.assertFalse(res.success)
        self.assertEqual(res.cause, "no_seal", res.detail)
        self.assertIn("edge", res.detail)
        # The oracle's physical cause as typed fields beside the controller's.
        self.assertEqual((res.cause_code, res.oracle_cause, res.oracle_cause_code),
                         (PickCause.NO_SEAL, "edge", PickCause.EDGE))

    def test_c_unreachable_and_below_table_refused_without_motion(self):
        for g, cause in ((pose("base_link", 0.88, 0.0, 0.05), "unreachable"),
                         (pose("base_link", 0.50, 0.0, -0.02), "below_table")):
            res, _, js = self.run_pick(g)
            self.assertFalse(res.success)
            self.assertEqual(res.cause, cause, res.detail)
            self.assertGreater(len(js), 0)
            for q in js:
                self.assertLess(max(abs(a - b) for a, b in zip(q, js[0])), 1e-12)

    def test_d_bad_input_keeps_node_alive(self):
        with self.lock:
            n0 = len(type(self).results)
        bad = pose("base_link", 0.5, 0.0, 0.05, q=(0.0, 0.0, 0.0, 0.0))
        self.grasp_pub.publish(bad)
        nan = pose("base_link", float("nan"), 0.0, 0.05)
        self.grasp_pub.publish(nan)
        time.sleep(1.0)
        with self.lock:
            self.assertEqual(len(type(self).results), n0)  # no output for bad input
        res, _, _ = self.run_pick(pose("no_such_frame", 0.5, 0.0, 0.05))
        self.assertEqual(res.cause, "invalid_input")
        # Still serving: a good pick through the topic interface publishes a result.
        self.grasp_pub.publish(pose("base_link", 0.45, 0.0, 0.06))
        deadline = time.time() + 20.0
        while time.time() < deadline:
            with self.lock:
                if len(type(self).results) > n0:
                    break
            time.sleep(0.05)
        with self.lock:
            self.assertGreater(len(type(self).results), n0)
            self.assertTrue(type(self).results[-1].success, type(self).results[-1].detail)

    def test_e_seal_lost_in_transport_stops_the_arm(self):
        res, tcp, js = self.run_pick(pose("base_link", 0.50, -0.20, 0.05))
        self.assertFalse(res.success)
        self.assertEqual(res.cause, "seal_lost", res.detail)
        self.assertEqual((res.cause_code, res.oracle_cause_code), (PickCause.SEAL_LOST, PickCause.MELTING))
        time.sleep(0.5)
        with self.lock:
            later = list(type(self).js)[-10:]
        for q in later:  # stopped and staying there, not at home
            self.assertLess(max(abs(a - b) for a, b in zip(q, later[0])), 1e-12)
        self.assertGreater(max(abs(a - b) for a, b in zip(later[-1], HOME)), 0.05)
        self.assertGreater(tcp[-1][2], 0.06)  # lifted off the table before stopping

    def ranked(self, grasps, max_seal_attempts):
        time.sleep(0.2)
        with self.lock:
            del type(self).oracle_calls[:]
            type(self).js = []
        res = self.pick_ranked(PickRankedRequest(grasps=grasps, max_seal_attempts=max_seal_attempts))
        time.sleep(0.5)
        with self.lock:
            return res, list(type(self).oracle_calls), list(type(self).js)

    def test_f_seal_feedback_retries_the_next_candidate(self):
        # The first candidate's seal fails in the oracle (edge), the second seals.
        first, second = pose("base_link", 0.50, 0.25, 0.05), pose("base_link", 0.50, 0.05, 0.05)
        res, calls, js = self.ranked([first, second], 3)
        self.assertTrue(res.result.success, res.result.cause + ": " + res.result.detail)
        self.assertEqual(res.result.attempts, 2)
        self.assertAlmostEqual(res.result.grasp_pose.pose.position.y, 0.05, places=6)
        self.assertIn("after 1 failed seal", res.result.detail)
        # Both attempts recorded, in order, with the oracle's reason on the first.
        self.assertEqual(len(res.attempts), 2)
        a0, a1 = res.attempts
        self.assertEqual((a0.grasp_index, a0.step, a0.cause, a0.contact), (0, "seal", "no_seal", True))
        self.assertIn("edge", a0.detail)
        self.assertEqual((a0.cause_code, a0.oracle_cause, a0.oracle_cause_code),
                         (PickCause.NO_SEAL, "edge", PickCause.EDGE))
        self.assertEqual((a1.cause_code, a1.oracle_cause, res.result.cause_code), (PickCause.NONE, "", PickCause.NONE))
        self.assertLess(a0.vacuum_pressure, 5000.0)
        self.assertEqual((a1.grasp_index, a1.step, a1.cause, a1.contact), (1, "", "", True))
        self.assertGreater(a1.vacuum_pressure, 30000.0)
        self.assertLessEqual(a0.end_time, a1.start_time + 1e-9)
        self.assertAlmostEqual(a1.end_time, res.result.cycle_time, places=6)
        self.assertEqual(a0.grasp_pose.header.frame_id, "base_link")
        # The oracle was asked twice: at the first grasp, then at the second.
        self.assertEqual(len(calls), 2)
        self.assertAlmostEqual(calls[0][1], 0.25, places=6)
        self.assertAlmostEqual(calls[1][1], 0.05, places=6)
        self.assertLess(max(abs(a - b) for a, b in zip(js[-1], HOME)), 1e-6)

    def test_g_seal_feedback_respects_the_attempt_limit(self):
        first, second = pose("base_link", 0.50, 0.25, 0.05), pose("base_link", 0.50, 0.05, 0.05)
        res, calls, _ = self.ranked([first, second], 1)
        self.assertFalse(res.result.success)
        self.assertEqual(res.result.cause, "no_seal", res.result.detail)
        self.assertEqual(len(res.attempts), 1)
        self.assertEqual(len(calls), 1)
        # 0 = the node's ~max_seal_attempts (default 1, no retry: the pick service's behaviour).
        res, calls, _ = self.ranked([first, second], 0)
        self.assertEqual(res.result.cause, "no_seal", res.result.detail)
        self.assertEqual(len(calls), 1)
        # Bad limit: refused without motion.
        res, calls, _ = self.ranked([first, second], -1)
        self.assertEqual(res.result.cause, "invalid_input")
        self.assertEqual(len(calls), 0)


    def call_within(self, call, seconds):
        """The service's answer, or a failure naming the deadline (never a hung test)."""
        out = []
        worker = threading.Thread(target=lambda: out.append(call()), daemon=True)
        worker.start()
        worker.join(seconds)
        self.assertFalse(worker.is_alive(), "no answer within %.1f s" % seconds)
        return out[0]

    def test_h_oracle_that_never_answers_frees_the_controller(self):
        # The fake oracle never answers a cup centre above z = 0.09 m.
        time.sleep(0.2)
        with self.lock:
            del type(self).suction[:]
        t0 = time.monotonic()
        res = self.call_within(lambda: self.pick(PickRequest(grasp=pose("base_link", 0.50, 0.0, 0.10))).result,
                               ORACLE_TIMEOUT + 20.0)
        elapsed = time.monotonic() - t0
        self.assertEqual((res.cause, res.cause_code), ("oracle_timeout", PickCause.ORACLE_TIMEOUT), res.detail)
        self.assertIn("step=vacuum_on", res.detail)
        self.assertGreaterEqual(elapsed, ORACLE_TIMEOUT)
        self.assertLess(elapsed, ORACLE_TIMEOUT + 5.0)  # the sim motions take < 1 s of wall time
        time.sleep(0.3)
        with self.lock:
            suction = list(type(self).suction)
        self.assertEqual(suction[-1:], [False])
        # The controller is free: the next pick is not "busy" and succeeds.
        res = self.call_within(lambda: self.pick(PickRequest(grasp=pose("base_link", 0.50, 0.05, 0.05))).result, 30.0)
        self.assertTrue(res.success, res.cause + ": " + res.detail)
        with self.lock:
            self.assertEqual(type(self).suction[-1], False)


    def test_i_release_vacuum_switches_it_off(self):
        rospy.wait_for_service("release_vacuum", timeout=10.0)
        with self.lock:
            n0 = len(type(self).suction)
        res = self.call_within(lambda: rospy.ServiceProxy("release_vacuum", ReleaseVacuum)(), 10.0)
        self.assertEqual((res.success, res.cause), (True, ""), res.detail)
        time.sleep(0.3)
        with self.lock:
            self.assertEqual(type(self).suction[n0:], [False])  # the command sent, published once


if __name__ == "__main__":
    rostest.rosrun("ur5_suction_control", "test_controller_sim", ControllerSimTest)
