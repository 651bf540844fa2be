#!/usr/bin/env python3
"""rostest node: two simulated scenes through the real nodes, every paper strategy."""
import json
import math
import os
import threading
import unittest

import rospy
import rostest
from bag_msgs.msg import PickResult

from bag_experiment.grid import PAPER_STRATEGIES, Trial
from bag_experiment.ros_driver import TrialDriver
from bag_experiment.session import STRATEGY_NODES

# Causes the controller may name (its README); a result outside this set is a defect.
NAMED_CAUSES = {"invalid_input", "outside_workspace", "below_table", "unreachable", "singular", "collision",
                "discontinuity", "speed_limit", "no_seal", "timeout", "seal_lost", "backend_error", "busy"}
SCENES = [Trial("small", 0.0, 0.0, False, 424242), Trial("big", 90.0, 20.0, False, 434343)]


class EndToEnd(unittest.TestCase):
    def test_every_strategy_picks_through_the_nodes(self):
        published = []
        lock = threading.Lock()

        def on_result(msg):
            with lock:
                published.append(msg)

        rospy.Subscriber("/ur5/pick_result", PickResult, on_result, queue_size=20)
        driver = TrialDriver({s: STRATEGY_NODES[s] for s in PAPER_STRATEGIES}, pose_timeout=20.0)
        self.assertTrue(driver.wait_for_subscribers(90.0), "perception/detector never subscribed to the camera")
        rospy.sleep(1.0)
        latencies = {}
        for trial in SCENES:
            rows, extra = driver.run_trial(trial)
            self.assertEqual({r["strategy"] for r in rows}, set(PAPER_STRATEGIES))
            for row in rows:
                answer = extra["answers"][row["strategy"]]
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
        rospy.sleep(1.0)
        with lock:
            self.assertGreaterEqual(len(published), len(SCENES) * len(PAPER_STRATEGIES),
                                    "controller did not publish a pick_result per pick")
        report = os.path.join(os.environ.get("ROS_HOME", "/tmp"), "e2e_latency_ms.json")
        with open(report, "w") as f:
            json.dump(latencies, f, indent=2)
        print("cloud-to-pose latency (ms):", json.dumps(latencies))


if __name__ == "__main__":
    rospy.init_node("e2e_strategies")
    rostest.rosrun("bagpick_system_tests", "e2e_strategies", EndToEnd)
