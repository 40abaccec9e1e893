#!/usr/bin/python3
"""Driver of launch/sim_leash.launch: drone on a leash (paper VI-D).

The vehicle hovers with the admittance controller fully compliant (k = 0 on every axis); the
world's scripted hand drags it by a 1 m string, stops and lets the string go slack. This node
sends the hover pose (stamped 0, before it loads the world: the admittance waits for it),
runs until the world's sim time passes the end of the observation window, closes the flight
recorders and, from them only, writes DIR/metrics.json, DIR/leash.csv and DIR/leash.png:

- follow_rms_m: RMS over the drag (hand moving) of the change of the horizontal vehicle-hand
  distance from its value when the drag starts (the string stays taut: the vehicle follows);
- displacement_error_m: |vehicle displacement - hand displacement| (horizontal) from the drag
  start to the release (the hand's last keyframe), i.e. once at rest;
- drift_after_release_m: how far the vehicle drifts (3-D) in the `observe_after_release` seconds
  after the release: the least-squares linear trend of its true position over that window times
  its length. A drifting admittance shows as a trend; the hover's wander about its mean (VI
  errors, ~2 cm RMS in the imperfect world) averages out of it;
- drift_endpoints_after_release_m: the same from 1 s means at the window's two ends (the earlier
  definition; it is dominated by that wander in the imperfect world);
- drift_after_release_estimate_m, estimate_error_drift_after_release_m: the same trend of the
  position the stack flies on (its state estimate: the stack's own drift) and of that estimate's
  error (estimate - truth: the sensor's drift, e.g. the VI random walk); the true drift is their
  vector sum;
plus the supporting numbers (reference drift, altitude change, peak tension, engagement).

The drag timing and the hand path come from the hand actor's profile in the world config (the
same YAML the world runs), so nothing here duplicates the scene.
"""
import os
import sys

import numpy as np
import rospy

from pfc_scenario import bag as pbag
from pfc_scenario import node
from pfc_scenario import outputs
from pfc_scenario import plots
from pfc_scenario import scene
from pfc_scenario import stack
from pfc_scenario import trajectory as ptraj

TAG = "leash"
# admittance controller, force estimator, MPC, hardware bridge
STACK_INPUTS = ("desired_pose", "rotor_speeds", "reference", "command/attitude_thrust")


class HandProfile(scene.ActorProfile):
    """The hand's drag: the first run of consecutive moving keyframe intervals (drag_start to
    drag_end) and the release at the profile's end."""

    def __init__(self, world_config_path, target):
        super().__init__(world_config_path, target)
        if self.period > 0.0:
            raise RuntimeError("a periodic hand profile has no release: not a leash drag")
        moving = self.moving()
        if not np.any(moving):
            raise RuntimeError("the hand never moves in %s" % world_config_path)
        first = last = np.nonzero(moving)[0][0]
        while last + 1 < len(moving) and moving[last + 1]:
            last += 1
        self.drag_start = self.times[first]
        self.drag_end = self.times[last + 1]
        self.release = self.times[-1]


def main():
    out_dir, mav = node.start_driver(TAG)
    world_config = rospy.get_param("~world_config")
    hover = node.position_param("hover_position", [0.0, 0.0, 1.6])
    hover_yaw = float(node.checked_param("hover_yaw", 0.0, node.is_finite, "must be finite"))
    (observe,) = node.positive_params(observe_after_release=30.0)
    hand_target = rospy.get_param("~hand", "hand")
    hand = HandProfile(world_config, hand_target)
    outputs.clear_stale_metrics(out_dir)
    end_time = hand.release + observe + 1.0
    rospy.loginfo("%s: drag %.2f-%.2f s, release %.2f s, observing until %.2f s (sim time)",
                  TAG, hand.drag_start, hand.drag_end, hand.release, end_time)

    pose_pub = ptraj.hold_publisher(mav)

    def plan(_starts):  # the hover pose from t = 0, sent before the world is loaded
        return {pose_pub: ptraj.pose(hover, hover_yaw, stamp=rospy.Time(0))}, end_time, None

    ran = stack.fly_planned(TAG, [mav], STACK_INPUTS, {mav: [pose_pub]}, plan,
                            from_initial_state=False)
    if ran is None:
        return
    bags = pbag.close_flight_logs(pbag.flight_logs(out_dir, [mav]))
    metrics = analyse(bags, mav, hand, observe, out_dir, end_time)
    metrics["real_time_factor"] = ran[1]
    metrics["estimator_impacts"] = pbag.estimator_impacts(bags, [mav])
    outputs.write_and_log_metrics(TAG, out_dir, metrics)


def analyse(bag_path, mav, hand, observe, out_dir, end_time):
    topics = pbag.vehicle_topics(mav)
    extractors = pbag.vehicle_extractors(topics, lambda m: [m.state, float(m.stale_wrench)])
    extractors["/ground_truth/wire_tensions"] = lambda m: [max(m.data) if len(m.data) else 0.0]
    flown = "/%s/odometry" % mav  # the state estimate the stack flies on (VI or mocap stand-in)
    extractors[flown] = pbag.position_xyz
    data = pbag.read_topics(bag_path, extractors, until=end_time)
    t_truth, p_truth = data[topics.odometry]
    if len(t_truth) < 100:
        raise RuntimeError("only %d ground-truth samples in %s" % (len(t_truth), bag_path))
    if t_truth[0] > hand.drag_start - 1.0:
        raise RuntimeError("the recording starts at %.2f s, after the drag start (%.2f s): the "
                           "recorder came up too late" % (t_truth[0], hand.drag_start))
    t = t_truth
    p = p_truth
    h = hand.at(t)

    def res(topic, cols):
        return pbag.resample_or_nan(*data[topic], t, cols)

    ref = res(topics.reference, 3)
    p_flown = res(flown, 3)
    f_est = res(topics.wrench, 3)
    f_true = res(topics.true_wrench, 3)
    t_status, v_status = data[topics.status]
    tension_series = res("/ground_truth/wire_tensions", 1)[:, 0]
    state = np.full(len(t), np.nan)
    if len(t_status):
        state = pbag.step_lookup(t_status, v_status[:, 0], t)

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
    drift_endpoints = float(np.linalg.norm(p_end_mean - p_rel_mean))
    after = (t >= hand.release) & (t <= t_end)
    basis = np.vstack([t[after] - hand.release, np.ones(np.count_nonzero(after))]).T

    def drift_of(series):
        """|least-squares linear trend| over the window times its length [m]."""
        rows = after & np.all(np.isfinite(series), axis=1)
        if np.count_nonzero(rows) < 2:
            return float("nan")
        fit = np.linalg.lstsq(basis[rows[after]], series[rows], rcond=None)[0][0]  # m/s per axis
        return float(np.linalg.norm(fit) * observe)

    drift = drift_of(p)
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
        "drift_endpoints_after_release_m": drift_endpoints,
        # The true drift is the sum of these two: the stack's own, on the position it flies on
        # (what the controller holds), and the state estimate's error trend (the sensor's).
        "drift_after_release_estimate_m": drift_of(p_flown),
        "estimate_error_drift_after_release_m": drift_of(p_flown - p),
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
    outputs.drop_non_finite(metrics, TAG)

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
    plots.save_figure(fig, out_dir, "leash.png", dpi=110)


if __name__ == "__main__":
    sys.exit(node.run_main(main))
