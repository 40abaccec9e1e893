#!/usr/bin/python3
"""A refused configuration ends a scenario launch at once, non-zero, with the reason.

Runs scripts/pfc_launch of sim_leash.launch with a copy of config/ whose admittance.yaml lacks
`admittance.axes.x.virtual_mass` (a key without a default), under its own ROS master (roslaunch -p), and
requires: exit code != 0, a FATAL line of the driver naming the refusing component and the
missing key, and the launch over before the hang guard (a hang is the failure this catches).

  check_refused_launch.py --build BUILD_DIR [--guard SECONDS]
"""
import argparse
import os
import re
import shutil
import signal
import socket
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
MISSING_KEY = "virtual_mass"


def free_port():
    with socket.socket() as s:
        s.bind(("localhost", 0))
        return s.getsockname()[1]


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--build", required=True, help="catkin build folder (its devel/setup.bash)")
    ap.add_argument("--guard", type=float, default=240.0,
                    help="wall s after which the launch counts as hanging (default 240)")
    a = ap.parse_args()
    tmp = tempfile.mkdtemp(prefix="pfc_refused_")
    try:
        config = os.path.join(tmp, "config")
        shutil.copytree(os.path.join(ROOT, "config"), config)
        path = os.path.join(config, "admittance.yaml")
        with open(path) as f:
            text = f.read()
        cut = re.sub(r"^(    x: +\{.*?)%s: [^,]*, " % MISSING_KEY, r"\1", text, count=1, flags=re.M)
        if cut == text:
            sys.exit("setup: admittance.yaml has no admittance.axes.x.%s" % MISSING_KEY)
        with open(path, "w") as f:
            f.write(cut)
        port = free_port()
        env = dict(os.environ, ROS_MASTER_URI="http://localhost:%d" % port,
                   ROS_HOSTNAME="localhost", ROS_HOME=os.path.join(tmp, "ros_home"))
        env["PATH"] = "/usr/bin:/bin:" + env.get("PATH", "")
        for k in ("ROS_PACKAGE_PATH", "CMAKE_PREFIX_PATH"):
            env.pop(k, None)
        setup = os.path.join(os.path.abspath(a.build), "devel", "setup.bash")
        cmd = ["bash", "-c", 'set +u; source "$1"; shift; exec "$@"', "refused", setup,
               os.path.join(ROOT, "scripts", "pfc_launch"), "-p", str(port),
               "passive_force_control", "sim_leash.launch", "config_dir:=" + config,
               "out_dir:=" + os.path.join(tmp, "out"),
               "lcm_url:=udpm://239.255.76.67:7693?ttl=0"]
        log_path = os.path.join(tmp, "launch.log")
        with open(log_path, "wb") as log:
            proc = subprocess.Popen(cmd, env=env, stdout=log, stderr=subprocess.STDOUT,
                                    stdin=subprocess.DEVNULL, start_new_session=True)
            try:
                returncode = proc.wait(timeout=a.guard)
            except subprocess.TimeoutExpired:
                returncode = None
                os.killpg(proc.pid, signal.SIGINT)
                try:
                    proc.wait(timeout=20)
                except subprocess.TimeoutExpired:
                    os.killpg(proc.pid, signal.SIGKILL)
                    proc.wait()
        with open(log_path, errors="replace") as f:
            out = f.read()
        if returncode is None:
            sys.stdout.write(out[-6000:])
            print("FAIL: the launch with a refused configuration still ran after %.0f s" % a.guard)
            return 1
        fatal = [l for l in out.splitlines() if "FATAL" in l and "leash_driver" in l]
        failures = []
        if returncode == 0:
            failures.append("pfc_launch exited 0")
        if not fatal:
            failures.append("no FATAL line of the driver")
        # Both components that read the admittance files refuse them (the MPC predicts the
        # admittance reference); the driver names the first refusal it hears.
        elif MISSING_KEY not in fatal[0] or not any(
                c in fatal[0] for c in ("/admittance_controller", "/linear_mpc")):
            failures.append("the FATAL line does not name the component and key: %s" % fatal[0])
        if failures:
            sys.stdout.write(out[-6000:])
            print("FAIL: " + "; ".join(failures))
            return 1
        print("ok: exit code %d; %s" % (returncode, fatal[0].strip()))
        return 0
    finally:
        shutil.rmtree(tmp, ignore_errors=True)


if __name__ == "__main__":
    sys.exit(main())
