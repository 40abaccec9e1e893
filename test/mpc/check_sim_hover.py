#!/usr/bin/python3
"""rostest node for test/sim_hover_*.test: waits until sim_hover writes metrics.json and checks
the closed-loop goals of the linear MPC (issue thresholds; ~estimator selects the hover one)."""
import json
import math
import os
import sys
import time
import unittest

import rospy
import rostest


def remove_old_results(out_dir):
    """A result of an earlier run must never pass for this one."""
    for name in ("metrics.json", "sim_hover.csv", "sim_hover.png"):
        try:
            os.remove(os.path.join(out_dir, name))
        except FileNotFoundError:
            pass


class SimHoverMetrics(unittest.TestCase):
    def setUp(self):
        out_dir = rospy.get_param("~out_dir")
        timeout = rospy.get_param("~timeout", 600.0)
        path = os.path.join(out_dir, "metrics.json")
        stall = rospy.get_param("~stall_timeout", 90.0)
        deadline = time.time() + timeout
        last_clock, last_change = None, time.time()
        while not os.path.exists(path) and time.time() < deadline and not rospy.is_shutdown():
            time.sleep(0.5)
            # A world that stopped (or never started) ends the wait early.
            clock = rospy.Time.now()
            if clock != last_clock:
                last_clock, last_change = clock, time.time()
            self.assertLess(time.time() - last_change, stall,
                            "sim time stood still for %.0f s (world stopped?)" % stall)
        self.assertTrue(os.path.exists(path), "sim_hover wrote no %s within %.0f s" % (path, timeout))
        with open(path) as f:
            self.m = json.load(f)
        self.estimator = rospy.get_param("~estimator")
        for name in ("sim_hover.csv", "sim_hover.png"):
            self.assertTrue(os.path.getsize(os.path.join(out_dir, name)) > 0, name)

    def test_goals(self):
        m = self.m
        print("sim_hover metrics (%s): %s" % (self.estimator, json.dumps(m, sort_keys=True)))
        for key in ("hover_pos_rms_m", "step_settle_s", "step_overshoot_frac",
                    "pull_steady_error_m", "real_time_factor"):
            self.assertIn(key, m)
            self.assertTrue(math.isfinite(m[key]), key)
        # Hover on ground truth. With vi the estimate's random-walk offset (which grows with the
        # world's age when the scenario starts, not with anything the MPC does) is removed;
        # its noise stays in. hover_pos_rms_m keeps the raw figure in metrics.json.
        if self.estimator == "mocap":
            self.assertLessEqual(m["hover_pos_rms_m"], 0.02)
        else:
            self.assertLessEqual(m["hover_pos_rms_debiased_m"], 0.05)
        # Step and pull judge the controller: with mocap on ground truth (the estimate is
        # mm-exact); with vi on the estimate the controller flies on, because the vi stand-in's
        # position drift (a random walk of cm over the run) is no tracking error of the MPC.
        suffix = "" if self.estimator == "mocap" else "_est"
        self.assertLessEqual(m["step_settle" + suffix + "_s"], 3.0)
        self.assertLessEqual(m["step_overshoot" + suffix + "_frac"], 0.10)
        self.assertLessEqual(m["pull_steady_error" + suffix + "_m"], 0.02)
        # The pull really happened (the world's force actor, seen in ground truth).
        self.assertGreater(m["pull_true_horizontal_force_N"], 1.8)
        self.assertGreater(m["real_time_factor"], 0.0)


if __name__ == "__main__":
    rospy.init_node("check_sim_hover")
    remove_old_results(rospy.get_param("~out_dir"))
    rostest.rosrun("passive_force_control", "sim_hover_metrics", SimHoverMetrics, sys.argv)
