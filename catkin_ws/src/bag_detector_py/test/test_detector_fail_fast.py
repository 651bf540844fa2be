#!/usr/bin/env python3
"""rostest: the detector node refuses to start without a usable model: a missing or a
corrupt weights file ends it at once with exit code 1 and a FATAL line naming ~weights."""
import os
import subprocess
import tempfile
import unittest

import rospy
import rostest


def run_detector(weights):
    """Exit code and output of a detector_node started with these weights (60 s at most)."""
    proc = subprocess.run(
        ["rosrun", "bag_detector_py", "detector_node", "__name:=fail_fast_detector", "_weights:=" + weights],
        capture_output=True, text=True, timeout=60, env=dict(os.environ))
    return proc.returncode, proc.stdout + proc.stderr


class DetectorFailsFast(unittest.TestCase):
    def test_missing_weights_file(self):
        code, out = run_detector("/nonexistent/bag_yolo.pt")
        self.assertEqual(code, 1, out)
        self.assertIn("refusing to start, no model", out)
        self.assertIn("~weights", out)
        self.assertIn("/nonexistent/bag_yolo.pt", out)

    def test_corrupt_weights_file(self):
        with tempfile.NamedTemporaryFile(suffix=".pt") as f:
            f.write(os.urandom(4096))
            f.flush()
            code, out = run_detector(f.name)
        self.assertEqual(code, 1, out)
        self.assertIn("refusing to start, no model", out)
        self.assertIn("is corrupt or not a bag_detector_py model", out)


if __name__ == "__main__":
    rospy.init_node("test_detector_fail_fast")
    rostest.rosrun("bag_detector_py", "detector_fail_fast", DetectorFailsFast)
