#!/usr/bin/env python3
"""Runs one scenario three times: seed S, seed S again while two busy processes load the
machine, and seed S+1. Passes when the two runs of seed S give identical metrics.json (without
wall-clock fields) and identical flight-log contents (up to --end-time, if given; else the
common prefix of each topic), and seed S+1 gives different metrics. Each run is isolated by
scripts/sweep_lib/runner.py, the sweep's runner (own network namespace or ROS master port and
LCM URL (ttl=0), ROS_HOME and folder).

  check_determinism.py --build BUILD_DIR [--scenario transport | --launch sim_X.launch]
      [--seed 5] [--arg name:=value ...] [--end-time S] [--out DIR] [--timeout 600]
"""
import argparse
import json
import multiprocessing
import os
import shutil
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..",
                                "scripts"))
from sweep_lib import runner  # noqa: E402

# Fields that measure the machine, not the flight.
WALL_CLOCK_FIELDS = ("real_time_factor", "solve_time", "wall")
# Without network namespaces: multicast ports no other test in the repository uses.
LCM_PORT_BASE = 7950


def burn():
    while True:
        pass


def run(build, launch, seed, args, out_dir, timeout, load=False):
    use_netns = runner.namespaces_available()
    master_port, lcm_url = runner.isolation(0, use_netns, LCM_PORT_BASE + os.getpid() % 40)
    ros_home = os.path.join(out_dir, "ros_home")
    env = runner.run_environment(ros_home, master_port, lcm_url)
    launch_args = ["out_dir:=" + out_dir, "seed:=%d" % seed, "lcm_url:=" + lcm_url] + list(args)
    cmd = runner.isolated_command(runner.roslaunch_command(build, master_port, launch,
                                                           launch_args), use_netns)
    burners = [multiprocessing.Process(target=burn, daemon=True) for _ in range(2 if load else 0)]
    for b in burners:
        b.start()
    try:
        with open(os.path.join(out_dir, "launch.log"), "w") as log:
            proc = subprocess.Popen(cmd, env=env, stdout=log, stderr=subprocess.STDOUT,
                                    stdin=subprocess.DEVNULL, start_new_session=True)
            try:
                proc.wait(timeout=timeout)
            except subprocess.TimeoutExpired:
                runner.stop(proc)  # the whole process group: roslaunch and its nodes
                raise SystemExit("FAIL: no end within %.0f s in %s (see launch.log)"
                                 % (timeout, out_dir))
    finally:
        for b in burners:
            b.terminate()
    path = os.path.join(out_dir, "metrics.json")
    if not os.path.exists(path):
        raise SystemExit("FAIL: no metrics.json in %s (see launch.log)" % out_dir)
    with open(path) as f:
        metrics = json.load(f)
    return {k: v for k, v in metrics.items() if not any(w in k for w in WALL_CLOCK_FIELDS)}


def stamped_prefix(out_dir, end_time):
    """{bag: {topic: [str(msg)]}} of the messages stamped at or before end_time."""
    import rosbag
    logs = {}
    for name in sorted(os.listdir(out_dir)):
        if not name.endswith(".bag"):
            continue
        topics = {}
        with rosbag.Bag(os.path.join(out_dir, name)) as bag:
            for topic, msg, _ in bag.read_messages():
                header = getattr(msg, "header", None)
                if (end_time is not None and header is not None
                        and header.stamp.to_sec() > end_time):
                    continue
                topics.setdefault(topic, []).append(str(msg))
        logs[name] = topics
    return logs


def compare_logs(a, b, end_time):
    """Problems found between two flight-log folders (empty: identical up to end_time)."""
    la, lb = stamped_prefix(a, end_time), stamped_prefix(b, end_time)
    problems = []
    if sorted(la) != sorted(lb):
        return ["different bags: %s vs %s" % (sorted(la), sorted(lb))]
    for bag in la:
        for topic in sorted(set(la[bag]) | set(lb[bag])):
            ma, mb = la[bag].get(topic, []), lb[bag].get(topic, [])
            # Messages without a stamp (e.g. wire tensions) end where the recorder was closed.
            n = min(len(ma), len(mb))
            if n == 0:
                problems.append("%s %s: no messages in one run" % (bag, topic))
                continue
            first = next((i for i in range(n) if ma[i] != mb[i]), None)
            if first is not None:
                problems.append("%s %s: message %d of %d differs" % (bag, topic, first, n))
    return problems


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--build", required=True, help="catkin build folder (its devel/setup.bash)")
    which = p.add_mutually_exclusive_group()
    which.add_argument("--scenario", help="NAME: launch/sim_NAME.launch (default transport)")
    which.add_argument("--launch", help="a launch file of the package instead")
    p.add_argument("--seed", type=int, default=5)
    p.add_argument("--arg", action="append", default=[], help="extra launch argument name:=value")
    p.add_argument("--end-time", type=float, default=None,
                   help="sim s up to which the flight logs must be identical (default: each "
                        "topic's common prefix)")
    p.add_argument("--out", default=None, help="output folder (default: a temporary one)")
    p.add_argument("--timeout", type=float, default=600.0, help="wall s per run")
    o = p.parse_args()
    launch = o.launch or "sim_%s.launch" % (o.scenario or "transport")
    out = o.out or tempfile.mkdtemp(prefix="pfc_determinism_")
    if os.path.exists(out) and os.listdir(out):
        shutil.rmtree(out)
    runs = {}
    for key, seed, load in (("a", o.seed, False), ("b", o.seed, True), ("c", o.seed + 1, False)):
        d = os.path.join(out, key)
        os.makedirs(d)
        runs[key] = run(o.build, launch, seed, o.arg, d, o.timeout, load)
        print("[determinism] run %s (seed %d%s): %s" % (key, seed, ", loaded" if load else "",
                                                       json.dumps(runs[key], sort_keys=True)))
    failures = []
    if runs["a"] != runs["b"]:
        diff = {k: (runs["a"].get(k), runs["b"].get(k)) for k in set(runs["a"]) | set(runs["b"])
                if runs["a"].get(k) != runs["b"].get(k)}
        failures.append("same seed, different metrics: %s" % diff)
    failures += ["same seed, " + x for x in compare_logs(os.path.join(out, "a"),
                                                           os.path.join(out, "b"), o.end_time)]
    if runs["a"] == runs["c"]:
        failures.append("seed %d and %d gave identical metrics" % (o.seed, o.seed + 1))
    for f in failures:
        print("[determinism] FAIL: " + f)
    if not failures:
        print("[determinism] ok (%s): seed %d twice identical (metrics and flight logs%s), "
              "seed %d different; outputs in %s"
              % (launch, o.seed, "" if o.end_time is None else " up to %.1f s" % o.end_time,
                 o.seed + 1, out))
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
