#!/usr/bin/env python3
"""Driver and judge of the collaborative transport scenario (paper VI-E).

Sends the master's desired path and every slave's desired hover (only the shared lift schedule:
no information flows from master to slave) as one sim-time trajectory each while the world waits
at step 0, so the run does not depend on wall-clock timing; then closes the flight recorders
(world and vehicles) and computes metrics.json, CSV time series and PNG plots in ~out_dir.
Run through launch/sim_transport.launch; `--help` prints this text.
"""
import math
import os
import sys

import numpy as np
import rospy

from pfc_scenario import bag as bagtools
from pfc_scenario import fault_outcome
from pfc_scenario import node
from pfc_scenario import outputs
from pfc_scenario import payload
from pfc_scenario import plots
from pfc_scenario import restart
from pfc_scenario import stack
from pfc_scenario import world_restart
from pfc_scenario import trajectory as ptraj
from pfc_scenario import transport_plan
from pfc_scenario.transport_plan import Schedule, admittance_stiffness_z, load_config

TAG = "transport"
# What each vehicle manager subscribes once its stack is up (bridge, estimator, admittance, MPC).
STACK_INPUTS = ("desired_trajectory", "rotor_speeds", "external_wrench", "reference",
                "command/attitude_thrust")




def fly(cfg, names, restarter=None, world_restarter=None):
    """Connects a latched trajectory publisher to every vehicle's stack, loads the world, plans
    from its state at t = 0 and sends every vehicle's whole profile as one trajectory stamped on
    sim time (the stacks answer no step before it has come, so no input depends on wall-clock
    timing), then sleeps until 1 s after the schedule's end (calling restarter.on_tick: the
    stack_restart harness, which also gets each plan). Returns the schedule, or None on ROS shutdown."""
    pubs = {n: ptraj.trajectory_publisher(n) for n in names}
    for n in names:
        stack.wait_for_vehicle_stack(n, STACK_INPUTS, publishers=(pubs[n],))
    with stack.loaded_world(TAG, wait_for_clock=False) as world:
        # The plan starts at t = 0, from the world's initial state.
        schedule = Schedule(cfg, stack.start_positions(names, world_process=world), 0.0)
        rospy.loginfo("transport: master %s, slaves %s, %.0f s of sim time", cfg["master"],
                      cfg["slaves"], schedule.end - schedule.t0)
        for name, prof in schedule.profiles.items():
            message = ptraj.profile_trajectory(
                prof, schedule.t0, schedule.end + 1.0,
                dt=float(cfg.get("trajectory_dt", transport_plan.TRAJECTORY_DT)))
            if restarter is not None:
                restarter.set_plan(name, pubs[name], message)
            pubs[name].publish(message)
        if not stack.run_until(schedule.end + 1.0, world, TAG,
                               on_tick=world_restart.chain(
                                   restarter.on_tick if restarter is not None else None,
                                   world_restarter.on_tick if world_restarter else None)):
            return None
        return schedule


def force_torque_z(msg):
    """[F_x, F_y, F_z, tau_z] of a WrenchStamped."""
    return bagtools.wrench_force(msg) + [msg.wrench.torque.z]


def transport_outcome(faults, recovery_window, schedule, t_grid, truth, desired, P, tensions):
    """Fault outcome metrics (docs/faults.md) on ground truth: each vehicle against its desired
    profile (less its own steady offset before the fault), the payload from its resting height
    at the start, the wires' tensions. Judged up to the fault's end + recovery_window, and no
    later than the MPC's preview before the master's path start (the slaves follow the master
    there, away from their own desired hover)."""
    window = fault_outcome.fault_window(faults, schedule.end)
    if window is None:
        return {}
    cap = (schedule.path_start - fault_outcome.PREVIEW_MARGIN if window[0] < schedule.path_start
           else schedule.end)
    eval_end = min(window[1] + recovery_window, cap)
    vehicles = {n: (t_grid, truth[n][:, :3], desired[n], fault_outcome.VEHICLE_REST_Z)
                for n in truth}
    return fault_outcome.outcome(window, eval_end, vehicles, payload=(t_grid, P, float(P[0, 2])),
                                 tensions=tensions)


def analyse(cfg, schedule, bag_path, out_dir, k_z, faults=(), recovery_window=4.0):
    master = cfg["master"]
    slaves = list(cfg["slaves"])
    names = [master] + slaves
    topics = {n: bagtools.vehicle_topics(n) for n in names}
    ex = {"/ground_truth/payload/pose": payload.pose_row,
          "/ground_truth/wire_tensions": lambda m: list(m.data)}
    for n in names:
        ex["/%s/odometry" % n] = lambda m: []  # the estimate in the vehicle's log: its stamps
        ex[topics[n].odometry] = lambda m: bagtools.position_xyz(m) + [
            payload.tilt_from_quaternion(m.pose.pose.orientation)]
        ex[topics[n].reference] = bagtools.position_xyz
        ex[topics[n].wrench] = force_torque_z
        ex[topics[n].true_wrench] = force_torque_z
        ex[topics[n].status] = lambda m: [m.state] + list(m.wrench) + list(m.offset)
    data = bagtools.read_topics(bag_path, ex)
    for topic, (t, _) in data.items():
        if len(t) == 0:
            raise RuntimeError("the bag has no messages on %s" % topic)

    # From the first recorded payload pose (the world's step 0 has no stamp: it is not logged).
    t_grid = np.arange(max(schedule.t0, data["/ground_truth/payload/pose"][0][0]), schedule.end,
                       0.02)
    P = bagtools.resample(*data["/ground_truth/payload/pose"], t_grid)
    truth, est, gt_w, status = bagtools.vehicle_series(data, topics, names, t_grid)
    desired = {n: np.array([schedule.profiles[n].sample(t)[:3] for t in t_grid]) for n in names}
    t_ten, ten = data["/ground_truth/wire_tensions"]
    keep = (t_ten >= schedule.t0) & (t_ten <= schedule.end)
    t_ten, ten = t_ten[keep], ten[keep]

    metrics = {}
    # How the tube follows the master: the point the master's wire holds against the master's
    # desired path (the tube's yaw is free with k_x = k_y = 0, pfc_scenario/payload.py); the
    # centre against the master's path shifted by their initial offset beside it
    # (payload_centre_*), as in the N-vehicle transport.
    m_start = schedule.profiles[master].start[:2]
    carry = (t_grid >= schedule.path_start) & (t_grid <= schedule.end)
    held, rot = payload.held_point(P, m_start)
    dev = np.linalg.norm(held[:, :2] - desired[master][:, :2], axis=1)
    metrics["payload_path_rms_m"] = float(np.sqrt(np.nanmean(dev[carry] ** 2)))
    metrics["payload_path_max_m"] = float(np.nanmax(dev[carry]))
    goal = schedule.profiles[master].end[:2]
    metrics["payload_goal_error_m"] = float(np.linalg.norm(held[-1, :2] - goal))
    payload_offset = P[0, :2] - m_start
    dev_c = np.linalg.norm(P[:, :2] - (desired[master][:, :2] + payload_offset), axis=1)
    metrics["payload_centre_path_rms_m"] = float(np.sqrt(np.nanmean(dev_c[carry] ** 2)))
    metrics["payload_centre_path_max_m"] = float(np.nanmax(dev_c[carry]))
    metrics["payload_centre_goal_error_m"] = float(
        np.linalg.norm(P[-1, :2] - (goal + payload_offset)))
    metrics["payload_yaw_change_deg"] = payload.yaw_change_deg(rot)
    metrics["payload_min_height_carry_m"] = float(np.nanmin(P[carry, 2]))
    metrics["max_wire_tension_N"] = float(np.max(ten)) if ten.size else 0.0
    metrics["max_tilt_deg"] = float(max(np.nanmax(truth[n][:, 3]) for n in names))

    # The carry: from the start of the master's path to the end (the payload moving). The
    # static hover after the lift (schedule.carry_window) is kept as lift_hover_* for context.
    windows = {"": (t_grid >= schedule.path_start) & (t_grid <= schedule.end),
               "lift_hover_": (t_grid >= schedule.carry_window[0]) &
                              (t_grid <= schedule.carry_window[1])}
    metrics["carry_window_start_s"] = float(schedule.path_start - schedule.t0)
    metrics["carry_window_end_s"] = float(schedule.end - schedule.t0)
    collided = False
    for i, s in enumerate(slaves):
        sfx = "" if len(slaves) == 1 else "_%d" % (i + 1)
        for prefix, win in windows.items():
            loss = float(np.nanmean(desired[s][win, 2] - truth[s][win, 2]))
            # The slave's spring k_z holds e_z = F_z / k_z: predicted from the TRUE wire force.
            predicted = float(np.nanmean(-gt_w[s][win, 2]) / k_z)
            metrics[prefix + "slave_altitude_loss_m" + sfx] = loss
            metrics[prefix + "predicted_altitude_loss_m" + sfx] = predicted
            metrics[prefix + "altitude_loss_prediction_error_m" + sfx] = abs(loss - predicted)
            metrics[prefix + "altitude_loss_relative_error" + sfx] = (
                abs(loss - predicted) / abs(predicted) if predicted != 0.0 else float("inf"))
            # The force the slave acts on (estimate - its FSM's calibrated offset, the paper's
            # offset removal) against the truth; the raw estimate carries the model mismatch.
            metrics[prefix + "slave_force_rms_error_N" + sfx] = float(np.sqrt(np.nanmean(
                np.sum((status[s][win, 1:4] - gt_w[s][win, :3]) ** 2, axis=1))))
            metrics[prefix + "slave_raw_force_rms_error_N" + sfx] = float(np.sqrt(np.nanmean(
                np.sum((est[s][win, :3] - gt_w[s][win, :3]) ** 2, axis=1))))
        # What the slave itself believes (FSM wrench = estimate - calibrated offset), for context.
        metrics["predicted_altitude_loss_from_estimate_m" + sfx] = float(
            np.nanmean(-status[s][windows[""], 3]) / k_z)
        engaged = status[s][:, 0]
        metrics["slave_engaged_fraction" + sfx] = float(np.nanmean(np.round(engaged[carry]) == 2))
        collided = collided or bool(np.any(np.round(engaged) == 3))
    a = cfg.get("analysis", {})
    completed = (metrics["payload_goal_error_m"] <= float(a.get("goal_tolerance", 0.35)) and
                 metrics["payload_min_height_carry_m"] >= float(a.get("min_payload_height", 0.3)) and
                 metrics["max_tilt_deg"] <= float(a.get("max_tilt_deg", 35.0)) and not collided)
    metrics["completed"] = 1.0 if completed else 0.0
    metrics["slave_collision_mode"] = 1.0 if collided else 0.0
    metrics["duration_s"] = float(schedule.end - schedule.t0)
    metrics.update(transport_outcome(faults, recovery_window, schedule, t_grid, truth, desired,
                                     P, (t_ten, ten)))
    window = fault_outcome.fault_window(faults, schedule.end)
    if window is not None:
        # Nothing lost: the world's truth of every vehicle and the payload throughout, each
        # vehicle's odometry in its own log outside the fault's window.
        metrics.update(fault_outcome.log_completeness(
            [data[topics[n].odometry][0] for n in names] + [data["/ground_truth/payload/pose"][0]],
            [data["/%s/odometry" % n][0] for n in names], schedule.t0, schedule.end,
            fault_outcome.state_gap_window(faults, schedule.end)))

    # Time series.
    cols = {"t": t_grid - schedule.t0,
            "payload_x": P[:, 0], "payload_y": P[:, 1], "payload_z": P[:, 2]}
    for n in names:
        for j, ax in enumerate("xyz"):
            cols["%s_%s" % (n, ax)] = truth[n][:, j]
            cols["%s_desired_%s" % (n, ax)] = desired[n][:, j]
        for j, ax in enumerate(["fx", "fy", "fz", "tz"]):
            cols["%s_est_%s" % (n, ax)] = est[n][:, j]
            cols["%s_true_%s" % (n, ax)] = gt_w[n][:, j]
    outputs.write_csv(os.path.join(out_dir, "transport.csv"), cols)
    plot(cols, names, master, slaves, t_ten - schedule.t0, ten, schedule, out_dir)
    return metrics


def plot(c, names, master, slaves, t_ten, ten, schedule, out_dir):
    plt = outputs.figure()
    fig, ax = plt.subplots(figsize=(7, 6))
    ax.plot(c["payload_x"], c["payload_y"], "k-", lw=2, label="payload (truth)")
    for n in names:
        ax.plot(c["%s_x" % n], c["%s_y" % n], label="%s (truth)" % n)
        ax.plot(c["%s_desired_x" % n], c["%s_desired_y" % n], "--", lw=1,
                label="%s desired" % n)
    for s in slaves:
        idx = np.arange(0, len(c["t"]), 100)
        ax.quiver(c["%s_x" % s][idx], c["%s_y" % s][idx], c["%s_est_fx" % s][idx],
                  c["%s_est_fy" % s][idx], angles="xy", scale_units="xy", scale=4.0,
                  color="k", width=0.003, label="%s estimated force (4 N/m)" % s)
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.set_aspect("equal")
    ax.grid(True)
    ax.legend(fontsize=7)
    ax.set_title("Transport: paths on the xy plane (cf. paper Fig. 9)")
    plots.save_figure(fig, out_dir, "transport_xy.png", dpi=110)

    fig, axs = plt.subplots(4, 1, figsize=(9, 10), sharex=True)
    t = c["t"]
    s = slaves[0]
    for j, ax_name in enumerate("xyz"):
        axs[j].plot(t, c["%s_%s" % (s, ax_name)], label="%s %s (truth)" % (s, ax_name))
        axs[j].plot(t, c["%s_desired_%s" % (s, ax_name)], "--", label="desired")
        axs[j].set_ylabel("%s [m]" % ax_name)
        axf = axs[j].twinx()
        axf.plot(t, c["%s_est_f%s" % (s, ax_name)], "r-", lw=0.8, label="F est")
        axf.plot(t, c["%s_true_f%s" % (s, ax_name)], "k:", lw=0.8, label="F true")
        axf.set_ylabel("F_%s [N]" % ax_name)
        axs[j].legend(loc="upper left", fontsize=7)
        axf.legend(loc="upper right", fontsize=7)
    axs[3].plot(t_ten, ten)
    axs[3].set_ylabel("wire tension [N]")
    axs[3].set_xlabel("t [s]")
    for a in axs:
        a.axvline(schedule.lift_start - schedule.t0, color="g", lw=0.5)
        a.axvline(schedule.path_start - schedule.t0, color="g", lw=0.5)
    fig.suptitle("Slave %s: position, estimated vs. true force (cf. paper Fig. 10)" % s)
    plots.save_figure(fig, out_dir, "transport_slave.png", dpi=110)


def main():
    if "--help" in sys.argv or "-h" in sys.argv:
        print(__doc__)
        print("Private params: ~config (scenario YAML), ~slave_admittance_config, ~out_dir,\n"
              "flight logs OUT_DIR/world.bag and OUT_DIR/MAV.bag (FlightRecorder nodelets).")
        return 0
    rospy.init_node("transport_driver")
    cfg = load_config(rospy.get_param("~config"))
    out_dir = rospy.get_param("~out_dir")
    k_z = admittance_stiffness_z(rospy.get_param("~slave_admittance_config"))
    if not k_z > 0.0:
        raise ValueError("the slave's k_z must be > 0 for the altitude-loss prediction")
    outputs.clear_stale_metrics(out_dir)
    names = [cfg["master"]] + list(cfg["slaves"])
    faults = fault_outcome.run_faults(rospy.get_param("~world_config"), {
        k: rospy.get_param("~" + k, "") for k in
        ("fault", "fault_start", "fault_duration", "fault_target")})
    # stack_restart: the harness kills the target's manager at the fault's start (an empty
    # target is the world's first vehicle, the master).
    restarter = restart.StackRestarter(faults, names[0], out_dir, TAG,
                                       rospy.get_param("~stack_restart_signal", "INT"))
    # world_restart: the harness reloads the world nodelet from its checkpoint.
    world_restarter = world_restart.WorldRestarter(faults, TAG)
    schedule = fly(cfg, names, restarter, world_restarter)
    if schedule is None:
        return 0
    logs, earlier = restart.flight_logs(out_dir, names, faults, names[0], restarter.crashed)
    bags = earlier + bagtools.close_flight_logs(logs)
    recovery_window = float(rospy.get_param("~fault_recovery_window", 4.0))
    if not (math.isfinite(recovery_window) and recovery_window > 0.0):
        raise ValueError("~fault_recovery_window must be > 0 s")
    metrics = analyse(cfg, schedule, bags, out_dir, k_z, faults, recovery_window)
    outputs.write_json(os.path.join(out_dir, "fault.json"),
                       {"fault": fault_outcome.fault_name(faults), "faults": faults})
    # Not recovered (recovery_time_s), no predicted altitude loss (a broken wire): left out.
    metrics = outputs.drop_non_finite(metrics, TAG)
    metrics["estimator_impacts"] = bagtools.estimator_impacts(bags, names)
    outputs.write_and_log_metrics(TAG, out_dir, metrics)
    return 0


if __name__ == "__main__":
    sys.exit(node.run_main(main))
