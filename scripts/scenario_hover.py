#!/usr/bin/python3
"""Scenario driver of launch/sim_hover.launch (linear MPC closed loop in the MuJoCo world).

Plans the whole flight from t = 0 as one MPC reference_trajectory (on the floor until
~takeoff_start, a minimum-jerk climb to ~hover_height, the hover, a step of ~step_size in x at
~step_time) and sends it while the world waits at step 0 (the MPC's wait_for_first_reference),
so no input depends on wall-clock timing; the world's force actor pulls the vehicle sideways
(window read from the scene YAML). At the end it closes the flight recorders (world.bag,
MAV.bag) and judges from them only, writing into ~out_dir: metrics.json (flat name -> number),
sim_hover.csv (time series) and sim_hover.png (plot). All times are sim time from the world's
t = 0.
"""
import math
import os
import sys

import numpy as np
import rospy
from geometry_msgs.msg import Transform, Twist
from trajectory_msgs.msg import MultiDOFJointTrajectory, MultiDOFJointTrajectoryPoint

from pfc_scenario import bag as pbag
from pfc_scenario import fault_outcome
from pfc_scenario import node
from pfc_scenario import outputs
from pfc_scenario import plots
from pfc_scenario import restart
from pfc_scenario import scene
from pfc_scenario import stack
from pfc_scenario import world_restart

TAG = "hover"
# What the vehicle manager subscribes once the MPC-only stack is up (MPC, hardware bridge).
STACK_INPUTS = ("reference_trajectory", "odometry", "command/attitude_thrust")
STEP_RISE = 1e-3  # s between the two points of the step (strictly increasing times)


def pull_window(world_config, mav):
    """(start, end, force, period) of the force actor's plateau on `mav` [s], or None."""
    pull = scene.ActorProfile(world_config, mav, kind="wind")
    norms = np.linalg.norm(pull.values, axis=1)
    peak = float(np.max(norms))
    if peak <= 0.0:
        return None
    plateau = pull.times[norms >= 0.999 * peak]
    return float(plateau[0]), float(plateau[-1]), peak, pull.period


class Plan:
    """The planned reference from t = 0: on the floor at the start, a minimum-jerk climb from
    takeoff_start, the hover, the step at step_time, held to the end."""

    def __init__(self, start, hover_height, takeoff_start, takeoff_speed, step_time, step_size,
                 end_time):
        self.x0, self.y0, self.z0 = start
        self.z1 = hover_height
        self.takeoff_start = takeoff_start
        # peak speed of a minimum-jerk move is 1.875 * distance / duration
        self.takeoff_duration = max(abs(self.z1 - self.z0) / takeoff_speed * 1.875, 1.0)
        self.step_time = step_time
        self.step_size = step_size
        self.end_time = end_time

    def at(self, t):
        """Reference position (x, y, z) at time t."""
        s = min(max((t - self.takeoff_start) / self.takeoff_duration, 0.0), 1.0)
        z = self.z0 + (self.z1 - self.z0) * (10 * s**3 - 15 * s**4 + 6 * s**5)
        x = self.x0 + (self.step_size if t >= self.step_time else 0.0)
        return (x, self.y0, z)

    def message(self, dt=0.05):
        """The plan as a MultiDOFJointTrajectory stamped 0 (the MPC interpolates linearly)."""
        msg = MultiDOFJointTrajectory()
        msg.header.stamp = rospy.Time(0)
        msg.header.frame_id = "world"
        msg.joint_names = ["base_link"]
        d = self.z1 - self.z0
        T = self.takeoff_duration

        def point(t, x, z, vz=0.0, az=0.0):
            p = MultiDOFJointTrajectoryPoint()
            tr = Transform()
            tr.translation.x, tr.translation.y, tr.translation.z = x, self.y0, z
            tr.rotation.w = 1.0
            tw, ac = Twist(), Twist()
            tw.linear.z, ac.linear.z = vz, az
            p.transforms, p.velocities, p.accelerations = [tr], [tw], [ac]
            p.time_from_start = rospy.Duration.from_sec(t)
            msg.points.append(p)

        point(0.0, self.x0, self.z0)
        n = max(int(math.ceil(T / dt)), 1)
        for i in range(n + 1):
            s = i / n
            point(self.takeoff_start + s * T, self.x0,
                  self.z0 + d * (10 * s**3 - 15 * s**4 + 6 * s**5),
                  d * (30 * s**2 - 60 * s**3 + 30 * s**4) / T,
                  d * (60 * s - 180 * s**2 + 120 * s**3) / T**2)
        point(self.step_time, self.x0, self.z1)
        point(self.step_time + STEP_RISE, self.x0 + self.step_size, self.z1)
        point(self.end_time, self.x0 + self.step_size, self.z1)
        return msg


class Driver:
    def __init__(self):
        self.out_dir, self.mav = node.start_driver(TAG)
        self.hover_height = float(node.checked_param("hover_height", 1.6, node.is_positive,
                                                     "must be > 0"))
        self.step_size = float(node.checked_param("step_size", 1.0, node.is_positive,
                                                  "must be > 0"))
        (self.takeoff_start, self.takeoff_speed, self.step_time, self.step_window,
         self.pull_settle, self.end_margin) = node.positive_params(
            takeoff_start=1.0, takeoff_speed=0.8, step_time=12.0, step_window=8.0,
            pull_settle=5.0, end_margin=1.5)
        self.hover_window = node.checked_param(
            "hover_window", [6.0, 10.0],
            lambda v: node.is_finite_vector(v, 2) and 0.0 <= v[0] < v[1],
            "[start, end] with 0 <= start < end")
        window = pull_window(rospy.get_param("~world_config"), self.mav)
        if window is None:
            raise RuntimeError("sim_hover: the scene has no force actor on %s" % self.mav)
        self.pull_start, self.pull_end, self.pull_force, _period = window
        if not (self.step_time + self.step_window <= self.pull_start):
            raise RuntimeError("sim_hover: the step window must end before the pull starts")
        if not (self.takeoff_start < self.hover_window[0] <= self.step_time):
            raise RuntimeError("sim_hover: need takeoff_start < hover_window[0] <= step_time")
        self.end_time = self.pull_end + self.end_margin
        # Faults (docs/faults.md): the scene's list and the launch line's one. The outcome is
        # judged from the fault's start to its end + ~fault_recovery_window, and before the step
        # (less the MPC's preview).
        self.faults = fault_outcome.run_faults(rospy.get_param("~world_config"), {
            k: rospy.get_param("~" + k, "") for k in
            ("fault", "fault_start", "fault_duration", "fault_target")})
        self.recovery_window = float(node.checked_param(
            "fault_recovery_window", 4.0, node.is_positive, "must be > 0 s"))
        self.fault_window = fault_outcome.fault_window(self.faults, self.end_time)
        # stack_restart: the harness kills the vehicle's manager at the fault's start.
        self.restarter = restart.StackRestarter(self.faults, self.mav, self.out_dir, TAG,
                                                rospy.get_param("~stack_restart_signal", "INT"))
        # world_restart: the harness reloads the world nodelet from its checkpoint.
        self.world_restarter = world_restart.WorldRestarter(self.faults, TAG)
        # ~fault_only: end the run at the fault's evaluation end (no step, no pull: rostests).
        self.fault_only = bool(rospy.get_param("~fault_only", False))
        if self.fault_window is not None:
            start, end = self.fault_window
            cap = (self.step_time - fault_outcome.PREVIEW_MARGIN if start < self.step_time
                   else self.end_time)
            self.eval_end = min(end + self.recovery_window, cap)
            if self.fault_only:
                self.end_time = self.eval_end + 0.5
        elif self.fault_only:
            raise RuntimeError("sim_hover: ~fault_only without a fault")
        self.inputs = STACK_INPUTS + (("rotor_speeds",) if rospy.get_param(
            "~with_estimator", True) else ())
        self.traj_pub = rospy.Publisher("/%s/reference_trajectory" % self.mav,
                                        MultiDOFJointTrajectory, queue_size=1, latch=True)

    def plan(self, starts):
        # With ~fault_only the run ends before the step: the plan steps after its end.
        step_time = max(self.step_time, self.end_time + 0.5) if self.fault_only else self.step_time
        plan = Plan(starts[self.mav], self.hover_height, self.takeoff_start, self.takeoff_speed,
                    step_time, self.step_size, max(self.end_time, step_time) + 1.0)
        if not plan.takeoff_start + plan.takeoff_duration <= self.hover_window[0]:
            raise RuntimeError("sim_hover: the climb (%.2f s) does not end before the hover "
                               "window" % plan.takeoff_duration)
        rospy.loginfo("%s: take off at %.1f s to %.2f m, %.2f m step in x at %.1f s, %.1f N pull "
                      "%.1f-%.1f s; %.1f s of sim time", TAG, self.takeoff_start,
                      self.hover_height, self.step_size, self.step_time, self.pull_force,
                      self.pull_start, self.pull_end, self.end_time)
        message = plan.message()
        self.restarter.set_plan(self.mav, self.traj_pub, message)
        return {self.traj_pub: message}, self.end_time, plan

    def run(self):
        outputs.clear_stale_metrics(self.out_dir)
        ran = stack.fly_planned(TAG, [self.mav], self.inputs, {self.mav: [self.traj_pub]},
                                self.plan, on_tick=world_restart.chain(
                                    self.restarter.on_tick, self.world_restarter.on_tick))
        if ran is None:
            return
        plan, rtf = ran
        logs, earlier = restart.flight_logs(self.out_dir, [self.mav], self.faults, self.mav,
                                            self.restarter.crashed)
        bags = earlier + pbag.close_flight_logs(logs)
        self.impacts = pbag.estimator_impacts(bags, [self.mav])
        self.write(self.analyse(bags, plan), rtf)

    def analyse(self, bags, plan):
        truth_topic = "/ground_truth/%s/odometry" % self.mav
        wrench_topic = "/ground_truth/%s/external_wrench" % self.mav
        est_topic = "/%s/odometry" % self.mav
        cmd_topic = "/%s/command/attitude_thrust" % self.mav
        data = pbag.read_topics(bags, {
            truth_topic: pbag.position_xyz, est_topic: pbag.position_xyz,
            wrench_topic: pbag.wrench_force,
            cmd_topic: lambda m: [m.roll, m.pitch, m.thrust]}, until=self.end_time)
        t, p = data[truth_topic]
        t_e, p_e = data[est_topic]
        pbag.require_recording(bags, [t, t_e, data[wrench_topic][0], data[cmd_topic][0]],
                               self.takeoff_start)
        ref = np.array([plan.at(x) for x in t])
        ref_e = np.array([plan.at(x) for x in t_e])
        # The true force of each truth sample's own step, the command of the same odometry step.
        w = pbag.step_lookup(*data[wrench_topic], t)
        c = pbag.step_lookup(*data[cmd_topic], t)
        est_on_t = pbag.resample(t_e, p_e, t)
        self.series = dict(t=t, ref=ref, p=p, est=est_on_t, cmd=c, w=w)
        return dict(truth=(t, ref, p), est=(t_e, ref_e, p_e), w=w, c=c)

    def outcome(self, a):
        """Fault outcome metrics (docs/faults.md) on ground truth: the planned reference, the
        floor height = the vehicle's height at t = 0 (it starts on the floor)."""
        t, ref, p = a["truth"]
        if self.fault_window is None:
            return {}
        m = fault_outcome.outcome(self.fault_window, self.eval_end,
                                  {self.mav: (t, p, ref, float(p[0, 2]))})
        # What the fault did, seen in the flight logs (a rostest asserts the fault acted), and
        # that the logs are complete: the truth throughout, the vehicle's odometry outside the
        # fault's window (a dropout or lost states leave their gap only inside it).
        start, end = self.fault_window
        t_e = a["est"][0]
        inside = (t_e >= start - 1e-6) & (t_e < end - 1e-6)
        steps = int(round((end - start) / 0.01))
        # Distinct stamps: a start-up handshake's re-sends repeat one step's odometry.
        m["fault_odometry_missing"] = (float(steps - len(np.unique(t_e[inside])))
                                       if steps else 0.0)
        m["fault_odometry_max_gap_s"] = pbag.max_gap(t_e, start, end) if end > start else 0.0
        m["fault_true_force_max_N"] = float(np.max(np.linalg.norm(
            a["w"][(t >= start) & (t <= max(end, start + 0.01))], axis=1)))
        m.update(fault_outcome.log_completeness(
            [t], [t_e], self.takeoff_start, t[-1],
            fault_outcome.state_gap_window(self.faults, t[-1])))
        if world_restart.world_restart_faults(self.faults):
            m["world_restart_count"] = float(len(self.world_restarter.log))
            m["world_restart_down_s"] = (max(d for _, d in self.world_restarter.log)
                                         if self.world_restarter.log else float("nan"))
        restarts = restart.restart_faults(self.faults, self.mav)
        if restarts:
            # The restarted stack's first odometry stamp
            # (the world's handshake step, the window's end, less the estimate's latency).
            m["restart_count"] = float(len(self.restarter.log))
            after = t_e[t_e > restarts[-1][1]]
            m["restart_first_odometry_s"] = float(after[0]) if len(after) else float("nan")
        return m

    def tracking(self, t, ref, p):
        """Hover RMS, step settling and overshoot, steady pull error of one position series."""
        err = np.linalg.norm(p - ref, axis=1)
        lo, hi = self.hover_window
        hover = (t >= lo) & (t < hi)
        hover_rms = float(np.sqrt(np.mean(err[hover] ** 2))) if np.any(hover) else float("nan")
        step = (t >= self.step_time) & (t < self.step_time + self.step_window)
        late = t[step & (err > 0.05)]
        settle = float(late[-1] - self.step_time) if len(late) else 0.0
        overshoot = float(np.max((p[step, 0] - ref[step, 0]) / self.step_size)) \
            if np.any(step) else float("nan")
        steady = (t >= self.pull_start + self.pull_settle) & (t < self.pull_end)
        pull_error = float(np.linalg.norm(np.mean(p[steady] - ref[steady], axis=0))) \
            if np.any(steady) else float("nan")
        return hover_rms, settle, max(overshoot, 0.0), pull_error

    def metrics(self, a):
        t, ref, p = a["truth"]
        t_e, ref_e, p_e = a["est"]
        hover, settle, overshoot, pull = self.tracking(t, ref, p)
        hover_e, settle_e, overshoot_e, pull_e = self.tracking(t_e, ref_e, p_e)
        steady = (t >= self.pull_start + self.pull_settle) & (t < self.pull_end)
        pull_force = float(np.mean(np.linalg.norm(a["w"][steady, :2], axis=1))) \
            if np.any(steady) else float("nan")
        max_tilt = float(np.max(np.abs(a["c"][:, :2]))) if len(t) else 0.0
        # The estimator's own offset during the hover (vi: a random walk since t = 0), and the
        # true hover error without it: what the controller makes of it.
        lo, hi = self.hover_window
        h, h_e = (t >= lo) & (t < hi), (t_e >= lo) & (t_e < hi)
        if np.any(h) and np.any(h_e):
            offset = np.mean(p_e[h_e], axis=0) - np.mean(p[h], axis=0)
            debiased = float(np.sqrt(np.mean(np.sum((p[h] - ref[h] + offset) ** 2, axis=1))))
        else:
            offset, debiased = np.full(3, np.nan), float("nan")
        return {
            "hover_pos_rms_debiased_m": debiased,
            "hover_estimator_offset_m": float(np.linalg.norm(offset)),
            # Ground truth (what the vehicle physically did; includes estimator errors).
            "hover_pos_rms_m": hover,
            "step_settle_s": settle,
            "step_overshoot_frac": overshoot,
            "pull_steady_error_m": pull,
            # The same on the vehicle's own state estimate (the controller's tracking).
            "hover_pos_rms_est_m": hover_e,
            "step_settle_est_s": settle_e,
            "step_overshoot_est_frac": overshoot_e,
            "pull_steady_error_est_m": pull_e,
            "pull_true_horizontal_force_N": pull_force,
            "max_tilt_command_deg": math.degrees(max_tilt),
            "samples": float(len(t)),
            "samples_estimate": float(len(t_e)),
        }

    def write(self, analysis, rtf):
        s = self.series
        cols = {"t": s["t"]}
        for j, ax in enumerate("xyz"):
            cols["ref_" + ax] = s["ref"][:, j]
        for j, ax in enumerate("xyz"):
            cols[ax] = s["p"][:, j]
        for j, ax in enumerate("xyz"):
            cols["est_" + ax] = s["est"][:, j]
        for j, name in enumerate(("roll_cmd", "pitch_cmd", "thrust_cmd")):
            cols[name] = s["cmd"][:, j]
        for j, ax in enumerate("xyz"):
            cols["f%s_true" % ax] = s["w"][:, j]
        outputs.write_csv(os.path.join(self.out_dir, "sim_hover.csv"), cols)
        metrics = self.metrics(analysis)
        metrics.update(self.outcome(analysis))
        outputs.write_json(os.path.join(self.out_dir, "fault.json"),
                           {"fault": fault_outcome.fault_name(self.faults),
                            "faults": self.faults})
        # Wall clock (a machine figure, left out of the determinism comparison).
        metrics["real_time_factor"] = rtf
        metrics = outputs.drop_non_finite(metrics, TAG)
        self.plot(cols)
        # Written last: its presence means the run is complete.
        metrics["estimator_impacts"] = self.impacts
        outputs.write_and_log_metrics(TAG, self.out_dir, metrics)

    def plot(self, c):
        plt = outputs.figure()
        t = c["t"]
        fig, axes = plt.subplots(4, 1, figsize=(10, 11), sharex=True)
        for i, name in enumerate("xyz"):
            axes[i].plot(t, c["ref_" + name], "k--", label="reference")
            axes[i].plot(t, c[name], label="true")
            axes[i].plot(t, c["est_" + name], alpha=0.6, label="estimate")
            axes[i].set_ylabel(name + " [m]")
            axes[i].grid(True)
            for x in (self.step_time, self.pull_start, self.pull_end):
                axes[i].axvline(x, color="grey", lw=0.5)
        axes[0].legend(loc="upper left")
        axes[3].plot(t, np.degrees(c["roll_cmd"]), label="roll cmd [deg]")
        axes[3].plot(t, np.degrees(c["pitch_cmd"]), label="pitch cmd [deg]")
        axes[3].plot(t, c["fy_true"], label="true f_y [N]")
        axes[3].set_xlabel("sim time [s]")
        axes[3].grid(True)
        axes[3].legend(loc="upper left")
        fig.suptitle("sim_hover: linear MPC in the MuJoCo world")
        plots.save_figure(fig, self.out_dir, "sim_hover.png", dpi=90)


def main():
    Driver().run()
    return 0


if __name__ == "__main__":
    sys.exit(node.run_main(main))
