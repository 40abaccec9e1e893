"""Runs of a sweep: each isolated (own network namespace or multicast port, ROS master port,
ROS_HOME, output folder), with a wall-clock timeout; several at once with a progress line."""
import json
import os
import shlex
import signal
import socket
import subprocess
import sys
import threading
import time
from concurrent.futures import ThreadPoolExecutor

LCM_GROUP = "239.255.76.67"
LCM_PORT_IN_NAMESPACE = 7667
LCM_PORT_BASE = 17700  # without namespaces: a distinct multicast port per concurrent slot
MASTER_PORT_IN_NAMESPACE = 11311
MASTER_PORT_BASE = 21311
KILL_GRACE_S = 10.0

_namespace_ok = None


def namespaces_available():
    """`unshare -n` with lo up and a multicast route on lo (needs CAP_SYS_ADMIN; root here)."""
    global _namespace_ok
    if _namespace_ok is None:
        if os.environ.get("PFC_SWEEP_NO_NETNS"):
            _namespace_ok = False
        else:
            try:
                r = subprocess.run(["unshare", "-n", "sh", "-c", _NETNS_SETUP + " && true"],
                                   stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, timeout=20)
                _namespace_ok = r.returncode == 0
            except (OSError, subprocess.TimeoutExpired):
                _namespace_ok = False
    return _namespace_ok


_NETNS_SETUP = "ip link set lo up && ip route add 224.0.0.0/4 dev lo"


def _free_port(preferred):
    for port in range(preferred, preferred + 200):
        with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as s:
            try:
                s.bind(("127.0.0.1", port))
                return port
            except OSError:
                continue
    raise RuntimeError("no free TCP port near %d" % preferred)


def isolation(slot, use_netns, lcm_port_base=LCM_PORT_BASE):
    """Master port and LCM URL of the run in `slot` (0 .. jobs-1). ttl=0 keeps LCM on the host."""
    if use_netns:
        master, lcm_port = MASTER_PORT_IN_NAMESPACE, LCM_PORT_IN_NAMESPACE
    else:
        master, lcm_port = _free_port(MASTER_PORT_BASE + 10 * slot), lcm_port_base + slot
    return master, "udpm://%s:%d?ttl=0" % (LCM_GROUP, lcm_port)


def roslaunch_command(build, master_port, launch, args):
    """roslaunch of passive_force_control's `launch` with its own master on `master_port`, in
    the devel space of the catkin folder `build`."""
    setup = os.path.join(build, "devel", "setup.bash")
    inner = ["roslaunch", "-p", str(master_port), "passive_force_control", launch] + list(args)
    return ["bash", "-c", "set +u; source %s; exec \"$@\"" % shlex.quote(setup), "sweep"] + inner


def isolated_command(cmd, use_netns):
    """`cmd` in a network namespace of its own (loopback with a multicast route) if use_netns."""
    if not use_netns:
        return list(cmd)
    return ["unshare", "-n", "sh", "-c", _NETNS_SETUP + ' && exec "$@"', "sweep-netns"] + list(cmd)


def run_environment(ros_home, master_port, lcm_url):
    """The environment of one isolated run: its master, ROS_HOME (and log folder), LCM URL; no
    inherited package paths (the devel space's setup.bash sets them)."""
    env = dict(os.environ)
    env["PATH"] = "/usr/bin:/bin:/usr/sbin:/sbin:" + env.get("PATH", "")
    for k in ("ROS_PACKAGE_PATH", "CMAKE_PREFIX_PATH"):
        env.pop(k, None)
    env.update({
        "ROS_MASTER_URI": "http://localhost:%d" % master_port,
        "ROS_HOSTNAME": "localhost",
        "ROS_HOME": ros_home,
        "ROS_LOG_DIR": os.path.join(ros_home, "log"),
        "PFC_LCM_URL": lcm_url,
        "LCM_DEFAULT_URL": lcm_url,
    })
    return env


def _fmt(v):
    return ("%.10g" % v) if isinstance(v, float) else str(v)


def launch_arguments(run, grid, lcm_url, out_dir):
    from sweep_lib.grid import AXES, case_arguments
    args = ["out_dir:=%s" % out_dir, "seed:=%s" % run["seed"], "lcm_url:=%s" % lcm_url, "rviz:=false"]
    args += ["%s:=%s" % (AXES[n], _fmt(v)) for n, v in sorted(run["params"].items())]
    if run.get("case") is not None:
        args += ["%s:=%s" % (k, _fmt(v)) for k, v in
                 sorted(case_arguments(grid, run["case"], run["scenario"]).items())]
    args += ["%s:=%s" % (k, _fmt(v)) for k, v in sorted(grid["launch_args"].items())]
    return args


def build_command(run, grid, paths, master_port, lcm_url):
    run_dir = os.path.join(paths["out"], "runs", run["id"])
    out_dir = os.path.join(run_dir, "out")
    args = launch_arguments(run, grid, lcm_url, out_dir)
    if grid["command"]:
        values = {"scenario": run["scenario"], "seed": str(run["seed"]), "out_dir": out_dir,
                  "run_dir": run_dir, "lcm_url": lcm_url}
        cmd = []
        for part in grid["command"]:
            if part == "{args}":
                cmd += args
            else:
                cmd.append(part.format(args=" ".join(args), **values))
    else:
        cmd = roslaunch_command(paths["build"], master_port, "sim_%s.launch" % run["scenario"],
                                args)
    return run_dir, out_dir, cmd


# roslaunch gives the master it starts 10 s of wall time and then fails with "could not contact
# master" before any node runs; on a machine at load 20-30 this happens to about 1 run in 25.
# Such a run never began, so it is started again (at most this many attempts in all); a run
# that began and failed is never repeated.
MASTER_START_ATTEMPTS = 3
_MASTER_NEVER_STARTED = b"could not contact master"


def _master_never_started(log_path, offset):
    """True if the log from `offset` on holds roslaunch's failure to reach its own master."""
    with open(log_path, "rb") as f:
        f.seek(offset)
        return _MASTER_NEVER_STARTED in f.read()


def _attempt(cmd, env, log, timeout):
    """One start of the run's command; (status, returncode), status ok/failed/timeout."""
    try:
        proc = subprocess.Popen(cmd, stdout=log, stderr=subprocess.STDOUT, env=env,
                                stdin=subprocess.DEVNULL, start_new_session=True)
    except OSError as e:
        log.write(("[sweep] cannot start: %s\n" % e).encode())
        return "failed", None
    try:
        returncode = proc.wait(timeout=timeout)
        return ("ok" if returncode == 0 else "failed"), returncode
    except subprocess.TimeoutExpired:
        stop(proc)
        return "timeout", proc.returncode


def run_one(run, grid, paths, slot, use_netns):
    """Runs one scenario to its end or its timeout; writes and returns runs/<id>/result.json."""
    master_port, lcm_url = isolation(slot, use_netns)
    run_dir, out_dir, cmd = build_command(run, grid, paths, master_port, lcm_url)
    os.makedirs(out_dir, exist_ok=True)
    ros_home = os.path.join(run_dir, "ros_home")
    os.makedirs(ros_home, exist_ok=True)
    for stale in ("metrics.json", "result.json"):
        p = os.path.join(out_dir if stale == "metrics.json" else run_dir, stale)
        if os.path.exists(p):
            os.remove(p)
    env = run_environment(ros_home, master_port, lcm_url)
    env["PFC_SWEEP_RUN"] = run["id"]
    cmd = isolated_command(cmd, use_netns)
    with open(os.path.join(run_dir, "command.txt"), "w") as f:
        f.write(" ".join(shlex.quote(c) for c in cmd) + "\n")
    start = time.monotonic()
    attempts = 0
    with open(os.path.join(run_dir, "log.txt"), "wb") as log:
        while True:
            attempts += 1
            log.flush()
            log_start = os.fstat(log.fileno()).st_size  # the child writes to the same file
            status, returncode = _attempt(cmd, env, log, grid["timeout"])
            if (status != "failed" or attempts >= MASTER_START_ATTEMPTS or
                    not _master_never_started(os.path.join(run_dir, "log.txt"), log_start) or
                    os.path.exists(os.path.join(out_dir, "metrics.json"))):
                break
            log.write(("[sweep] roslaunch's own master did not come up (attempt %d of %d): "
                       "the scenario never started; starting the run again\n"
                       % (attempts, MASTER_START_ATTEMPTS)).encode())
            log.flush()
    wall = time.monotonic() - start
    metrics, note = {}, ""
    mpath = os.path.join(out_dir, "metrics.json")
    if status == "ok":
        try:
            with open(mpath) as f:
                metrics = json.load(f)
            if not isinstance(metrics, dict):
                raise ValueError("not a mapping")
        except (OSError, ValueError) as e:
            status, note, metrics = "failed", "no usable metrics.json (%s)" % e, {}
    elif status == "timeout":
        note = "no end within %.0f s (timeout): stopped" % grid["timeout"]
    else:
        note = "exit code %s" % returncode
    if attempts > 1:
        note = ("%s; " % note if note else "") + (
            "%d attempts (roslaunch could not contact its own master)" % attempts)
    success = status == "ok" and meets(metrics, grid["success"].get(run["scenario"], {}))
    result = dict(run, status=status, success=success, returncode=returncode,
                  wall_s=round(wall, 3), note=note, metrics=metrics, lcm_url=lcm_url,
                  master_port=master_port, netns=use_netns, attempts=attempts)
    tmp = os.path.join(run_dir, "result.json.tmp")
    with open(tmp, "w") as f:
        json.dump(result, f, indent=1, sort_keys=True)
    os.replace(tmp, os.path.join(run_dir, "result.json"))
    return result


def stop(proc, grace_s=KILL_GRACE_S):
    """SIGINT to the run's process group (roslaunch shuts down cleanly), then SIGKILL after
    grace_s. roslaunch starts each node in a session of its own, so a roslaunch killed before
    it stopped them leaves them (and its master) running: give it the time its nodes need."""
    for sig, grace in ((signal.SIGINT, grace_s), (signal.SIGKILL, 5.0)):
        try:
            os.killpg(proc.pid, sig)
        except ProcessLookupError:
            return
        try:
            proc.wait(timeout=grace)
            return
        except subprocess.TimeoutExpired:
            continue


def meets(metrics, bounds):
    for name, b in bounds.items():
        v = metrics.get(name)
        if not isinstance(v, (int, float)) or v != v:
            return False
        if "at_least" in b and v < b["at_least"]:
            return False
        if "at_most" in b and v > b["at_most"]:
            return False
    return True


def _duration(s):
    s = int(round(s))
    return "%dh%02dm%02ds" % (s // 3600, s % 3600 // 60, s % 60) if s >= 3600 else \
        "%dm%02ds" % (s // 60, s % 60)


class Progress:
    def __init__(self, total, done=0, stream=sys.stderr):
        self.total, self.done, self.failed, self.stream = total, done, 0, stream
        self.start, self.lock, self.ran = time.monotonic(), threading.Lock(), 0

    def finished(self, result):
        with self.lock:
            self.done += 1
            self.ran += 1
            self.failed += result["status"] != "ok"
            elapsed = time.monotonic() - self.start
            left = self.total - self.done
            eta = elapsed / self.ran * left if self.ran else 0.0
            self.stream.write("[sweep] %d/%d done (%d failed) elapsed %s ETA %s  last: %s %s\n"
                              % (self.done, self.total, self.failed, _duration(elapsed),
                                 _duration(eta), result["id"], result["status"]))
            self.stream.flush()


def run_all(runs, grid, paths, jobs, progress):
    use_netns = namespaces_available()
    slots = list(range(jobs))
    slot_lock = threading.Lock()

    def work(run):
        with slot_lock:
            slot = slots.pop()
        try:
            result = run_one(run, grid, paths, slot, use_netns)
        finally:
            with slot_lock:
                slots.append(slot)
        progress.finished(result)
        return result

    with ThreadPoolExecutor(max_workers=jobs) as pool:
        return list(pool.map(work, runs))
