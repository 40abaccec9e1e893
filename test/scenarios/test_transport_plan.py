"""The transport plan's YAML checks (trajectory_dt and the required keys) and WaypointProfile's
sampling by bisection, against the piece-by-piece definition, without ROS."""
import math
import os
import tempfile
import unittest

import numpy as np
import yaml

from pfc_scenario import transport_plan
from pfc_scenario.profile import WaypointProfile

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


def reference_sample(profile, t):
    """The linear search WaypointProfile.sample replaced."""
    pieces = profile._pieces
    if not pieces or t <= pieces[0][0]:
        return profile.start.copy()
    for t0, t1, p0, p1, _ in pieces:
        if t <= t1:
            s = (t - t0) / (t1 - t0)
            s = 0.5 - 0.5 * math.cos(math.pi * s)
            return p0 + s * (p1 - p0)
    return profile.end.copy()


class PlanConfig(unittest.TestCase):
    def load(self, **changes):
        with open(os.path.join(ROOT, "config", "scenarios", "transport.yaml")) as f:
            root = yaml.safe_load(f)
        root["transport"].update(changes)
        with tempfile.NamedTemporaryFile("w", suffix=".yaml", delete=False) as f:
            yaml.safe_dump(root, f)
        try:
            return transport_plan.load_config(f.name)
        finally:
            os.remove(f.name)

    def test_trajectory_dt_defaults_and_is_checked(self):
        self.assertNotIn("trajectory_dt", self.load())
        self.assertEqual(self.load(trajectory_dt=0.25)["trajectory_dt"], 0.25)
        for bad in (0.0, -0.1, 1.5, float("nan"), float("inf"), "fast", True, None):
            with self.assertRaisesRegex(ValueError, "trajectory_dt"):
                self.load(trajectory_dt=bad)

    def test_missing_or_impossible_keys_are_refused(self):
        with self.assertRaisesRegex(ValueError, "lift_speed"):
            self.load(lift_speed=0.0)
        with self.assertRaisesRegex(ValueError, "path"):
            self.load(path=[])


class ProfileSampling(unittest.TestCase):
    def test_bisection_equals_the_piece_by_piece_definition(self):
        segments = [{"to": [1.0, 0.0, 1.0], "speed": 0.5, "hold": 2.0},
                    {"to": [1.0, 2.0, 1.0], "speed": 0.25, "hold": 0.0},
                    {"to": [0.0, 2.0, 1.5], "speed": 1.0, "hold": 1.0}]
        p = WaypointProfile([0.0, 0.0, 1.0], segments, start_time=3.0)
        ends = [piece[1] for piece in p._pieces]
        times = list(np.linspace(0.0, p.end_time + 2.0, 997)) + ends + [3.0, p.end_time]
        for t in times:
            np.testing.assert_array_equal(p.sample(t), reference_sample(p, t), err_msg=str(t))


if __name__ == "__main__":
    unittest.main()
