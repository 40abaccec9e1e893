#!/usr/bin/env python3
"""Runs one scenario three times: seed S, seed S again while two busy processes load the
machine, and seed S+1. Passes when the two runs of seed S give identical metrics.json (without
wall-clock fields) and identical flight-log contents up to the scenario's end, and seed S+1 gives
different metrics. Each run has its own ROS master port, LCM URL (ttl=0), ROS_HOME and folder.

  check_determinism.py --build BUILD_DIR [--launch sim_transport.launch] [--seed 5]
      [--arg name:=value ...] [--out DIR] [--timeout 600]
"""
import argparse
import json
import multiprocessing
import os
import shlex
import shutil
import socket
import subprocess
import sys
import tempfile

# Fields that measure the machine, not the flight.
WALL_CLOCK_FIELDS = ("real_time_factor", "solve_time", "wall")


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def burn():
    while True:
        pass


def run(build, launch, seed, args, out_dir, lcm_port, timeout, load=False):
    port = free_port()
    env = dict(os.environ, ROS_MASTER_URI="http://127.0.0.1:%d" % port,
               ROS_HOME=os.path.join(out_dir, "ros_home"))
    setup = os.path.join(build, "devel", "setup.bash")
    roslaunch = ["roslaunch", "-p", str(port), "passive_force_control", launch,
                 "out_dir:=" + out_dir, "seed:=%d" % seed,
                 "lcm_url:=udpm://239.255.76.67:%d?ttl=0" % lcm_port] + list(args)
    cmd = ["bash", "-c", "set +u; source %s; exec \"$@\"" % shlex.quote(setup), "run"] + roslaunch
    burners = [multiprocessing.Process(target=burn, daemon=True) for _ in range(2 if load else 0)]
    for b in burners:
        b.start()
    try:
        with open(os.path.join(out_dir, "launch.log"), "w") as log:
            subprocess.run(cmd, env=env, stdout=log, stderr=subprocess.STDOUT, timeout=timeout,
                           check=False)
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
                if header is not None and header.stamp.to_sec() > end_time:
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
    p.add_argument("--launch", default="sim_transport.launch")
    p.add_argument("--seed", type=int, default=5)
    p.add_argument("--arg", action="append", default=[], help="extra launch argument name:=value")
    p.add_argument("--end-time", type=float, required=True,
                   help="sim s up to which the flight logs must be identical")
    p.add_argument("--out", default=None, help="output folder (default: a temporary one)")
    p.add_argument("--timeout", type=float, default=600.0, help="wall s per run")
    o = p.parse_args()
    out = o.out or tempfile.mkdtemp(prefix="pfc_determinism_")
    if os.path.exists(out) and os.listdir(out):
        shutil.rmtree(out)
    lcm = 7950 + os.getpid() % 50  # a range no other test in the repository uses
    runs = {}
    for key, seed, load in (("a", o.seed, False), ("b", o.seed, True), ("c", o.seed + 1, False)):
        d = os.path.join(out, key)
        os.makedirs(d)
        runs[key] = run(o.build, o.launch, seed, o.arg, d, lcm, o.timeout, load)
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
        print("[determinism] ok: seed %d twice identical (metrics and flight logs up to %.1f s), "
              "seed %d different; outputs in %s" % (o.seed, o.end_time, o.seed + 1, out))
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
