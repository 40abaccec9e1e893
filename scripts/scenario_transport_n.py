#!/usr/bin/env python3
"""The N-vehicle transport: one process per role, each on its own ROS master.

~mode participant (one per vehicle, on that vehicle's master): waits until its own stack is up
  and connected, marks ~ready_file, plans its desired profile from its first odometry (the
  master: lift schedule + path; a slave: the shared lift schedule only; nothing else is known
  about the other vehicles) and sends it as one trajectory stamped on sim time 0; when its
  clock (the HardwareBridge's ~publish_clock) passes the mission's end, closes its own flight
  log (~bag, through ~close) and marks ~log_closed_file.
~mode judge (on the world's master): waits for ~go_file (the launcher writes it once every
  stack is up and the masters are checked for isolation), loads the world, runs it until every
  vehicle has closed its flight log, closes the world's, and computes metrics.json, CSV and PNG
  plots in ~out_dir from the flight logs (world.bag, MAV.bag).
Started by scripts/run_transport_n.py (launch/include/transport_n_*.launch); `--help` prints
this text.
"""
import json
import math
import os
import sys
import threading
import time

import numpy as np
import rospy
from nav_msgs.msg import Odometry

from pfc_scenario import bag as bagtools
from pfc_scenario import outputs
from pfc_scenario import payload
from pfc_scenario import plots
from pfc_scenario.outputs import write_json
from pfc_scenario import stack
from pfc_scenario import trajectory as ptraj
from pfc_scenario import transport_plan as plan

TAG = "transport_n"
SECTION = "transport_n"
REQUIRED = ("master",) + plan.REQUIRED_KEYS
# What each vehicle manager subscribes once its stack is up (bridge, estimator, admittance, MPC,
# flight recorder).
STACK_INPUTS = ("desired_trajectory", "rotor_speeds", "external_wrench", "reference",
                "command/attitude_thrust")
END_MARGIN = 1.0  # s of sim time a vehicle keeps logging after the mission's end
WAIT_WALL = 300.0  # s, bound of every wait on another process


def vehicle_names(n):
    return ["firefly%d" % (i + 1) for i in range(n)]


def mission_end(cfg, start):
    """End of the master's profile from `start`: the mission length every vehicle knows (the
    path's offsets are shared; only the climb depends on the start height)."""
    return plan.vehicle_profile(cfg, start, True).end_time


def wait_for_file(path, what, timeout=WAIT_WALL, alive=None):
    deadline = time.monotonic() + timeout
    while not os.path.exists(path):
        if rospy.is_shutdown():
            return False
        if time.monotonic() > deadline:
            raise RuntimeError("%s: %s not there after %.0f s" % (what, path, timeout))
        if alive is not None:
            alive()
        time.sleep(0.05)
    return True


# --- participant (vehicle master) ----------------------------------------------------------------
def participant():
    mav = rospy.get_param("~mav_name")
    cfg = plan.load_config(rospy.get_param("~config"), SECTION, REQUIRED)
    bag_path = rospy.get_param("~bag")
    ready_file = rospy.get_param("~ready_file", "")
    closed_file = rospy.get_param("~log_closed_file", "")
    is_master = mav == cfg["master"]
    first = {}
    got_first = threading.Event()

    def on_odometry(msg):
        if not got_first.is_set():
            first["position"] = bagtools.position_xyz(msg)
            first["stamp"] = msg.header.stamp.to_sec()
            got_first.set()

    pub = ptraj.trajectory_publisher(mav)
    sub = rospy.Subscriber("/%s/odometry" % mav, Odometry, on_odometry, queue_size=1)
    stack.wait_for_vehicle_stack(mav, STACK_INPUTS, publishers=(pub,))
    deadline = time.monotonic() + WAIT_WALL
    while sub.get_num_connections() < 1 and not rospy.is_shutdown():
        if time.monotonic() > deadline:
            raise RuntimeError("%s: the bridge's odometry never connected" % mav)
        time.sleep(0.02)
    if ready_file:
        write_json(ready_file, {"mav": mav})
    rospy.loginfo("%s: %s stack up; waiting for its first odometry", TAG, mav)
    if not got_first.wait(WAIT_WALL):
        raise RuntimeError("%s: no odometry within %.0f s: is the world running?" % (mav, WAIT_WALL))
    start = first["position"]
    end = mission_end(cfg, start)
    profile = plan.vehicle_profile(cfg, start, is_master)
    pub.publish(ptraj.profile_trajectory(profile, 0.0, end + END_MARGIN))
    rospy.loginfo("%s: %s (%s) plans from (%.2f, %.2f, %.2f) until t = %.1f s", TAG, mav,
                  "master" if is_master else "slave", start[0], start[1], start[2], end)
    while not rospy.is_shutdown() and rospy.Time.now().to_sec() < end + END_MARGIN:
        time.sleep(0.02)
    if rospy.is_shutdown():
        return 0
    bagtools.close_flight_logs([("/%s/flight_recorder/close" % mav, bag_path)])
    if closed_file:
        write_json(closed_file, {"mav": mav, "start": start, "mission_end": end})
    rospy.spin()
    return 0


# --- judge (world master) -------------------------------------------------------------------------
def fly(cfg, names, out_dir, closed_files):
    """Loads the world, runs it until every vehicle closed its flight log. Returns the wall
    time the world took for [first step, mission end] of sim time, and the mission end."""
    with stack.loaded_world(TAG, wait_for_clock=False) as world:
        starts = stack.start_positions(names, world_process=world, timeout=WAIT_WALL)
        end = mission_end(cfg, starts[cfg["master"]])
        rospy.loginfo("%s: master %s, %d slaves, %.0f s of sim time", TAG, cfg["master"],
                      len(names) - 1, end)
        t_wall = {}

        def tick(now):
            if "first" not in t_wall and now > 0.0:
                t_wall["first"] = (time.monotonic(), now)
            if "end" not in t_wall and now >= end:
                t_wall["end"] = (time.monotonic(), now)

        if not stack.run_until(end + END_MARGIN, world, TAG, on_tick=tick):
            return None
        tick(rospy.Time.now().to_sec())

        def alive():
            if world.poll() is not None:
                raise RuntimeError("the world nodelet loader exited (code %s)" % world.returncode)

        for path in closed_files:
            if not wait_for_file(path, "vehicle flight log", alive=alive):
                return None
        (w0, s0), (w1, s1) = t_wall["first"], t_wall["end"]
        return (s1 - s0) / max(w1 - w0, 1e-9), end


def first_point(msg):
    t = msg.points[0].transforms[0].translation
    return [t.x, t.y, t.z]


def analyse(cfg, names, bags, out_dir, k_z):
    master = cfg["master"]
    slaves = [n for n in names if n != master]
    topics = {n: bagtools.vehicle_topics(n) for n in names}
    ex = {"/ground_truth/payload/pose": payload.pose_row,
          "/ground_truth/wire_tensions": lambda m: list(m.data)}
    for n in names:
        ex[topics[n].odometry] = lambda m: (bagtools.position_xyz(m) +
                                            [payload.tilt_from_quaternion(m.pose.pose.orientation)])
        ex[topics[n].wrench] = bagtools.wrench_force
        ex[topics[n].true_wrench] = bagtools.wrench_force
        ex[topics[n].status] = lambda m: [m.state] + list(m.wrench) + list(m.offset)
        ex["/%s/desired_trajectory" % n] = first_point
    data = bagtools.read_topics(bags, ex)
    for topic, (t, _) in data.items():
        if len(t) == 0:
            raise RuntimeError("the flight logs have no messages on %s" % topic)
    # Each vehicle's plan, rebuilt from the start its participant planned from (first point of
    # the trajectory it sent): the same profile it flew.
    starts = {n: tuple(data["/%s/desired_trajectory" % n][1][0]) for n in names}
    cfg = dict(cfg, slaves=slaves)
    schedule = plan.Schedule(cfg, starts, 0.0)

    t_grid = np.arange(max(0.0, data["/ground_truth/payload/pose"][0][0]), schedule.end, 0.02)
    P = bagtools.resample(*data["/ground_truth/payload/pose"], t_grid)
    truth, est, gt_w, status = bagtools.vehicle_series(data, topics, names, t_grid)
    desired = {n: np.array([schedule.profiles[n].sample(t)[:3] for t in t_grid]) for n in names}
    t_ten, ten = data["/ground_truth/wire_tensions"]
    keep = (t_ten >= 0.0) & (t_ten <= schedule.end)
    t_ten, ten = t_ten[keep], np.atleast_2d(ten[keep])
    a = cfg.get("analysis", {})

    m = {"vehicle_count": float(len(names))}
    carry = (t_grid >= schedule.path_start) & (t_grid <= schedule.end)
    lifted = t_grid >= schedule.lift_end
    # The point of the plate the master holds against the master's desired path (the plate's
    # yaw is free, pfc_scenario/payload.py); the centre against the master's path shifted by
    # their initial offset is reported beside it (payload_centre_*).
    held, rot = payload.held_point(P, starts[master][:2])
    dev = np.linalg.norm(held[:, :2] - desired[master][:, :2], axis=1)
    m["payload_path_rms_m"] = float(np.sqrt(np.nanmean(dev[carry] ** 2)))
    m["payload_path_max_m"] = float(np.nanmax(dev[carry]))
    goal = schedule.profiles[master].end[:2]
    m["payload_goal_error_m"] = float(np.linalg.norm(held[-1, :2] - goal))
    payload_offset = P[0, :2] - np.asarray(starts[master][:2])
    dev_c = np.linalg.norm(P[:, :2] - (desired[master][:, :2] + payload_offset), axis=1)
    m["payload_centre_path_rms_m"] = float(np.sqrt(np.nanmean(dev_c[carry] ** 2)))
    m["payload_centre_path_max_m"] = float(np.nanmax(dev_c[carry]))
    m["payload_centre_goal_error_m"] = float(np.linalg.norm(P[-1, :2] - (goal + payload_offset)))
    m["payload_yaw_change_deg"] = payload.yaw_change_deg(rot)
    m["payload_min_height_carry_m"] = float(np.nanmin(P[carry, 2]))
    m["payload_tilt_max_deg"] = float(np.nanmax(P[lifted, 3]))
    m["max_tilt_deg"] = float(max(np.nanmax(truth[n][:, 3]) for n in names))
    for i, n in enumerate(names):  # wire i+1 hangs from firefly i+1 (generated scene)
        m["max_wire_tension_N_" + n] = float(np.max(ten[:, i])) if ten.size else 0.0
    m["max_wire_tension_N"] = float(np.max(ten)) if ten.size else 0.0

    # Closest approach of any two vehicles (centres, ground truth) over the whole run.
    closest = math.inf
    for i in range(len(names)):
        for j in range(i + 1, len(names)):
            d = np.linalg.norm(truth[names[i]][:, :3] - truth[names[j]][:, :3], axis=1)
            closest = min(closest, float(np.nanmin(d)))
    m["min_vehicle_distance_m"] = closest
    separation = float(a.get("min_separation", 0.7))
    m["vehicle_collision"] = 1.0 if closest < separation else 0.0

    # Altitude loss over the carry (the master's path, as in the two-vehicle transport) and the
    # static hover after the lift (lift_hover_*): the slave's spring k_z holds e_z = F_z / k_z,
    # predicted from the TRUE wire force; *_from_estimate: from the force the slave acts on (its
    # FSM wrench, estimate - calibrated offset), i.e. the admittance law alone.
    windows = {"": carry, "lift_hover_": (t_grid >= schedule.carry_window[0]) &
               (t_grid <= schedule.carry_window[1])}
    collided = False
    worst_ratio_error = 0.0
    for s in slaves:
        for prefix, win in windows.items():
            loss = float(np.nanmean(desired[s][win, 2] - truth[s][win, 2]))
            predicted = float(np.nanmean(-gt_w[s][win, 2]) / k_z)
            believed = float(np.nanmean(-status[s][win, 3]) / k_z)
            m[prefix + "slave_altitude_loss_m_" + s] = loss
            m[prefix + "predicted_altitude_loss_m_" + s] = predicted
            m[prefix + "altitude_loss_relative_error_" + s] = abs(loss - predicted) / max(
                abs(predicted), 1e-6)
            m[prefix + "altitude_loss_relative_error_from_estimate_" + s] = abs(
                loss - believed) / max(abs(believed), 1e-6)
        worst_ratio_error = max(worst_ratio_error, m["altitude_loss_relative_error_" + s])
        # The force the slave acts on against the truth over the carry.
        m["slave_force_rms_error_N_" + s] = float(np.sqrt(np.nanmean(
            np.sum((status[s][carry, 1:4] - gt_w[s][carry, :3]) ** 2, axis=1))))
        engaged = np.round(status[s][:, 0])
        m["slave_engaged_fraction_" + s] = float(np.nanmean(engaged[carry] == 2))
        collided = collided or bool(np.any(engaged == 3))
    m["altitude_loss_relative_error_max"] = worst_ratio_error
    m["slave_collision_mode"] = 1.0 if collided else 0.0
    completed = (m["payload_goal_error_m"] <= float(a.get("goal_tolerance", 0.4)) and
                 m["payload_min_height_carry_m"] >= float(a.get("min_payload_height", 0.3)) and
                 m["max_tilt_deg"] <= float(a.get("max_tilt_deg", 35.0)) and
                 not collided and not m["vehicle_collision"])
    # Judged beside completion (the rostest bounds it): the plate's tilt follows from the load
    # split and k_z (a slave sags by F_z / k_z) and from the master's climb, which the slaves
    # follow only as far as it shifts load onto them.
    m["payload_tilt_ok"] = 1.0 if m["payload_tilt_max_deg"] <= float(
        a.get("max_payload_tilt_deg", 20.0)) else 0.0
    m["completed"] = 1.0 if completed else 0.0
    m["duration_s"] = float(schedule.end)

    cols = {"t": t_grid, "payload_x": P[:, 0], "payload_y": P[:, 1], "payload_z": P[:, 2],
            "payload_tilt_deg": P[:, 3], "held_x": held[:, 0], "held_y": held[:, 1]}
    for n in names:
        for j, ax in enumerate("xyz"):
            cols["%s_%s" % (n, ax)] = truth[n][:, j]
            cols["%s_desired_%s" % (n, ax)] = desired[n][:, j]
            cols["%s_est_f%s" % (n, ax)] = est[n][:, j]
            cols["%s_true_f%s" % (n, ax)] = gt_w[n][:, j]
    outputs.write_csv(os.path.join(out_dir, "transport_n.csv"), cols)
    plot(cols, names, master, slaves, schedule, k_z, out_dir)
    return m


def plot(c, names, master, slaves, schedule, k_z, out_dir):
    plt = outputs.figure()
    fig, ax = plt.subplots(figsize=(7, 6))
    ax.plot(c["payload_x"], c["payload_y"], "k-", lw=2.5, label="payload centre (truth)")
    ax.plot(c["held_x"], c["held_y"], "k:", lw=1.5, label="plate point under %s" % master)
    for n in names:
        line, = ax.plot(c["%s_x" % n], c["%s_y" % n],
                        label="%s%s (truth)" % (n, " master" if n == master else ""))
        ax.plot(c["%s_desired_x" % n], c["%s_desired_y" % n], "--", lw=0.8,
                color=line.get_color())
        ax.plot(c["%s_x" % n][0], c["%s_y" % n][0], "o", color=line.get_color())
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.set_aspect("equal")
    ax.grid(True)
    ax.legend(fontsize=7)
    ax.set_title("%d-vehicle transport: xy paths (dashed: desired)" % len(names))
    plots.save_figure(fig, out_dir, "transport_n_xy.png", dpi=110)

    fig, axs = plt.subplots(len(slaves), 2, figsize=(11, 2.6 * len(slaves)), sharex=True,
                            squeeze=False)
    t = c["t"]
    for i, s in enumerate(slaves):
        axs[i][0].plot(t, c["%s_z" % s], label="z (truth)")
        axs[i][0].plot(t, c["%s_desired_z" % s], "--", label="desired z")
        axs[i][0].set_ylabel("%s z [m]" % s)
        axs[i][0].legend(fontsize=7, loc="lower right")
        axs[i][1].plot(t, c["%s_est_fz" % s], "r-", lw=0.8, label="F_z estimated")
        axs[i][1].plot(t, c["%s_true_fz" % s], "k:", lw=0.8, label="F_z true")
        axs[i][1].plot(t, c["%s_est_fx" % s], "b-", lw=0.6, label="F_x estimated")
        axs[i][1].plot(t, c["%s_est_fy" % s], "g-", lw=0.6, label="F_y estimated")
        axs[i][1].set_ylabel("force [N]")
        axs[i][1].legend(fontsize=7, loc="lower right")
        for a in axs[i]:
            a.axvline(schedule.lift_start, color="g", lw=0.5)
            a.axvline(schedule.path_start, color="g", lw=0.5)
            a.grid(True)
    axs[-1][0].set_xlabel("t [s]")
    axs[-1][1].set_xlabel("t [s]")
    fig.suptitle("Slaves: altitude and external force (altitude loss = -F_z / k_z, k_z = %g N/m)"
                 % k_z)
    plots.save_figure(fig, out_dir, "transport_n_slaves.png", dpi=100)


def judge():
    cfg = plan.load_config(rospy.get_param("~config"), SECTION, REQUIRED)
    n = int(rospy.get_param("~vehicles"))
    names = vehicle_names(n)
    if cfg["master"] not in names:
        raise ValueError("the master %s is not one of %s" % (cfg["master"], names))
    out_dir = rospy.get_param("~out_dir")
    k_z = plan.admittance_stiffness_z(rospy.get_param("~slave_admittance_config"))
    if not k_z > 0.0:
        raise ValueError("the slave's k_z must be > 0 for the altitude-loss prediction")
    outputs.clear_stale_metrics(out_dir)
    go_file = rospy.get_param("~go_file", "")
    if go_file and not wait_for_file(go_file, "the launcher's go"):
        return 0
    closed = [os.path.join(out_dir, "%s.log_closed" % v) for v in names]
    flown = fly(cfg, names, out_dir, closed)
    if flown is None:
        return 0
    rtf, _ = flown
    bags = bagtools.close_flight_logs([("/flight_recorder/close", os.path.join(out_dir, "world.bag"))])
    bags += [os.path.join(out_dir, v + ".bag") for v in names]
    metrics = analyse(cfg, names, bags, out_dir, k_z)
    metrics["real_time_factor"] = rtf
    if go_file:
        with open(go_file) as f:
            isolation = json.load(f)
        metrics["isolation_violations"] = float(len(isolation["violations"]))
        metrics["isolated_masters"] = float(isolation["masters_checked"])
    outputs.write_and_log_metrics(TAG, out_dir, metrics)
    return 0


def main():
    if "--help" in sys.argv or "-h" in sys.argv:
        print(__doc__)
        print("Private params: ~mode (participant | judge), ~config (scenario YAML);\n"
              "participant: ~mav_name, ~bag, ~ready_file, ~log_closed_file;\n"
              "judge: ~vehicles (N), ~out_dir, ~slave_admittance_config, ~go_file,\n"
              "~world_manager (/world_manager).")
        return 0
    rospy.init_node("transport_n")  # the launch file names it
    mode = rospy.get_param("~mode")
    if mode == "participant":
        return participant()
    if mode == "judge":
        return judge()
    raise ValueError("~mode must be participant or judge, got %r" % mode)


if __name__ == "__main__":
    sys.exit(main())
