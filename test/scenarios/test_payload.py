"""Unit tests of pfc_scenario.payload (no ROS): the point the master holds, the object's yaw,
and refusals of poses that are not poses."""
import math
import unittest

import numpy as np

from pfc_scenario import payload


def row(xyz, yaw):
    """A pose_row of an object at xyz turned by yaw [rad] about world z."""
    q = (math.cos(yaw / 2), 0.0, 0.0, math.sin(yaw / 2))
    return list(xyz) + [0.0] + list(q)


class HeldPointTest(unittest.TestCase):
    def test_the_held_point_turns_with_the_object(self):
        # The master starts 0.6 m along +x of the object's centre; the object then turns by
        # 90 deg about z and moves 1 m along y: the held point is at (0, 1.6, 1).
        P = np.array([row((0, 0, 1), 0.0), row((0, 1, 1), math.pi / 2)])
        held, rot = payload.held_point(P, (0.6, 0.0))
        np.testing.assert_allclose(held[0], [0.6, 0.0, 1.0], atol=1e-12)
        np.testing.assert_allclose(held[1], [0.0, 1.6, 1.0], atol=1e-12)
        self.assertAlmostEqual(payload.yaw_change_deg(rot), 90.0, places=9)

    def test_a_quaternion_that_is_not_unit_is_refused_with_its_row(self):
        P = np.array([row((0, 0, 1), 0.0), row((0, 0, 1), 0.0)])
        P[1, 4:8] *= 1.05
        with self.assertRaisesRegex(ValueError, "row 1: .*not a unit quaternion"):
            payload.held_point(P, (0.6, 0.0))

    def test_a_resampled_quaternion_is_normalised(self):
        # Linear resampling between two orientations 0.02 rad apart leaves |q| = 1 - 5e-5.
        q0, q1 = np.array(row((0, 0, 1), 0.0)[4:]), np.array(row((0, 0, 1), 0.02)[4:])
        P = np.array([row((0, 0, 1), 0.0), [0, 0, 1, 0] + list((q0 + q1) / 2)])
        self.assertLess(np.linalg.norm(P[1, 4:8]), 1.0 - 1e-5)
        held, rot = payload.held_point(P, (0.6, 0.0))
        np.testing.assert_allclose(rot[1] @ rot[1].T, np.eye(3), atol=1e-12)
        self.assertAlmostEqual(payload.yaw_change_deg(rot), math.degrees(0.01), places=9)

    def test_a_start_that_is_not_finite_is_refused_and_a_gap_stays_a_gap(self):
        P = np.array([row((0, 0, 1), 0.0), row((0, 0, 1), 0.0)])
        P[0, 4] = math.nan
        with self.assertRaisesRegex(ValueError, "row 0 \\(the start\\) is not finite"):
            payload.held_point(P, (0.6, 0.0))
        P = np.array([row((0, 0, 1), 0.0), [math.nan] * 8, row((0, 0, 1), 0.0)])
        held, _ = payload.held_point(P, (0.6, 0.0))
        self.assertTrue(np.all(np.isnan(held[1])))
        np.testing.assert_allclose(held[2], [0.6, 0.0, 1.0], atol=1e-12)

    def test_pose_row_of_a_pose_message(self):
        from geometry_msgs.msg import PoseStamped
        m = PoseStamped()
        m.pose.position.x, m.pose.position.y, m.pose.position.z = 1.0, 2.0, 3.0
        a = math.radians(10)
        m.pose.orientation.w, m.pose.orientation.y = math.cos(a / 2), math.sin(a / 2)
        r = payload.pose_row(m)
        self.assertEqual(r[:3], [1.0, 2.0, 3.0])
        self.assertAlmostEqual(r[3], 10.0, places=9)
        self.assertEqual(r[4:], [math.cos(a / 2), 0.0, math.sin(a / 2), 0.0])
        held, _ = payload.held_point(np.array([r]), (1.0, 2.0))
        np.testing.assert_allclose(held[0], [1.0, 2.0, 3.0], atol=1e-12)

    def test_tilt(self):
        class Q:
            pass
        q = Q()
        a = math.radians(30)
        q.w, q.x, q.y, q.z = math.cos(a / 2), math.sin(a / 2), 0.0, 0.0
        self.assertAlmostEqual(payload.tilt_from_quaternion(q), 30.0, places=9)


if __name__ == "__main__":
    unittest.main()
