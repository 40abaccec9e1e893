"""Unit tests of pfc_scenario.fault_outcome on synthetic series (no ROS): each outcome can be
reached and can fail."""
import math
import os
import tempfile
import unittest

import numpy as np

from pfc_scenario import fault_outcome as fo

DT = 0.01
T = np.arange(0.0, 12.0, DT)
REST_Z = 0.1
HOVER = np.array([0.0, 0.0, 1.5])


def hover_run(bump=0.0, bump_end=6.0, fall_speed=None):
    """A vehicle hovering at HOVER (its reference), pushed off by `bump` m in x from 5 s to
    bump_end (then back at once), or falling at fall_speed m/s from 5 s onto the floor."""
    r = np.tile(HOVER, (len(T), 1))
    p = r.copy()
    pushed = (T >= 5.0) & (T < bump_end)
    p[pushed, 0] += bump
    if fall_speed is not None:
        falling = T >= 5.0
        p[falling, 2] = np.maximum(HOVER[2] - fall_speed * (T[falling] - 5.0), REST_Z)
    return T, p, r, REST_Z


class FaultWindow(unittest.TestCase):
    def test_window_of_timed_and_permanent_faults(self):
        self.assertIsNone(fo.fault_window([], 20.0))
        self.assertEqual(fo.fault_window([{"name": "gust", "start": 5, "duration": 1}], 20.0),
                         (5.0, 6.0))
        # A permanent fault (duration 0): recovery is judged under it, from its start.
        self.assertEqual(fo.fault_window([{"name": "rotor_efficiency", "start": 5}], 20.0),
                         (5.0, 5.0))
        self.assertEqual(fo.fault_window([{"name": "gust", "start": 5, "duration": 1},
                                          {"name": "gust", "start": 3, "duration": 10}], 8.0),
                         (3.0, 8.0))

    def test_run_faults_reads_the_yaml_and_the_launch_line(self):
        with tempfile.TemporaryDirectory() as d:
            path = os.path.join(d, "w.yaml")
            with open(path, "w") as f:
                f.write("world:\n  faults:\n    - {name: gust, start: 2, duration: 1}\n")
            faults = fo.run_faults(path, {"fault": "lcm_loss", "fault_start": "7",
                                          "fault_duration": "", "fault_target": ""})
        self.assertEqual([f["name"] for f in faults], ["gust", "lcm_loss"])
        self.assertEqual(faults[1]["start"], 7.0)
        self.assertEqual(faults[1]["duration"], 0.0)
        self.assertEqual(fo.fault_name(faults), "gust+lcm_loss")
        self.assertEqual(fo.fault_name([]), "none")


class Outcome(unittest.TestCase):
    WINDOW = (5.0, 6.0)

    def run_outcome(self, vehicles, **kw):
        return fo.outcome(self.WINDOW, 11.0, vehicles, **kw)

    def test_small_bump_recovers(self):
        m = self.run_outcome({"a": hover_run(bump=0.3)})
        self.assertEqual(m["recovered"], 1.0)
        self.assertEqual(m["vehicle_crashed"], 0.0)
        self.assertEqual(m["payload_dropped"], 0.0)
        self.assertAlmostEqual(m["max_deviation_m"], 0.3, places=6)
        self.assertAlmostEqual(m["recovery_time_s"], 0.0, places=6)

    def test_deviation_that_lasts_past_the_window_is_not_recovered(self):
        m = self.run_outcome({"a": hover_run(bump=0.3, bump_end=20.0)})
        self.assertEqual(m["recovered"], 0.0)
        self.assertTrue(math.isnan(m["recovery_time_s"]))

    def test_steady_offset_before_the_fault_is_the_baseline(self):
        t, p, r, z = hover_run(bump=0.0)
        p = p + np.array([0.0, 0.0, -0.2])  # a slave's altitude loss: its own steady offset
        m = self.run_outcome({"a": (t, p, r, z)})
        self.assertEqual(m["recovered"], 1.0)
        self.assertAlmostEqual(m["max_deviation_m"], 0.0, places=9)

    def test_one_vehicle_off_means_not_recovered(self):
        m = self.run_outcome({"a": hover_run(), "b": hover_run(bump=0.5, bump_end=20.0)})
        self.assertEqual(m["recovered"], 0.0)
        self.assertAlmostEqual(m["max_deviation_m"], 0.5, places=6)

    def test_fast_fall_to_the_floor_is_a_crash(self):
        m = self.run_outcome({"a": hover_run(fall_speed=3.0)})
        self.assertEqual(m["vehicle_crashed"], 1.0)
        self.assertEqual(m["recovered"], 0.0)

    def test_slow_descent_to_the_floor_is_no_crash(self):
        m = self.run_outcome({"a": hover_run(fall_speed=0.3)})
        self.assertEqual(m["vehicle_crashed"], 0.0)
        self.assertEqual(m["recovered"], 0.0)  # on the floor, 1.4 m below its reference

    def test_payload_falling_fast_is_dropped_slow_is_not(self):
        for speed, dropped in ((2.0, 1.0), (0.3, 0.0)):
            z = np.maximum(0.8 - speed * np.clip(T - 5.0, 0.0, None), 0.05)
            payload = (T, np.stack([np.zeros_like(T), np.zeros_like(T), z], axis=1), 0.05)
            m = self.run_outcome({"a": hover_run()}, payload=payload)
            self.assertEqual(m["payload_dropped"], dropped, speed)

    def test_payload_on_a_wire_that_stays_slack_fell_from_it(self):
        payload = (T, np.tile([0.0, 0.0, 0.8], (len(T), 1)), 0.05)
        tension = np.full((len(T), 2), 2.0)
        m = self.run_outcome({"a": hover_run()}, payload=payload, tensions=(T, tension))
        self.assertEqual(m["payload_dropped"], 0.0)
        tension[T >= 5.5, 1] = 0.0  # wire 2 broke
        m = self.run_outcome({"a": hover_run()}, payload=payload, tensions=(T, tension))
        self.assertEqual(m["payload_dropped"], 1.0)
        # Slack for a moment only (a jerk), taut again at the end: not fallen.
        tension[T >= 7.0, 1] = 2.0
        m = self.run_outcome({"a": hover_run()}, payload=payload, tensions=(T, tension))
        self.assertEqual(m["payload_dropped"], 0.0)

    def test_contact_before_the_fault_does_not_count(self):
        # A takeoff from the floor (contact at t = 0) and a landing-like touch at 2 s.
        t, p, r, z = hover_run()
        p[T < 2.0, 2] = np.maximum(1.5 - 3.0 * T[T < 2.0], REST_Z)
        m = self.run_outcome({"a": (t, p, r, z)})
        self.assertEqual(m["vehicle_crashed"], 0.0)


if __name__ == "__main__":
    unittest.main()


class LogCompleteness(unittest.TestCase):
    """Nothing lost: gaps in the truth count everywhere, gaps in the odometry outside the fault."""

    def test_complete_logs_show_one_period(self):
        m = fo.log_completeness([T, T], [T], 0.0, T[-1], (5.0, 6.0))
        self.assertAlmostEqual(m["log_truth_max_gap_s"], DT, places=9)
        self.assertAlmostEqual(m["log_odometry_max_gap_outside_fault_s"], DT, places=9)

    def test_an_odometry_gap_inside_the_window_is_expected(self):
        odom = T[(T < 5.0) | (T >= 6.0)]
        m = fo.log_completeness([T], [odom], 0.0, T[-1], (5.0, 6.0))
        self.assertAlmostEqual(m["log_odometry_max_gap_outside_fault_s"], DT, places=9)

    def test_a_gap_outside_the_window_or_in_any_truth_stream_shows(self):
        odom = T[(T < 8.0) | (T >= 8.5)]
        m = fo.log_completeness([T], [T, odom], 0.0, T[-1], (5.0, 6.0))
        self.assertAlmostEqual(m["log_odometry_max_gap_outside_fault_s"], 0.51, places=6)
        truth = T[(T < 2.0) | (T >= 2.2)]
        m = fo.log_completeness([T, truth], [T], 0.0, T[-1], (5.0, 6.0))
        self.assertAlmostEqual(m["log_truth_max_gap_s"], 0.21, places=6)

    def test_a_log_that_ends_early_shows_at_the_end(self):
        truth = T[T < 10.0]
        m = fo.log_completeness([truth], [T], 0.0, T[-1], None)
        self.assertGreater(m["log_truth_max_gap_s"], 1.9)
        for stop in (4.0, 5.0):  # the odometry stops before or at the fault and never returns
            odom = T[T < stop]
            m = fo.log_completeness([T], [odom], 0.0, T[-1], (5.0, 6.0))
            self.assertGreater(m["log_odometry_max_gap_outside_fault_s"], 5.9)

    def test_a_permanent_dropout_withholds_the_odometry_to_the_end(self):
        dropout = [{"name": "odometry_dropout", "start": 5.0, "duration": 0.0}]
        self.assertEqual(fo.state_gap_window(dropout, 12.0), (5.0, 12.0))
        for name in ("gust", "wire_break"):  # permanent, but the states keep coming
            self.assertEqual(fo.state_gap_window([{"name": name, "start": 5.0}], 12.0),
                             (5.0, 5.0))
        timed = [{"name": "lcm_loss", "start": 5.0, "duration": 1.0}]
        self.assertEqual(fo.state_gap_window(timed, 12.0), (5.0, 6.0))
        self.assertIsNone(fo.state_gap_window([], 12.0))
        odom = T[T < 5.0]
        m = fo.log_completeness([T], [odom], 0.0, T[-1], fo.state_gap_window(dropout, T[-1]))
        self.assertAlmostEqual(m["log_odometry_max_gap_outside_fault_s"], DT, places=9)

