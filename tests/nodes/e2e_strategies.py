#!/usr/bin/env python3
"""rostest node: starts the rosrun session (as bag_experiment's Session expands
bagpick_session's description, on the test's master), then two simulated scenes through the
real nodes, every perception the session shares (the method files with reads: shared), each
through its method with the most seal attempts: the paper's four, and seal_aware with seal
feedback (its ranked candidates' tool poses through pick_ranked)."""
import json
import math
import os
import threading
import unittest

import numpy as np
import rospy
import rostest
from bag_msgs.msg import PickResult
from bag_sim import causes

from bag_experiment.grid import Trial
from bag_experiment.methods import experiment_methods, method_table
from bag_experiment.ros_driver import TrialDriver
from bag_experiment.session import STRATEGY_NODES, Session

# A failed pick names a cause of bag_msgs/PickCause; "unknown" (a name not listed) is a defect.
NAMED_CAUSES = set(causes.CODES) - {""}
SCENES = [Trial("small", 0.0, 0.0, False, 424242), Trial("big", 90.0, 20.0, False, 434343)]


def most_attempts_per_perception(methods):
    """The method with the most seal attempts of each perception, in report order."""
    best = {}
    for m in methods:
        if m.perception not in best or m.seal_attempts > best[m.perception].seal_attempts:
            best[m.perception] = m
    return [m for m in methods if best[m.perception] is m]


METHODS = method_table(most_attempts_per_perception([m for m in experiment_methods() if m.reads == "shared"]))
STRATEGIES = list(dict.fromkeys(perception for perception, _ in METHODS.values()))
FEEDBACK = [(perception, attempts) for perception, attempts in METHODS.values() if attempts > 1]


def rotation(q):
    w, x, y, z = q.w, q.x, q.y, q.z
    return np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
                     [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
                     [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]])


def position(p):
    return np.array([p.x, p.y, p.z])


TIME_SCALE = 25.0


class EndToEnd(unittest.TestCase):
    def setUp(self):
        self.session = Session(os.path.join(os.environ.get("ROS_HOME", "/tmp"), "e2e_strategies_logs"),
                               list(STRATEGIES), TIME_SCALE)
        self.session.start(own_master=False)

    def tearDown(self):
        self.session.stop()

    def check_ranked_pick(self, candidates, attempts, request, response):
        self.assertEqual(request["max_seal_attempts"], attempts)
        self.assertEqual([g.pose for g in request["grasps"]], [c.tool_pose for c in candidates.candidates])
        self.assertGreaterEqual(len(response.attempts), 1, response.result.detail)
        self.assertEqual([a.grasp_index for a in response.attempts], list(range(len(response.attempts))))
        for a in response.attempts:
            c = candidates.candidates[a.grasp_index]
            self.assertEqual(a.grasp_pose.header.frame_id, "base_link")
            np.testing.assert_allclose(position(a.grasp_pose.pose.position), position(c.tool_pose.position),
                                       atol=1e-9)
            tool = rotation(a.grasp_pose.pose.orientation)
            np.testing.assert_allclose(tool, rotation(c.tool_pose.orientation), atol=1e-9)
            np.testing.assert_allclose(tool[:, 2], -position(c.normal), atol=1e-5)  # +z into the surface

    def test_every_strategy_picks_through_the_nodes(self):
        published = []
        lock = threading.Lock()

        def on_result(msg):
            with lock:
                published.append(msg)

        rospy.Subscriber("/ur5/pick_result", PickResult, on_result, queue_size=20)
        driver = TrialDriver({s: STRATEGY_NODES[s] for s in STRATEGIES}, METHODS, pose_timeout=20.0)
        ranked_calls = []
        pick_ranked = driver.pick_ranked

        def record_ranked(**request):
            response = pick_ranked(**request)
            ranked_calls.append((request, response))
            return response

        driver.pick_ranked = record_ranked
        self.assertTrue(FEEDBACK, "no shared method with seal feedback among the method files")
        self.assertTrue(driver.wait_for_subscribers(90.0),
                        f"perception/detector never subscribed to the camera; dead: {self.session.dead_nodes()}")
        rospy.sleep(1.0)
        latencies = {}
        for trial in SCENES:
            calls_before = len(ranked_calls)
            rows, extra = driver.run_trial(trial)
            self.assertEqual({r["strategy"] for r in rows}, set(METHODS))
            for row in rows:
                answer = extra["answers"][METHODS[row["strategy"]][0]]
                self.assertIsNotNone(answer, f"{trial.scene_id}: no pose from {row['strategy']}")
                pose, candidates, latency = answer
                self.assertEqual(pose.header.frame_id, "base_link")
                self.assertEqual(candidates.header.frame_id, "base_link")
                # The controller is given the best candidate's tool pose as perception made it.
                self.assertEqual(pose.pose, candidates.candidates[0].tool_pose)
                q = pose.pose.orientation
                self.assertAlmostEqual(math.sqrt(q.x ** 2 + q.y ** 2 + q.z ** 2 + q.w ** 2), 1.0, places=5)
                self.assertGreater(latency, 0.0)
                latencies.setdefault(row["strategy"], []).append(latency)
                if row["success"]:
                    self.assertEqual(row["cause"], "")
                    self.assertGreater(row["cycle_time_s"], 0.0)
                else:
                    self.assertIn(row["cause"], NAMED_CAUSES, row["detail"])
            # Seal feedback: each method with several attempts handed the controller its ranked
            # candidates as their carried tool poses, tried in rank order from the first.
            self.assertEqual(len(ranked_calls), calls_before + len(FEEDBACK), f"{trial.scene_id}: pick_ranked calls")
            for (perception, attempts), (request, response) in zip(FEEDBACK, ranked_calls[calls_before:]):
                self.check_ranked_pick(extra["answers"][perception][1], attempts, request, response)
                print(f"{trial.scene_id}: seal feedback over {len(request['grasps'])} candidates, "
                      f"{len(response.attempts)} tried, success {response.result.success} {response.result.cause}")
        rospy.sleep(1.0)
        with lock:
            self.assertGreaterEqual(len(published), len(SCENES) * len(METHODS),
                                    "controller did not publish a pick_result per pick")
        report = os.path.join(os.environ.get("ROS_HOME", "/tmp"), "e2e_latency_ms.json")
        with open(report, "w") as f:
            json.dump(latencies, f, indent=2)
        print("cloud-to-pose latency (ms):", json.dumps(latencies))


if __name__ == "__main__":
    rospy.init_node("e2e_strategies")
    rostest.rosrun("bagpick_system_tests", "e2e_strategies", EndToEnd)
