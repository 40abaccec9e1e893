"""The carried object in the transports' judges: its pose series and the point the master holds.

With k_x = k_y = 0 on the slaves nothing resists the object's yaw, so its centre swings round
behind the master in a turn; how the object follows the master is measured at the point the
master's wire holds (from the start, when that wire hangs straight down).
"""
import math

import numpy as np


def tilt_from_quaternion(q):
    """Angle [deg] between body z and world z of a geometry_msgs quaternion."""
    c = 1.0 - 2.0 * (q.x * q.x + q.y * q.y)  # world z . body z
    return math.degrees(math.acos(max(-1.0, min(1.0, c))))


# |q| - 1 allowed (the stack's odometry tolerance): MuJoCo's quaternions are unit to ~1e-15, and
# a linear resampling between 1 kHz samples leaves them unit to ~1e-5 (then normalised here).
UNIT_TOLERANCE = 1e-2


def quaternion_matrix(q):
    """Rotation matrix of a unit quaternion (w, x, y, z), normalised first. ValueError for one
    that is not finite or further than UNIT_TOLERANCE from unit: that is not an orientation."""
    w, x, y, z = (float(v) for v in q)
    norm = math.sqrt(w * w + x * x + y * y + z * z)
    if not (math.isfinite(norm) and abs(norm - 1.0) <= UNIT_TOLERANCE):
        raise ValueError("payload orientation %r is not a unit quaternion (|q| = %r)"
                         % (tuple(q), norm))
    w, x, y, z = w / norm, x / norm, y / norm, z / norm
    return np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
                     [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
                     [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)]])


def pose_row(msg):
    """Extractor of /ground_truth/payload/pose: x, y, z, tilt [deg], qw, qx, qy, qz."""
    p, q = msg.pose.position, msg.pose.orientation
    return [p.x, p.y, p.z, tilt_from_quaternion(q), q.w, q.x, q.y, q.z]


def held_point(P, master_start_xy):
    """World position of the point of the object under the master's start, for every row of
    P (pose_row columns): the object's attachment of the master's wire. A row that is NaN (a
    resampling outside the recording) gives NaN; ValueError naming the row when a quaternion
    is not unit, or when the first row (the reference of the geometry) is not finite."""
    P = np.asarray(P, dtype=float)
    if not np.all(np.isfinite(P[0, :8])):
        raise ValueError("payload pose row 0 (the start) is not finite: %r" % (P[0, :8],))
    nan_rot = np.full((3, 3), np.nan)
    rot = []
    for k in range(len(P)):
        if not np.all(np.isfinite(P[k, :8])):
            rot.append(nan_rot)
            continue
        try:
            rot.append(quaternion_matrix(P[k, 4:8]))
        except ValueError as e:
            raise ValueError("payload pose row %d: %s" % (k, e)) from None
    start = np.asarray(master_start_xy, dtype=float)[:2]
    held_body = rot[0].T @ np.array(list(start - P[0, :2]) + [0.0])
    return np.array([P[k, :3] + rot[k] @ held_body for k in range(len(P))]), rot


def yaw_change_deg(rot):
    """Yaw of the object at the end minus at the start [deg], wrapped to (-180, 180]."""
    yaw = [math.atan2(r[1, 0], r[0, 0]) for r in (rot[0], rot[-1])]
    return float(math.degrees(math.atan2(math.sin(yaw[1] - yaw[0]), math.cos(yaw[1] - yaw[0]))))
