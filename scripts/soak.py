#!/usr/bin/python3
"""soak: one long unpaced scenario run, and whether its processes stay flat.

Runs `launch/sim_<scenario>.launch` (default: the leash, whose vehicle then hovers with the
admittance engaged for the whole observation after the release) for --sim-seconds of sim time
in its own network namespace with its own ROS master, and samples every --period wall seconds:
the resident memory (VmRSS), open file descriptors and threads of every process of the launch
(the master, the managers, the driver, rosout), and the flight recorders' queue depths from
/diagnostics. At the end it stops the launch and writes OUT/soak.json (per process: first and
last value and the least-squares slope per simulated hour over the samples after --warmup of
sim time; the verdict) and OUT/soak.csv (every sample), and prints a table.

  scripts/soak.py --sim-seconds 3600 --out out/soak              # the leash, one simulated hour
  scripts/soak.py --sim-seconds 600 --out /tmp/s -- estimator:=mocap

The leash's length is a launch argument (observe_after_release). For the transport the soak
writes the plan (OUT/soak_transport.yaml): config/scenarios/transport.yaml's lift, then the
master carries the tube 1.5 m out and back, again and again, until past --sim-seconds. The
other scenarios end when their plan ends and are refused.

  scripts/soak.py --scenario transport --sim-seconds 3600 --out out/soak_transport

A process is flat when its RSS grows by at most --max-rss-mb-per-hour and its open files by at
most --max-fds-per-hour per simulated hour. Exit code 0: the run reached its sim time and every
process was flat; 1: growth or the run ended early; 2: bad arguments.
"""
import argparse
import csv
import json
import math
import os
import re
import signal
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)

from sweep_lib import runner  # noqa: E402  (the sweep's isolation: netns, master, LCM URL)

# How long a scenario's launch keeps its vehicle flying, per scenario (launch arg).
DURATION_ARG = {"leash": "observe_after_release"}
# Scenarios whose plan is written for the soak: the transport's master carries the tube out and
# back (TRANSPORT_LEG, TRANSPORT_SPEED, TRANSPORT_HOLD) until past --sim-seconds.
PLANNED = ("transport",)
SOAKABLE = tuple(sorted(set(DURATION_ARG) | set(PLANNED)))
TRANSPORT_LEG = (-1.5, 0.0, 0.0)  # m, the default plan's first leg (config/scenarios/transport.yaml)
TRANSPORT_SPEED = 0.25            # m/s
TRANSPORT_HOLD = 4.0              # s after each leg
# An hour at the scenario's 0.05 s is 72 000 points per vehicle: rospy takes longer than the
# lockstep timeout to send it. The admittance interpolates linearly: at 0.25 s a cosine move
# (acceleration a) is off by at most a h^2 / 8, 1.6 mm on the legs and 3.3 mm in the lift.
TRANSPORT_TRAJECTORY_DT = 0.25


def parse_args(argv):
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                formatter_class=argparse.RawDescriptionHelpFormatter,
                                epilog=__doc__.split("\n\n", 1)[1])
    p.add_argument("--scenario", default="leash", choices=SOAKABLE,
                   help="leash (its length is a launch argument) or transport (repeated "
                        "out-and-back carries, a plan written for the soak) (leash)")
    p.add_argument("--sim-seconds", type=float, default=3600.0, help="sim time to run (3600)")
    p.add_argument("--period", type=float, default=5.0, help="wall s between samples (5)")
    p.add_argument("--warmup", type=float, default=60.0,
                   help="sim s left out of the slopes (start-up, the drag) (60)")
    p.add_argument("--seed", type=int, default=1)
    p.add_argument("--out", required=True, help="output folder")
    p.add_argument("--build", default=os.environ.get("PFC_BUILD_DIR",
                                                     os.path.join(os.path.dirname(HERE), "build")))
    p.add_argument("--max-rss-mb-per-hour", type=float, default=5.0)
    p.add_argument("--max-fds-per-hour", type=float, default=1.0)
    p.add_argument("launch_args", nargs="*", help="more name:=value launch arguments")
    a = p.parse_args(argv)
    for name in ("sim_seconds", "period", "max_rss_mb_per_hour", "max_fds_per_hour"):
        v = getattr(a, name)
        if not (math.isfinite(v) and v > 0.0):
            p.error("--%s must be > 0, got %r" % (name.replace("_", "-"), v))
    if not (math.isfinite(a.warmup) and 0.0 <= a.warmup < a.sim_seconds):
        p.error("--warmup must be in [0, --sim-seconds)")
    for arg in a.launch_args:
        if ":=" not in arg:
            p.error("launch argument %r is not name:=value" % arg)
    return a


# --- what a process is and what it uses (/proc) ---------------------------------------------------
def children(pid, table):
    """Every descendant of pid in {pid: ppid}."""
    out, todo = [], [pid]
    while todo:
        p = todo.pop()
        kids = [c for c, pp in table.items() if pp == p]
        out += kids
        todo += kids
    return out


def process_table():
    table = {}
    for d in os.listdir("/proc"):
        if d.isdigit():
            try:
                with open("/proc/%s/stat" % d) as f:
                    stat = f.read()
                table[int(d)] = int(stat[stat.rindex(")") + 2:].split()[1])
            except (OSError, ValueError, IndexError):
                continue
    return table


def process_name(argv):
    """A readable name of a process from its argv, so that a restarted process keeps its row:
    the node's namespace and name from roslaunch's log file (__log:=.../ns-name-INDEX.log, so
    two vehicles' nodes of one name are two rows), else its name (__name:=X), else the
    program."""
    for a in argv:
        if a.startswith("__log:="):
            m = re.match(r"(.+)-\d+\.log$", os.path.basename(a[len("__log:="):]))
            if m:
                return m.group(1)
    for a in argv:
        if a.startswith("__name:="):
            return a[len("__name:="):]
    prog = [os.path.basename(a) for a in argv[:3] if not os.path.basename(a).startswith("python")]
    return prog[0] if prog else (os.path.basename(argv[0]) if argv else "?")


def usage(pid):
    """(name, rss_kb, fds, threads) of pid, or None when it is gone."""
    try:
        with open("/proc/%d/cmdline" % pid, "rb") as f:
            argv = [a.decode(errors="replace") for a in f.read().split(b"\0") if a]
        rss = threads = None
        with open("/proc/%d/status" % pid) as f:
            for line in f:
                if line.startswith("VmRSS:"):
                    rss = int(line.split()[1])
                elif line.startswith("Threads:"):
                    threads = int(line.split()[1])
        fds = len(os.listdir("/proc/%d/fd" % pid))
    except (OSError, ValueError):
        return None
    if rss is None:
        return None  # a zombie or a kernel thread
    return process_name(argv), rss, fds, threads


# --- the verdict -----------------------------------------------------------------------------------
def slope_per_hour(t_sim, values):
    """Least-squares slope of values against sim time [per simulated hour]; NaN for < 2
    distinct times."""
    n = len(t_sim)
    if n < 2:
        return float("nan")
    mt = sum(t_sim) / n
    mv = sum(values) / n
    var = sum((t - mt) ** 2 for t in t_sim)
    if var <= 0.0:
        return float("nan")
    cov = sum((t - mt) * (v - mv) for t, v in zip(t_sim, values))
    return cov / var * 3600.0


def judge(samples, warmup, max_rss_mb_per_hour, max_fds_per_hour):
    """{process: {...}} and the list of problems from samples [(t_sim, name, rss_kb, fds,
    threads)], judged after `warmup` s of sim time."""
    by_name = {}
    for t, name, rss, fds, threads in samples:
        by_name.setdefault(name, []).append((t, rss, fds, threads))
    report, problems = {}, []
    for name, rows in sorted(by_name.items()):
        rows = [r for r in rows if r[0] >= warmup]
        if len(rows) < 2:
            continue
        t = [r[0] for r in rows]
        rss_mb = [r[1] / 1024.0 for r in rows]
        fds = [float(r[2]) for r in rows]
        entry = {
            "samples": len(rows),
            "rss_mb_first": rss_mb[0], "rss_mb_last": rss_mb[-1], "rss_mb_max": max(rss_mb),
            "rss_mb_per_hour": slope_per_hour(t, rss_mb),
            "fds_first": fds[0], "fds_last": fds[-1], "fds_per_hour": slope_per_hour(t, fds),
            "threads_last": rows[-1][3],
        }
        report[name] = entry
        if entry["rss_mb_per_hour"] > max_rss_mb_per_hour:
            problems.append("%s: RSS grows %.1f MB per simulated hour (%.1f -> %.1f MB)"
                            % (name, entry["rss_mb_per_hour"], rss_mb[0], rss_mb[-1]))
        if entry["fds_per_hour"] > max_fds_per_hour:
            problems.append("%s: open files grow %.1f per simulated hour (%d -> %d)"
                            % (name, entry["fds_per_hour"], fds[0], fds[-1]))
    return report, problems


# --- the run (inside the network namespace) ---------------------------------------------------------
def repeated_transport(base, sim_seconds, margin=60.0):
    """The transport scenario `base` (its mapping) with its path replaced by out-and-back legs
    (TRANSPORT_LEG and back to the start, TRANSPORT_SPEED, TRANSPORT_HOLD) until the plan is
    longer than sim_seconds + margin: the launch is still carrying when the soak stops it."""
    c = dict(base)
    lift = (float(c["settle_time"]) + float(c["lift_altitude"]) / float(c["lift_speed"])
            + float(c["hold_after_lift"]))
    leg = math.sqrt(sum(v * v for v in TRANSPORT_LEG)) / TRANSPORT_SPEED + TRANSPORT_HOLD
    n = max(2, int(math.ceil((sim_seconds + margin - lift) / leg)))
    c["trajectory_dt"] = TRANSPORT_TRAJECTORY_DT
    c["path"] = [{"offset": list(TRANSPORT_LEG) if i % 2 == 0 else [0.0, 0.0, 0.0],
                  "speed": TRANSPORT_SPEED, "hold": TRANSPORT_HOLD} for i in range(n)]
    return c


def write_transport_plan(a, out_dir):
    import yaml
    src = os.path.join(os.path.dirname(HERE), "config", "scenarios", "transport.yaml")
    with open(src) as f:
        base = yaml.safe_load(f)["transport"]
    os.makedirs(out_dir, exist_ok=True)
    path = os.path.join(out_dir, "soak_transport.yaml")
    with open(path, "w") as f:
        f.write("# Written by scripts/soak.py from config/scenarios/transport.yaml\n")
        yaml.safe_dump({"transport": repeated_transport(base, a.sim_seconds)}, f,
                       default_flow_style=None, sort_keys=False)
    return path


def launch_command(a, out_dir, master_port, lcm_url):
    args = ["out_dir:=%s" % out_dir, "seed:=%d" % a.seed, "lcm_url:=%s" % lcm_url,
            "rviz:=false"] + list(a.launch_args)
    if a.scenario in DURATION_ARG:
        args.append("%s:=%s" % (DURATION_ARG[a.scenario], a.sim_seconds))
    if a.scenario == "transport":
        args.append("scenario_config:=%s" % write_transport_plan(a, out_dir))
    return runner.roslaunch_command(a.build, master_port, "sim_%s.launch" % a.scenario, args)


def load_average():
    """The 1-minute load average (/proc/loadavg), NaN if unreadable."""
    try:
        with open("/proc/loadavg") as f:
            return float(f.read().split()[0])
    except (OSError, ValueError, IndexError):
        return float("nan")


def log_problems(path):
    """Lines of the launch's log that report an error: {"error": [ROS ERROR lines], "fatal": [...],
    "died": [a process died]}, counted by the caller. A missing log is no lines."""
    found = {"error": 0, "fatal": 0, "died": 0}
    try:
        with open(path, errors="replace") as f:
            for line in f:
                if "[ERROR]" in line:
                    found["error"] += 1
                if "[FATAL]" in line:
                    found["fatal"] += 1
                if "has died" in line:
                    found["died"] += 1
    except OSError:
        pass
    return found


def recorder_queue(values):
    """(queued, high water) from a recorder's diagnostic key/values (docs/recorder.md), or None
    when it has none or they are not non-negative integers (diagnostics are untrusted input)."""
    try:
        q = (int(values["queued"]), int(values["queue_high_water"]))
    except (KeyError, TypeError, ValueError):
        return None
    return q if min(q) >= 0 else None


class Clock:
    """The sim time (/clock) and the recorders' queue depths (/diagnostics), via rospy."""

    def __init__(self):
        import rospy
        from diagnostic_msgs.msg import DiagnosticArray
        from rosgraph_msgs.msg import Clock as ClockMsg
        self.rospy = rospy
        self.now = 0.0
        self.queues = {}  # recorder -> (queued, high water)
        self.malformed = 0  # recorder diagnostics whose queue values are not counts
        rospy.init_node("soak_probe", anonymous=True, disable_signals=True)
        rospy.Subscriber("/clock", ClockMsg, self._on_clock, queue_size=1)
        rospy.Subscriber("/diagnostics", DiagnosticArray, self._on_diag, queue_size=20)

    def _on_clock(self, msg):
        self.now = msg.clock.to_sec()

    def _on_diag(self, msg):
        for st in msg.status:
            q = recorder_queue({kv.key: kv.value for kv in st.values})
            if q is not None:
                self.queues[st.name] = q
            elif "queued" in {kv.key for kv in st.values}:
                self.malformed += 1


def wait_for_master(port, timeout=300.0):
    import xmlrpc.client
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        try:
            xmlrpc.client.ServerProxy("http://localhost:%d" % port).getPid("/soak")
            return True
        except OSError:
            time.sleep(0.5)
    return False


def run_inside(a):
    out_dir = os.path.abspath(a.out)
    os.makedirs(out_dir, exist_ok=True)
    # In its own namespace the sweep's fixed port and group; without one a free master port
    # and a distinct LCM port (ttl=0: the host only), as the sweep does.
    master_port, lcm_url = runner.isolation(0, os.environ.get("PFC_SOAK_IN_NETNS") == "1",
                                            lcm_port_base=runner.LCM_PORT_BASE + 50)
    env = runner.run_environment(os.path.join(out_dir, "ros_home"), master_port, lcm_url)
    os.environ.update(env)
    cmd = launch_command(a, os.path.join(out_dir, "run"), master_port, lcm_url)
    with open(os.path.join(out_dir, "command.txt"), "w") as f:
        f.write(" ".join(cmd) + "\n")
    log = open(os.path.join(out_dir, "log.txt"), "wb")
    proc = subprocess.Popen(cmd, stdout=log, stderr=subprocess.STDOUT, env=os.environ.copy(),
                            stdin=subprocess.DEVNULL, start_new_session=True)
    samples, queues, loads, ended_early = [], [], [], False
    wall0 = time.monotonic()
    try:
        if not wait_for_master(master_port):
            print("soak: the launch's master did not come up (log: %s/log.txt)" % out_dir,
                  file=sys.stderr)
            return 1
        clock = Clock()
        last_print = -1e9
        while True:
            if proc.poll() is not None:
                ended_early = clock.now < a.sim_seconds
                break
            t = clock.now
            if t >= a.sim_seconds:
                break
            table = process_table()
            for pid in children(proc.pid, table) + [proc.pid]:
                u = usage(pid)
                if u is not None and u[0] != "soak_probe":
                    samples.append((t,) + u)
            for name, (queued, high) in clock.queues.items():
                queues.append((t, name, queued, high))
            loads.append(load_average())
            if time.monotonic() - last_print > 60.0:
                last_print = time.monotonic()
                rtf = t / max(time.monotonic() - wall0, 1e-9)
                print("soak: sim %.0f / %.0f s (%.1fx real time)" % (t, a.sim_seconds, rtf),
                      flush=True)
            time.sleep(a.period)
    finally:
        # The recorders close bags of a simulated hour (GBs): roslaunch needs minutes, not the
        # sweep's 10 s, or it is killed before it stopped its master and nodes.
        runner.stop(proc, grace_s=300.0)
        log.close()
    report, problems = judge(samples, a.warmup, a.max_rss_mb_per_hour, a.max_fds_per_hour)
    queue_report = {}
    for t, name, queued, high in queues:
        q = queue_report.setdefault(name, {"queued_max": 0, "queue_high_water_last": 0})
        q["queued_max"] = max(q["queued_max"], queued)
        q["queue_high_water_last"] = high
    sim_reached = max((s[0] for s in samples), default=0.0)
    if ended_early:
        problems.append("the launch ended at sim %.0f s, before %.0f s (log: %s/log.txt)"
                        % (sim_reached, a.sim_seconds, out_dir))
    result = {"scenario": a.scenario, "seed": a.seed, "sim_seconds": a.sim_seconds,
              "sim_reached_s": sim_reached, "wall_s": time.monotonic() - wall0,
              "warmup_s": a.warmup, "processes": report, "recorder_queues": queue_report,
              "malformed_recorder_diagnostics": clock.malformed,
              "load_average": {"min": min(loads, default=float("nan")),
                               "max": max(loads, default=float("nan"))},
              "log_lines": log_problems(os.path.join(out_dir, "log.txt")),
              "problems": problems, "flat": not problems,
              "bounds": {"rss_mb_per_hour": a.max_rss_mb_per_hour,
                         "fds_per_hour": a.max_fds_per_hour}}
    with open(os.path.join(out_dir, "soak.json"), "w") as f:
        json.dump(result, f, indent=1, sort_keys=True)
    with open(os.path.join(out_dir, "soak.csv"), "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["sim_s", "process", "rss_kb", "fds", "threads"])
        w.writerows(samples)
    print("soak: %s, %.0f s of sim time in %.0f s wall, load average %.1f-%.1f" % (
        a.scenario, sim_reached, result["wall_s"], result["load_average"]["min"],
        result["load_average"]["max"]))
    print("soak: log lines: %(error)d ERROR, %(fatal)d FATAL, %(died)d 'has died'"
          % result["log_lines"])
    print("%-28s %8s %8s %10s %6s %6s %8s" % ("process", "RSS MB", "max", "MB/h", "fds",
                                              "fds/h", "threads"))
    for name, e in report.items():
        print("%-28s %8.1f %8.1f %10.2f %6d %6.2f %8d" % (
            name, e["rss_mb_last"], e["rss_mb_max"], e["rss_mb_per_hour"], e["fds_last"],
            e["fds_per_hour"], e["threads_last"]))
    for name, q in sorted(queue_report.items()):
        print("recorder %s: queued at most %d, high water %d" % (name, q["queued_max"],
                                                                 q["queue_high_water_last"]))
    for p in problems:
        print("soak: " + p, file=sys.stderr)
    print("soak: %s (%s/soak.json)" % ("flat" if not problems else "NOT flat", out_dir))
    return 0 if not problems else 1


def main(argv):
    a = parse_args(argv)
    if os.environ.get("PFC_SOAK_IN_NETNS") != "1" and runner.namespaces_available():
        # Re-run in a network namespace of its own: the master and LCM stay private.
        cmd = runner.isolated_command([sys.executable, os.path.abspath(__file__)] + argv, True)
        env = dict(os.environ, PFC_SOAK_IN_NETNS="1")
        for k in ("ROS_PACKAGE_PATH", "CMAKE_PREFIX_PATH"):
            env.pop(k, None)
        proc = subprocess.Popen(cmd, env=env)
        try:
            return proc.wait()
        except KeyboardInterrupt:
            proc.send_signal(signal.SIGINT)
            return proc.wait()
    return run_inside(a)


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
