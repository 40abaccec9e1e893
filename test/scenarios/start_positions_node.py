#!/usr/bin/python3
"""rostest node of test/scenarios/start_positions.test: every bad start of a scenario driver
(pfc_scenario.stack.start_positions) fails fast with a message that names the cause. The long
timeouts passed below would exceed the test's time limit: passing proves the failure was not a
timeout."""
import subprocess
import sys
import time
import unittest

import rospy
import rostest

from pfc_scenario import stack

LONG = 600.0  # s wall: longer than the test's time-limit


class StartPositions(unittest.TestCase):
    def test_a_vehicle_the_world_has(self):
        self.assertEqual(stack.start_positions(["firefly1"], world="/fake_world", timeout=LONG),
                         {"firefly1": (0.5, -1.0, 0.05)})

    def test_a_vehicle_the_world_lacks(self):
        with self.assertRaisesRegex(RuntimeError, r"no vehicle \['firefly7'\].*firefly1"):
            stack.start_positions(["firefly1", "firefly7"], world="/fake_world", timeout=LONG)

    def test_a_malformed_initial_position(self):
        with self.assertRaisesRegex(RuntimeError, "firefly2/position .* not 3 numbers"):
            stack.start_positions(["firefly2"], world="/fake_world", timeout=LONG)

    def test_a_world_loader_that_exited(self):
        loader = subprocess.Popen(["/bin/false"])
        loader.wait()
        with self.assertRaisesRegex(RuntimeError, "loader exited .*initial_state"):
            stack.start_positions(["firefly1"], world_process=loader, world="/absent_world",
                                  timeout=LONG)

    def test_no_initial_state_names_the_parameter(self):
        with self.assertRaisesRegex(RuntimeError, "no /absent_world/initial_state/vehicles"):
            stack.start_positions(["firefly1"], world="/absent_world", timeout=0.5)

    def test_a_world_that_refuses_its_configuration(self):
        loader = stack.start_world("/refusal_manager", "refusing_world")
        try:
            with self.assertRaisesRegex(RuntimeError, "refused its configuration .*mismatch"):
                stack.start_positions(["firefly1"], world_process=loader,
                                      world="/refusing_world", timeout=LONG)
        finally:
            stack.stop_world(loader)


if __name__ == "__main__":
    rospy.init_node("test_start_positions")
    # The fake world's parameters come from the launch; wait until the master serves them.
    deadline = time.monotonic() + 30.0
    while not rospy.has_param("/fake_world/initial_state/vehicles") and time.monotonic() < deadline:
        time.sleep(0.05)
    rostest.rosrun("passive_force_control", "start_positions", StartPositions, sys.argv)
