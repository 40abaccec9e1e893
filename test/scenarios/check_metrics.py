#!/usr/bin/env python3
"""rostest node: waits for a scenario's metrics.json and asserts each metric's bounds.

Private params: ~metrics_file, ~timeout (s of wall time), ~at_least: {name: min},
~at_most: {name: max} (XML-RPC cannot carry None, hence two maps). Fails if the file does not
appear, a metric is missing, or one is out of bounds.
"""
import json
import math
import os
import sys
import time
import unittest

import rospy
import rostest


class CheckMetrics(unittest.TestCase):
    def test_metrics_within_bounds(self):
        path = rospy.get_param("~metrics_file")
        timeout = float(rospy.get_param("~timeout", 600.0))
        at_least = rospy.get_param("~at_least", {})
        at_most = rospy.get_param("~at_most", {})
        self.assertTrue(at_least or at_most, "no ~at_least / ~at_most bounds given")
        if os.path.exists(path):  # a previous run's file must never pass this one
            os.remove(path)
        deadline = time.monotonic() + timeout
        while not os.path.exists(path):
            self.assertLess(time.monotonic(), deadline, "%s not written within %.0f s" % (path, timeout))
            time.sleep(0.5)
        time.sleep(0.5)  # the writer closes the file right after creating it
        with open(path) as f:
            metrics = json.load(f)
        report = ", ".join("%s=%.4g" % (k, v) for k, v in sorted(metrics.items()))
        rospy.loginfo("metrics: %s", report)
        print("metrics: " + report)
        for bounds, below in ((at_least, True), (at_most, False)):
            for name, limit in sorted(bounds.items()):
                self.assertIn(name, metrics, "metric %s missing from %s" % (name, path))
                v = float(metrics[name])
                self.assertTrue(math.isfinite(v), "%s is not finite" % name)
                if below:
                    self.assertGreaterEqual(v, float(limit), "%s = %.4g < %.4g" % (name, v, limit))
                else:
                    self.assertLessEqual(v, float(limit), "%s = %.4g > %.4g" % (name, v, limit))


if __name__ == "__main__":
    rospy.init_node("check_metrics")
    rostest.rosrun("passive_force_control", "check_metrics", CheckMetrics, sys.argv)
