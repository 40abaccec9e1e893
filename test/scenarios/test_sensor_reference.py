"""Unit tests of pfc_scenario.sensor_reference: estimates judged against a force sensor at their
publish time (paper Table I), without ROS."""
import math
import unittest

import numpy as np

from pfc_scenario import sensor_reference as sr

# The paper's Table I (VI-B), the ceiling the force-accuracy rostest asserts.
TABLE_I = {"x": 0.43, "y": 0.49, "z": 0.57}


def pulls(t):
    """Paper-like pulls (N, world): -4 N in z, then 3 N in x, then 3 N in y, with smooth edges."""
    def bump(t0, t1):
        return 0.5 * (np.tanh((t - t0) / 0.3) - np.tanh((t - t1) / 0.3))
    return np.stack([3.0 * bump(12, 17), 3.0 * bump(21, 26), -4.0 * bump(5, 10)], axis=1)


class SensorReference(unittest.TestCase):
    def setUp(self):
        self.t = np.arange(0.0, 30.0, 0.01)
        self.level = np.tile([0.0, 0.0, 0.0, 1.0], (len(self.t), 1))  # x, y, z, w

    def judge(self, f_est, latency=0.015, t_sensor=None, f_sensor=None, q=None):
        t_sensor = self.t if t_sensor is None else t_sensor
        f_sensor = pulls(t_sensor) if f_sensor is None else f_sensor
        world = sr.sensor_in_world(t_sensor, f_sensor, self.t, self.level if q is None else q)
        stamps = self.t - latency  # the estimate describes its odometry's (older) stamp
        published = sr.publish_times(stamps, stamps, self.t)
        return sr.metrics(sr.compare(published, f_est, t_sensor, world, (2.0, 29.0)))

    def test_a_zero_estimator_fails_table_one(self):
        m = self.judge(np.zeros((len(self.t), 3)))
        for axis, ceiling in TABLE_I.items():
            self.assertGreater(m["rms_f%s_N" % axis], ceiling, axis)
            self.assertAlmostEqual(m["relative_rms_f%s" % axis], 1.0, places=9)
            self.assertAlmostEqual(m["rms_f%s_N" % axis], m["rms_signal_f%s_N" % axis], places=9)
        self.assertAlmostEqual(m["peak_fz_N"], 4.0, places=2)

    def test_the_latency_counts(self):
        # An estimate exact at its stamp (15 ms old when published) still has an error.
        stamps = self.t - 0.015
        exact = pulls(stamps)
        m = self.judge(exact)
        self.assertGreater(m["rms_fz_N"], 0.0)
        self.assertLess(m["rms_fz_N"], 0.2)
        # The same estimate with no latency is exact.
        m0 = self.judge(pulls(self.t), latency=0.0)
        for axis in "xyz":
            self.assertLess(m0["rms_f%s_N" % axis], 1e-12)

    def test_an_offset_shows_as_rms_and_mean(self):
        est = pulls(self.t) + np.array([0.0, 0.0, -1.4])
        m = self.judge(est, latency=0.0)
        self.assertAlmostEqual(m["rms_fz_N"], 1.4, places=9)
        self.assertAlmostEqual(m["mean_error_fz_N"], -1.4, places=9)
        self.assertLess(m["rms_fx_N"], 1e-12)

    def test_the_sensor_is_rotated_into_the_world(self):
        # Vehicle yawed by 90 deg: a body-x reading is a world-y force.
        yaw = math.pi / 2
        q = np.tile([0.0, 0.0, math.sin(yaw / 2), math.cos(yaw / 2)], (len(self.t), 1))
        body = np.zeros((len(self.t), 3))
        body[:, 0] = 2.0
        world = sr.sensor_in_world(self.t, body, self.t, q)
        np.testing.assert_allclose(world[:, 1], 2.0, atol=1e-12)
        np.testing.assert_allclose(world[:, 0], 0.0, atol=1e-12)

    def test_a_slower_sensor_is_held_not_interpolated(self):
        ts = np.arange(0.0, 30.0, 0.03)  # 33 Hz sensor
        c = sr.compare(self.t, np.zeros((len(self.t), 3)), ts, pulls(ts), (1.0, 2.0))
        idx = sr.latest_at(ts, c["t"])
        np.testing.assert_array_equal(c["sensor"], pulls(ts)[idx])

    def test_estimates_without_a_receipt_are_left_out(self):
        stamps = self.t.copy()
        published = sr.publish_times(stamps, stamps[::2], self.t[::2])
        self.assertTrue(np.all(np.isnan(published[1::2])))
        c = sr.compare(published, np.zeros((len(self.t), 3)), self.t, pulls(self.t), (0.0, 30.0))
        self.assertEqual(len(c["t"]), len(self.t[::2]))


if __name__ == "__main__":
    unittest.main()
