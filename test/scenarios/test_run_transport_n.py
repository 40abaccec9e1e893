"""scripts/run_transport_n.py without ROS: the isolation rule, argument refusals, the scene it
writes for N and the payload."""
import contextlib
import io
import os
import tempfile
import unittest

import yaml

import run_transport_n as launcher

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


class FakeMaster:
    def __init__(self, name, nodes=(), topics=(), services=()):
        self.name = name
        self._graph = (set(nodes), set(topics), set(services))

    def graph(self):
        return self._graph


def vehicle(name, extra_topics=(), extra_nodes=()):
    return FakeMaster(name, nodes=["/rosout", "/%s/%s_manager" % (name, name)] + list(extra_nodes),
                      topics=["/clock", "/rosout", "/%s/odometry" % name] + list(extra_topics),
                      services=["/%s/flight_recorder/close" % name])


class Isolation(unittest.TestCase):
    def test_isolated_masters_pass(self):
        world = FakeMaster("world", nodes=["/mujoco_world"],
                           topics=["/clock", "/ground_truth/firefly1/odometry",
                                   "/ground_truth/firefly2/odometry"])
        self.assertEqual(launcher.isolation_violations(
            world, [vehicle("firefly1"), vehicle("firefly2"), vehicle("firefly3")]), [])

    def test_another_vehicles_topic_node_or_the_world_is_a_violation(self):
        world = FakeMaster("world")
        v = launcher.isolation_violations(world, [
            vehicle("firefly1", extra_topics=["/firefly2/desired_trajectory"]),
            vehicle("firefly2", extra_nodes=["/firefly3/transport_n_participant"]),
            vehicle("firefly3", extra_topics=["/ground_truth/payload/pose"])])
        self.assertEqual(v, ["firefly1 master knows topic /firefly2/desired_trajectory",
                             "firefly2 master knows node /firefly3/transport_n_participant",
                             "firefly3 master knows topic /ground_truth/payload/pose"])

    def test_a_vehicle_name_that_only_shares_a_prefix_is_not_another_vehicle(self):
        self.assertEqual(launcher.isolation_violations(
            FakeMaster("world"), [vehicle("firefly1", extra_topics=["/firefly12_tools/x"]),
                                  vehicle("firefly2")]), [])

    def test_the_world_master_must_not_know_a_vehicle_namespace(self):
        world = FakeMaster("world", topics=["/firefly2/odometry", "/ground_truth/firefly2/odometry"])
        self.assertEqual(launcher.isolation_violations(world, [vehicle("firefly1"),
                                                               vehicle("firefly2")]),
                         ["world master knows topic /firefly2/odometry"])


class _Stub:
    """A master's processes: one that ends on SIGINT, one that ignores it (needs SIGKILL)."""

    def __init__(self):
        import subprocess
        self.procs = [
            subprocess.Popen(["sleep", "60"], start_new_session=True),
            subprocess.Popen(["bash", "-c", "trap '' INT; sleep 60 & wait"],
                             start_new_session=True)]

    def processes(self):
        return self.procs


class Teardown(unittest.TestCase):
    def test_every_master_is_stopped_even_when_a_sigterm_comes_during_the_teardown(self):
        import signal
        import threading
        masters = [_Stub(), _Stub(), _Stub()]
        got = []

        def handler(*_):
            got.append("term")

        previous = signal.signal(signal.SIGTERM, handler)
        try:
            # rostest's roslaunch sends SIGTERM 15 s after its SIGINT: here during the grace.
            threading.Timer(0.3, lambda: os.kill(os.getpid(), signal.SIGTERM)).start()
            launcher.stop_all(masters, grace=1.0)
            self.assertEqual(got, [], "the SIGTERM reached the handler during the teardown")
            for m in masters:
                for p in m.procs:
                    self.assertIsNotNone(p.poll(), "a process outlived the teardown")
            # The handler is back afterwards.
            self.assertIs(signal.getsignal(signal.SIGTERM), handler)
        finally:
            signal.signal(signal.SIGTERM, previous)


class Arguments(unittest.TestCase):
    def test_n_outside_the_range_and_a_bad_payload_are_refused(self):
        for n in ("2", "7", "0"):
            self.assertEqual(launcher.main(["--n", n]), 2, n)
        self.assertEqual(launcher.main(["--payload", "-1"]), 2)
        self.assertEqual(launcher.main(["--payload", "0"]), 2)

    def test_a_missing_or_foreign_scene_or_scenario_is_refused_before_any_master(self):
        with tempfile.TemporaryDirectory() as out:
            missing = os.path.join(out, "nope.yaml")
            foreign = os.path.join(out, "hover.yaml")
            with open(foreign, "w") as f:
                f.write("world:\n  vehicles: []\n")
            lacking = os.path.join(out, "lacking.yaml")
            with open(lacking, "w") as f:
                f.write("world:\n  transport_n: {vehicle_count: 4}\n")
            for path, words in ((missing, "no such file"), (foreign, "world.transport_n"),
                                (lacking, "wire_length")):
                a = launcher.parse_args(["--scene-config", path, "--out-dir", out])
                with self.assertRaisesRegex(ValueError, words):
                    launcher.write_scene(a, ROOT)
                err = io.StringIO()
                with contextlib.redirect_stderr(err):
                    code = launcher.main(["--scene-config", path, "--out-dir", out])
                self.assertEqual(code, 2, path)
                self.assertIn(words, err.getvalue())
                self.assertFalse(os.path.isdir(os.path.join(out, "ros")), "a master started")
            err = io.StringIO()
            with contextlib.redirect_stderr(err):
                code = launcher.main(["--scenario-config", missing, "--out-dir", out])
            self.assertEqual(code, 2)
            self.assertIn("--scenario-config", err.getvalue())

    def test_roslaunch_arguments_are_ignored(self):
        a = launcher.parse_args(["--n", "5", "__name:=x", "__log:=/tmp/y.log", "--mismatch", ""])
        self.assertEqual(a.n, 5)
        self.assertEqual(a.mismatch, "")
        self.assertEqual(a.require_completed, "false")

    def test_scene_gets_n_and_payload_with_absolute_paths(self):
        with tempfile.TemporaryDirectory() as out:
            a = launcher.parse_args(["--n", "6", "--payload", "2.5", "--out-dir", out])
            path = launcher.write_scene(a, ROOT)
            with open(path) as f:
                w = yaml.safe_load(f)["world"]
        self.assertEqual(w["transport_n"]["vehicle_count"], 6)
        self.assertEqual(w["transport_n"]["payload_mass"], 2.5)
        self.assertEqual(w["transport_n"]["shape"], "plate")
        self.assertTrue(os.path.isabs(w["models_directory"]))
        self.assertTrue(os.path.isfile(w["firefly_parameters"]))
        # The default scene's nylon: one spring per generated wire, the two-vehicle transport's
        # 1963 N/m and 3.1 N s/m at 1 m.
        self.assertEqual([e["name"] for e in w["wires"]], ["wire%d" % i for i in range(1, 7)])
        self.assertAlmostEqual(w["wires"][0]["stiffness"], 1963.0)
        self.assertAlmostEqual(w["wires"][0]["damping"], 3.12, places=2)
        self.assertEqual(w["mismatch"]["mass"], 0.045)  # the imperfect world, like every scene

    def test_wire_material_scales_with_length_and_bad_material_is_refused(self):
        springs = launcher.wire_springs(
            {"axial_stiffness": 1963.0, "loss_factor": 0.05, "frequency": 5.0}, 1.3, 3, "s.yaml")
        self.assertEqual(len(springs), 3)
        self.assertAlmostEqual(springs[2]["stiffness"], 1510.0, places=0)  # docs/sim.md
        self.assertAlmostEqual(springs[2]["damping"], 2.4, places=1)
        good = {"axial_stiffness": 1963.0, "loss_factor": 0.05, "frequency": 5.0}
        for key, bad in (("axial_stiffness", -1.0), ("loss_factor", 0.0),
                         ("frequency", float("nan")), ("axial_stiffness", "stiff"),
                         ("loss_factor", True)):
            with self.assertRaisesRegex(ValueError, "wire_material.%s" % key):
                launcher.wire_springs(dict(good, **{key: bad}), 1.0, 4, "s.yaml")
        with self.assertRaisesRegex(ValueError, "unknown keys \\['modulus'\\]"):
            launcher.wire_springs(dict(good, modulus=2.5e9), 1.0, 4, "s.yaml")
        with self.assertRaisesRegex(ValueError, "must map"):
            launcher.wire_springs([1963.0], 1.0, 4, "s.yaml")


if __name__ == "__main__":
    unittest.main()


class CoreRestart(unittest.TestCase):
    """A roscore that exits at start-up (its free port taken meanwhile) is started again on
    another port; a port given by --ports is not changed."""

    class Flaky:
        def __init__(self, failures):
            self.failures, self.ports, self.starts = failures, [11000], 0

        def wait_core(self):
            if self.failures:
                self.failures -= 1
                raise RuntimeError("roscore on port %d exited (1)" % self.ports[-1])

        def use_port(self, port):
            self.ports.append(port)

        def start_core(self):
            self.starts += 1

        def processes(self):
            return []

    def test_a_roscore_that_exits_is_started_again_on_another_port(self):
        m = self.Flaky(failures=2)
        with contextlib.redirect_stdout(io.StringIO()) as out:
            launcher.start_master(m, retry=True)
        self.assertEqual((len(m.ports), m.starts), (3, 2))
        self.assertIn("attempt 2 of 3", out.getvalue())

    def test_it_gives_up_after_three_attempts_or_at_once_on_a_given_port(self):
        with contextlib.redirect_stdout(io.StringIO()):
            with self.assertRaises(RuntimeError):
                launcher.start_master(self.Flaky(failures=3), retry=True)
        m = self.Flaky(failures=1)
        with self.assertRaises(RuntimeError):
            launcher.start_master(m, retry=False)
        self.assertEqual((m.ports, m.starts), ([11000], 0))
