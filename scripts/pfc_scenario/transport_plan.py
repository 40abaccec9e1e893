"""The collaborative transport's plan (paper VI-E), shared by the two-vehicle driver
(scenario_transport.py) and the N-vehicle participants and judge (scenario_transport_n.py):
the scenario YAML, the slave's k_z, and each vehicle's desired profile from its start. A slave's
profile holds only the shared lift schedule (settle, climb, hold); the master's adds the path."""
import math

import yaml

from .profile import WaypointProfile

REQUIRED_KEYS = ("settle_time", "lift_altitude", "lift_speed", "hold_after_lift", "path")
POSITIVE_KEYS = ("settle_time", "lift_altitude", "lift_speed", "hold_after_lift")
# s between the points of the trajectory each vehicle is sent (optional key trajectory_dt): a
# plan of an hour (the soak) is sent coarser, or one message takes seconds to serialise.
TRAJECTORY_DT = 0.05


def load_config(path, section="transport", required=("master", "slaves") + REQUIRED_KEYS):
    """The `section` mapping of the scenario YAML, its keys checked (ValueError naming them)."""
    with open(path) as f:
        root = yaml.safe_load(f)
    if not isinstance(root, dict) or section not in root:
        raise ValueError("%s: missing '%s' mapping" % (path, section))
    c = root[section]
    for key in required:
        if key not in c:
            raise ValueError("%s: %s.%s missing" % (path, section, key))
    for key in POSITIVE_KEYS:
        v = float(c[key])
        if not math.isfinite(v) or v <= 0.0:
            raise ValueError("%s: %s.%s must be > 0, got %r" % (path, section, key, c[key]))
    if not c["path"]:
        raise ValueError("%s: %s.path must not be empty" % (path, section))
    dt = c.get("trajectory_dt", TRAJECTORY_DT)
    if isinstance(dt, bool) or not isinstance(dt, (int, float)) or not 0.0 < dt <= 1.0:
        raise ValueError("%s: %s.trajectory_dt must be in (0, 1] s, got %r" % (path, section, dt))
    return c


def admittance_stiffness_z(path):
    """k_z of the admittance configuration file `path`."""
    with open(path) as f:
        adm = yaml.safe_load(f)["admittance"]
    return float(adm["axes"]["z"]["stiffness"])


def vehicle_profile(cfg, start, is_master, t0=0.0):
    """The desired profile of one vehicle from its start (x, y, z): hold during settle_time,
    climb to lift_altitude at lift_speed, hold hold_after_lift; the master then flies `path`
    (offsets from its start, z from lift_altitude)."""
    settle = float(cfg["settle_time"])
    alt = float(cfg["lift_altitude"])
    lift_speed = float(cfg["lift_speed"])
    hold = float(cfg["hold_after_lift"])
    lift_to = [start[0], start[1], alt]
    segments = [{"to": list(start), "speed": 1.0, "hold": settle},
                {"to": lift_to, "speed": lift_speed, "hold": hold}]
    if is_master:
        for seg in cfg["path"]:
            off = [float(v) for v in seg["offset"]]
            segments.append({"to": [start[0] + off[0], start[1] + off[1], alt + off[2]],
                             "speed": float(seg.get("speed", 0.25)),
                             "hold": float(seg.get("hold", 0.0))})
    return WaypointProfile(list(start) + [0.0], segments, start_time=t0)


class Schedule:
    """The shared timeline and each vehicle's desired profile (starts: {name: (x, y, z)})."""

    def __init__(self, cfg, starts, t0):
        master = cfg["master"]
        alt = float(cfg["lift_altitude"])
        hold = float(cfg["hold_after_lift"])
        self.t0 = t0
        self.profiles = {name: vehicle_profile(cfg, start, name == master, t0)
                         for name, start in starts.items()}
        self.lift_start = t0 + float(cfg["settle_time"])
        self.lift_end = self.lift_start + (alt - starts[master][2]) / float(cfg["lift_speed"])
        self.carry_window = (self.lift_end + 0.5 * hold, self.lift_end + hold)
        self.path_start = self.lift_end + hold
        # A slave's profile ends after its lift hold and then holds there until the master ends.
        self.end = max(p.end_time for p in self.profiles.values())
