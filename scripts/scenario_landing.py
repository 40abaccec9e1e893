#!/usr/bin/env python3
"""Driver of launch/sim_landing.launch: landing detection and auto-disengagement (paper V-D).

The vehicle hovers until its admittance FSM has engaged by itself, then this node sends a
descent to landing_target_z (below the floor contact, so the MPC keeps pressing down). On the
floor the ground reaction makes the estimated F_z positive (ENU, up); once it exceeds F_bar for
T_landing the FSM disengages (IDLE) and restores the offset. After observe_after_disengage the
node stops the recorder and writes into ~out_dir metrics.json, landing.csv and landing.png:

- touchdown_s: first ground-truth sample after the descent start with F_z > contact threshold;
- disengage_s / disengage_delay_s: the FSM's first IDLE after touchdown (status stamp = wrench
  stamp), and its delay after the touchdown (goal: T_landing + detection of F_bar);
- fbar_after_touchdown_s: touchdown to the start of the last run of F_z (as the FSM sees it)
  above F_bar; disengage_after_fbar_s: from there to the disengagement (the FSM's T_landing);
- reference_drift_m: largest distance of the admittance reference from where it was at
  touchdown, between touchdown and disengagement (what the ground reaction did to it);
- offset_after_disengage_m: |offset (reference - desired)| in xyz once disengaged;
- max_climb_after_disengage_m: how far the vehicle rose above its touchdown height afterwards.
"""
import math
import os
import sys

import numpy as np
import rospy
import yaml
from trajectory_msgs.msg import MultiDOFJointTrajectory

from passive_force_control.msg import AdmittanceStatus

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from pfc_scenario import bag as pbag  # noqa: E402
from pfc_scenario import outputs  # noqa: E402
from pfc_scenario import stack  # noqa: E402
from pfc_scenario import trajectory as ptraj  # noqa: E402

TAG = "landing"
IDLE = AdmittanceStatus.IDLE
ENGAGED = AdmittanceStatus.ENGAGED


def param(name, default, check, what):
    value = rospy.get_param("~" + name, default)
    if not check(value):
        raise RuntimeError("parameter ~%s = %r: %s" % (name, value, what))
    return value


def finite(v):
    return isinstance(v, (int, float)) and math.isfinite(v)


def positive(v):
    return finite(v) and v > 0.0


def main():
    rospy.init_node("landing_driver")
    out_dir = rospy.get_param("~out_dir")
    mav = rospy.get_param("~mav_name", "firefly1")
    start = [float(v) for v in param(
        "start_position", [0.0, 0.0, 1.0],
        lambda v: isinstance(v, list) and len(v) == 3 and all(finite(x) for x in v),
        "3 finite numbers")]
    target_z = float(param("landing_target_z", -0.3, lambda v: finite(v) and v < start[2],
                           "finite, below the start"))
    speed = float(param("descent_speed", 0.3, positive, "must be > 0"))
    ramp = float(param("descent_ramp_time", 0.5, positive, "must be > 0"))
    contact_threshold = float(param("contact_force_threshold", 0.5, positive, "must be > 0"))
    with open(rospy.get_param("~admittance_config")) as f:  # the FSM's own F_bar
        f_bar = float(yaml.safe_load(f)["admittance"]["landing"]["force_threshold"])
    observe = float(param("observe_after_disengage", 3.0, positive, "must be > 0"))
    engage_timeout = float(param("engage_timeout", 20.0, positive, "must be > 0"))
    recorder = rospy.get_param("~recorder", "/landing_recorder")
    bag_path = rospy.get_param("~bag", os.path.join(out_dir, "landing.bag"))
    os.makedirs(out_dir, exist_ok=True)
    stale = os.path.join(out_dir, "metrics.json")
    if os.path.exists(stale):
        os.remove(stale)

    status = {"msg": None, "idle_after_go": None, "go": None}

    def on_status(msg):
        status["msg"] = msg
        go = status["go"]
        if go is not None and msg.state == IDLE and status["idle_after_go"] is None \
                and msg.header.stamp.to_sec() > go:
            status["idle_after_go"] = msg.header.stamp.to_sec()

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
        stack.wait_for(lambda: status["msg"] is not None and status["msg"].state == ENGAGED,
                       engage_timeout, world, "the admittance FSM engaging by itself")
        t_go = rospy.Time.now().to_sec() + 0.5
        status["go"] = t_go
        traj, duration = ptraj.straight_line(start, [start[0], start[1], target_z], speed, ramp,
                                             t_go)
        pub.publish(traj)
        rospy.loginfo("%s: engaged; descending at %.2f m/s from %.2f s (sim)", TAG, speed, t_go)
        try:
            stack.wait_for(lambda: status["idle_after_go"] is not None, duration + 10.0, world,
                           "the FSM disengaging after the landing")
            end_time = status["idle_after_go"] + observe
        except RuntimeError as e:  # measured and written anyway: the metrics say what happened
            rospy.logerr("%s: %s", TAG, e)
            end_time = rospy.Time.now().to_sec()
        finished = stack.run_until(end_time, world, TAG)
    finally:
        stack.stop_world(world)
    if not finished:
        return
    pbag.stop_recorder(recorder, bag_path)
    metrics = analyse(bag_path, mav, t_go, contact_threshold, f_bar, out_dir)
    path = outputs.write_metrics(out_dir, metrics)
    rospy.loginfo("%s: metrics written to %s: %s", TAG, path,
                  ", ".join("%s=%.4g" % kv for kv in sorted(metrics.items())))


def analyse(bag_path, mav, t_go, contact_threshold, f_bar, out_dir):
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
        stat: lambda m: [m.state, m.offset[0], m.offset[1], m.offset[2], m.landing_progress,
                         m.wrench[2]],
        ref: lambda m: [m.pose.position.x, m.pose.position.y, m.pose.position.z],
    })
    t, p = data[odom]
    t_f, f_true = data[truth]
    t_e, f_est = data[est]
    t_s, s = data[stat]
    t_r, r = data[ref]
    if min(len(t), len(t_f), len(t_s), len(t_r)) < 100 or t[0] > t_go:
        raise RuntimeError("the recording in %s is incomplete" % bag_path)
    f_true_t = pbag.resample(t_f, f_true, t)
    f_est_t = pbag.resample(t_e, f_est, t) if len(t_e) > 1 else np.full_like(p, np.nan)
    ref_t = pbag.resample(t_r, r, t)
    state = pbag.step_lookup(t_s, s[:, 0], t)
    m = {"descent_start_s": t_go}
    m["max_truth_gap_s"] = max(pbag.max_gap(t, t_go, t[-1]), pbag.max_gap(t_f, t_go, t[-1]),
                               pbag.max_gap(t_s, t_go, t[-1]))
    touchdown = pbag.first_crossing(t, f_true_t[:, 2], contact_threshold, start=t_go)
    idle = np.nonzero((s[:, 0] == IDLE) & (t_s > t_go))[0]
    if touchdown is not None:
        m["touchdown_s"] = touchdown
        m["touchdown_height_m"] = float(np.interp(touchdown, t, p[:, 2]))
    if len(idle):
        disengage = float(t_s[idle[0]])
        m["disengage_s"] = disengage
        after = t_s >= disengage
        m["offset_after_disengage_m"] = float(np.max(np.linalg.norm(s[after, 1:4], axis=1)))
        m["stayed_idle"] = float(np.all(s[after, 0] == IDLE))
        # The FSM's own part: from the start of the last run of F_z (as the FSM sees it,
        # estimate - offset) above F_bar before the disengagement.
        before = np.nonzero((t_s < disengage) & (s[:, 5] <= f_bar))[0]
        if len(before) and before[-1] + 1 < len(t_s):
            above_since = float(t_s[before[-1] + 1])
            m["fbar_exceeded_s"] = above_since
            m["disengage_after_fbar_s"] = disengage - above_since
            if touchdown is not None:
                m["fbar_after_touchdown_s"] = above_since - touchdown
        if touchdown is not None:
            m["disengage_delay_s"] = disengage - touchdown
            window = (t_r >= touchdown) & (t_r <= disengage)
            r0 = pbag.resample(t_r, r, np.array([touchdown]))[0]
            m["reference_drift_m"] = float(np.max(np.linalg.norm(r[window] - r0, axis=1))) \
                if np.any(window) else 0.0
            h0 = m["touchdown_height_m"]
            m["max_climb_after_disengage_m"] = float(np.max(p[t >= disengage, 2]) - h0)
            m["final_height_m"] = float(p[-1, 2])
            onground = (t >= touchdown) & (t <= disengage)
            m["mean_true_fz_before_disengage_N"] = float(np.mean(f_true_t[onground, 2]))
    cols = {"t": t, "z": p[:, 2], "reference_z": ref_t[:, 2], "force_true_z": f_true_t[:, 2],
            "force_est_z": f_est_t[:, 2], "fsm_state": state}
    outputs.write_csv(os.path.join(out_dir, "landing.csv"), cols)
    plot(out_dir, cols, m)
    return m


def plot(out_dir, c, m):
    plt = outputs.figure()
    fig, axes = plt.subplots(3, 1, figsize=(10, 9), sharex=True)
    t = c["t"]
    axes[0].plot(t, c["reference_z"], "C1", label="admittance reference z")
    axes[0].plot(t, c["z"], "C0", label="vehicle z (truth)")
    axes[0].set_ylabel("z [m]")
    axes[0].legend(loc="best", fontsize=8)
    axes[1].plot(t, c["force_true_z"], "k", lw=0.8, label="true F_z")
    axes[1].plot(t, c["force_est_z"], "C3", lw=1.0, label="estimated F_z")
    axes[1].set_ylabel("F_z [N]")
    axes[1].legend(loc="best", fontsize=8)
    axes[2].step(t, c["fsm_state"], where="post")
    axes[2].set_yticks([0, 1, 2, 3])
    axes[2].set_yticklabels(["idle", "calibrating", "engaged", "collision"])
    axes[2].set_xlabel("sim time [s]")
    for ax in axes:
        ax.grid(True)
        for key in ("touchdown_s", "fbar_exceeded_s", "disengage_s"):
            if key in m:
                ax.axvline(m[key], color="0.5", lw=0.8, ls="--")
    fig.suptitle("landing (paper V-D): disengaged %.3f s after touchdown, reference drift %.3f m"
                 % (m.get("disengage_delay_s", float("nan")), m.get("reference_drift_m",
                                                                     float("nan"))))
    fig.tight_layout()
    fig.savefig(os.path.join(out_dir, "landing.png"), dpi=100)


if __name__ == "__main__":
    try:
        main()
    except rospy.ROSInterruptException:
        pass
