"""Start-up and shut-down of a lockstep scenario: wait until every observer and the vehicle
stack have subscribed, then load the MujocoWorld nodelet (so no second of the run is missed at
many times real time), run until a sim time, and unload the world again."""
import contextlib
import signal
import subprocess
import time

import rosgraph
import rospy

from . import bag
from . import trajectory

# What the vehicle manager subscribes once the whole stack driven by desired poses and
# trajectories is up (admittance controller, force estimator, MPC, hardware bridge).
ADMITTANCE_STACK_INPUTS = ("desired_pose", "desired_trajectory", "rotor_speeds",
                           "command/attitude_thrust")


REFUSED = "configuration refused"  # every component's ERROR diagnostic when it refuses (docs)


class ComponentRefusals:
    """Listens on /diagnostics for any component's refusal of its configuration (ERROR status
    "configuration refused", value `error` = the reason): a stack that refused will never
    subscribe, so a driver waiting for it fails at once with the reason instead of waiting."""

    def __init__(self):
        from diagnostic_msgs.msg import DiagnosticArray
        self.refusals = {}
        self.heard = set()  # every status name heard (diagnostic_updater: "<node>: <name>")
        self._sub = rospy.Subscriber("/diagnostics", DiagnosticArray, self._on, queue_size=50)

    def _on(self, msg):
        for st in msg.status:
            self.heard.add(st.name)
            if st.message == REFUSED:
                values = {kv.key: kv.value for kv in st.values}
                self.refusals.setdefault(st.name, values.get("error", st.message))

    def reason(self, suffix):
        """The reason of the first refusal by a component whose status name ends with `suffix`
        (e.g. WORLD_DIAGNOSTIC), else None."""
        for name, why in sorted(self.refusals.items()):
            if name.endswith(suffix):
                return why
        return None

    @staticmethod
    def node_of(status_name):
        """The node that published a status, with its leading slash: diagnostic_updater names
        a status "<node>: <task>" with the node's name without the slash."""
        return "/" + status_name.split(":", 1)[0].strip().lstrip("/")

    def check(self):
        """RuntimeError naming every refusing component and its reason, if any refused."""
        if self.refusals:
            raise RuntimeError("configuration refused: " + "; ".join(
                "%s: %s" % kv for kv in sorted(self.refusals.items())))

    def close(self):
        self._sub.unregister()


_refusals = None


def component_refusals():
    """The driver's one ComponentRefusals listener (made at first use, after init_node)."""
    global _refusals
    if _refusals is None:
        _refusals = ComponentRefusals()
    return _refusals


def wait_until_subscribed(node, topic, timeout=120.0):
    """Blocks until `node` has subscribed `topic` at the master. RuntimeError at once when a
    component refused its configuration (its ERROR diagnostic), and on timeout."""
    refusals = component_refusals()
    master = rosgraph.Master(rospy.get_name())
    deadline = time.monotonic() + timeout
    while not rospy.is_shutdown():
        _, subscribers, _ = master.getSystemState()
        if any(t == topic and node in nodes for t, nodes in subscribers):
            return
        refusals.check()
        if time.monotonic() > deadline:
            raise RuntimeError("%s did not subscribe %s within %.0f s" % (node, topic, timeout))
        time.sleep(0.1)


def wait_for_vehicle_stack(mav, topics, recorder=None, recorder_topic=None, timeout=120.0,
                           publishers=()):
    """Waits for the recorder (if any), for the vehicle manager `/<mav>/<mav>_manager` to
    subscribe each of `topics` (relative to the vehicle namespace) and for each of the driver's
    `publishers` to have a subscriber connected."""
    if recorder:
        wait_until_subscribed(recorder, recorder_topic, timeout)
    manager = "/%s/%s_manager" % (mav, mav)
    for topic in topics:
        wait_until_subscribed(manager, "/%s/%s" % (mav, topic), timeout)
    wait_for_component_diagnostics(mav, timeout)
    for publisher in publishers:
        wait_for_publisher_connections(publisher)


# The nodelets of a vehicle stack that report their configuration on /diagnostics (docs).
STACK_COMPONENTS = ("force_estimator", "admittance_controller", "linear_mpc")


def wait_for_component_diagnostics(mav, timeout=120.0):
    """Blocks until every stack component of `mav` that is running (a node /<mav>/<component>)
    has reported on /diagnostics, and raises RuntimeError with the reason if any refused its
    configuration: the recorder subscribes the stack's topics too, so subscriptions alone do
    not prove that the stack came up."""
    refusals = component_refusals()
    master = rosgraph.Master(rospy.get_name())
    publishers, _, _ = master.getSystemState()
    nodes = {n for t, ns in publishers for n in ns}
    expected = [n for n in ("/%s/%s" % (mav, c) for c in STACK_COMPONENTS) if n in nodes]
    deadline = time.monotonic() + timeout
    while not rospy.is_shutdown():
        refusals.check()
        heard = {ComponentRefusals.node_of(name) for name in list(refusals.heard)}
        missing = [n for n in expected if n not in heard]
        if not missing:
            return
        if time.monotonic() > deadline:
            raise RuntimeError("no diagnostics from %s within %.0f s" % (missing, timeout))
        time.sleep(0.05)


def wait_for_admittance_stack(mav, hold_position, recorder, recorder_topic):
    """Holds `mav` at hold_position (latched desired pose), then waits until the recorder has
    subscribed recorder_topic and the admittance-driven stack (ADMITTANCE_STACK_INPUTS) is up
    and connected to the driver's desired pose and trajectory. Returns (trajectory publisher,
    hold publisher); keep both."""
    trajectory_pub = trajectory.trajectory_publisher(mav)
    hold_pub = trajectory.hold_at(mav, hold_position)
    wait_for_vehicle_stack(mav, ADMITTANCE_STACK_INPUTS, recorder, recorder_topic,
                           publishers=(hold_pub, trajectory_pub))
    return trajectory_pub, hold_pub


def nodelet_loader():
    """The path of pfc_nodelet_loader (a `nodelet load` without the bond, docs/faults.md)."""
    import roslib.packages
    found = roslib.packages.find_node("passive_force_control", "pfc_nodelet_loader")
    if not found:
        raise RuntimeError("pfc_nodelet_loader not found: is the package built and sourced?")
    return found[0]


def start_world(manager, name):
    """Loads the MujocoWorld nodelet `name` (private parameters set by the launch file) with
    pfc_nodelet_loader: no bond whose heartbeat timeout could unload the world mid-run."""
    return subprocess.Popen([nodelet_loader(), "passive_force_control/MujocoWorld", manager,
                             "__name:=" + name])


def start_world_from_params(tag):
    """Loads the world named by the private parameters ~world_nodelet (default mujoco_world)
    into ~world_manager (default /world_manager)."""
    manager = rospy.get_param("~world_manager", "/world_manager")
    rospy.loginfo("%s: stack up; loading the world into %s", tag, manager)
    return start_world(manager, rospy.get_param("~world_nodelet", "mujoco_world"))


class WorldLoader:
    """The world nodelet's loader process, replaceable (world_restart loads the world again
    with a new loader): poll, returncode, send_signal, wait and kill act on the current one."""

    def __init__(self, process):
        self.process = process

    def replace(self, process):
        self.process = process

    def poll(self):
        return self.process.poll()

    @property
    def returncode(self):
        return self.process.returncode

    def send_signal(self, sig):
        self.process.send_signal(sig)

    def wait(self, timeout=None):
        return self.process.wait(timeout=timeout)

    def kill(self):
        self.process.kill()


_current_world = None


def current_world():
    """The WorldLoader of the running loaded_world context (None outside one)."""
    return _current_world


@contextlib.contextmanager
def loaded_world(tag, recorder=None, recorded_topics=(), wait_for_clock=True):
    """Context of a run: loads the world (start_world_from_params), waits until sim time runs
    (unless wait_for_clock is False: a world that waits at its first steps for the scenario's
    input) and `recorder` has a live connection on each of `recorded_topics` (each connects on
    its own), yields the loader (a WorldLoader, also current_world()) and unloads the world on
    the way out, also on errors."""
    global _current_world
    world = WorldLoader(start_world_from_params(tag))
    _current_world = world
    try:
        if wait_for_clock:
            bag.wait_for_sim_time()
        for topic in recorded_topics:
            wait_until_connected(recorder, topic)
        yield world
    finally:
        _current_world = None
        stop_world(world)


def stop_world(process):
    """Unloads the world (the loader unloads its nodelet on SIGINT)."""
    if process.poll() is None:
        process.send_signal(signal.SIGINT)
        try:
            process.wait(timeout=10.0)
        except subprocess.TimeoutExpired:
            process.kill()


WORLD_DIAGNOSTIC = "MuJoCo world"  # the world nodelet's diagnostic status name (its suffix)


def start_positions(names, world_process=None, world="/mujoco_world", timeout=60.0):
    """{name: (x, y, z)} of every vehicle at t = 0, from the world's ~initial_state parameters
    (set before its first step): the plan does not depend on when the driver starts.

    Fails fast with a clear RuntimeError: at once when the world refused its configuration (its
    ERROR diagnostic) or its loader `world_process` exited, when a vehicle of `names` is not in
    the world, and after `timeout` wall s without ~initial_state. Refusals come from the driver's
    one listener (component_refusals()); make it before loading the world so that no report is
    missed."""
    key = world + "/initial_state/vehicles"
    refusals = component_refusals()
    deadline = time.monotonic() + timeout
    while not rospy.has_param(key):
        if rospy.is_shutdown():
            raise rospy.ROSInterruptException("shutdown while waiting for %s" % key)
        reason = refusals.reason(WORLD_DIAGNOSTIC)
        if reason is not None:
            raise RuntimeError("the world refused its configuration (%s): no %s" % (reason, key))
        if world_process is not None and world_process.poll() is not None:
            raise RuntimeError("the world nodelet loader exited (code %s) before setting %s"
                               % (world_process.returncode, key))
        if time.monotonic() > deadline:
            raise RuntimeError("no %s after %.0f s: is the world loaded?" % (key, timeout))
        time.sleep(0.005)
    known = list(rospy.get_param(key))
    missing = [n for n in names if n not in known]
    if missing:
        raise RuntimeError("the world has no vehicle %s (it has %s)" % (missing, known))
    out = {}
    for n in names:
        p = rospy.get_param("%s/initial_state/%s/position" % (world, n), None)
        if not (isinstance(p, list) and len(p) == 3 and all(isinstance(v, (int, float)) for v in p)):
            raise RuntimeError("%s/initial_state/%s/position is %r, not 3 numbers" % (world, n, p))
        out[n] = tuple(float(v) for v in p)
    return out


class WallClock:
    """Wall-clock seconds of a run and its real-time factor (sim s / wall s): a machine figure,
    never a flight metric (the determinism check leaves `real_time_factor` out)."""

    def __init__(self):
        self.wall0 = time.monotonic()
        self.sim0 = rospy.Time.now().to_sec()

    def real_time_factor(self):
        wall = time.monotonic() - self.wall0
        return (rospy.Time.now().to_sec() - self.sim0) / max(wall, 1e-9)


def fly_planned(tag, mavs, stack_inputs, publishers, plan, from_initial_state=True,
                on_tick=None):
    """The lockstep scenario's run, no input on wall-clock timing: waits until every vehicle
    manager `/<mav>/<mav>_manager` has subscribed `stack_inputs` and each publisher in
    `publishers` ({mav: [publisher]}) has a subscriber, loads the world (it waits at step 0 for
    the stacks' first commands), calls plan(starts) with the world's initial vehicle positions
    ({mav: (x, y, z)}) -> ({publisher: message}, end_time [s sim], result), publishes every
    message and runs until end_time. A plan that does not need the initial state
    (from_initial_state False: plan(None)) is published before the world is loaded, so it is
    there before the first step whatever the machine's load; the world's initial state is then
    only checked (every vehicle in it). on_tick(now) is called in the run loop (run_until),
    e.g. restart.StackRestarter's. Returns (result, real-time factor), None on ROS shutdown."""
    for mav in mavs:
        wait_for_vehicle_stack(mav, stack_inputs, publishers=publishers.get(mav, ()))
    early = None
    if not from_initial_state:
        early = plan(None)
        for publisher, message in early[0].items():
            publisher.publish(message)
    component_refusals()  # subscribed before the world exists: no report is missed
    with loaded_world(tag, wait_for_clock=False) as world:
        starts = start_positions(mavs, world_process=world)
        if early is None:
            messages, end_time, result = plan(starts)
            for publisher, message in messages.items():
                publisher.publish(message)
        else:
            _, end_time, result = early
        clock = WallClock()
        if not run_until(end_time, world, tag, on_tick=on_tick):
            return None
        return result, clock.real_time_factor()


def run_until(end_time, world, tag, on_tick=None, log_period=10.0, pace=None):
    """Sleeps until sim time reaches end_time; on_tick(now) is called every loop, pace() sleeps
    between loops (default 5 ms wall; e.g. a rospy.Rate's sleep). Raises RuntimeError if the
    world loader (None: not ours) dies. Returns False on ROS shutdown."""
    last_log = -1e9
    while not rospy.is_shutdown():
        now = rospy.Time.now().to_sec()
        if now >= end_time:
            return True
        if now - last_log > log_period:
            rospy.loginfo("%s: sim time %.1f / %.1f s", tag, now, end_time)
            last_log = now
        if world is not None and world.poll() is not None:
            raise RuntimeError("the world nodelet loader exited (code %s)" % world.returncode)
        if on_tick is not None:
            on_tick(now)
        if pace is not None:
            pace()
        else:
            time.sleep(0.005)
    return False


def wait_until_connected(node, topic, timeout=120.0):
    """Blocks until `node` (e.g. a rosbag recorder) has a live inbound connection on `topic`
    (its XML-RPC getBusInfo), i.e. it really receives the topic, not just subscribed at the
    master. At many times real time the difference is seconds of sim time."""
    import xmlrpc.client

    master = rosgraph.Master(rospy.get_name())
    deadline = time.monotonic() + timeout
    while not rospy.is_shutdown():
        try:
            api = master.lookupNode(node)
            code, _, info = xmlrpc.client.ServerProxy(api).getBusInfo(rospy.get_name())
            if code == 1 and any(len(c) >= 6 and c[4] == topic and c[2] == "i" and c[5]
                                 for c in info):
                return
        except Exception:  # node not registered yet, or busy: retry
            pass
        if time.monotonic() > deadline:
            raise RuntimeError("%s has no connection on %s within %.0f s" % (node, topic, timeout))
        time.sleep(0.05)


def wait_for_publisher_connections(publisher, count=1, timeout=60.0):
    """Blocks until a rospy publisher has `count` subscribers connected."""
    deadline = time.monotonic() + timeout
    while not rospy.is_shutdown() and publisher.get_num_connections() < count:
        if time.monotonic() > deadline:
            raise RuntimeError("nobody connected to %s within %.0f s" % (publisher.name, timeout))
        time.sleep(0.02)


def wait_for(predicate, timeout, world, what, detail=None):
    """Polls predicate() until true; RuntimeError after `timeout` s of sim time (with detail(),
    if given, in the message) or if the world loader exits."""
    deadline = rospy.Time.now().to_sec() + timeout
    while not rospy.is_shutdown() and not predicate():
        if rospy.Time.now().to_sec() > deadline:
            raise RuntimeError("%s did not happen within %.1f s (sim)%s" % (
                what, timeout, "" if detail is None else ": " + detail()))
        if world is not None and world.poll() is not None:
            raise RuntimeError("the world nodelet loader exited (code %s)" % world.returncode)
        time.sleep(0.002)


def wait_or_log(predicate, timeout, world, what, tag):
    """wait_for() that logs a timeout as an error and returns False instead of raising: the
    run goes on and its metrics say what happened. A dead world loader still raises."""
    try:
        wait_for(predicate, timeout, world, what)
        return True
    except RuntimeError as e:
        if world is not None and world.poll() is not None:
            raise
        rospy.logerr("%s: %s", tag, e)
        return False
