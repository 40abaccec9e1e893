"""The end-of-run handshake with the flight recorders (and `rosbag record`) and reading bags
into numpy arrays."""
import collections
import os
import time

import numpy as np
import rosbag
import rosnode
import rospy

from . import fault_outcome


def recorder_params(name, out_dir):
    """(node, bag path) of the scenario's recorder (launch/include/recorder.launch.xml): the
    private parameters ~recorder (default /NAME_recorder) and ~bag (default OUT_DIR/NAME.bag)."""
    return (rospy.get_param("~recorder", "/%s_recorder" % name),
            rospy.get_param("~bag", os.path.join(out_dir, name + ".bag")))


def stop_recorder(node_name, bag_path, timeout=30.0):
    """Asks the recorder node to shut down and waits until its bag is closed (no .active file).

    Raises RuntimeError when the bag does not appear: a scenario must never report metrics from
    a truncated recording.
    """
    rosnode.kill_nodes([node_name])
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        if os.path.exists(bag_path) and not os.path.exists(bag_path + ".active"):
            return bag_path
        time.sleep(0.1)
    raise RuntimeError("recorder %s did not close %s within %.0f s" % (node_name, bag_path, timeout))


def flight_logs(out_dir, vehicles):
    """[(close service, bag path)] of the FlightRecorders the scenario launches start with
    the scenario launches: the world's (/flight_recorder, OUT/world.bag) and each vehicle's
    (/MAV/flight_recorder, OUT/MAV.bag)."""
    logs = [("/flight_recorder/close", os.path.join(out_dir, "world.bag"))]
    logs += [("/%s/flight_recorder/close" % m, os.path.join(out_dir, m + ".bag")) for m in vehicles]
    return logs


class RecorderCounters:
    """The FlightRecorders' counters from their diagnostics (/diagnostics, 1 Hz wall timer):
    bag_file -> {key: int} of the latest status whose summary says the bag is closed (or an
    ERROR: drops or write errors)."""

    COUNTERS = ("received", "written", "dropped_queue_full", "write_errors")

    def __init__(self):
        from diagnostic_msgs.msg import DiagnosticArray
        self.closed = {}
        self._sub = rospy.Subscriber("/diagnostics", DiagnosticArray, self._on, queue_size=50)

    def _on(self, msg):
        for st in msg.status:
            values = {kv.key: kv.value for kv in st.values}
            if "bag_file" not in values or "dropped_queue_full" not in values:
                continue
            if st.message != "closed" and st.level < 2:
                continue  # still recording: its counters may grow
            try:
                counts = {k: int(values[k]) for k in self.COUNTERS}
            except (KeyError, ValueError):
                continue
            self.closed[os.path.realpath(values["bag_file"])] = counts

    def wait(self, path, timeout):
        key = os.path.realpath(path)
        deadline = time.monotonic() + timeout
        while key not in self.closed:
            if rospy.is_shutdown() or time.monotonic() > deadline:
                raise RuntimeError("no closed-bag diagnostics for %s within %.0f s" % (path, timeout))
            time.sleep(0.05)
        return self.closed[key]

    def close(self):
        self._sub.unregister()


def incomplete(counts):
    """Why a recorder's counters (RecorderCounters) mean an incomplete flight log, or None."""
    if counts["dropped_queue_full"] != 0:
        return "%d messages dropped (queue full)" % counts["dropped_queue_full"]
    if counts["write_errors"] != 0:
        return "%d write errors" % counts["write_errors"]
    if counts["written"] != counts["received"]:
        return "%d of %d received messages written" % (counts["written"], counts["received"])
    return None


def close_flight_logs(logs, timeout=60.0):
    """Closes every FlightRecorder of `logs` (flight_logs) through its ~close service and returns
    the bag paths. Whether anything was lost is decided from the recorder's own counters (its
    diagnostics `dropped_queue_full`, `write_errors`, `received` = `written` once closed), not
    from the reply's text. Raises RuntimeError if a recorder is missing, failed, dropped or did
    not write a message: a judge never reads an incomplete flight log."""
    from std_srvs.srv import Trigger
    counters = RecorderCounters()
    try:
        for service, _ in logs:
            rospy.wait_for_service(service, timeout=timeout)
            res = rospy.ServiceProxy(service, Trigger)()
            if not res.success:
                raise RuntimeError("%s failed: %s" % (service, res.message))
            rospy.loginfo("%s", res.message)
        paths = []
        for service, path in logs:
            why = incomplete(counters.wait(path, timeout))
            if why is not None:
                raise RuntimeError("%s: incomplete flight log %s: %s" % (service, path, why))
            deadline = time.monotonic() + timeout
            while not os.path.exists(path) or os.path.exists(path + ".active"):
                if time.monotonic() > deadline:
                    raise RuntimeError("%s did not appear within %.0f s" % (path, timeout))
                time.sleep(0.05)
            paths.append(path)
    finally:
        counters.close()
    return paths


VehicleTopics = collections.namedtuple(
    "VehicleTopics", ["true_wrench", "status", "odometry", "wrench", "reference"])


def vehicle_topics(mav):
    """The topics a single-vehicle scenario records of `mav`: true external wrench and pose
    (ground truth), admittance status, estimated external wrench, admittance reference."""
    return VehicleTopics(true_wrench="/ground_truth/%s/external_wrench" % mav,
                         status="/%s/status" % mav,
                         odometry="/ground_truth/%s/odometry" % mav,
                         wrench="/%s/external_wrench" % mav,
                         reference="/%s/reference" % mav)


def position_xyz(msg):
    """[x, y, z] of a PoseStamped's or an Odometry's position."""
    p = msg.pose.pose.position if hasattr(msg.pose, "pose") else msg.pose.position
    return [p.x, p.y, p.z]


def wrench_force(msg):
    """[x, y, z] of a WrenchStamped's force."""
    f = msg.wrench.force
    return [f.x, f.y, f.z]


def vehicle_extractors(topics, status):
    """read_topics extractors of a vehicle's standard recording (topics: VehicleTopics): true
    and estimated external force and the true and reference positions as xyz, the admittance
    status through status(msg) -> list of floats."""
    return {topics.odometry: position_xyz, topics.true_wrench: wrench_force,
            topics.wrench: wrench_force, topics.status: status, topics.reference: position_xyz}


def vehicle_series(data, topics, names, t_grid):
    """Each vehicle's standard recording (read_topics of vehicle_topics) resampled at t_grid:
    dicts name -> array of true odometry, estimated wrench, true wrench, admittance status."""
    def each(field):
        return {n: resample(*data[getattr(topics[n], field)], t_grid) for n in names}
    return each("odometry"), each("wrench"), each("true_wrench"), each("status")


def read_topics(bag_path, extractors, until=None):
    """extractors: topic -> function(msg) -> list of floats. Returns topic -> (t, values) arrays,
    t from the message header stamp when it has one, else the bag receive time. bag_path may be
    a list of bags (the flight logs of the world and of each vehicle): each topic from one.
    `until` [s sim]: messages after it are left out (the recorders close some wall-clock time
    after the scenario's end: what they got meanwhile is no part of the run)."""
    rows = {topic: ([], []) for topic in extractors}
    paths = [bag_path] if isinstance(bag_path, str) else list(bag_path)
    for path in paths:
        with rosbag.Bag(path) as bag:
            for topic, msg, t_recv in bag.read_messages(topics=list(extractors.keys())):
                header = getattr(msg, "header", None)
                t = header.stamp.to_sec() if header is not None else t_recv.to_sec()
                if until is not None and t > until:
                    continue
                rows[topic][0].append(t)
                rows[topic][1].append(extractors[topic](msg))
    out = {}
    for topic, (ts, vs) in rows.items():
        t, v = np.asarray(ts, dtype=float), np.asarray(vs, dtype=float)
        if len(paths) > 1 and len(t):
            # One topic from several bags (a restarted vehicle's two flight logs): in time order.
            order = np.argsort(t, kind="stable")
            t, v = t[order], v[order]
        out[topic] = (t, v)
    return out


def estimator_impacts(bag_path, vehicles):
    """How often the vehicles' force estimators took an impact step (docs/estimation.md,
    "Impacts"): the sum over `vehicles` of the last recorded ForceEstimatorStatus.impacts. 0 in
    a flight without a collision; a run where it is not 0 says the estimate jumped."""
    topics = {"/%s/force_estimator_status" % mav: (lambda m: [float(m.impacts)])
              for mav in vehicles}
    total = 0.0
    # Per bag: a restarted stack (its second flight log) counts from 0 again.
    for path in [bag_path] if isinstance(bag_path, str) else list(bag_path):
        data = read_topics(path, topics)
        total += float(sum(v[-1, 0] for _, v in data.values() if len(v)))
    return total


def resample(t_src, v_src, t_dst):
    """Linear interpolation of each column of v_src at t_dst (NaN outside the source range)."""
    v_src = np.atleast_2d(np.asarray(v_src, dtype=float))
    if v_src.shape[0] != len(t_src):
        v_src = v_src.T
    out = np.full((len(t_dst), v_src.shape[1]), np.nan)
    if len(t_src) < 2:
        return out
    for j in range(v_src.shape[1]):
        out[:, j] = np.interp(t_dst, t_src, v_src[:, j], left=np.nan, right=np.nan)
    return out


def resample_or_nan(t_src, v_src, t_dst, columns):
    """resample() that also takes a stream with fewer than 2 samples (e.g. never published):
    then `columns` columns of NaN."""
    if len(t_src) < 2:
        return np.full((len(t_dst), columns), np.nan)
    return resample(t_src, v_src, t_dst)


def require_recording(bag_path, times, start, minimum=100):
    """RuntimeError unless every time array in `times` has at least `minimum` samples and the
    first (the analysis' time base) begins at or before `start`: a truncated recording."""
    if min(len(t) for t in times) < minimum or times[0][0] > start:
        raise RuntimeError("the recording in %s is incomplete" % bag_path)


def wait_for_sim_time(timeout_wall=60.0):
    """Blocks until /clock runs (sim time > 0)."""
    deadline = time.monotonic() + timeout_wall
    while not rospy.is_shutdown() and rospy.Time.now().to_sec() <= 0.0:
        if time.monotonic() > deadline:
            raise RuntimeError("no /clock after %.0f s: is the world running?" % timeout_wall)
        time.sleep(0.05)


def step_lookup(t_src, v_src, t_dst):
    """Zero-order hold of v_src (rows) at t_dst: the latest sample at or before each t_dst
    (the first sample before the source starts). For discrete signals such as FSM states."""
    v_src = np.asarray(v_src, dtype=float)
    idx = np.clip(np.searchsorted(t_src, t_dst, side="right") - 1, 0, len(t_src) - 1)
    return v_src[idx]


def first_crossing(t, values, threshold, start=None):
    """Time of the first sample with values > threshold (at or after `start`), else None."""
    values = np.asarray(values, dtype=float)
    sel = values > threshold
    if start is not None:
        sel &= np.asarray(t) >= start
    idx = np.nonzero(sel)[0]
    return float(t[idx[0]]) if len(idx) else None


def centred_moving_average(t, values, window):
    """Centred moving average of uniformly sampled rows over `window` seconds (an odd number of
    samples, at least 1; shorter at the ends). No lag: for comparing an estimate with a truth
    whose single samples alias a faster process (e.g. a wire's limit constraint chattering at
    the physics rate between 100 Hz samples)."""
    values = np.atleast_2d(np.asarray(values, dtype=float))
    if len(t) < 2 or window <= 0.0:
        return values.copy()
    dt = float(np.median(np.diff(t)))
    half = int(round(window / dt / 2.0))
    if half < 1:
        return values.copy()
    kernel = np.ones(2 * half + 1)
    counts = np.convolve(np.ones(len(t)), kernel, mode="same")
    out = np.empty_like(values)
    for j in range(values.shape[1]):
        out[:, j] = np.convolve(values[:, j], kernel, mode="same") / counts
    return out


def largest_gap(times, t0, t1):
    """max_gap() over several streams' sample times: the longest a stream was silent."""
    return max(max_gap(t, t0, t1) for t in times)


max_gap = fault_outcome.max_gap  # one definition, ROS-free (fault_outcome)