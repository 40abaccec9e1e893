#!/usr/bin/env python3
"""Driver of launch/sim_wall_collision.launch: collision with a wall (paper VI-C, Fig. 6-7).

The vehicle (mocap stand-in) hovers at its start while the admittance FSM calibrates and
engages by itself (the collision check runs only while calibrating or engaged); from the planned
sim time experiment_start its desired trajectory (one message from t = 0, sent before the
world's first step) flies toward the wall at y = -1.94 m at approach_speed. On impact the ForceEstimator's
wrench crosses the FSM's collision threshold and the FSM switches to its pre-stored safe
position, which the LinearMpc flies to. Observed until observe_after_detection after the
line's planned end, judged from the flight recorders (world.bag, MAV.bag; the FSM must have
engaged by experiment_start), writing into ~out_dir metrics.json, wall_collision.csv,
wall_collision.png:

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
import os
import sys

import numpy as np
import rospy

from passive_force_control.msg import AdmittanceStatus

from pfc_scenario import bag as pbag
from pfc_scenario import node
from pfc_scenario import outputs
from pfc_scenario import plots
from pfc_scenario import trajectory as ptraj
from pfc_scenario.flight import AdmittanceFlight

TAG = "wall_collision"
COLLISION = AdmittanceStatus.COLLISION
WALL_Y = -1.94  # m, the wall face of the scene wall_runup (for the plot)


def main():
    flight = AdmittanceFlight(TAG, [0.0, 1.0, 1.0])
    start = flight.start
    speed, accel_time, contact_threshold, contact_gap, observe = node.positive_params(
        approach_speed=1.2, approach_acceleration_time=0.8, contact_force_threshold=0.5,
        contact_gap=0.2, observe_after_detection=6.0)
    target_y = float(node.checked_param(
        "approach_target_y", -3.0, lambda v: node.is_finite(v) and v < start[1],
        "must be finite and below the start's y"))
    settle_window = float(node.checked_param(
        "settle_window", 1.0, lambda v: node.is_positive(v) and v < observe,
        "must be > 0 and < observe_after_detection"))

    def approach(t_go):
        # The wall stops the vehicle before the line's end: observing until the line would
        # have ended plus observe_after_detection covers the detection and the retreat.
        msg, duration = ptraj.hold_then_line(start, [start[0], target_y, start[2]], speed,
                                             accel_time, t_go)
        rospy.loginfo("%s: hold at %s until %.2f s, then approach at %.2f m/s (sim)", TAG,
                      start, t_go, speed)
        return msg, t_go + duration + observe

    end_time = flight.run(approach)
    if end_time is None:
        return
    metrics = analyse(flight, flight.t_go, end_time, contact_threshold, contact_gap,
                      settle_window)
    metrics["real_time_factor"] = flight.real_time_factor
    outputs.write_and_log_metrics(TAG, flight.out_dir, metrics)


def episodes(t, active, gap):
    """[(start, end)] of runs of `active` samples, runs closer than `gap` merged."""
    out = []
    for i in np.nonzero(active)[0]:
        if out and t[i] - out[-1][1] <= gap:
            out[-1][1] = t[i]
        else:
            out.append([t[i], t[i]])
    return out


def analyse(flight, t_go, end_time, contact_threshold, contact_gap, settle_window):
    rec = flight.read_recording(
        lambda m: [m.state, m.safe_position.x, m.safe_position.y, m.safe_position.z],
        ("true_wrench", "wrench", "status"), end_time)
    t, p, f_true_t, f_est_t = rec.t, rec.position, rec.true_force, rec.estimated_force
    (t_e, f_est), (t_s, s) = rec.raw.wrench, rec.raw.status
    f_true_n = np.linalg.norm(f_true_t, axis=1)
    contact = (f_true_n > contact_threshold) & (t >= t_go)
    impacts = episodes(t, contact, contact_gap)
    m = {"impacts": float(len(impacts)), "second_impact": float(len(impacts) > 1),
         "approach_start_s": t_go}
    m["max_truth_gap_s"] = rec.max_truth_gap_s
    collided = np.nonzero(s[:, 0] == COLLISION)[0]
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
    cols = {"t": t, "y": p[:, 1], "z": p[:, 2], "vy": v[:, 1], "reference_y": rec.reference[:, 1],
            "force_true_y": f_true_t[:, 1], "force_true_norm": f_true_n,
            "force_est_y": f_est_t[:, 1], "force_est_norm": np.linalg.norm(f_est_t, axis=1),
            "fsm_state": rec.state}
    outputs.write_csv(os.path.join(flight.out_dir, "wall_collision.csv"), cols)
    plot(flight.out_dir, cols, m)
    return m


def plot(out_dir, c, m):
    wall = np.full(len(c["t"]), WALL_Y)
    plots.fsm_scenario_plot(
        out_dir, "wall_collision.png", c["t"],
        (("y [m]", ((c["reference_y"], "C1", "reference y (MPC input)", None),
                    (c["y"], "C0", "vehicle y (truth)", None), (wall, "k", "wall", 1.5))),
         ("F_y [N]", ((c["force_true_y"], "k", "true F_y", 1.0),
                      (c["force_est_y"], "C3", "estimated F_y", 1.0)))),
        c["fsm_state"], m, ("contact_onset_s", "detection_s"),
        "wall_collision (paper VI-C): detection %.3f s after contact, peak %.1f N"
        % (m.get("detection_latency_s", float("nan")), m.get("peak_force_N", float("nan"))))


if __name__ == "__main__":
    sys.exit(node.run_main(main))
