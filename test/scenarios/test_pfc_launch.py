"""scripts/pfc_launch without ROS: a stand-in `roslaunch` first on PATH prints what roslaunch
prints (ros_comm 1.15 roslaunch/pmon.py: "=" * 80 + "REQUIRED process [NAME] has died!", then
nodeprocess.py's "process has died [pid P, exit code C, cmd ...].") and exits with its own status; the wrapper must return the
required process's code, 128 + n for a signal, and roslaunch's own status otherwise."""
import os
import stat
import subprocess
import tempfile
import unittest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
PFC_LAUNCH = os.path.join(ROOT, "scripts", "pfc_launch")

FAKE = """#!/bin/bash
printf '%s' "$FAKE_OUTPUT"
exit "${FAKE_STATUS:-0}"
"""


def died(name, code, required=True):
    lines = ""
    if required:
        lines += "=" * 80 + "REQUIRED process [%s] has died!\n" % name
    lines += "process has died [pid 4242, exit code %d, cmd /opt/x __name:=%s].\n" % (code, name)
    if required:
        lines += "Initiating shutdown!\n" + "=" * 80 + "\n"
    return lines


class PfcLaunchTest(unittest.TestCase):
    def setUp(self):
        self.dir = tempfile.TemporaryDirectory()
        fake = os.path.join(self.dir.name, "roslaunch")
        with open(fake, "w") as f:
            f.write(FAKE)
        os.chmod(fake, os.stat(fake).st_mode | stat.S_IXUSR)

    def tearDown(self):
        self.dir.cleanup()

    def run_wrapper(self, output, status=0):
        env = dict(os.environ, PATH=self.dir.name + ":/usr/bin:/bin", FAKE_OUTPUT=output,
                   FAKE_STATUS=str(status))
        return subprocess.run(["bash", PFC_LAUNCH, "pkg", "x.launch"], env=env,
                              capture_output=True, text=True, timeout=30)

    def test_a_required_process_exit_code_is_returned(self):
        r = self.run_wrapper("started roslaunch server\n" + died("leash_driver", 1))
        self.assertEqual(r.returncode, 1)
        self.assertIn("REQUIRED process [leash_driver] has died!", r.stdout)  # passed through
        self.assertIn("exit code 1", r.stderr)

    def test_a_required_process_killed_by_a_signal_gives_128_plus_n(self):
        r = self.run_wrapper(died("hover_driver", -9))
        self.assertEqual(r.returncode, 137)
        r = self.run_wrapper(died("hover_driver", -11))
        self.assertEqual(r.returncode, 139)

    def test_a_clean_end_and_a_silent_roslaunch_give_roslaunch_status(self):
        self.assertEqual(self.run_wrapper(died("hover_driver", 0)).returncode, 0)
        r = self.run_wrapper("")
        self.assertEqual(r.returncode, 0)
        self.assertEqual(r.stdout, "")
        # roslaunch failing by itself (e.g. a launch file it cannot parse) keeps its status.
        self.assertEqual(self.run_wrapper("RLException: x.launch is neither\n", 1).returncode, 1)

    def test_a_process_that_is_not_required_does_not_change_the_status(self):
        r = self.run_wrapper(died("rviz", 1, required=False) + "done\n")
        self.assertEqual(r.returncode, 0)

    def test_output_without_a_final_newline_is_passed_through(self):
        r = self.run_wrapper("last line without newline")
        self.assertEqual(r.stdout, "last line without newline\n")

    def test_help(self):
        r = subprocess.run(["bash", PFC_LAUNCH, "--help"], capture_output=True, text=True)
        self.assertEqual(r.returncode, 0)
        self.assertIn("required process", r.stdout)


if __name__ == "__main__":
    unittest.main()
