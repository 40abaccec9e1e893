#!/usr/bin/env python3
"""rostest node of test/sim_force_accuracy.test, sim_wall_collision.test and sim_landing.test:
waits until the scenario's driver wrote ~out_dir/metrics.json (the launch runs to its end) and
asserts the paper's goals for ~scenario (force_accuracy | wall_collision | landing)."""
import json
import math
import os
import sys
import time
import unittest

import rospy
import rostest
import yaml

OUTPUTS = {
    "force_accuracy": ("force_accuracy.csv", "force_accuracy.png"),
    "wall_collision": ("wall_collision.csv", "wall_collision.png"),
    "landing": ("landing.csv", "landing.png"),
}


def remove_old_results(out_dir, scenario):
    """A result of an earlier run must never pass for this one."""
    for name in ("metrics.json",) + OUTPUTS[scenario]:
        try:
            os.remove(os.path.join(out_dir, name))
        except FileNotFoundError:
            pass


def admittance_section(path):
    with open(path) as f:
        return yaml.safe_load(f)["admittance"]


class PaperScenario(unittest.TestCase):
    def setUp(self):
        self.scenario = rospy.get_param("~scenario")
        self.out_dir = rospy.get_param("~out_dir")
        timeout = float(rospy.get_param("~timeout", 280.0))
        path = os.path.join(self.out_dir, "metrics.json")
        deadline = time.time() + timeout
        while not os.path.exists(path) and time.time() < deadline and not rospy.is_shutdown():
            time.sleep(0.5)
        self.assertTrue(os.path.exists(path), "%s wrote no %s within %.0f s"
                        % (self.scenario, path, timeout))
        time.sleep(0.5)  # metrics.json is written last, after the CSV and the PNG
        with open(path) as f:
            self.m = json.load(f)
        print("%s metrics: %s" % (self.scenario, json.dumps(self.m, sort_keys=True)))
        for name in OUTPUTS[self.scenario]:
            self.assertGreater(os.path.getsize(os.path.join(self.out_dir, name)), 0, name)

    def need(self, *keys):
        for key in keys:
            self.assertIn(key, self.m, "metrics.json has no %s" % key)
            self.assertTrue(math.isfinite(self.m[key]), key)

    def test_goals(self):
        getattr(self, "check_" + self.scenario)()

    def check_force_accuracy(self):
        m = self.m
        self.need("rms_fx", "rms_fy", "rms_fz", "estimate_coverage", "truth_coverage",
                  "peak_true_fx_N", "peak_true_fy_N", "peak_true_fz_N")
        # The whole run was recorded and the estimate was valid throughout.
        self.assertGreaterEqual(m["estimate_coverage"], 0.95)
        self.assertGreaterEqual(m["truth_coverage"], 0.95)
        # The wire really pulled on every axis (else a small RMS would mean nothing).
        min_peak = float(rospy.get_param("~min_peak_force", 0.5))
        for axis in "xyz":
            self.assertGreaterEqual(m["peak_true_f%s_N" % axis], min_peak, axis)
        limit = float(rospy.get_param("~max_rms", 0.6))
        for axis in "xyz":
            self.assertLessEqual(m["rms_f%s" % axis], limit, "rms_f" + axis)

    def check_recording(self):
        # Truth and FSM status recorded without holes (a recorder that lagged or came late).
        self.need("max_truth_gap_s")
        self.assertLessEqual(self.m["max_truth_gap_s"], 0.05)

    def check_wall_collision(self):
        m = self.m
        self.check_recording()
        self.need("detection_latency_s", "peak_force_N", "impact_speed_mps", "safe_retreat_m",
                  "settle_error_m", "second_impact", "collision_held",
                  "estimated_force_at_detection_N")
        adm = admittance_section(rospy.get_param("~admittance_config"))
        threshold = float(adm["collision"]["force_threshold"])
        speed = float(rospy.get_param("~approach_speed", 1.2))
        # The experiment is the paper's: an impact at the approach speed, hard enough to trip
        # the FSM's threshold.
        self.assertGreater(m["impact_speed_mps"], 0.85 * speed)
        self.assertLess(m["impact_speed_mps"], 1.15 * speed)
        self.assertGreater(m["peak_force_N"], threshold)
        self.assertGreater(m["estimated_force_at_detection_N"], threshold)
        # Detected after the true onset (never before: causality) and within 50 ms (paper).
        self.assertGreaterEqual(m["detection_latency_s"], 0.0)
        self.assertLessEqual(m["detection_latency_s"], float(rospy.get_param("~max_latency", 0.05)))
        # It went to the safe position, stayed in collision mode, and never hit the wall again.
        self.assertEqual(m["second_impact"], 0.0)
        self.assertEqual(m["collision_held"], 1.0)
        self.assertLessEqual(m["settle_error_m"], float(rospy.get_param("~max_settle_error", 0.1)))
        self.assertGreater(m["safe_retreat_m"], 0.3)

    def check_landing(self):
        m = self.m
        self.check_recording()
        self.need("disengage_delay_s", "disengage_after_fbar_s", "fbar_after_touchdown_s",
                  "reference_drift_m", "stayed_idle", "max_climb_after_disengage_m",
                  "offset_after_disengage_m")
        adm = admittance_section(rospy.get_param("~admittance_config"))
        t_landing = float(adm["landing"]["duration"])
        period = 1.0 / float(adm["control_rate"])
        # The FSM: F_z above F_bar for T_landing disengages, exact to a control step and never
        # earlier (paper V-D).
        self.assertGreaterEqual(m["disengage_after_fbar_s"], t_landing - period - 1e-6)
        self.assertLessEqual(m["disengage_after_fbar_s"], t_landing + 0.1)
        # From the true touchdown (paper V-D, the scenario's goal): within T_landing + 0.1 s,
        # i.e. the estimated ground reaction has crossed F_bar within ~0.1 s of the contact.
        self.assertGreaterEqual(m["fbar_after_touchdown_s"], 0.0)
        self.assertAlmostEqual(m["disengage_delay_s"],
                               m["fbar_after_touchdown_s"] + m["disengage_after_fbar_s"],
                               delta=1e-6)
        self.assertLessEqual(m["disengage_delay_s"], t_landing + 0.1)
        self.assertEqual(m["stayed_idle"], 1.0)
        # Disengaged, the vehicle stays down: the restored offset does not lift it again.
        self.assertLessEqual(m["max_climb_after_disengage_m"], 0.05)


if __name__ == "__main__":
    rospy.init_node("check_paper_scenarios")
    remove_old_results(rospy.get_param("~out_dir"), rospy.get_param("~scenario"))
    rostest.rosrun("passive_force_control", "paper_scenario_metrics", PaperScenario, sys.argv)
