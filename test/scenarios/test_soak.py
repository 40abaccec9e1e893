"""scripts/soak.py without ROS: the slope per simulated hour, the verdict on flat and growing
processes, the names of processes and the process tree, the argument refusals."""
import os
import subprocess
import sys
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
sys.path.insert(0, os.path.join(ROOT, "scripts"))

import soak  # noqa: E402


def run(name, rss_kb_at, fds_at, times):
    return [(t, name, rss_kb_at(t), fds_at(t), 7) for t in times]


class SoakTest(unittest.TestCase):
    def test_slope_is_per_simulated_hour(self):
        t = [0.0, 600.0, 1200.0, 1800.0]
        self.assertAlmostEqual(soak.slope_per_hour(t, [10.0, 11.0, 12.0, 13.0]), 6.0)
        self.assertAlmostEqual(soak.slope_per_hour(t, [5.0] * 4), 0.0)
        self.assertTrue(soak.slope_per_hour([1.0], [1.0]) != soak.slope_per_hour([1.0], [1.0]))
        self.assertTrue(soak.slope_per_hour([1.0, 1.0], [1.0, 2.0]) !=
                        soak.slope_per_hour([1.0, 1.0], [1.0, 2.0]))  # NaN: one time

    def test_a_flat_process_passes_and_a_leak_is_named(self):
        times = [120.0 + 60.0 * k for k in range(60)]
        samples = run("firefly1_manager", lambda t: 34000, lambda t: 37, times)
        # 10 MB per simulated hour, and one more open file every 10 minutes.
        samples += run("leaky", lambda t: 50000 + 10 * 1024 * t / 3600.0,
                       lambda t: 20 + int(t / 600.0), times)
        report, problems = soak.judge(samples, warmup=120.0, max_rss_mb_per_hour=5.0,
                                      max_fds_per_hour=1.0)
        self.assertAlmostEqual(report["firefly1_manager"]["rss_mb_per_hour"], 0.0)
        self.assertAlmostEqual(report["leaky"]["rss_mb_per_hour"], 10.0, places=6)
        self.assertGreater(report["leaky"]["fds_per_hour"], 5.0)
        self.assertEqual(len(problems), 2)
        self.assertTrue(all(p.startswith("leaky: ") for p in problems))

    def test_the_warmup_is_left_out(self):
        # Memory that grows only while starting (first 60 s) is not a leak.
        times = [10.0 * k for k in range(100)]
        samples = run("world_manager", lambda t: 20000 + (1000 * t if t < 60 else 60000),
                      lambda t: 30, times)
        _, problems = soak.judge(samples, 60.0, 5.0, 1.0)
        self.assertEqual(problems, [])
        _, problems = soak.judge(samples, 0.0, 5.0, 1.0)
        self.assertEqual(len(problems), 1)

    def test_process_names(self):
        self.assertEqual(soak.process_name(["/usr/lib/nodelet/nodelet", "manager",
                                            "__name:=firefly1_manager", "__log:=x"]),
                         "firefly1_manager")
        self.assertEqual(soak.process_name(["/usr/bin/python3", "/usr/bin/rosmaster", "--core"]),
                         "rosmaster")
        # Two vehicles' loaders of one node name are two rows (roslaunch's log file name).
        names = {soak.process_name(["/opt/ros/lib/nodelet/nodelet", "load", "X", "m",
                                    "__name:=linear_mpc",
                                    "__log:=/h/log/u/firefly%d-linear_mpc-%d.log" % (i, 9 + i)])
                 for i in (1, 2)}
        self.assertEqual(names, {"firefly1-linear_mpc", "firefly2-linear_mpc"})

    def test_children_of_a_process_tree(self):
        table = {1: 0, 10: 1, 11: 10, 12: 10, 13: 11, 20: 1}
        self.assertEqual(sorted(soak.children(10, table)), [11, 12, 13])
        self.assertEqual(soak.children(13, table), [])
        self.assertIn(os.getpid(), soak.children(os.getppid(), soak.process_table()))

    def test_recorder_queue_values_are_untrusted(self):
        self.assertEqual(soak.recorder_queue({"queued": "12", "queue_high_water": "40"}), (12, 40))
        for bad in ({"queued": "1.5", "queue_high_water": "4"}, {"queued": "x",
                    "queue_high_water": "4"}, {"queued": "-1", "queue_high_water": "4"},
                    {"queued": "3"}, {"queue_high_water": "4"}, {}, {"queued": None,
                    "queue_high_water": "4"}, {"queued": "nan", "queue_high_water": "4"}):
            self.assertIsNone(soak.recorder_queue(bad), bad)

    def test_the_repeated_transport_outlasts_the_soak_and_comes_back(self):
        import yaml
        from pfc_scenario import transport_plan
        with open(os.path.join(ROOT, "config", "scenarios", "transport.yaml")) as f:
            base = yaml.safe_load(f)["transport"]
        c = soak.repeated_transport(base, 3600.0)
        self.assertEqual(c["master"], base["master"])
        self.assertEqual(c["lift_altitude"], base["lift_altitude"])
        offsets = [tuple(leg["offset"]) for leg in c["path"]]
        self.assertEqual(offsets[0], soak.TRANSPORT_LEG)
        self.assertEqual(set(offsets), {soak.TRANSPORT_LEG, (0.0, 0.0, 0.0)})
        self.assertTrue(all(a != b for a, b in zip(offsets, offsets[1:])))  # out, back, out...
        starts = {"firefly1": (-0.6, 0.0, 1.06), "firefly2": (0.6, 0.0, 1.06)}
        schedule = transport_plan.Schedule(c, starts, 0.0)
        self.assertGreater(schedule.end, 3600.0)
        self.assertLess(schedule.end, 3600.0 + 60.0 + 2 * 10.0)
        # The master ends each pair of legs where it started them.
        self.assertAlmostEqual(schedule.profiles["firefly1"].end_time, schedule.end)

    def test_log_problems_counts_error_fatal_and_died_lines(self):
        import tempfile
        with tempfile.NamedTemporaryFile("w", suffix=".txt", delete=False) as f:
            f.write("\x1b[0m[ INFO] [1.0]: fine\n"
                    "\x1b[31m[ERROR] [2.0]: bad\n"
                    "\x1b[31m[FATAL] [3.0]: MujocoWorld STOPPED\n"
                    "REQUIRED process [world_manager-2] has died!\n"
                    "[ WARN] [4.0]: not an error\n")
        try:
            self.assertEqual(soak.log_problems(f.name), {"error": 1, "fatal": 1, "died": 1})
        finally:
            os.remove(f.name)
        self.assertEqual(soak.log_problems("/nonexistent/log.txt"),
                         {"error": 0, "fatal": 0, "died": 0})
        self.assertTrue(soak.load_average() >= 0.0)

    def test_bad_arguments_are_refused(self):
        for argv in (["--sim-seconds", "0"], ["--sim-seconds", "nan"], ["--period", "-1"],
                     ["--warmup", "4000"], ["seed=3"],
                     # A scenario that ends with its plan cannot run for --sim-seconds.
                     ["--scenario", "hover"], ["--scenario", "nonexistent"]):
            r = subprocess.run([sys.executable, os.path.join(ROOT, "scripts", "soak.py"),
                                "--out", "/nonexistent/never"] + argv,
                               capture_output=True, text=True, timeout=30)
            self.assertEqual(r.returncode, 2, argv)
            self.assertFalse(os.path.exists("/nonexistent/never"))


if __name__ == "__main__":
    unittest.main()
