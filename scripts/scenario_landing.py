#!/usr/bin/env python3
"""Driver of launch/sim_landing.launch: landing detection and auto-disengagement (paper V-D).

The vehicle hovers at its start while its admittance FSM calibrates and engages by itself; from
the planned sim time experiment_start its desired trajectory (one message from t = 0, sent before
the world's first step) descends to landing_target_z (below the floor contact, so the MPC keeps
pressing down). On the
floor the ground reaction makes the estimated F_z positive (ENU, up); once it exceeds F_bar for
T_landing the FSM disengages (IDLE) and restores the offset. Observed until T_landing +
observe_after_disengage after the descent's planned end, judged from the flight recorders
(world.bag, MAV.bag; the FSM must have engaged by experiment_start), writing into ~out_dir
metrics.json, landing.csv and landing.png:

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

from pfc_scenario import bag as pbag
from pfc_scenario import node
from pfc_scenario import outputs
from pfc_scenario import plots
from pfc_scenario import trajectory as ptraj
from pfc_scenario.flight import AdmittanceFlight

TAG = "landing"
IDLE = AdmittanceStatus.IDLE


def main():
    flight = AdmittanceFlight(TAG, [0.0, 0.0, 1.0])
    start = flight.start
    target_z = float(node.checked_param(
        "landing_target_z", -0.3, lambda v: node.is_finite(v) and v < start[2],
        "finite, below the start"))
    speed, ramp, contact_threshold, observe = node.positive_params(
        descent_speed=0.3, descent_ramp_time=0.5, contact_force_threshold=0.5,
        observe_after_disengage=3.0)
    with open(rospy.get_param("~admittance_config")) as f:  # the FSM's own F_bar, T_landing
        landing = yaml.safe_load(f)["admittance"]["landing"]
    f_bar, t_landing = float(landing["force_threshold"]), float(landing["duration"])

    def descend(t_go):
        # The floor stops the vehicle before the line's end; the FSM disengages T_landing after
        # F_bar is passed: observing T_landing + observe_after_disengage after the line's
        # planned end covers both.
        msg, duration = ptraj.hold_then_line(start, [start[0], start[1], target_z], speed, ramp,
                                             t_go)
        rospy.loginfo("%s: hold at %s until %.2f s, then descend at %.2f m/s (sim)", TAG, start,
                      t_go, speed)
        return msg, t_go + duration + t_landing + observe

    end_time = flight.run(descend)
    if end_time is None:
        return
    metrics = analyse(flight, flight.t_go, end_time, contact_threshold, f_bar)
    metrics["real_time_factor"] = flight.real_time_factor
    metrics["estimator_impacts"] = pbag.estimator_impacts(flight.bags, [flight.mav])
    outputs.write_and_log_metrics(TAG, flight.out_dir, metrics)


def analyse(flight, t_go, end_time, contact_threshold, f_bar):
    rec = flight.read_recording(
        lambda m: [m.state, m.offset[0], m.offset[1], m.offset[2], m.landing_progress,
                   m.wrench[2]], ("true_wrench", "status", "reference"), end_time)
    t, p, f_true_t = rec.t, rec.position, rec.true_force
    (t_s, s), (t_r, r) = rec.raw.status, rec.raw.reference
    m = {"descent_start_s": t_go, "max_truth_gap_s": rec.max_truth_gap_s}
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
    cols = {"t": t, "z": p[:, 2], "reference_z": rec.reference[:, 2], "force_true_z": f_true_t[:, 2],
            "force_est_z": rec.estimated_force[:, 2], "fsm_state": rec.state}
    outputs.write_csv(os.path.join(flight.out_dir, "landing.csv"), cols)
    plot(flight.out_dir, cols, m)
    return m


def plot(out_dir, c, m):
    plots.fsm_scenario_plot(
        out_dir, "landing.png", c["t"],
        (("z [m]", ((c["reference_z"], "C1", "admittance reference z", None),
                    (c["z"], "C0", "vehicle z (truth)", None))),
         ("F_z [N]", ((c["force_true_z"], "k", "true F_z", 0.8),
                      (c["force_est_z"], "C3", "estimated F_z", 1.0)))),
        c["fsm_state"], m, ("touchdown_s", "fbar_exceeded_s", "disengage_s"),
        "landing (paper V-D): disengaged %.3f s after touchdown, reference drift %.3f m"
        % (m.get("disengage_delay_s", float("nan")), m.get("reference_drift_m", float("nan"))))


if __name__ == "__main__":
    sys.exit(node.run_main(main))
