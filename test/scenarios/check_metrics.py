#!/usr/bin/env python3
"""rostest node: waits for a scenario's metrics.json and asserts each metric's bounds.

Private params: ~metrics_file, ~timeout (s of wall time), ~bounds: {name: [min, max]} (either may
be null). Fails if the file does not appear, a metric is missing, or one is out of bounds.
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
        bounds = rospy.get_param("~bounds")
        self.assertTrue(bounds, "no ~bounds given")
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
        for name, (lo, hi) in sorted(bounds.items()):
            self.assertIn(name, metrics, "metric %s missing from %s" % (name, path))
            v = float(metrics[name])
            self.assertTrue(math.isfinite(v), "%s is not finite" % name)
            if lo is not None:
                self.assertGreaterEqual(v, float(lo), "%s = %.4g below %.4g" % (name, v, lo))
            if hi is not None:
                self.assertLessEqual(v, float(hi), "%s = %.4g above %.4g" % (name, v, hi))


if __name__ == "__main__":
    rospy.init_node("check_metrics")
    rostest.rosrun("passive_force_control", "check_metrics", CheckMetrics, sys.argv)
