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
import os
import sys

import numpy as np
import rospy
import yaml

from passive_force_control.msg import AdmittanceStatus

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from pfc_scenario import bag as pbag  # noqa: E402
from pfc_scenario import node  # noqa: E402
from pfc_scenario import outputs  # noqa: E402
from pfc_scenario import plots  # noqa: E402
from pfc_scenario import stack  # noqa: E402
from pfc_scenario import trajectory as ptraj  # noqa: E402
from pfc_scenario.status import FsmWatch  # noqa: E402

TAG = "landing"
IDLE = AdmittanceStatus.IDLE
ENGAGED = AdmittanceStatus.ENGAGED


def main():
    rospy.init_node("landing_driver")
    out_dir = rospy.get_param("~out_dir")
    mav = rospy.get_param("~mav_name", "firefly1")
    positive = (node.is_positive, "must be > 0")
    start = [float(v) for v in node.checked_param("start_position", [0.0, 0.0, 1.0],
                                                  node.is_finite_vector, "3 finite numbers")]
    target_z = float(node.checked_param(
        "landing_target_z", -0.3, lambda v: node.is_finite(v) and v < start[2],
        "finite, below the start"))
    speed = float(node.checked_param("descent_speed", 0.3, *positive))
    ramp = float(node.checked_param("descent_ramp_time", 0.5, *positive))
    contact_threshold = float(node.checked_param("contact_force_threshold", 0.5, *positive))
    with open(rospy.get_param("~admittance_config")) as f:  # the FSM's own F_bar
        f_bar = float(yaml.safe_load(f)["admittance"]["landing"]["force_threshold"])
    observe = float(node.checked_param("observe_after_disengage", 3.0, *positive))
    engage_timeout = float(node.checked_param("engage_timeout", 20.0, *positive))
    recorder = rospy.get_param("~recorder", "/landing_recorder")
    bag_path = rospy.get_param("~bag", os.path.join(out_dir, "landing.bag"))
    outputs.clear_stale_metrics(out_dir)

    fsm = FsmWatch(mav)
    topics = pbag.vehicle_topics(mav)
    traj_pub, _hold_pub = stack.wait_for_admittance_stack(mav, start, recorder, topics.true_wrench)
    with stack.loaded_world(TAG, recorder, topics) as world:
        fsm.wait_for_state(ENGAGED, engage_timeout, world, "the admittance FSM engaging by itself")
        t_go, duration = ptraj.send_straight_line(traj_pub, start,
                                                  [start[0], start[1], target_z], speed, ramp)
        fsm.watch(IDLE, after=t_go)
        rospy.loginfo("%s: engaged; descending at %.2f m/s from %.2f s (sim)", TAG, speed, t_go)
        if stack.wait_or_log(lambda: fsm.first(IDLE) is not None, duration + 10.0, world,
                             "the FSM disengaging after the landing", TAG):
            end_time = fsm.first(IDLE) + observe
        else:
            end_time = rospy.Time.now().to_sec()
        finished = stack.run_until(end_time, world, TAG)
    if not finished:
        return
    pbag.stop_recorder(recorder, bag_path)
    metrics = analyse(bag_path, mav, t_go, contact_threshold, f_bar, out_dir)
    outputs.write_and_log_metrics(TAG, out_dir, metrics)


def analyse(bag_path, mav, t_go, contact_threshold, f_bar, out_dir):
    topics = pbag.vehicle_topics(mav)
    data = pbag.read_topics(bag_path, pbag.vehicle_extractors(
        topics, lambda m: [m.state, m.offset[0], m.offset[1], m.offset[2], m.landing_progress,
                           m.wrench[2]]))
    t, p = data[topics.odometry]
    t_f, f_true = data[topics.true_wrench]
    t_e, f_est = data[topics.wrench]
    t_s, s = data[topics.status]
    t_r, r = data[topics.reference]
    pbag.require_recording(bag_path, (t, t_f, t_s, t_r), t_go)
    f_true_t = pbag.resample(t_f, f_true, t)
    f_est_t = pbag.resample_or_nan(t_e, f_est, t, 3)
    ref_t = pbag.resample(t_r, r, t)
    state = pbag.step_lookup(t_s, s[:, 0], t)
    m = {"descent_start_s": t_go}
    m["max_truth_gap_s"] = pbag.largest_gap((t, t_f, t_s), t_go, t[-1])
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
    fig, axes = plots.fsm_scenario_axes()
    t = c["t"]
    axes[0].plot(t, c["reference_z"], "C1", label="admittance reference z")
    axes[0].plot(t, c["z"], "C0", label="vehicle z (truth)")
    axes[0].set_ylabel("z [m]")
    axes[0].legend(loc="best", fontsize=8)
    axes[1].plot(t, c["force_true_z"], "k", lw=0.8, label="true F_z")
    axes[1].plot(t, c["force_est_z"], "C3", lw=1.0, label="estimated F_z")
    axes[1].set_ylabel("F_z [N]")
    axes[1].legend(loc="best", fontsize=8)
    plots.state_panel_and_events(axes, t, c["fsm_state"], m,
                                 ("touchdown_s", "fbar_exceeded_s", "disengage_s"))
    fig.suptitle("landing (paper V-D): disengaged %.3f s after touchdown, reference drift %.3f m"
                 % (m.get("disengage_delay_s", float("nan")), m.get("reference_drift_m",
                                                                     float("nan"))))
    plots.save_figure(fig, out_dir, "landing.png")


if __name__ == "__main__":
    node.run_main(main)
