#!/usr/bin/env python3
"""Runs the N-vehicle transport with every vehicle under its own ROS master, as on separate
onboard computers, and the world under another: N + 1 masters on this machine, joined only by
the LCM hardware link. One roscore and one roslaunch per master:

  world    launch/include/transport_n_world.launch    MuJoCo world, its flight recorder, judge
  fireflyI launch/include/transport_n_vehicle.launch  vehicle.launch (role master for firefly1,
                                                      slave otherwise) + scenario participant

Sequence: writes OUT_DIR/scene.yaml (config/scenes/transport_n.yaml with N and the payload
mass), starts every master and launch, waits until every vehicle's participant reports its
stack up (OUT_DIR/MAV.ready), checks that no vehicle master knows any other vehicle's (or the
world's) topics, services or nodes and the world's master none of a vehicle's, writes
OUT_DIR/isolation.json (the judge's go: it then loads the world), waits for the judge's
OUT_DIR/metrics.json, checks the isolation once more and tears every process down (also on
failure or a signal). Exit code 0: the run produced metrics, all masters stayed isolated (and,
with --require-completed, the transport completed); 1 otherwise; 2: bad arguments.

  run_transport_n.py --n 4 --seed 3 --out-dir /tmp/pfc_transport_n
  roslaunch passive_force_control sim_transport_n.launch n:=6 seed:=2   (runs this script)
"""
import argparse
import json
import math
import os
import re
import signal
import socket
import subprocess
import sys
import time
import xmlrpc.client

import yaml

from pfc_scenario.outputs import write_json

HERE = os.path.dirname(os.path.abspath(__file__))
PKG = "passive_force_control"
# The generated scene's range (sim::kMinTransportVehicles, kMaxTransportVehicles): refused
# early here so that no stack starts for a scene the world would refuse anyway.
N_RANGE = (3, 6)
WORLD_TOPICS = ("/ground_truth", "/mujoco_world", "/world_manager", "/flight_recorder",
                "/world_markers", "/tf")


def package_root():
    """The source tree: this script's directory's parent (scripts/..), also when installed via
    the devel space's relay (which runs the source file)."""
    return os.path.dirname(HERE)


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def parse_args(argv):
    p = argparse.ArgumentParser(description=__doc__,
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--n", type=int, default=4, help="vehicles: 1 master + N-1 slaves (3..6)")
    p.add_argument("--seed", type=int, default=1)
    p.add_argument("--estimator", choices=("vi", "mocap"), default="vi")
    p.add_argument("--payload", type=float, default=None,
                   help="payload mass in kg (default: the scene's, 1.5 kg)")
    p.add_argument("--mismatch", default="", help="model mismatch fraction (world.launch)")
    p.add_argument("--out-dir", default="/tmp/pfc_transport_n")
    p.add_argument("--scene-config", default=None, help="default config/scenes/transport_n.yaml")
    p.add_argument("--scenario-config", default=None,
                   help="default config/scenarios/transport_n.yaml")
    p.add_argument("--ports", type=int, default=0,
                   help="first of N+1 consecutive ROS master ports (world, firefly1..N); 0 = free ports")
    p.add_argument("--lcm-url", default="",
                   help="LCM URL of the hardware link; default a private port with ttl=0")
    p.add_argument("--timeout", type=float, default=900.0, help="s wall for the whole run")
    p.add_argument("--require-completed", nargs="?", const="true", default="false",
                   choices=("true", "false"),
                   help="exit 1 unless metrics.json says completed = 1")
    # roslaunch appends __name:=... and __log:=...: not ours.
    return p.parse_args([a for a in argv if not a.startswith("__")])


def wire_springs(material, length, n, source):
    """`wires:` overrides of the generated wire1..n: nylon's tension-only spring for a rest
    length `length` (docs/sim.md, "Nylon wires"): k = EA / L0, c = loss_factor k / (2 pi f).
    ValueError naming the key when the material is not positive and finite."""
    if not isinstance(material, dict):
        raise ValueError("%s: wire_material must map axial_stiffness, loss_factor, frequency"
                         % source)
    values = {}
    for key in ("axial_stiffness", "loss_factor", "frequency"):
        v = material.get(key)
        if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v) or v <= 0:
            raise ValueError("%s: wire_material.%s must be a number > 0, got %r" % (source, key, v))
        values[key] = float(v)
    unknown = sorted(set(material) - set(values))
    if unknown:
        raise ValueError("%s: wire_material has unknown keys %s" % (source, unknown))
    k = values["axial_stiffness"] / float(length)
    c = values["loss_factor"] * k / (2.0 * math.pi * values["frequency"])
    return [{"name": "wire%d" % (i + 1), "length": float(length), "stiffness": k, "damping": c}
            for i in range(n)]


def write_scene(args, root):
    src = args.scene_config or os.path.join(root, "config/scenes/transport_n.yaml")
    if not os.path.isfile(src):
        raise ValueError("--scene-config %s: no such file" % src)
    with open(src) as f:
        scene = yaml.safe_load(f)
    w = scene.get("world") if isinstance(scene, dict) else None
    if not isinstance(w, dict) or not isinstance(w.get("transport_n"), dict):
        raise ValueError("--scene-config %s: needs a world.transport_n mapping (the generated "
                         "scene's geometry, config/scenes/transport_n.yaml)" % src)
    missing = [k for k in ("wire_length",) if k not in w["transport_n"]] + [
        k for k in ("models_directory", "firefly_parameters") if k not in w]
    if missing:
        raise ValueError("--scene-config %s: lacks %s" % (src, ", ".join(missing)))
    w["transport_n"]["vehicle_count"] = args.n
    if args.payload is not None:
        w["transport_n"]["payload_mass"] = args.payload
    material = scene.pop("wire_material", None)
    if material is not None:
        w["wires"] = wire_springs(material, w["transport_n"]["wire_length"], args.n, src)
    base = os.path.dirname(os.path.abspath(src))
    for key in ("models_directory", "firefly_parameters"):
        w[key] = os.path.normpath(os.path.join(base, w[key]))
    path = os.path.join(args.out_dir, "scene.yaml")
    with open(path, "w") as f:
        f.write("# Generated by run_transport_n.py from %s\n" % src)
        yaml.safe_dump(scene, f, default_flow_style=None, sort_keys=False)
    return path


CORE_ATTEMPTS = 3


def start_master(master, retry):
    """Waits for master's roscore (started); one that exits at start-up (its free port taken
    meanwhile by another process, or it could not contact itself on a loaded machine) is
    started again on another free port, at most CORE_ATTEMPTS times in all, when the ports were
    chosen here (retry); a port given by --ports is not changed."""
    for attempt in range(1, CORE_ATTEMPTS + 1):
        try:
            master.wait_core()
            return
        except RuntimeError as e:
            if not retry or attempt == CORE_ATTEMPTS:
                raise
            print("run_transport_n: %s; starting it again on another port (attempt %d of %d)"
                  % (e, attempt + 1, CORE_ATTEMPTS), flush=True)
            stop_all([master], grace=5.0)
            master.use_port(free_port())
            master.start_core()


class Master:
    """One ROS master (roscore) and one roslaunch on it, each in its own process group."""

    def __init__(self, name, port, out_dir):
        self.name = name
        self.log_dir = os.path.join(out_dir, "ros", name)
        os.makedirs(self.log_dir, exist_ok=True)
        self.core = None
        self.launch = None
        self.use_port(port)

    def use_port(self, port):
        self.port = port
        self.uri = "http://127.0.0.1:%d" % port
        self.env = dict(os.environ, ROS_MASTER_URI=self.uri, ROS_HOME=self.log_dir,
                        ROS_LOG_DIR=self.log_dir, ROS_IP="127.0.0.1")
        self.env.pop("ROS_HOSTNAME", None)
        self.env["PATH"] = "/usr/bin:/bin:" + self.env.get("PATH", "")

    def start_core(self):
        self.core = subprocess.Popen(["roscore", "-p", str(self.port)], env=self.env,
                                     stdout=open(os.path.join(self.log_dir, "roscore.out"), "w"),
                                     stderr=subprocess.STDOUT, start_new_session=True)

    def wait_core(self, timeout=60.0):
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline:
            if self.core.poll() is not None:
                raise RuntimeError("%s: roscore on port %d exited (%s)" % (
                    self.name, self.port, self.core.returncode))
            try:
                code, _, _ = self.proxy().getPid("/run_transport_n")
                if code == 1:
                    return
            except OSError:
                pass
            time.sleep(0.1)
        raise RuntimeError("%s: no master on port %d after %.0f s" % (self.name, self.port, timeout))

    def start_launch(self, launch_file, launch_args, echo):
        cmd = ["roslaunch", "--wait", "-p", str(self.port), launch_file] + [
            "%s:=%s" % kv for kv in launch_args.items()]
        out = None if echo else open(os.path.join(self.log_dir, "roslaunch.out"), "w")
        self.launch = subprocess.Popen(cmd, env=self.env, stdout=out,
                                       stderr=subprocess.STDOUT if out else None,
                                       start_new_session=True)

    def proxy(self):
        return xmlrpc.client.ServerProxy(self.uri)

    def graph(self):
        """(nodes, topics, services) names known to this master."""
        code, msg, (pubs, subs, srvs) = self.proxy().getSystemState("/run_transport_n")
        if code != 1:
            raise RuntimeError("%s: getSystemState failed: %s" % (self.name, msg))
        topics = {t for t, _ in pubs} | {t for t, _ in subs}
        nodes = {n for _, ns in list(pubs) + list(subs) + list(srvs) for n in ns}
        services = {s for s, _ in srvs}
        return nodes, topics, services

    def processes(self):
        return [p for p in (self.launch, self.core) if p is not None]

    def stop(self):
        stop_all([self])


def stop_all(masters, grace=12.0):
    """Stops every master's roslaunch and roscore at once: SIGINT to each process group, one
    shared grace period, then SIGKILL to what is left. While it runs, SIGINT and SIGTERM are
    ignored: roslaunch (or rostest) escalates to SIGTERM 15 s after its SIGINT and to SIGKILL 2 s
    later, and a teardown cut short left vehicle stacks and masters running; the grace (12 s)
    ends before that."""
    previous = {sig: signal.signal(sig, signal.SIG_IGN) for sig in (signal.SIGINT, signal.SIGTERM)}
    try:
        procs = [p for m in masters for p in m.processes()]
        for proc in procs:
            if proc.poll() is None:
                try:
                    os.killpg(proc.pid, signal.SIGINT)
                except ProcessLookupError:
                    pass
        deadline = time.monotonic() + grace
        for proc in procs:
            try:
                proc.wait(timeout=max(0.0, deadline - time.monotonic()))
            except subprocess.TimeoutExpired:
                pass
        for proc in procs:
            if proc.poll() is None:
                try:
                    os.killpg(proc.pid, signal.SIGKILL)
                except ProcessLookupError:
                    pass
                proc.wait()
    finally:
        for sig, handler in previous.items():
            signal.signal(sig, handler)


def isolation_violations(world, vehicles):
    """Names a master knows that belong to another master's side: for a vehicle, any other
    vehicle's or the world's; for the world, any vehicle's."""
    out = []
    names = [v.name for v in vehicles]
    for m in vehicles:
        nodes, topics, services = m.graph()
        others = [n for n in names if n != m.name]
        for kind, items in (("node", nodes), ("topic", topics), ("service", services)):
            for item in sorted(items):
                if any(re.search(r"(^|/)%s(/|$)" % o, item) for o in others) or \
                        item.startswith(WORLD_TOPICS):
                    out.append("%s master knows %s %s" % (m.name, kind, item))
    nodes, topics, services = world.graph()
    for kind, items in (("node", nodes), ("topic", topics), ("service", services)):
        for item in sorted(items):
            if any(re.search(r"(^|/)%s(/|$)" % n, item) and not item.startswith(WORLD_TOPICS)
                   for n in names):
                out.append("world master knows %s %s" % (kind, item))
    return out


def run(args):
    root = package_root()
    os.makedirs(args.out_dir, exist_ok=True)
    names = ["firefly%d" % (i + 1) for i in range(args.n)]
    for stale in ["metrics.json", "isolation.json", "world.bag"] + [
            "%s%s" % (n, s) for n in names for s in (".ready", ".log_closed", ".bag")]:
        path = os.path.join(args.out_dir, stale)
        if os.path.exists(path):
            os.remove(path)
    scene = write_scene(args, root)
    scenario = args.scenario_config or os.path.join(root, "config/scenarios/transport_n.yaml")
    lcm_url = args.lcm_url or "udpm://239.255.76.67:%d?ttl=0" % (20000 + os.getpid() % 20000)
    ports = [free_port() for _ in range(args.n + 1)] if args.ports == 0 else [
        args.ports + i for i in range(args.n + 1)]
    world = Master("world", ports[0], args.out_dir)
    vehicles = [Master(n, p, args.out_dir) for n, p in zip(names, ports[1:])]
    masters = [world] + vehicles
    record = ["/ground_truth/payload/pose:geometry_msgs/PoseStamped",
              "/ground_truth/wire_tensions:std_msgs/Float64MultiArray"]
    for n in names:
        record += ["/ground_truth/%s/odometry:nav_msgs/Odometry" % n,
                   "/ground_truth/%s/external_wrench:geometry_msgs/WrenchStamped" % n]
    go_file = os.path.join(args.out_dir, "isolation.json")
    metrics_path = os.path.join(args.out_dir, "metrics.json")
    print("run_transport_n: %d vehicles, seed %d, LCM %s; masters: %s" % (
        args.n, args.seed, lcm_url, ", ".join("%s :%d" % (m.name, m.port) for m in masters)),
        flush=True)
    deadline = time.monotonic() + args.timeout
    try:
        for m in masters:
            m.start_core()
        for m in masters:
            start_master(m, retry=args.ports == 0)
        world.start_launch(os.path.join(root, "launch/include/transport_n_world.launch"), {
            "out_dir": args.out_dir, "vehicles": args.n, "world_config": scene,
            "scenario_config": scenario, "seed": args.seed, "estimator": args.estimator,
            "lcm_url": lcm_url, "record_topics": " ".join(record), "go_file": go_file,
            "mismatch": args.mismatch}, echo=True)
        for v in vehicles:
            v.start_launch(os.path.join(root, "launch/include/transport_n_vehicle.launch"), {
                "mav_name": v.name, "role": "master" if v.name == names[0] else "slave",
                "out_dir": args.out_dir, "scenario_config": scenario,
                "estimator": args.estimator, "lcm_url": lcm_url}, echo=False)

        def check_alive(judge_may_end=False):
            for m in masters:
                if m.core.poll() is not None:
                    raise RuntimeError("%s: roscore exited" % m.name)
                if m.launch.poll() is not None and not (judge_may_end and m is world):
                    raise RuntimeError("%s: roslaunch exited (code %s), see %s" % (
                        m.name, m.launch.returncode, m.log_dir))
            if time.monotonic() > deadline:
                raise RuntimeError("timeout after %.0f s" % args.timeout)

        ready = [os.path.join(args.out_dir, n + ".ready") for n in names]
        while not all(os.path.exists(r) for r in ready):
            check_alive()
            time.sleep(0.2)
        violations = isolation_violations(world, vehicles)
        write_json(go_file, {"masters_checked": len(masters), "violations": violations,
                             "ports": {m.name: m.port for m in masters}})
        print("run_transport_n: every stack is up; isolation: %d violations" % len(violations),
              flush=True)
        while not os.path.exists(metrics_path):
            check_alive(judge_may_end=True)
            if world.launch.poll() is not None:
                break
            time.sleep(0.5)
        if not os.path.exists(metrics_path):
            raise RuntimeError("the judge ended without metrics.json (code %s)" %
                               world.launch.returncode)
        violations_after = isolation_violations(world, vehicles)
        for v in violations + violations_after:
            print("run_transport_n: ISOLATION: %s" % v, flush=True)
        with open(metrics_path) as f:
            metrics = json.load(f)
        print("run_transport_n: metrics %s" % json.dumps(metrics, sort_keys=True), flush=True)
        if violations or violations_after:
            return 1
        if args.require_completed == "true" and metrics.get("completed") != 1.0:
            print("run_transport_n: the transport did not complete", flush=True)
            return 1
        return 0
    finally:
        stop_all(masters)


def main(argv):
    args = parse_args(argv)
    if not N_RANGE[0] <= args.n <= N_RANGE[1]:
        print("run_transport_n: --n must be in [%d, %d] (the generated scene's range), got %d"
              % (N_RANGE + (args.n,)), file=sys.stderr)
        return 2
    if args.payload is not None and not args.payload > 0.0:
        print("run_transport_n: --payload must be > 0 kg", file=sys.stderr)
        return 2
    scenario = args.scenario_config
    if scenario and not os.path.isfile(scenario):
        print("run_transport_n: --scenario-config %s: no such file" % scenario, file=sys.stderr)
        return 2
    try:  # the scene is written before any master starts: a bad one ends here
        os.makedirs(args.out_dir, exist_ok=True)
        write_scene(args, package_root())
    except (ValueError, yaml.YAMLError) as e:
        print("run_transport_n: %s" % e, file=sys.stderr)
        return 2
    stop = {"signal": None}

    def on_signal(signum, _frame):
        stop["signal"] = signum
        raise KeyboardInterrupt

    signal.signal(signal.SIGTERM, on_signal)
    try:
        return run(args)
    except KeyboardInterrupt:
        print("run_transport_n: interrupted; everything torn down", file=sys.stderr)
        return 1
    except Exception as e:  # noqa: any failure tears down and exits non-zero
        print("run_transport_n: FAILED: %s" % e, file=sys.stderr)
        return 1


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
