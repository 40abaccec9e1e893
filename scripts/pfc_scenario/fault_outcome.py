"""Closed-loop outcome of a fault (docs/faults.md, "Outcome metrics"), from ground truth only.

Pure functions on time series (no ROS), shared by the hover and transport judges:
  payload_dropped   the payload hit the ground faster than PAYLOAD_IMPACT_SPEED, or a wire of
                    it stayed slack from some time after the fault to the end (fell from it)
  vehicle_crashed   a vehicle touched the ground faster than VEHICLE_IMPACT_SPEED
  recovered         every vehicle's deviation was back within RECOVERY_TOLERANCE by the end of
                    the evaluation window and stayed there
  max_deviation_m   the largest deviation of any vehicle in the evaluation window
where a vehicle's deviation is |p(t) - r(t) - b|: p the true position, r its planned
reference, b the mean of p - r over the BASELINE seconds before the fault (the vehicle's own
steady offset, e.g. a slave's altitude loss under the wire force).
"""
import math

import numpy as np
import yaml

PAYLOAD_IMPACT_SPEED = 0.5  # m/s
VEHICLE_IMPACT_SPEED = 1.0  # m/s
RECOVERY_TOLERANCE = 0.1    # m
BASELINE = 1.0              # s before the fault
# The MPC previews 2 s of its reference (config/linear_mpc.yaml: 20 x 0.1 s): a judged window
# ends this long before the scenario's next planned move, or the vehicle is already leaving.
PREVIEW_MARGIN = 2.5        # s
GROUND_MARGIN = 0.03        # m above the payload's resting height counts as ground contact
# A vehicle's body origin within this of its resting height touches the ground (a frame tipped
# on its side keeps the origin up to an arm's length, 0.215 m, above the floor).
VEHICLE_GROUND_MARGIN = 0.15
VEHICLE_REST_Z = 0.05       # m: the Firefly's body origin standing on the floor
SLACK_TENSION = 0.1         # N
IMPACT_LOOKBACK = 0.1       # s before a contact: its impact speed is the fastest fall in it


def run_faults(world_config_path, launch_fault=None):
    """The faults of a run: the world YAML's `faults:` list and the launch line's one (a dict
    of the world.launch `fault*` values as strings, "" = unset; start/duration default 0, the
    world's defaults). Each a dict with name, start, duration, target."""
    with open(world_config_path) as f:
        root = yaml.safe_load(f) or {}
    world = root.get("world", root)
    faults = [dict(f) for f in world.get("faults", []) or []]
    launch_fault = launch_fault or {}
    name = str(launch_fault.get("fault", "") or "")
    if name:
        def number(key):
            v = launch_fault.get(key, "")
            return float(v) if v not in ("", None) else 0.0
        faults.append({"name": name, "start": number("fault_start"),
                       "duration": number("fault_duration"),
                       "target": str(launch_fault.get("fault_target", "") or "")})
    return faults


def fault_name(faults):
    """A run's fault as one word: "none", the name, or the names joined by "+"."""
    return "+".join(str(f.get("name")) for f in faults) if faults else "none"


# Faults whose duration is wall time: nothing happens in sim time (world_restart's outage).
WALL_CLOCK_FAULTS = ("world_restart",)


def sim_duration(f):
    """The fault's duration in sim time [s]: 0 for a wall-clock fault."""
    if str(f.get("name")) in WALL_CLOCK_FAULTS:
        return 0.0
    return float(f.get("duration", 0.0) or 0.0)


def fault_window(faults, run_end):
    """(start, end) of the faults [s]: the earliest start and the latest end, a permanent fault
    (duration 0) and a wire break ending at its start (their effect persists: recovery is judged
    under them). faults: dicts with name, start, duration. None without faults."""
    if not faults:
        return None
    start = min(float(f.get("start", 0.0)) for f in faults)
    end = max(float(f.get("start", 0.0)) + sim_duration(f) for f in faults)
    return start, min(max(end, start), run_end)


# Faults that withhold a vehicle's states: a permanent one leaves its odometry gap to the end.
STATE_WITHHOLDING = ("odometry_dropout", "lcm_loss")


def state_gap_window(faults, run_end):
    """fault_window for the logs' completeness: a permanent (duration 0) odometry dropout or
    LCM loss withholds states to the run's end, so its window ends there; None without faults."""
    window = fault_window(faults, run_end)
    if window is None:
        return None
    permanent = any(str(f.get("name")) in STATE_WITHHOLDING and
                    not float(f.get("duration", 0.0) or 0.0) for f in faults)
    return (window[0], run_end) if permanent else window


def vertical_speed(t, z):
    """dz/dt by central differences (one-sided at the ends)."""
    t = np.asarray(t, dtype=float)
    z = np.asarray(z, dtype=float)
    if len(t) < 2:
        return np.zeros_like(z)
    return np.gradient(z, t)


def impact_speed(t, z, ground_z, after, margin=GROUND_MARGIN):
    """Largest downward speed [m/s] within IMPACT_LOOKBACK before each ground contact (z at or
    below ground_z + margin) that begins at or after `after`; 0 without contact."""
    t = np.asarray(t, dtype=float)
    z = np.asarray(z, dtype=float)
    vz = vertical_speed(t, z)
    contact = z <= ground_z + margin
    onsets = np.nonzero(contact & ~np.concatenate(([True], contact[:-1])))[0]
    worst = 0.0
    for i in onsets:
        if t[i] < after:
            continue
        recent = (t >= t[i] - IMPACT_LOOKBACK) & (t <= t[i])
        worst = max(worst, float(-np.min(vz[recent])))
    return worst


def slack_until_end(t, tensions, after):
    """True if a wire (column of tensions) stays below SLACK_TENSION from some time at or after
    `after` to the end, for at least the last second."""
    t = np.asarray(t, dtype=float)
    tensions = np.atleast_2d(np.asarray(tensions, dtype=float))
    if tensions.shape[0] != len(t):
        tensions = tensions.T
    if len(t) == 0 or t[-1] - max(after, t[0]) < 1.0:
        return False
    tail = t >= t[-1] - 1.0
    late = t >= after
    for w in range(tensions.shape[1]):
        taut_late = late & (tensions[:, w] >= SLACK_TENSION)
        if not np.any(taut_late & tail) and np.all(tensions[tail, w] < SLACK_TENSION):
            return True
    return False


def deviation(t, p, r, fault_start):
    """|p - r - b| per sample, b = mean(p - r) over [fault_start - BASELINE, fault_start)."""
    t = np.asarray(t, dtype=float)
    e = np.asarray(p, dtype=float) - np.asarray(r, dtype=float)
    before = (t >= fault_start - BASELINE) & (t < fault_start)
    b = np.nanmean(e[before], axis=0) if np.any(before) else np.zeros(e.shape[1])
    return np.linalg.norm(e - b, axis=1)


def recovery_time(t, dev, fault_end, eval_end):
    """First time >= fault_end from which dev stays <= RECOVERY_TOLERANCE before eval_end (with
    at least one sample after it), else None."""
    t = np.asarray(t, dtype=float)
    win = (t >= fault_end) & (t < eval_end)
    if not np.any(win):
        return None
    tw, dw = t[win], np.asarray(dev)[win]
    bad = np.nonzero(~(dw <= RECOVERY_TOLERANCE))[0]
    if len(bad) == 0:
        return float(tw[0])
    if bad[-1] == len(tw) - 1:
        return None
    return float(tw[bad[-1] + 1])


def outcome(window, eval_end, vehicles, payload=None, tensions=None):
    """The outcome metrics of one run (numbers only: metrics.json; the name goes to fault.json).

    window: (start, end) from fault_window (None:
    no fault, then the judged window is the whole series up to eval_end and the baseline is 0);
    eval_end: the end of the evaluation window [s]; vehicles: {name: (t, p (N, 3) true
    positions, r (N, 3) planned references, ground_z resting height)}; payload: (t, p (N, 3),
    ground_z) or None; tensions: (t, (N, W)) or None. Returns a flat dict of numbers (booleans
    as 0/1, recovery_time_s NaN when not recovered)."""
    start, end = window if window is not None else (-math.inf, -math.inf)
    max_dev = 0.0
    recovered_at = []
    crashed = False
    for t, p, r, ground_z in vehicles.values():
        t = np.asarray(t, dtype=float)
        p = np.asarray(p, dtype=float)
        dev = deviation(t, p, r, start) if window is not None else np.linalg.norm(
            p - np.asarray(r, dtype=float), axis=1)
        judged = (t >= start) & (t < eval_end)
        if np.any(judged):
            max_dev = max(max_dev, float(np.nanmax(dev[judged])))
        recovered_at.append(recovery_time(t, dev, max(end, t[0]), eval_end))
        crashed = crashed or impact_speed(t, p[:, 2], ground_z, max(start, t[0]),
                                          VEHICLE_GROUND_MARGIN) > VEHICLE_IMPACT_SPEED
    dropped = False
    if payload is not None:
        t_p, p_p, ground_p = payload
        after = max(start, float(np.asarray(t_p)[0]))
        dropped = impact_speed(t_p, np.asarray(p_p)[:, 2], ground_p, after) > \
            PAYLOAD_IMPACT_SPEED
        if tensions is not None:
            dropped = dropped or slack_until_end(tensions[0], tensions[1], after)
    recovered = all(x is not None for x in recovered_at) and not crashed
    return {
        "fault_start_s": start if window is not None else float("nan"),
        "fault_end_s": end if window is not None else float("nan"),
        "fault_eval_end_s": float(eval_end),
        "payload_dropped": 1.0 if dropped else 0.0,
        "vehicle_crashed": 1.0 if crashed else 0.0,
        "recovered": 1.0 if recovered else 0.0,
        "max_deviation_m": max_dev,
        "recovery_time_s": (max(recovered_at) - end) if recovered else float("nan"),
    }


def max_gap(t, t0, t1):
    """Largest spacing of the samples t within [t0, t1], the window's ends included."""
    t = np.asarray(t, dtype=float)
    inside = t[(t >= t0) & (t <= t1)]
    edges = np.concatenate(([t0], inside, [t1]))
    return float(np.max(np.diff(edges)))


def log_completeness(truth_times, odometry_times, t0, t_end, window):
    """"Nothing lost" (docs/faults.md) from the flight logs' sample times: the longest silence
    of any ground-truth stream (the world's log) over [t0, t_end], and of any vehicle's
    odometry (its own log) outside the fault's window (start, end), where a dropout or lost
    states leave their gap by design. truth_times, odometry_times: lists of stamp arrays (one
    per vehicle). With a window (None: the whole run) the odometry is judged over [t0, start]
    and [end + 0.02, t_end]: the first step after the window may still be the estimate's
    latency away. A log that stops (before or after the fault) shows as a gap up to t_end."""
    out = {"log_truth_max_gap_s": max(max_gap(t, t0, t_end) for t in truth_times)}
    gaps = []
    for t in odometry_times:
        t = np.asarray(t, dtype=float)
        if window is None:
            gaps.append(max_gap(t, t0, t_end))
            continue
        start, end = window
        gaps.append(max(max_gap(t, t0, start),
                        max_gap(t, end + 0.02, t_end) if t_end > end + 0.02 else 0.0))
    out["log_odometry_max_gap_outside_fault_s"] = max(gaps)
    return out

