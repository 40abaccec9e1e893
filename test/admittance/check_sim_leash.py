#!/usr/bin/python3
"""rostest node for test/sim_leash.test: waits for the leash scenario's metrics.json and asserts
the thresholds of issue 6 (paper VI-D)."""
import json
import os
import time
import unittest

import rospy
import rostest


class SimLeash(unittest.TestCase):
    def test_metrics(self):
        out_dir = rospy.get_param("~out_dir")
        timeout = float(rospy.get_param("~timeout", 1500.0))
        path = os.path.join(out_dir, "metrics.json")
        started = time.time()
        deadline = time.monotonic() + timeout

        def fresh():  # written by this run, not left over from an earlier one
            return os.path.exists(path) and os.path.getmtime(path) >= started - 1.0

        while not fresh() and time.monotonic() < deadline and not rospy.is_shutdown():
            time.sleep(0.5)
        self.assertTrue(fresh(), "no new %s after %.0f s" % (path, timeout))
        time.sleep(0.5)  # written in one go; let the writer close it
        with open(path) as f:
            m = json.load(f)
        print("leash metrics: " + ", ".join("%s=%.4g" % kv for kv in sorted(m.items())))
        self.assertEqual(m["engaged_at_drag_start"], 1.0, "admittance not engaged when the drag began")
        self.assertLessEqual(m["follow_rms_m"], 0.15)
        self.assertLessEqual(m["displacement_error_m"], 0.2)
        self.assertLessEqual(m["drift_after_release_m"], 0.05)
        # The vehicle was really dragged (not a scenario where nothing happened).
        self.assertGreater(m["vehicle_displacement_x_m"], 1.5)
        self.assertGreater(m["vehicle_displacement_y_m"], 0.7)
        for name in ("leash.csv", "leash.png"):
            self.assertTrue(os.path.getsize(os.path.join(out_dir, name)) > 0, name)


if __name__ == "__main__":
    rospy.init_node("check_sim_leash")
    rostest.rosrun("passive_force_control", "sim_leash", SimLeash)
