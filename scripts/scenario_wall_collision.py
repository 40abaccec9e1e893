#!/usr/bin/env python3
"""Driver of launch/sim_wall_collision.launch: collision with a wall (paper VI-C, Fig. 6-7).

The vehicle (mocap stand-in) hovers at its start until the admittance FSM has engaged by itself
(the collision check runs only while calibrating or engaged), then this node sends a desired
trajectory toward the wall at y = -1.94 m at approach_speed. On impact the ForceEstimator's
wrench crosses the FSM's collision threshold and the FSM switches to its pre-stored safe
position, which the LinearMpc flies to. After observe_after_detection the node stops the
recorder and writes into ~out_dir metrics.json, wall_collision.csv, wall_collision.png:

- detection_latency_s: FSM entering COLLISION (status stamp = the wrench's stamp) minus the true
  contact onset (first ground-truth sample with |F| > contact_force_threshold); paper 0.042 s;
- peak_force_N: largest true |F| of the impact; impact_speed_mps: true speed toward the wall at
  the onset; estimated_force_at_detection_N;
- safe_retreat_m: horizontal distance from the impact point (true position at the onset) to the
  safe reference the FSM chose; settled_retreat_m: to where the vehicle settles (mean over the
  last settle_window); settle_error_m: settled position to the safe reference (3-D);
- impacts: contact episodes (separated by > contact_gap without contact); second_impact (0/1);
  collision_held (the FSM stayed in COLLISION to the end).
"""
import math
import os
import sys
import time

import numpy as np
import rospy
from trajectory_msgs.msg import MultiDOFJointTrajectory, MultiDOFJointTrajectoryPoint
from geometry_msgs.msg import Transform, Twist

from passive_force_control.msg import AdmittanceStatus

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from pfc_scenario import bag as pbag  # noqa: E402
from pfc_scenario import outputs  # noqa: E402
from pfc_scenario import stack  # noqa: E402
from pfc_scenario import trajectory as ptraj  # noqa: E402

TAG = "wall_collision"
COLLISION = AdmittanceStatus.COLLISION
ENGAGED = AdmittanceStatus.ENGAGED


def param(name, default, check, what):
    value = rospy.get_param("~" + name, default)
    if not check(value):
        raise RuntimeError("parameter ~%s = %r: %s" % (name, value, what))
    return value


def finite3(v):
    return isinstance(v, (list, tuple)) and len(v) == 3 and all(
        isinstance(x, (int, float)) and math.isfinite(x) for x in v)


def positive(v):
    return isinstance(v, (int, float)) and math.isfinite(v) and v > 0.0


def main():
    rospy.init_node("wall_collision_driver")
    out_dir = rospy.get_param("~out_dir")
    mav = rospy.get_param("~mav_name", "firefly1")
    start = [float(v) for v in param("start_position", [0.0, 1.0, 1.0], finite3, "3 finite numbers")]
    speed = float(param("approach_speed", 1.2, positive, "must be > 0"))
    accel_time = float(param("approach_acceleration_time", 0.8, positive, "must be > 0"))
    target_y = float(param("approach_target_y", -3.0, lambda v: math.isfinite(v) and v < start[1],
                           "must be finite and below the start's y"))
    contact_threshold = float(param("contact_force_threshold", 0.5, positive, "must be > 0"))
    contact_gap = float(param("contact_gap", 0.2, positive, "must be > 0"))
    observe = float(param("observe_after_detection", 6.0, positive, "must be > 0"))
    settle_window = float(param("settle_window", 1.0, lambda v: positive(v) and v < observe,
                                "must be > 0 and < observe_after_detection"))
    engage_timeout = float(param("engage_timeout", 20.0, positive, "must be > 0"))
    recorder = rospy.get_param("~recorder", "/wall_collision_recorder")
    bag_path = rospy.get_param("~bag", os.path.join(out_dir, "wall_collision.bag"))
    os.makedirs(out_dir, exist_ok=True)
    stale = os.path.join(out_dir, "metrics.json")
    if os.path.exists(stale):
        os.remove(stale)

    status = {"msg": None, "collision_at": None}

    def on_status(msg):
        status["msg"] = msg
        if msg.state == COLLISION and status["collision_at"] is None:
            status["collision_at"] = msg.header.stamp.to_sec()

    rospy.Subscriber("/%s/status" % mav, AdmittanceStatus, on_status, queue_size=10)
    pub = rospy.Publisher("/%s/desired_trajectory" % mav, MultiDOFJointTrajectory, queue_size=1,
                          latch=True)
    pose_pub = ptraj.hold_publisher(mav)
    pose_pub.publish(ptraj.pose(start))
    truth_topic = "/ground_truth/%s/external_wrench" % mav
    stack.wait_for_vehicle_stack(mav, ("desired_pose", "desired_trajectory", "rotor_speeds",
                                       "command/attitude_thrust"), recorder, truth_topic)
    stack.wait_for_publisher_connections(pose_pub)
    stack.wait_for_publisher_connections(pub)
    rospy.loginfo("%s: stack up; loading the world", TAG)
    world = stack.start_world(rospy.get_param("~world_manager", "/world_manager"),
                              rospy.get_param("~world_nodelet", "mujoco_world"))
    try:
        pbag.wait_for_sim_time()
        # every topic the recorder records (each connects on its own)
        for topic in (truth_topic, "/%s/status" % mav, "/ground_truth/%s/odometry" % mav,
                      "/%s/external_wrench" % mav, "/%s/reference" % mav):
            stack.wait_until_connected(recorder, topic)
        # The FSM checks for collisions only once calibrated (paper V-C): wait for ENGAGED.
        deadline = rospy.Time.now().to_sec() + engage_timeout
        while not rospy.is_shutdown() and (status["msg"] is None or status["msg"].state != ENGAGED):
            if rospy.Time.now().to_sec() > deadline:
                raise RuntimeError("the admittance FSM did not engage within %.0f s (state %s)" % (
                    engage_timeout, status["msg"].state_name if status["msg"] else "none"))
            if world.poll() is not None:
                raise RuntimeError("the world nodelet loader exited")
            time.sleep(0.005)
        t_go = rospy.Time.now().to_sec() + 0.5
        traj, duration = ptraj.straight_line(start, [start[0], target_y, start[2]], speed,
                                             accel_time, t_go)
        pub.publish(traj)
        rospy.loginfo("%s: engaged; approach at %.2f m/s from %.2f s (sim)", TAG, speed, t_go)
        # Until the detection (or the trajectory has ended without one), then observe.
        while not rospy.is_shutdown() and status["collision_at"] is None:
            if rospy.Time.now().to_sec() > t_go + duration + 2.0:
                rospy.logerr("%s: no collision detected", TAG)
                break
            if world.poll() is not None:
                raise RuntimeError("the world nodelet loader exited")
            time.sleep(0.002)
        detected = status["collision_at"]
        end_time = (detected if detected is not None else rospy.Time.now().to_sec()) + observe
        finished = stack.run_until(end_time, world, TAG)
    finally:
        stack.stop_world(world)
    if not finished:
        return
    pbag.stop_recorder(recorder, bag_path)
    metrics = analyse(bag_path, mav, t_go, end_time, contact_threshold, contact_gap,
                      settle_window, out_dir)
    path = outputs.write_metrics(out_dir, metrics)
    rospy.loginfo("%s: metrics written to %s: %s", TAG, path,
                  ", ".join("%s=%.4g" % kv for kv in sorted(metrics.items())))


def episodes(t, active, gap):
    """[(start, end)] of runs of `active` samples, runs closer than `gap` merged."""
    out = []
    for i in np.nonzero(active)[0]:
        if out and t[i] - out[-1][1] <= gap:
            out[-1][1] = t[i]
        else:
            out.append([t[i], t[i]])
    return out


def analyse(bag_path, mav, t_go, end_time, contact_threshold, contact_gap, settle_window,
            out_dir):
    odom = "/ground_truth/%s/odometry" % mav
    truth = "/ground_truth/%s/external_wrench" % mav
    est = "/%s/external_wrench" % mav
    stat = "/%s/status" % mav
    ref = "/%s/reference" % mav
    force = lambda m: [m.wrench.force.x, m.wrench.force.y, m.wrench.force.z]  # noqa: E731
    data = pbag.read_topics(bag_path, {
        odom: lambda m: [m.pose.pose.position.x, m.pose.pose.position.y, m.pose.pose.position.z],
        truth: force,
        est: force,
        stat: lambda m: [m.state, m.safe_position.x, m.safe_position.y, m.safe_position.z],
        ref: lambda m: [m.pose.position.x, m.pose.position.y, m.pose.position.z],
    })
    t, p = data[odom]
    t_f, f_true = data[truth]
    t_e, f_est = data[est]
    t_s, s = data[stat]
    t_r, r = data[ref]
    if min(len(t), len(t_f), len(t_e), len(t_s)) < 100 or t[0] > t_go:
        raise RuntimeError("the recording in %s is incomplete" % bag_path)
    f_true_t = pbag.resample(t_f, f_true, t)
    f_true_n = np.linalg.norm(f_true_t, axis=1)
    contact = (f_true_n > contact_threshold) & (t >= t_go)
    impacts = episodes(t, contact, contact_gap)
    m = {"impacts": float(len(impacts)), "second_impact": float(len(impacts) > 1),
         "approach_start_s": t_go}
    m["max_truth_gap_s"] = max(pbag.max_gap(t, t_go, t[-1]), pbag.max_gap(t_f, t_go, t[-1]),
                               pbag.max_gap(t_s, t_go, t[-1]))
    state = pbag.step_lookup(t_s, s[:, 0], t)
    collided = np.nonzero(s[:, 0] == COLLISION)[0]
    f_est_t = pbag.resample(t_e, f_est, t)
    ref_t = pbag.resample(t_r, r, t) if len(t_r) > 1 else np.full_like(p, np.nan)
    v = np.gradient(p, t, axis=0)
    if impacts:
        onset = impacts[0][0]
        i0 = int(np.searchsorted(t, onset))
        in_first = (t >= impacts[0][0]) & (t <= impacts[0][1])
        m.update({
            "contact_onset_s": onset,
            "peak_force_N": float(np.max(f_true_n[in_first])),
            "impact_speed_mps": float(-v[max(i0 - 1, 0), 1]),
            "impact_y_m": float(p[i0, 1]),
            "contact_duration_s": impacts[0][1] - impacts[0][0],
            # The margin against a false detection: the largest estimate in free flight.
            "max_estimated_force_before_contact_N": float(np.max(np.linalg.norm(
                f_est_t[(t >= t_go) & (t < onset)], axis=1))),
        })
    if len(collided):
        detected = float(t_s[collided[0]])
        safe = s[collided[0], 1:4]
        m["detection_s"] = detected
        m["estimated_force_at_detection_N"] = float(np.linalg.norm(
            pbag.resample(t_e, f_est, np.array([detected]))[0]))
        m["collision_held"] = float(np.all(s[collided[0]:, 0] == COLLISION))
        m["safe_reference_y_m"] = float(safe[1])
        last = t >= end_time - settle_window
        settled = np.mean(p[last], axis=0)
        m["settled_y_m"] = float(settled[1])
        m["settle_error_m"] = float(np.linalg.norm(settled - safe))
        if impacts:
            impact_point = p[int(np.searchsorted(t, impacts[0][0]))]
            m["detection_latency_s"] = detected - impacts[0][0]
            m["safe_retreat_m"] = float(np.linalg.norm(safe[:2] - impact_point[:2]))
            m["settled_retreat_m"] = float(np.linalg.norm(settled[:2] - impact_point[:2]))
    cols = {"t": t, "y": p[:, 1], "z": p[:, 2], "vy": v[:, 1], "reference_y": ref_t[:, 1],
            "force_true_y": f_true_t[:, 1], "force_true_norm": f_true_n,
            "force_est_y": f_est_t[:, 1], "force_est_norm": np.linalg.norm(f_est_t, axis=1),
            "fsm_state": state}
    outputs.write_csv(os.path.join(out_dir, "wall_collision.csv"), cols)
    plot(out_dir, cols, m)
    return m


def plot(out_dir, c, m):
    plt = outputs.figure()
    fig, axes = plt.subplots(3, 1, figsize=(10, 9), sharex=True)
    t = c["t"]
    axes[0].plot(t, c["reference_y"], "C1", label="reference y (MPC input)")
    axes[0].plot(t, c["y"], "C0", label="vehicle y (truth)")
    axes[0].axhline(-1.94, color="k", lw=1.5, label="wall")
    axes[0].set_ylabel("y [m]")
    axes[0].legend(loc="best", fontsize=8)
    axes[1].plot(t, c["force_true_y"], "k", lw=1.0, label="true F_y")
    axes[1].plot(t, c["force_est_y"], "C3", lw=1.0, label="estimated F_y")
    axes[1].set_ylabel("F_y [N]")
    axes[1].legend(loc="best", fontsize=8)
    axes[2].step(t, c["fsm_state"], where="post")
    axes[2].set_yticks([0, 1, 2, 3])
    axes[2].set_yticklabels(["idle", "calibrating", "engaged", "collision"])
    axes[2].set_xlabel("sim time [s]")
    for ax in axes:
        ax.grid(True)
        for key in ("contact_onset_s", "detection_s"):
            if key in m:
                ax.axvline(m[key], color="0.5", lw=0.8, ls="--")
    fig.suptitle("wall_collision (paper VI-C): detection %.3f s after contact, peak %.1f N" % (
        m.get("detection_latency_s", float("nan")), m.get("peak_force_N", float("nan"))))
    fig.tight_layout()
    fig.savefig(os.path.join(out_dir, "wall_collision.png"), dpi=100)


if __name__ == "__main__":
    try:
        main()
    except rospy.ROSInterruptException:
        pass
