"""pfc_scenario.restart: which faults are stack restarts, their targets and windows, and the
flight logs a restarted vehicle leaves (OUT/<mav>.bag, then OUT/<mav>.restartN.bag)."""
import os
import signal
import subprocess
import sys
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

    def test_the_kill_signal_is_int_or_kill_and_named_when_refused(self):
        self.assertEqual(restart.kill_signal("INT"), signal.SIGINT)
        self.assertEqual(restart.kill_signal("KILL"), signal.SIGKILL)
        for bad in ("TERM", "int", "", "9"):
            with self.assertRaises(ValueError) as e:
                restart.kill_signal(bad)
            self.assertIn("~stack_restart_signal", str(e.exception))

    def test_a_crashed_recorders_bag_is_recovered_up_to_what_it_wrote(self):
        faults = [{"name": "stack_restart", "start": 7.0, "duration": 2.0, "target": ""}]
        with tempfile.TemporaryDirectory() as out:
            first = os.path.join(out, "firefly1.bag")
            # A recorder killed mid-write: 3000 messages written, never closed (no index).
            crash = subprocess.run([sys.executable, "-c", CRASHING_WRITER, first + ".active"],
                                   capture_output=True, text=True)
            self.assertEqual(crash.returncode, 0, crash.stderr)
            self.assertFalse(os.path.exists(first))
            # A clean stop must have closed it: refused.
            with self.assertRaises(RuntimeError):
                restart.flight_logs(out, ["firefly1"], faults, "firefly1")
            logs, earlier = restart.flight_logs(out, ["firefly1"], faults, "firefly1",
                                                crashed=True)
            self.assertEqual(earlier, [first])
            self.assertFalse(os.path.exists(first + ".active"))
            import rosbag
            with rosbag.Bag(first) as b:
                stamps = [t.to_sec() for _, _, t in b.read_messages(topics=["/firefly1/odometry"])]
            # Everything up to the last closed chunk: at most one 64 KB chunk (~90 of these
            # ~720-byte messages) lost, in order.
            self.assertGreaterEqual(len(stamps), 3000 - 100)
            self.assertLessEqual(len(stamps), 3000)
            self.assertEqual(stamps, sorted(stamps))
            # Nothing to recover: refused, not silently judged.
            os.remove(first)
            with self.assertRaises(RuntimeError):
                restart.flight_logs(out, ["firefly1"], faults, "firefly1", crashed=True)


# Writes 3000 odometry messages into argv[1] with the rosbag API (the recorder's chunk size),
# flushes the file and exits without closing the bag: what a SIGKILL leaves of an uncompressed
# bag.
CRASHING_WRITER = """
import os, sys
import rosbag, rospy
from nav_msgs.msg import Odometry
b = rosbag.Bag(sys.argv[1], "w", chunk_threshold=65536)  # config/flight_recorder.yaml's
for i in range(3000):
    m = Odometry()
    m.header.stamp = rospy.Time.from_sec(0.01 * (i + 1))
    b.write("/firefly1/odometry", m, m.header.stamp)
b._file.flush()
os._exit(0)
"""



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
