#!/usr/bin/env python3
"""Driver and judge of launch/sim_force_accuracy.launch: force-estimator accuracy (paper VI-B,
Fig. 5, Table I), measured the way the paper measured it.

The vehicle hovers on the LinearMpc (admittance off, VI stand-in by default) in the imperfect
world; a person pulls a nylon wire tied to a force sensor (OptoForce OMD-20-FE-200N-like) at its
bottom. The reference is the sensor: each estimate is compared with the sensor's latest reading at
the time the estimate was published (its odometry's receipt, so the VI latency counts), in the
world axes, over [analysis_start, end]. With no admittance FSM on the vehicle, the estimator
removes its own hover offset (offset_calibration in config/force_estimator.yaml).

All inputs are on sim time: the hover reference is latched before the world loads and the MPC
answers no step before it (wait_for_first_reference); the pulls are the world's hand actor. The
run is judged from the flight recorders (OUT_DIR/world.bag, OUT_DIR/<mav>.bag). Writes into
~out_dir: metrics.json, force_accuracy.csv, force_accuracy.png.

metrics.json: rms_f{x,y,z}_N (RMS error against the sensor), relative_rms_f* (RMS error / RMS
sensor signal), peak_f*_N (largest |sensor| reading), rms_signal_f*_N, mean_error_f*_N;
rms_f*_truth_N (the same estimates against the world's true wrench at their stamp: the estimator
alone, without latency or sensor); calibrated_before_analysis (1 if the estimator's offset was
calibrated before analysis_start), offset_f*_N; estimate_coverage; hover_pos_rms_m.
`--help` prints this text.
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
from pfc_scenario import sensor_reference as sr
from pfc_scenario import stack
from pfc_scenario import trajectory as ptraj

TAG = "force_accuracy"
CALIBRATION_DONE = 3  # ForceEstimatorStatus.CALIBRATION_DONE


def main():
    if "--help" in sys.argv or "-h" in sys.argv:
        print(__doc__)
        print("Private params: ~out_dir, ~mav_name, ~world_config, ~hover_position, ~hover_yaw,\n"
              "~analysis_start, ~end_margin (config/scenarios/force_accuracy.yaml).")
        return 0
    out_dir, mav = node.start_driver(TAG)
    world_config = rospy.get_param("~world_config")
    hover = node.position_param("hover_position", [0.0, 0.0, 1.6])
    yaw = float(node.checked_param("hover_yaw", 0.0, node.is_finite, "must be finite"))
    analysis_start = float(node.checked_param("analysis_start", 5.0, node.is_positive, "must be > 0"))
    end_margin = float(node.checked_param("end_margin", 3.0, node.is_positive, "must be > 0"))
    hand = scene.ActorProfile(world_config, "hand")
    moving = np.nonzero(hand.moving())[0]
    if len(moving) == 0:
        raise RuntimeError("the hand never moves in %s" % world_config)
    first_pull = float(hand.times[moving[0]])
    end_time = float(hand.times[moving[-1] + 1]) + end_margin
    if not analysis_start <= first_pull:
        raise RuntimeError("analysis_start %.2f s is after the hand's first move at %.2f s"
                           % (analysis_start, first_pull))
    outputs.clear_stale_metrics(out_dir)

    pub = ptraj.hold_publisher(mav, "reference")  # the MPC's own input: admittance off
    pub.publish(ptraj.pose(hover, yaw, stamp=rospy.Time(0)))
    stack.wait_for_vehicle_stack(mav, ("reference", "rotor_speeds", "command/attitude_thrust"),
                                 publishers=(pub,))
    with stack.loaded_world(TAG, wait_for_clock=False) as world:
        rospy.loginfo("%s: hover at %s, pulls from %.1f s, until %.1f s (sim)", TAG, hover,
                      first_pull, end_time)
        if not stack.run_until(end_time, world, TAG):
            return 0
    bags = pbag.close_flight_logs(pbag.flight_logs(out_dir, [mav]))
    metrics = analyse(bags, mav, hover, analysis_start, end_time, out_dir)
    metrics["estimator_impacts"] = pbag.estimator_impacts(bags, [mav])
    outputs.write_and_log_metrics(TAG, out_dir, metrics)
    return 0


def analyse(bags, mav, hover, analysis_start, end_time, out_dir):
    est_topic = "/%s/external_wrench" % mav
    truth_topic = "/ground_truth/%s/external_wrench" % mav
    sensor_topic = "/ground_truth/%s/force_sensor" % mav
    odom_topic = "/ground_truth/%s/odometry" % mav
    receipt_topic = "/%s/odometry_receipt" % mav
    status_topic = "/%s/force_estimator_status" % mav

    def pose(m):
        p, q = m.pose.pose.position, m.pose.pose.orientation
        return [p.x, p.y, p.z, q.x, q.y, q.z, q.w]

    data = pbag.read_topics(bags, {
        est_topic: pbag.wrench_force, truth_topic: pbag.wrench_force,
        sensor_topic: pbag.wrench_force, odom_topic: pose,
        receipt_topic: lambda m: [m.time_ref.to_sec()],
        status_topic: lambda m: [m.offset_calibration] + list(m.offset),
    })
    for topic, (t, _) in data.items():
        if len(t) < 100:
            raise RuntimeError("the flight logs hold only %d messages on %s" % (len(t), topic))
    t_est, f_est = data[est_topic]
    t_odom, odom = data[odom_topic]
    t_sensor, f_sensor = data[sensor_topic]
    t_receipt, receipt = data[receipt_topic]
    t_status, status = data[status_topic]
    published = sr.publish_times(t_est, t_receipt, receipt[:, 0])
    sensor_world = sr.sensor_in_world(t_sensor, f_sensor, t_odom, odom[:, 3:7])
    c = sr.compare(published, f_est, t_sensor, sensor_world, (analysis_start, end_time))
    if len(c["t"]) < 100:
        raise RuntimeError("only %d estimates in the analysis window" % len(c["t"]))
    metrics = sr.metrics(c)
    # The estimator alone: the same estimates against the true period-mean wrench at their stamp
    # (a period mean describes the middle of its 10 ms period).
    t_true, f_true = data[truth_topic]
    in_window = (t_est >= analysis_start) & (t_est <= end_time)
    truth_at_stamp = pbag.resample(t_true - 0.005, f_true, t_est[in_window])
    ok = np.all(np.isfinite(truth_at_stamp), axis=1)
    rms_truth = np.sqrt(np.mean((f_est[in_window][ok] - truth_at_stamp[ok]) ** 2, axis=0))
    done = t_status[status[:, 0] == CALIBRATION_DONE]
    offset = status[-1, 1:4]
    p = pbag.resample(t_odom, odom[:, :3], c["t"])
    metrics.update({
        "rms_fx_truth_N": float(rms_truth[0]), "rms_fy_truth_N": float(rms_truth[1]),
        "rms_fz_truth_N": float(rms_truth[2]),
        "calibrated_before_analysis": float(len(done) > 0 and done[0] <= analysis_start),
        "calibration_done_s": float(done[0]) if len(done) else float("nan"),
        "offset_fx_N": float(offset[0]), "offset_fy_N": float(offset[1]),
        "offset_fz_N": float(offset[2]),
        "estimate_coverage": min(len(c["t"]) / ((end_time - analysis_start) * 100.0), 1.0),
        "hover_pos_rms_m": float(np.sqrt(np.nanmean(np.sum((p - np.asarray(hover)) ** 2,
                                                           axis=1)))),
        "analysis_start_s": analysis_start, "analysis_end_s": end_time,
    })
    outputs.drop_non_finite(metrics, TAG)
    cols = {"t_published": c["t"]}
    for j, axis in enumerate("xyz"):
        cols["force_sensor_" + axis] = c["sensor"][:, j]
    for j, axis in enumerate("xyz"):
        cols["force_est_" + axis] = c["estimate"][:, j]
    outputs.write_csv(os.path.join(out_dir, "force_accuracy.csv"), cols)
    plot(out_dir, c, metrics)
    return metrics


# The paper's Table I (VI-B), drawn beside the measured RMS.
TABLE_I = {"x": 0.43, "y": 0.49, "z": 0.57}


def plot(out_dir, c, m):
    plt = outputs.figure()
    fig, axes = plt.subplots(3, 1, figsize=(10, 8), sharex=True)
    for j, axis in enumerate("xyz"):
        ax = axes[j]
        ax.plot(c["t"], c["sensor"][:, j], "k", lw=1.0, label="force sensor (world axes)")
        ax.plot(c["t"], c["estimate"][:, j], "C%d" % j, lw=0.8, label="estimated, at publish time")
        ax.set_ylabel("F_%s [N]" % axis)
        ax.set_title("RMS error %.3f N (paper Table I: %.2f N)"
                     % (m["rms_f%s_N" % axis], TABLE_I[axis]), fontsize=9, loc="right")
        ax.grid(True)
        ax.legend(loc="upper left", fontsize=8)
    axes[-1].set_xlabel("sim time [s]")
    fig.suptitle("force_accuracy (paper VI-B, Fig. 5): hover, wire pulled by a person")
    plots.save_figure(fig, out_dir, "force_accuracy.png", dpi=100)


if __name__ == "__main__":
    sys.exit(node.run_main(main))
