"""The harness side of the `stack_restart` fault (docs/faults.md): kill the target vehicle's
nodelet manager by its pid when sim time reaches the fault's start; roslaunch respawns it
(vehicle.launch respawn:=true) and the world, which withholds the vehicle's states in the
window, waits after it for the new stack's first answer (a start-up handshake).

The plan reaches the restarted stack again through the driver's latched publishers (the MPC's
reference_trajectory, the admittance's desired_trajectory and desired pose): a latched
publisher hands its last message to every new subscriber. The vehicle's flight recorder runs
in the killed manager: before the kill its ~bag_file parameter is pointed at a second file
(restart_bag_path), so the respawned recorder does not overwrite the first bag, and the judges
read both (vehicle_bags)."""
import os
import signal
import time
import xmlrpc.client

import rosgraph
import rospy

NAME = "stack_restart"
# How the manager is stopped (the drivers' ~stack_restart_signal): INT is a clean stop (the
# manager unloads its nodelets, the first bag closes), KILL a crash (nothing runs down: the
# first bag is left BAG.active, recovered by reindexing, recover_active_bag).
KILL_SIGNALS = {"INT": signal.SIGINT, "KILL": signal.SIGKILL}


def kill_signal(name):
    """The signal of ~stack_restart_signal; ValueError naming the parameter otherwise."""
    if name not in KILL_SIGNALS:
        raise ValueError("~stack_restart_signal must be one of %s, got %r"
                         % ("/".join(sorted(KILL_SIGNALS)), name))
    return KILL_SIGNALS[name]


def restart_bag_path(out_dir, mav, n=1):
    """The n-th restarted recorder's bag of `mav`: OUT/<mav>.restartN.bag."""
    return os.path.join(out_dir, "%s.restart%d.bag" % (mav, n))


def restart_faults(faults, default_target):
    """[(target, start, end)] of the stack_restart faults in `faults` (fault_outcome.run_faults
    dicts); an empty target is the first vehicle, `default_target`."""
    out = []
    for f in faults:
        if str(f.get("name")) != NAME:
            continue
        start = float(f.get("start", 0.0) or 0.0)
        duration = float(f.get("duration", 0.0) or 0.0)
        out.append((str(f.get("target", "") or "") or default_target, start, start + duration))
    return out


def vehicle_bags(out_dir, mav, faults, default_target):
    """The flight logs of `mav`, in order: OUT/<mav>.bag and one per stack_restart of it."""
    n = sum(1 for target, _, _ in restart_faults(faults, default_target) if target == mav)
    return [os.path.join(out_dir, mav + ".bag")] + [
        restart_bag_path(out_dir, mav, i + 1) for i in range(n)]


def node_pid(node, timeout=10.0):
    """The pid of a ROS node (its XML-RPC getPid)."""
    master = rosgraph.Master(rospy.get_name())
    deadline = time.monotonic() + timeout
    while True:
        try:
            code, _, pid = xmlrpc.client.ServerProxy(master.lookupNode(node)).getPid(
                rospy.get_name())
            if code == 1:
                return int(pid)
        except Exception:  # not registered yet, or busy: retry
            pass
        if time.monotonic() > deadline:
            raise RuntimeError("%s: no pid for %s within %.0f s" % (NAME, node, timeout))
        time.sleep(0.05)


def alive(pid):
    try:
        os.kill(pid, 0)
        return True
    except ProcessLookupError:
        return False
    except PermissionError:
        return True


def rebased_plan(msg, t0):
    """A MultiDOFJointTrajectory planned from sim time 0 (header stamp 0) as the same plan from
    sim time t0 on: stamped t0 (a stamp of 0 would mean "now" to the receiver, and the
    restarted stack's now is not t = 0), its first point the plan at t0 (linear interpolation
    of position, velocity and acceleration, as the MPC samples it), then every later point."""
    import copy
    import rospy as _rospy
    base = msg.header.stamp.to_sec()  # 0 for the scenarios' plans (planned from t = 0)
    times = [base + p.time_from_start.to_sec() for p in msg.points]
    out = copy.deepcopy(msg)
    out.header.stamp = _rospy.Time.from_sec(t0)
    later = [i for i, t in enumerate(times) if t > t0]
    before = [i for i, t in enumerate(times) if t <= t0]
    first = copy.deepcopy(msg.points[before[-1] if before else 0])
    if before and later:
        a, b = msg.points[before[-1]], msg.points[later[0]]
        w = (t0 - times[before[-1]]) / (times[later[0]] - times[before[-1]])

        def mix(u, v):
            return u + w * (v - u)
        pairs = [(a.transforms, b.transforms, first.transforms, "translation")]
        pairs += [(a.velocities, b.velocities, first.velocities, "linear"),
                  (a.accelerations, b.accelerations, first.accelerations, "linear")]
        for xs, ys, outs, attr in pairs:
            for x, y, o in zip(xs, ys, outs):  # empty lists (no velocities) stay empty
                src, dst, field = getattr(x, attr), getattr(y, attr), getattr(o, attr)
                field.x, field.y, field.z = mix(src.x, dst.x), mix(src.y, dst.y), mix(src.z, dst.z)
    first.time_from_start = _rospy.Duration(0)
    out.points = [first] + [copy.deepcopy(msg.points[i]) for i in later]
    for p, i in zip(out.points[1:], later):
        p.time_from_start = _rospy.Duration.from_sec(times[i] - t0)
    return out


class StackRestarter:
    """on_tick(now) of the driver's run loop (stack.run_until): kills each stack_restart
    target's manager once sim time reaches its start. A kill that comes after the window's
    end would let the old stack answer the world's handshake: that run is refused
    (RuntimeError), never judged as a restart."""

    def __init__(self, faults, default_target, out_dir, tag, signal_name="INT"):
        self.signal = kill_signal(signal_name)
        self.crashed = self.signal == signal.SIGKILL  # its recorders' bags need recovery
        self.pending = sorted(restart_faults(faults, default_target), key=lambda f: f[1])
        self.out_dir = out_dir
        self.tag = tag
        self.count = {}
        self.prepared = None  # pid of the next target's manager
        self.last_end = -1.0
        self.plans = {}  # mav -> [(publisher, message planned from t = 0)]

    def set_plan(self, mav, publisher, message):
        """The plan the driver sent `mav` on a latched `publisher`: at a kill the publisher is
        replaced by a new one that latches the plan re-based to the window's end (the restarted
        stack's first step), so the new stack gets exactly that and nothing older."""
        self.plans.setdefault(mav, []).append((publisher, message))
        self.log = []  # (target, sim time of the kill, pid, wall s until the process was gone)

    def on_tick(self, now):
        # Prepared once the previous window is over (a respawned manager has a new pid).
        if self.pending and self.prepared is None and now >= self.last_end:
            self.prepare(self.pending[0][0])
        if self.pending and self.prepared is not None and now >= self.pending[0][1]:
            target, _, end = self.pending.pop(0)
            self.kill(target, end)
            self.last_end = end

    def prepare(self, mav):
        """Ahead of the kill: the manager's pid, and the respawned recorder's bag (its loader
        reads ~bag_file anew: a second file, not the first; the running one read it at load)."""
        n = self.count.get(mav, 0) + 1
        self.count[mav] = n
        rospy.set_param("/%s/flight_recorder/bag_file" % mav,
                        restart_bag_path(self.out_dir, mav, n))
        self.prepared = node_pid("/%s/%s_manager" % (mav, mav))

    def kill(self, mav, window_end):
        manager = "/%s/%s_manager" % (mav, mav)
        pid, self.prepared = self.prepared, None
        t_kill = rospy.Time.now().to_sec()
        if t_kill >= window_end:
            raise RuntimeError("%s: sim time %.3f s already at the window's end %.3f s before "
                               "the kill of %s" % (NAME, t_kill, window_end, manager))
        wall0 = time.monotonic()
        os.kill(pid, self.signal)
        # The old plan's latched publisher would hand the new stack a plan stamped 0 ("now"):
        # replaced at once by one latching the plan from the window's end.
        replaced = []
        for publisher, message in self.plans.get(mav, []):
            topic = publisher.resolved_name  # cleared by unregister()
            publisher.unregister()
            fresh = rospy.Publisher(topic, type(message), queue_size=1, latch=True)
            fresh.publish(rebased_plan(message, window_end))
            replaced.append((fresh, message))
        self.plans[mav] = replaced
        rospy.loginfo("%s: %s (pid %d) sent signal %d at t = %.3f s", self.tag, manager, pid,
                      self.signal, t_kill)
        while alive(pid) and time.monotonic() - wall0 < 30.0:
            time.sleep(0.01)
        if alive(pid):
            os.kill(pid, signal.SIGKILL)
        gone = time.monotonic() - wall0
        rospy.loginfo("%s: %s gone after %.2f s wall (sim t = %.3f s); roslaunch respawns it",
                      self.tag, manager, gone, rospy.Time.now().to_sec())
        self.log.append((mav, t_kill, pid, gone))


def recover_active_bag(path):
    """A crashed recorder's BAG.active (never closed: no index) reindexed into BAG, as `rosbag
    reindex` does; what its writer had not written yet is lost. Returns the messages recovered.
    RuntimeError if there is nothing to recover."""
    import rosbag
    active = path + ".active"
    if not os.path.exists(active):
        raise RuntimeError("%s: neither %s nor %s.active exists" % (NAME, path, path))
    with rosbag.Bag(active, "a", allow_unindexed=True) as b:
        for _ in b.reindex():
            pass
    os.rename(active, path)
    with rosbag.Bag(path) as b:
        return b.get_message_count()


def flight_logs(out_dir, mavs, faults, default_target, crashed=False):
    """([(close service, bag path)] of the recorders running at the end, [earlier bags]):
    bag.flight_logs with each restarted vehicle's last bag, and the bags its killed recorders
    left. After a clean stop (crashed False) each must have been closed by its manager:
    RuntimeError if one is missing or left BAG.active (its log up to the fault would be
    incomplete). After a crash (crashed True) a BAG.active is recovered (recover_active_bag) and
    the judges' log gaps show what was lost."""
    from . import bag
    logs, earlier = [], []
    for service, path in bag.flight_logs(out_dir, mavs):
        mav = os.path.basename(path)[:-len(".bag")]
        if mav in mavs:
            paths = vehicle_bags(out_dir, mav, faults, default_target)
            earlier += paths[:-1]
            path = paths[-1]
        logs.append((service, path))
    for path in earlier:
        if crashed and not os.path.exists(path):
            n = recover_active_bag(path)
            rospy.loginfo("%s: recovered %d messages of the crashed recorder's %s", NAME, n, path)
        if not os.path.exists(path) or os.path.exists(path + ".active"):
            raise RuntimeError("%s: the killed recorder's %s was not closed" % (NAME, path))
    return logs, earlier
