"""Piecewise-linear waypoint profiles with per-segment speeds, evaluated on sim time."""
import bisect
import math

import numpy as np


class WaypointProfile:
    """Waypoints [x, y, z, yaw] visited in order at a given speed, with a dwell after each.

    `segments` is a list of dicts: {"to": [x, y, z] or [x, y, z, yaw], "speed": m/s, "hold": s}.
    Motion along a segment follows a smooth (cosine) speed profile whose mean speed is `speed`,
    so the reference never steps.
    """

    def __init__(self, start, segments, start_time=0.0):
        start = list(map(float, start))
        if len(start) == 3:
            start.append(0.0)
        if len(start) != 4 or not all(math.isfinite(v) for v in start):
            raise ValueError("profile start must be 3 or 4 finite numbers, got %r" % (start,))
        self._pieces = []  # (t0, t1, p0, p1, kind)
        t = float(start_time)
        p = np.array(start)
        for i, seg in enumerate(segments):
            to = list(map(float, seg["to"]))
            if len(to) == 3:
                to.append(p[3])
            to = np.array(to)
            if to.shape != (4,) or not np.all(np.isfinite(to)):
                raise ValueError("segment %d: 'to' must be 3 or 4 finite numbers" % i)
            speed = float(seg.get("speed", 0.5))
            hold = float(seg.get("hold", 0.0))
            if not speed > 0.0 or hold < 0.0:
                raise ValueError("segment %d: speed must be > 0 and hold >= 0" % i)
            dist = float(np.linalg.norm(to[:3] - p[:3]))
            duration = max(dist / speed, abs(to[3] - p[3]) / 0.5, 1e-9)
            self._pieces.append((t, t + duration, p.copy(), to.copy(), "move"))
            t += duration
            if hold > 0.0:
                self._pieces.append((t, t + hold, to.copy(), to.copy(), "hold"))
                t += hold
            p = to
        self.end_time = t
        self._ends = [piece[1] for piece in self._pieces]
        self.start = np.array(start)
        self.end = p

    def sample(self, t):
        """Reference [x, y, z, yaw] at time t (clamped to the ends)."""
        if not self._pieces or t <= self._pieces[0][0]:
            return self.start.copy()
        i = bisect.bisect_left(self._ends, t)  # the first piece with t <= t1 (an hour's plan
        if i == len(self._pieces):             # has hundreds: no linear search per sample)
            return self.end.copy()
        t0, t1, p0, p1, _ = self._pieces[i]
        s = (t - t0) / (t1 - t0)
        s = 0.5 - 0.5 * math.cos(math.pi * s)
        return p0 + s * (p1 - p0)
