"""pfc_scenario.restart: which faults are stack restarts, their targets and windows, and the
flight logs a restarted vehicle leaves (OUT/<mav>.bag, then OUT/<mav>.restartN.bag)."""
import os
import tempfile
import unittest

from pfc_scenario import restart


class RestartFaults(unittest.TestCase):
    def test_only_stack_restarts_with_the_default_target(self):
        faults = [{"name": "gust", "start": 1.0, "duration": 1.0, "target": "firefly1"},
                  {"name": "stack_restart", "start": 7.0, "duration": 2.0, "target": ""},
                  {"name": "stack_restart", "start": 12.0, "duration": 1.5,
                   "target": "firefly2"}]
        self.assertEqual(restart.restart_faults(faults, "firefly1"),
                         [("firefly1", 7.0, 9.0), ("firefly2", 12.0, 13.5)])
        self.assertEqual(restart.restart_faults(faults[:1], "firefly1"), [])

    def test_vehicle_bags_one_more_per_restart_of_that_vehicle(self):
        faults = [{"name": "stack_restart", "start": 7.0, "duration": 2.0, "target": "firefly2"}]
        self.assertEqual(restart.vehicle_bags("/o", "firefly2", faults, "firefly1"),
                         ["/o/firefly2.bag", "/o/firefly2.restart1.bag"])
        self.assertEqual(restart.vehicle_bags("/o", "firefly1", faults, "firefly1"),
                         ["/o/firefly1.bag"])

    def test_flight_logs_close_the_last_bag_and_check_the_earlier_one(self):
        faults = [{"name": "stack_restart", "start": 7.0, "duration": 2.0, "target": ""}]
        with tempfile.TemporaryDirectory() as out:
            first = os.path.join(out, "firefly1.bag")
            # The killed recorder left no closed bag: refused (its log would be incomplete).
            with self.assertRaises(RuntimeError):
                restart.flight_logs(out, ["firefly1"], faults, "firefly1")
            open(first, "w").close()
            open(first + ".active", "w").close()
            with self.assertRaises(RuntimeError):
                restart.flight_logs(out, ["firefly1"], faults, "firefly1")
            os.remove(first + ".active")
            logs, earlier = restart.flight_logs(out, ["firefly1"], faults, "firefly1")
            self.assertEqual(earlier, [first])
            self.assertIn(("/firefly1/flight_recorder/close",
                           os.path.join(out, "firefly1.restart1.bag")), logs)
            self.assertIn(("/flight_recorder/close", os.path.join(out, "world.bag")), logs)



class RebasedPlan(unittest.TestCase):
    def test_the_same_plan_from_the_restart_on_stamped_then(self):
        import rospy
        from geometry_msgs.msg import Transform, Twist
        from trajectory_msgs.msg import MultiDOFJointTrajectory, MultiDOFJointTrajectoryPoint
        msg = MultiDOFJointTrajectory()
        for t, z, vz in ((0.0, 0.0, 0.0), (2.0, 1.0, 0.5), (10.0, 1.0, 0.0)):
            p = MultiDOFJointTrajectoryPoint()
            tr = Transform()
            tr.translation.z = z
            tr.rotation.w = 1.0
            tw = Twist()
            tw.linear.z = vz
            p.transforms, p.velocities, p.accelerations = [tr], [tw], [Twist()]
            p.time_from_start = rospy.Duration.from_sec(t)
            msg.points.append(p)
        out = restart.rebased_plan(msg, 1.0)
        self.assertAlmostEqual(out.header.stamp.to_sec(), 1.0)
        self.assertEqual([p.time_from_start.to_sec() for p in out.points], [0.0, 1.0, 9.0])
        self.assertAlmostEqual(out.points[0].transforms[0].translation.z, 0.5)
        self.assertAlmostEqual(out.points[0].velocities[0].linear.z, 0.25)
        self.assertEqual(len(msg.points), 3)  # the original is left as it was
        self.assertEqual(msg.header.stamp.to_sec(), 0.0)
        # After the last point: the last point, held.
        late = restart.rebased_plan(msg, 12.0)
        self.assertEqual(len(late.points), 1)
        self.assertAlmostEqual(late.points[0].transforms[0].translation.z, 1.0)


if __name__ == "__main__":
    unittest.main()
