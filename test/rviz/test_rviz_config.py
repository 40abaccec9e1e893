"""The rviz configs (the committed rviz/pfc.rviz and every scenario's generated one) parse as
YAML, name only display classes rviz ships, and list the world's and every vehicle's marker
topic with a camera that frames the scene."""
import os
import subprocess
import sys
import tempfile
import unittest
import xml.etree.ElementTree as ET

import yaml

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
SCRIPT = os.path.join(ROOT, "scripts", "make_rviz_config.py")
RVIZ_PLUGINS = "/usr/share/rviz/plugin_description.xml"
sys.path.insert(0, os.path.join(ROOT, "scripts"))
import make_rviz_config  # noqa: E402


def rviz_classes():
    return {c.get("name") for c in ET.parse(RVIZ_PLUGINS).getroot().iter("class")}


# rviz/pfc.rviz (world.launch rviz:=true, any scenario): a fixed camera over the transport.
PFC_RVIZ_ARGS = ["--scenario", "transport", "--target-frame", "", "--focal", "-1.2", "0.4", "1.2",
                 "--distance", "7"]


def read(path):
    with open(path) as f:
        return f.read()


def displays(cfg):
    return cfg["Visualization Manager"]["Displays"]


class RvizConfigTest(unittest.TestCase):
    def check(self, path, mavs):
        cfg = yaml.safe_load(read(path))
        classes = rviz_classes() if os.path.exists(RVIZ_PLUGINS) else None
        for d in displays(cfg):
            if classes is not None:
                self.assertIn(d["Class"], classes, path)
        topics = [d.get("Marker Topic") for d in displays(cfg) if d["Class"] == "rviz/MarkerArray"]
        self.assertEqual(topics, ["/world_markers"] + ["/%s/markers" % m for m in mavs])
        self.assertEqual(len({d["Name"] for d in displays(cfg)}), len(displays(cfg)))
        view = cfg["Visualization Manager"]["Views"]["Current"]
        self.assertEqual(view["Class"], "rviz/Orbit")
        self.assertGreater(view["Distance"], 1.0)
        target = view["Target Frame"]
        self.assertTrue(target == "<Fixed Frame>" or target.split("/")[0] in mavs, target)
        self.assertEqual(cfg["Visualization Manager"]["Global Options"]["Fixed Frame"], "world")

    def test_committed_config_is_the_generated_transport_one(self):
        path = os.path.join(ROOT, "rviz", "pfc.rviz")
        self.check(path, ["firefly1", "firefly2"])
        with tempfile.TemporaryDirectory() as d:
            out = os.path.join(d, "pfc.rviz")
            subprocess.check_call([sys.executable, SCRIPT] + PFC_RVIZ_ARGS + ["-o", out])
            self.assertEqual(read(out), read(path), "regenerate rviz/pfc.rviz")

    def test_every_scenario_and_any_vehicle_count(self):
        with tempfile.TemporaryDirectory() as d:
            for name, spec in make_rviz_config.SCENARIOS.items():
                out = os.path.join(d, name + ".rviz")
                subprocess.check_call([sys.executable, SCRIPT, "--scenario", name, "-o", out])
                self.check(out, spec[0])
            mavs = ["uav%d" % i for i in range(7)]
            out = os.path.join(d, "seven.rviz")
            subprocess.check_call([sys.executable, SCRIPT, "--mav"] + mavs + ["-o", out])
            self.check(out, mavs)

    def test_vehicles_from_a_scene(self):
        n = make_rviz_config.vehicles_of_scene(os.path.join(ROOT, "config/scenes/transport_n.yaml"))
        self.assertEqual(n, ["firefly1", "firefly2", "firefly3", "firefly4"])
        t = make_rviz_config.vehicles_of_scene(os.path.join(ROOT, "config/scenes/transport.yaml"))
        self.assertEqual(t, ["firefly1", "firefly2"])

    def test_bad_arguments_are_refused(self):
        with tempfile.TemporaryDirectory() as d:
            out = os.path.join(d, "x.rviz")
            for args in (["--mav", "fire fly"], ["--mav", "a/b"], ["--distance", "-1"],
                         ["--scenario", "nope"], ["--mav", "a", "--target-frame", "b/base_link"]):
                r = subprocess.run([sys.executable, SCRIPT, "-o", out] + args,
                                   stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
                self.assertNotEqual(r.returncode, 0, args)
                self.assertFalse(os.path.exists(out), args)


if __name__ == "__main__":
    unittest.main()
