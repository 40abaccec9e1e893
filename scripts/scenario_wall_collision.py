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

- contact_onset_s: the first physics step (1 kHz) with a non-zero contact force on the vehicle
  after the approach start (the world's /ground_truth/MAV/contact_wrench, one message per
  physics step in contact, stamped with the step's time);
- detection_latency_s: from that onset to the sim time the MPC first receives a safe
  reference: the first reference the admittance publishes in COLLISION is stamped with its
  odometry's stamp k, and in the chain lockstep the MPC computes the command for k only with
  the reference stamped k (docs/bridge.md, "Protocol"), within the world step that sent
  odometry k, at world time receipt(k) (the bridge's odometry_receipt: stamp -> world time
  of arrival); so receipt = the first sim time the MPC uses the safe reference. Goal 0.030 s;
  the paper's 0.042 s was measured from its force plot (impact to detection);
- detection_latency_stamp_s: the former definition, kept for comparison: the FSM's first
  COLLISION status stamp (its wrench's stamp = the odometry's, which lags world time by the
  mocap latency) minus the first 100 Hz truth sample with |F| > contact_force_threshold;
- peak_force_N: largest true contact |F| of the first impact at 1 kHz (peak_force_100hz_N:
  the largest 100 Hz period mean); impact_speed_mps: true speed toward the wall at the onset;
  estimated_force_at_detection_N; contact_duration_s;
- safe_retreat_m: horizontal distance from the impact point (true position at the onset) to the
  safe reference the FSM chose; settled_retreat_m: to where the vehicle settles (mean over the
  last settle_window); settle_error_m: settled position to the safe reference (3-D);
- impacts: contact episodes (1 kHz samples separated by > contact_gap without contact);
  second_impact (0/1); collision_held (the FSM stayed in COLLISION to the end).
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
GUARD_RADIUS = 0.33  # m, the prop guards' collision cylinder (sim/models/firefly.xml)
PAPER_PEAK_N = 34.5  # the paper's Fig. 6 reaction force, drawn for comparison
PAPER_LATENCY_S = 0.042  # the paper's Fig. 7: impact at 3.855 s, detection at 3.897 s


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
    metrics["estimator_impacts"] = pbag.estimator_impacts(flight.bags, [flight.mav])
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
    t_r, ref = rec.raw.reference
    contact_topic = "/ground_truth/%s/contact_wrench" % flight.mav
    receipt_topic = "/%s/odometry_receipt" % flight.mav
    extra = pbag.read_topics(flight.bags, {contact_topic: pbag.wrench_force,
                                           receipt_topic: lambda m: [m.time_ref.to_sec()]},
                             until=end_time)
    t_c, f_c = extra[contact_topic]
    t_rc, rc = extra[receipt_topic]
    if len(t_c):
        order = np.argsort(t_c, kind="stable")  # filed per control period, in step order
        t_c, f_c = t_c[order], f_c[order]
    f_c_n = np.linalg.norm(f_c, axis=1) if len(t_c) else np.zeros(0)
    after = (t_c >= t_go) & (f_c_n > 0.0)
    impacts = episodes(t_c, after, contact_gap)
    f_true_n = np.linalg.norm(f_true_t, axis=1)
    m = {"impacts": float(len(impacts)), "second_impact": float(len(impacts) > 1),
         "approach_start_s": t_go, "contact_samples": float(np.count_nonzero(after))}
    m["max_truth_gap_s"] = rec.max_truth_gap_s
    collided = np.nonzero(s[:, 0] == COLLISION)[0]
    v = np.gradient(p, t, axis=0)
    onset_100hz = pbag.first_crossing(t, f_true_n, contact_threshold, start=t_go)
    if impacts:
        onset = impacts[0][0]
        i0 = int(np.searchsorted(t, onset))
        in_first = (t_c >= impacts[0][0]) & (t_c <= impacts[0][1])
        in_first_100hz = (t >= impacts[0][0]) & (t <= impacts[0][1] + 0.01)
        m.update({
            "contact_onset_s": onset,
            "peak_force_N": float(np.max(f_c_n[in_first])),
            "peak_force_100hz_N": float(np.max(f_true_n[in_first_100hz])),
            "impact_speed_mps": float(-v[max(i0 - 1, 0), 1]),
            "impact_y_m": float(p[max(i0 - 1, 0), 1]),
            "contact_duration_s": impacts[0][1] - impacts[0][0] + 0.001,
            # The margin against a false detection: the largest estimate in free flight.
            "max_estimated_force_before_contact_N": float(np.max(np.linalg.norm(
                f_est_t[(t >= t_go) & (t < onset)], axis=1))),
        })
    if onset_100hz is not None:
        m["contact_onset_100hz_s"] = float(onset_100hz)
    if len(collided):
        detected = float(t_s[collided[0]])
        safe = s[collided[0], 1:4]
        m["detection_s"] = detected
        m["estimated_force_at_detection_N"] = float(np.linalg.norm(
            pbag.resample(t_e, f_est, np.array([detected]))[0]))
        m["collision_held"] = float(np.all(s[collided[0]:, 0] == COLLISION))
        m["safe_reference_y_m"] = float(safe[1])
        # The first reference of the COLLISION step (same stamp as its status) and when the
        # MPC received it: the world time of that step's odometry (lockstep chain).
        k = int(np.searchsorted(t_r, detected - 1e-9))
        if k < len(t_r) and abs(t_r[k] - detected) < 1e-6:
            m["safe_reference_offset_m"] = float(np.linalg.norm(ref[k] - safe))
        j = int(np.searchsorted(t_rc, detected - 1e-9))
        if j < len(t_rc) and abs(t_rc[j] - detected) < 1e-6:
            m["safe_reference_received_s"] = float(rc[j, 0])
        last = t >= end_time - settle_window
        settled = np.mean(p[last], axis=0)
        m["settled_y_m"] = float(settled[1])
        m["settle_error_m"] = float(np.linalg.norm(settled - safe))
        if onset_100hz is not None:
            m["detection_latency_stamp_s"] = detected - float(onset_100hz)
        if impacts:
            impact_point = p[max(int(np.searchsorted(t, impacts[0][0])) - 1, 0)]
            if "safe_reference_received_s" in m:
                m["detection_latency_s"] = m["safe_reference_received_s"] - impacts[0][0]
            m["safe_retreat_m"] = float(np.linalg.norm(safe[:2] - impact_point[:2]))
            m["settled_retreat_m"] = float(np.linalg.norm(settled[:2] - impact_point[:2]))
    gap = p[:, 1] - (WALL_Y + GUARD_RADIUS)
    cols = {"t": t, "y": p[:, 1], "z": p[:, 2], "vy": v[:, 1], "reference_y": rec.reference[:, 1],
            "guard_to_wall_m": gap,
            "force_true_y": f_true_t[:, 1], "force_true_norm": f_true_n,
            "force_est_y": f_est_t[:, 1], "force_est_norm": np.linalg.norm(f_est_t, axis=1),
            "fsm_state": rec.state}
    outputs.write_csv(os.path.join(flight.out_dir, "wall_collision.csv"), cols)
    outputs.write_csv(os.path.join(flight.out_dir, "wall_contact_1khz.csv"),
                      {"t": t_c, "force_x": f_c[:, 0] if len(t_c) else t_c,
                       "force_y": f_c[:, 1] if len(t_c) else t_c,
                       "force_z": f_c[:, 2] if len(t_c) else t_c})
    plot(flight.out_dir, cols, (t_c, f_c), (t_e, f_est), m, collision_threshold())
    return m


def collision_threshold():
    """The FSM's collision threshold [N] for the plot: ~admittance_config (the admittance YAML
    the launch loads there), None when absent or not a positive number."""
    value = rospy.get_param("~admittance_config/admittance/collision/force_threshold", None)
    return float(value) if node.is_positive(value) else None


def plot(out_dir, c, contact, estimate, m, threshold):
    """wall_collision.png like the paper's Fig. 6 (whole run: positions along y, wall-normal
    force, FSM state) beside Fig. 7 (the impact in detail: estimated against true force at
    1 kHz and 100 Hz, the guards' distance to the wall, FSM state), onset and detection marked,
    the paper's 34.5 N drawn."""
    from pfc_scenario import outputs as pout
    plt = pout.figure()
    t = c["t"]
    t_c, f_c = contact
    t_e, f_e = estimate
    fig, ax = plt.subplots(3, 2, figsize=(14, 9), sharex="col",
                           gridspec_kw={"height_ratios": [2, 2, 1]})
    onset, received = m.get("contact_onset_s"), m.get("safe_reference_received_s")
    ax[0, 0].plot(t, c["reference_y"], "C1", label="reference y (MPC input: desired, then safe)")
    ax[0, 0].plot(t, c["y"], "C0", label="vehicle y (truth)")
    ax[0, 0].axhline(WALL_Y, color="k", lw=1.5, label="wall (y = -1.94 m)")
    ax[0, 0].set_ylabel("y [m]")
    for col in (0, 1):
        fa = ax[1, col]
        fa.plot(t_e, f_e[:, 1] if len(t_e) else t_e, "C3", lw=1.2, marker="." if col else None,
                label="estimated F_y (ForceEstimator, 100 Hz, at its odometry's stamp)")
        fa.plot(t, c["force_true_y"], "k", lw=1.0, drawstyle="steps-pre",
                label="true F_y, 10 ms mean (100 Hz)")
        if len(t_c):
            fa.plot(t_c, f_c[:, 1], "C2.", ms=3, label="true contact F_y (1 kHz)")
        fa.axhline(PAPER_PEAK_N, color="C4", ls=":", lw=1.5, label="paper's peak (34.5 N)")
        if threshold is not None:
            fa.axhline(threshold, color="0.4", ls="-.", lw=1.0,
                       label="collision threshold on |F| (%.0f N)" % threshold)
        fa.set_ylabel("wall-normal force F_y [N]")
    if onset is not None:
        w0, w1 = onset - 0.05, onset + 0.2
        ax[1, 1].set_xlim(w0, w1)
        sel = (t >= w0) & (t <= w1)
        ax[0, 1].plot(t[sel], 1000.0 * c["guard_to_wall_m"][sel], "C0",
                      label="prop guard to wall (truth, < 0: compressed)")
        ax[0, 1].axhline(0.0, color="k", lw=1.0)
        ax[0, 1].set_ylabel("guard-to-wall distance [mm]")
    ax[2, 0].set_xlabel("sim time [s]")
    ax[2, 1].set_xlabel("sim time [s] (impact detail, like the paper's Fig. 7)")
    for col in (0, 1):
        plots.fsm_state_axis(ax[2, col], t, c["fsm_state"])
        for a in ax[:, col]:
            a.grid(True)
            if onset is not None:
                a.axvline(onset, color="C2", lw=1.0, ls="--")
            if received is not None:
                a.axvline(received, color="C3", lw=1.0, ls="--")
        ax[0, col].legend(loc="best", fontsize=8)
        ax[1, col].legend(loc="center right" if col else "best", fontsize=7)
    if onset is not None:
        ax[0, 1].text(0.01, 0.02, "green: contact onset %.3f s (1 kHz)\nred: MPC receives the "
                      "safe reference %.3f s" % (onset, received if received else float("nan")),
                      transform=ax[0, 1].transAxes, fontsize=8)
    fig.suptitle("wall_collision (paper VI-C, Fig. 6-7): detection %.3f s after contact "
                 "(paper %.3f s), peak %.1f N at %.2f m/s (paper 34.5 N at 1.2 m/s)"
                 % (m.get("detection_latency_s", float("nan")), PAPER_LATENCY_S,
                    m.get("peak_force_N", float("nan")), m.get("impact_speed_mps", float("nan"))))
    return plots.save_figure(fig, out_dir, "wall_collision.png")


if __name__ == "__main__":
    sys.exit(node.run_main(main))
