"""Desired poses and straight-line desired trajectories for the admittance controller's inputs
(`desired_pose`, `desired_trajectory`), stamped on sim time."""
import copy
import math

import numpy as np
import rospy
from geometry_msgs.msg import PoseStamped, Transform, Twist
from trajectory_msgs.msg import MultiDOFJointTrajectory, MultiDOFJointTrajectoryPoint


def pose(position, yaw=0.0, frame="world", stamp=None):
    """A PoseStamped at `position` with heading `yaw`, stamped `stamp` (default: now)."""
    msg = PoseStamped()
    msg.header.frame_id = frame
    msg.header.stamp = rospy.Time.now() if stamp is None else stamp
    msg.pose.position.x, msg.pose.position.y, msg.pose.position.z = [float(v) for v in position]
    msg.pose.orientation.w = math.cos(yaw / 2.0)
    msg.pose.orientation.z = math.sin(yaw / 2.0)
    return msg


def hold_publisher(mav, topic="desired_pose", queue_size=1):
    """A latched desired-pose publisher in the vehicle namespace."""
    return rospy.Publisher("/%s/%s" % (mav, topic), PoseStamped, queue_size=queue_size,
                           latch=True)


def hold_at(mav, position, yaw=0.0):
    """Publishes a latched desired pose (the stack gets it whenever it subscribes); returns the
    publisher, which must be kept."""
    publisher = hold_publisher(mav)
    publisher.publish(pose(position, yaw))
    return publisher


def trajectory_publisher(mav, topic="desired_trajectory"):
    """A latched desired-trajectory publisher in the vehicle namespace."""
    return rospy.Publisher("/%s/%s" % (mav, topic), MultiDOFJointTrajectory, queue_size=1,
                           latch=True)


def send_straight_line(publisher, start, end, speed, ramp_time, lead=0.5):
    """Publishes straight_line(start, end, ...) starting `lead` s of sim time from now (time
    for it to arrive). Returns (start time, duration) [s, sim]."""
    t0 = rospy.Time.now().to_sec() + lead
    msg, duration = straight_line(start, end, speed, ramp_time, t0)
    publisher.publish(msg)
    return t0, duration


def hold_then_line(start, end, speed, ramp_time, t_go, frame="world"):
    """One desired trajectory from t = 0: hold at `start` until sim time t_go, then
    straight_line(start, end, ...) (held at `end` after it). Stamped 0, sent before the world
    steps: the experiment's start is planned, not a wall-clock event. Returns (message,
    duration of the line)."""
    if not t_go > 0.0:
        raise ValueError("hold_then_line: t_go must be > 0, got %r" % (t_go,))
    msg, duration = straight_line(start, end, speed, ramp_time, 0.0, frame=frame)
    first = copy.deepcopy(msg.points[0])
    for point in msg.points:
        point.time_from_start = rospy.Duration.from_sec(point.time_from_start.to_sec() + t_go)
    msg.points.insert(0, first)  # time_from_start 0: the hold
    return msg, duration


def trapezoid(distance, speed, ramp_time):
    """Arc length s(t), speed ds/dt of a move over `distance` at cruise `speed` with cosine speed
    ramps of `ramp_time` at both ends (the speed is lowered for a short move). Returns
    (duration, function t -> (s, ds))."""
    if distance <= 0.0:
        return 0.0, lambda t: (0.0, 0.0)
    speed = min(speed, distance / ramp_time)  # ramps cover speed * ramp_time together
    cruise = distance / speed - ramp_time
    duration = cruise + 2.0 * ramp_time

    def ramp(tau):  # distance and speed after tau in [0, ramp_time] of the speed-up
        w = math.pi / ramp_time
        return (speed * (tau / 2.0 - math.sin(w * tau) / (2.0 * w)),
                speed * (1.0 - math.cos(w * tau)) / 2.0)

    def at(t):
        t = min(max(t, 0.0), duration)
        if t <= ramp_time:
            return ramp(t)
        if t <= ramp_time + cruise:
            return speed * ramp_time / 2.0 + speed * (t - ramp_time), speed
        s_end, v_end = ramp(duration - t)
        return distance - s_end, v_end

    return duration, at


def straight_line(start, end, speed, ramp_time, t0, yaw=0.0, dt=0.05, frame="world"):
    """A MultiDOFJointTrajectory from `start` to `end` (world, m) starting at sim time t0.
    Returns (message, duration)."""
    start = np.asarray(start, dtype=float)
    end = np.asarray(end, dtype=float)
    delta = end - start
    distance = float(np.linalg.norm(delta))
    direction = delta / distance if distance > 0.0 else np.zeros(3)
    duration, at = trapezoid(distance, speed, ramp_time)
    msg = MultiDOFJointTrajectory()
    msg.header.stamp = rospy.Time.from_sec(t0)
    msg.header.frame_id = frame
    msg.joint_names = ["base_link"]
    n = max(int(math.ceil(duration / dt)), 1)
    for i in range(n + 1):
        t = duration * i / n
        s, ds = at(t)
        point = MultiDOFJointTrajectoryPoint()
        tr = Transform()
        tr.translation.x, tr.translation.y, tr.translation.z = start + s * direction
        tr.rotation.w = math.cos(yaw / 2.0)
        tr.rotation.z = math.sin(yaw / 2.0)
        tw = Twist()
        tw.linear.x, tw.linear.y, tw.linear.z = ds * direction
        point.transforms = [tr]
        point.velocities = [tw]
        point.accelerations = [Twist()]
        point.time_from_start = rospy.Duration.from_sec(t)
        msg.points.append(point)
    return msg, duration


def profile_trajectory(profile, t0, t_end, dt=0.05, frame="world"):
    """The whole `profile` (a WaypointProfile on sim time) from t0 to t_end as one
    MultiDOFJointTrajectory stamped t0, points every dt (the admittance interpolates linearly):
    sent before the world steps, it makes the scenario's input independent of wall-clock timing."""
    if not t_end > t0 or not dt > 0.0:
        raise ValueError("profile_trajectory: need t_end > t0 and dt > 0")
    msg = MultiDOFJointTrajectory()
    msg.header.stamp = rospy.Time.from_sec(t0)
    msg.header.frame_id = frame
    msg.joint_names = ["base_link"]
    n = int(math.ceil((t_end - t0) / dt))
    for i in range(n + 1):
        t = min(t0 + i * dt, t_end)
        x, y, z, yaw = (float(v) for v in profile.sample(t))
        point = MultiDOFJointTrajectoryPoint()
        tr = Transform()
        tr.translation.x, tr.translation.y, tr.translation.z = x, y, z
        tr.rotation.w = math.cos(yaw / 2.0)
        tr.rotation.z = math.sin(yaw / 2.0)
        point.transforms = [tr]
        point.time_from_start = rospy.Duration.from_sec(t - t0)
        msg.points.append(point)
    return msg
