#!/usr/bin/python3
"""Driver of launch/sim_leash.launch: drone on a leash (paper VI-D, issue 6).

The vehicle hovers with the admittance controller fully compliant (k = 0 on every axis); the
world's scripted hand drags it by a 1 m string, stops and lets the string go slack. This node
sends the hover pose, waits until the world's sim time passes the end of the observation window,
stops the bag recorder, and writes DIR/metrics.json, DIR/leash.csv and DIR/leash.png:

- follow_rms_m: RMS over the drag (hand moving) of the change of the horizontal vehicle-hand
  distance from its value when the drag starts (the string stays taut: the vehicle follows);
- displacement_error_m: |vehicle displacement - hand displacement| (horizontal) from the drag
  start to the release (the hand's last keyframe), i.e. once at rest;
- drift_after_release_m: how far the vehicle moves (1 s means of its true position, 3-D) in the
  `observe_after_release` seconds after the release;
plus the supporting numbers (reference drift, altitude change, peak tension, engagement).

The drag timing and the hand path come from the hand actor's profile in the world config (the
same YAML the world runs), so nothing here duplicates the scene.
"""
import math
import os
import signal
import subprocess
import sys
import time

import numpy as np
import rosgraph
import rospy
import yaml
from geometry_msgs.msg import PoseStamped

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from pfc_scenario import bag as pbag  # noqa: E402
from pfc_scenario import outputs  # noqa: E402


class HandProfile:
    """The world's piecewise-linear mocap profile (sim::Profile::valueAt), evaluated in numpy."""

    def __init__(self, world_config_path, target):
        with open(world_config_path) as f:
            root = yaml.safe_load(f)
        world = root.get("world", root)
        actors = [a for a in world.get("actors", []) if a.get("target") == target]
        if not actors:
            raise RuntimeError("%s has no actor driving '%s'" % (world_config_path, target))
        prof = actors[0]["profile"]
        self.t = np.asarray(prof["times"], dtype=float)
        self.v = np.asarray(prof["values"], dtype=float)
        if self.v.shape != (len(self.t), 3) or np.any(np.diff(self.t) <= 0):
            raise RuntimeError("hand profile of %s is malformed" % world_config_path)
        if float(prof.get("period", 0.0)) > 0.0:
            raise RuntimeError("a periodic hand profile has no release: not a leash drag")
        moving = np.linalg.norm(np.diff(self.v, axis=0), axis=1) > 1e-9
        if not np.any(moving):
            raise RuntimeError("the hand never moves in %s" % world_config_path)
        seg = np.nonzero(moving)[0]
        # Drag: the first run of consecutive moving segments; release: the profile's end.
        first = seg[0]
        last = first
        while last + 1 < len(moving) and moving[last + 1]:
            last += 1
        self.drag_start = self.t[first]
        self.drag_end = self.t[last + 1]
        self.release = self.t[-1]

    def at(self, t):
        t = np.atleast_1d(t)
        return np.stack([np.interp(t, self.t, self.v[:, j]) for j in range(3)], axis=1)


def main():
    rospy.init_node("leash_driver")
    out_dir = rospy.get_param("~out_dir")
    mav = rospy.get_param("~mav_name", "firefly1")
    world_config = rospy.get_param("~world_config")
    hover = [float(v) for v in rospy.get_param("~hover_position", [0.0, 0.0, 1.6])]
    hover_yaw = float(rospy.get_param("~hover_yaw", 0.0))
    observe = float(rospy.get_param("~observe_after_release", 30.0))
    recorder = rospy.get_param("~recorder", "leash_recorder")
    bag_path = rospy.get_param("~bag", os.path.join(out_dir, "leash.bag"))
    hand_target = rospy.get_param("~hand", "hand")
    if len(hover) != 3 or not all(math.isfinite(v) for v in hover) or not observe > 0:
        raise RuntimeError("hover_position must be 3 finite numbers and observe_after_release > 0")
    hand = HandProfile(world_config, hand_target)
    os.makedirs(out_dir, exist_ok=True)
    stale = os.path.join(out_dir, "metrics.json")
    if os.path.exists(stale):
        os.remove(stale)  # never leave an earlier run's metrics next to this run's outputs
    end_time = hand.release + observe + 1.0
    rospy.loginfo("leash: drag %.2f-%.2f s, release %.2f s, observing until %.2f s (sim time)",
                  hand.drag_start, hand.drag_end, hand.release, end_time)

    pub = rospy.Publisher("/%s/desired_pose" % mav, PoseStamped, queue_size=1, latch=True)
    msg = PoseStamped()
    msg.header.frame_id = "world"
    msg.pose.position.x, msg.pose.position.y, msg.pose.position.z = hover
    msg.pose.orientation.w = math.cos(hover_yaw / 2.0)
    msg.pose.orientation.z = math.sin(hover_yaw / 2.0)
    pub.publish(msg)  # latched: the admittance controller gets it whenever it subscribes

    # Lockstep runs many times faster than real time: the world may start only once everything
    # that observes or takes part in the run is up.
    wait_until_subscribed(recorder, "/ground_truth/%s/odometry" % mav)
    manager = "/%s/%s" % (mav, mav_manager(mav))
    for topic in ("desired_pose", "rotor_speeds", "reference", "command/attitude_thrust"):
        # admittance controller, force estimator, MPC, hardware bridge
        wait_until_subscribed(manager, "/%s/%s" % (mav, topic))
    world = start_world(rospy.get_param("~world_manager", "/world_manager"),
                        rospy.get_param("~world_nodelet", "mujoco_world"))
    try:
        pbag.wait_for_sim_time()
        last_log = -1e9
        while not rospy.is_shutdown() and rospy.Time.now().to_sec() < end_time:
            now = rospy.Time.now().to_sec()
            if now - last_log > 10.0:
                rospy.loginfo("leash: sim time %.1f / %.1f s", now, end_time)
                last_log = now
            if world.poll() is not None:
                raise RuntimeError("the world nodelet loader exited (code %s)" % world.returncode)
            time.sleep(0.02)
    finally:
        stop_world(world)
    if rospy.is_shutdown():
        return
    pbag.stop_recorder(recorder, bag_path)
    metrics = analyse(bag_path, mav, hand, observe, out_dir)
    path = outputs.write_metrics(out_dir, metrics)
    rospy.loginfo("leash: metrics written to %s: %s", path,
                  ", ".join("%s=%.4g" % kv for kv in sorted(metrics.items())))


def mav_manager(mav):
    return "%s_manager" % mav


def wait_until_subscribed(node, topic, timeout=120.0):
    """Blocks until `node` (e.g. the recorder) has subscribed `topic` at the master."""
    master = rosgraph.Master(rospy.get_name())
    deadline = time.monotonic() + timeout
    while not rospy.is_shutdown():
        _, subscribers, _ = master.getSystemState()
        if any(t == topic and node in nodes for t, nodes in subscribers):
            return
        if time.monotonic() > deadline:
            raise RuntimeError("%s did not subscribe %s within %.0f s" % (node, topic, timeout))
        time.sleep(0.1)


def start_world(manager, name):
    """Loads the MujocoWorld nodelet (its private parameters are set by the launch file)."""
    rospy.loginfo("leash: recorder and vehicle stack up; loading the world into %s", manager)
    return subprocess.Popen(["/usr/lib/nodelet/nodelet", "load", "passive_force_control/MujocoWorld",
                             manager, "__name:=" + name])


def stop_world(process):
    if process.poll() is None:
        process.send_signal(signal.SIGINT)  # the loader unloads the nodelet on SIGINT
        try:
            process.wait(timeout=10.0)
        except subprocess.TimeoutExpired:
            process.kill()


def analyse(bag_path, mav, hand, observe, out_dir):
    truth_topic = "/ground_truth/%s/odometry" % mav
    topics = {
        truth_topic: lambda m: [m.pose.pose.position.x, m.pose.pose.position.y,
                                m.pose.pose.position.z],
        "/ground_truth/%s/external_wrench" % mav: lambda m: [m.wrench.force.x, m.wrench.force.y,
                                                            m.wrench.force.z],
        "/%s/external_wrench" % mav: lambda m: [m.wrench.force.x, m.wrench.force.y,
                                                m.wrench.force.z],
        "/%s/reference" % mav: lambda m: [m.pose.position.x, m.pose.position.y,
                                          m.pose.position.z],
        "/%s/status" % mav: lambda m: [m.state, float(m.stale_wrench)],
        "/ground_truth/wire_tensions": lambda m: [max(m.data) if len(m.data) else 0.0],
    }
    data = pbag.read_topics(bag_path, topics)
    t_truth, p_truth = data[truth_topic]
    if len(t_truth) < 100:
        raise RuntimeError("only %d ground-truth samples in %s" % (len(t_truth), bag_path))
    if t_truth[0] > hand.drag_start - 1.0:
        raise RuntimeError("the recording starts at %.2f s, after the drag start (%.2f s): the "
                           "recorder came up too late" % (t_truth[0], hand.drag_start))
    t = t_truth
    p = p_truth
    h = hand.at(t)

    def res(topic, cols):
        ts, vs = data[topic]
        if len(ts) < 2:
            return np.full((len(t), cols), np.nan)
        return pbag.resample(ts, vs, t)

    ref = res("/%s/reference" % mav, 3)
    f_est = res("/%s/external_wrench" % mav, 3)
    f_true = res("/ground_truth/%s/external_wrench" % mav, 3)
    t_status, v_status = data["/%s/status" % mav]
    tension_series = res("/ground_truth/wire_tensions", 1)[:, 0]
    state = np.full(len(t), np.nan)
    if len(t_status):
        idx = np.clip(np.searchsorted(t_status, t, side="right") - 1, 0, len(t_status) - 1)
        state = v_status[idx, 0]

    def value_at(series, when):
        return np.array([np.interp(when, t, series[:, j]) for j in range(series.shape[1])])

    def mean_over(series, t0, t1):
        sel = (t >= t0) & (t <= t1)
        return np.nanmean(series[sel], axis=0)

    horizontal = np.linalg.norm(p[:, :2] - h[:, :2], axis=1)
    drag = (t >= hand.drag_start) & (t <= hand.drag_end)
    d0 = np.interp(hand.drag_start, t, horizontal)
    follow_rms = float(np.sqrt(np.mean((horizontal[drag] - d0) ** 2)))
    p_start = value_at(p, hand.drag_start)
    p_release = value_at(p, hand.release)
    hand_disp = hand.at(hand.drag_end)[0] - hand.at(hand.drag_start)[0]
    veh_disp = p_release - p_start
    displacement_error = float(np.linalg.norm(veh_disp[:2] - hand_disp[:2]))
    t_end = hand.release + observe
    p_rel_mean = mean_over(p, hand.release, hand.release + 1.0)
    p_end_mean = mean_over(p, t_end - 1.0, t_end)
    drift = float(np.linalg.norm(p_end_mean - p_rel_mean))
    after = (t >= hand.release) & (t <= t_end)
    max_excursion = float(np.max(np.linalg.norm(p[after] - p_release, axis=1)))
    ref_rel = value_at(ref, hand.release)
    ref_end = value_at(ref, t_end)
    engaged_at_start = float(np.interp(hand.drag_start, t, state) == 2.0) if len(t_status) else 0.0
    err = f_est - f_true
    during = (t >= hand.drag_start) & (t <= hand.release)
    metrics = {
        "follow_rms_m": follow_rms,
        "displacement_error_m": displacement_error,
        "drift_after_release_m": drift,
        "max_excursion_after_release_m": max_excursion,
        "reference_drift_after_release_m": float(np.linalg.norm(ref_end - ref_rel)),
        "vehicle_displacement_x_m": float(veh_disp[0]),
        "vehicle_displacement_y_m": float(veh_disp[1]),
        "hand_displacement_x_m": float(hand_disp[0]),
        "hand_displacement_y_m": float(hand_disp[1]),
        "altitude_change_m": float(p_release[2] - p_start[2]),
        "distance_at_drag_start_m": float(d0),
        "peak_tension_N": float(np.nanmax(tension_series)),
        "force_rms_error_N": float(np.sqrt(np.nanmean(np.sum(err[during] ** 2, axis=1)))),
        "engaged_at_drag_start": engaged_at_start,
        "drag_start_s": float(hand.drag_start),
        "drag_end_s": float(hand.drag_end),
        "release_s": float(hand.release),
    }
    for key in [k for k, v in metrics.items() if not math.isfinite(v)]:
        rospy.logwarn("leash: metric %s is not finite (missing data): left out", key)
        metrics.pop(key)

    cols = {"t": t}
    for name, series in (("vehicle", p), ("hand", h), ("reference", ref), ("force_est", f_est),
                         ("force_true", f_true)):
        for j, axis in enumerate("xyz"):
            cols["%s_%s" % (name, axis)] = series[:, j]
    cols["horizontal_distance"] = horizontal
    cols["tension"] = tension_series
    cols["state"] = state
    outputs.write_csv(os.path.join(out_dir, "leash.csv"), cols)
    plot(out_dir, t, p, h, ref, f_est, f_true, horizontal, d0, hand, metrics)
    return metrics


def plot(out_dir, t, p, h, ref, f_est, f_true, horizontal, d0, hand, metrics):
    plt = outputs.figure()
    fig = plt.figure(figsize=(12, 8))
    ax = fig.add_subplot(2, 2, 1)
    ax.plot(h[:, 0], h[:, 1], "k--", label="hand")
    ax.plot(ref[:, 0], ref[:, 1], "C1", label="admittance reference")
    ax.plot(p[:, 0], p[:, 1], "C0", label="vehicle (truth)")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.set_aspect("equal", adjustable="datalim")
    ax.legend(loc="best", fontsize=8)
    ax.set_title("top view")
    ax = fig.add_subplot(2, 2, 2)
    for j, axis in enumerate("xyz"):
        ax.plot(t, p[:, j], "C%d" % j, label="vehicle %s" % axis)
        ax.plot(t, ref[:, j], "C%d:" % j, label="reference %s" % axis)
    for when in (hand.drag_start, hand.drag_end, hand.release):
        ax.axvline(when, color="0.6", lw=0.8)
    ax.set_xlabel("t [s]")
    ax.set_ylabel("position [m]")
    ax.legend(loc="best", fontsize=7, ncol=2)
    ax = fig.add_subplot(2, 2, 3)
    for j, axis in enumerate("xyz"):
        ax.plot(t, f_true[:, j], "C%d" % j, lw=0.8, label="true F_%s" % axis)
        ax.plot(t, f_est[:, j], "C%d--" % j, lw=0.8, label="estimated F_%s" % axis)
    ax.set_xlabel("t [s]")
    ax.set_ylabel("external force [N]")
    ax.legend(loc="best", fontsize=7, ncol=2)
    ax = fig.add_subplot(2, 2, 4)
    ax.plot(t, horizontal - d0, "C0")
    ax.axvspan(hand.drag_start, hand.drag_end, color="C2", alpha=0.15, label="drag")
    ax.set_xlabel("t [s]")
    ax.set_ylabel("horizontal vehicle-hand distance change [m]")
    ax.set_title("follow_rms %.3f m, displacement error %.3f m, drift %.3f m" %
                 (metrics["follow_rms_m"], metrics["displacement_error_m"],
                  metrics["drift_after_release_m"]), fontsize=9)
    ax.legend(loc="best", fontsize=8)
    fig.tight_layout()
    fig.savefig(os.path.join(out_dir, "leash.png"), dpi=110)


if __name__ == "__main__":
    try:
        main()
    except rospy.ROSInterruptException:
        pass
