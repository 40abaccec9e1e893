"""One vehicle's admittance-driven flight, the frame of the drivers whose experiment starts once
the admittance FSM has engaged by itself (landing, wall collision). Everything is planned from
t = 0: the vehicle holds at its start while the FSM calibrates and engages, the experiment starts
at the planned sim time ~experiment_start; the whole desired trajectory reaches the stack before
the world's first step. The judge reads the flight recorders (world.bag, MAV.bag) and checks that
the FSM had engaged by the experiment's start."""
import types

from passive_force_control.msg import AdmittanceStatus

from . import bag
from . import node
from . import outputs
from . import stack
from . import trajectory

# What the vehicle manager subscribes once the admittance-driven stack is up (admittance
# controller, force estimator, MPC, hardware bridge).
STACK_INPUTS = ("desired_pose", "desired_trajectory", "rotor_speeds", "command/attitude_thrust")


class AdmittanceFlight:
    """Reads the common private parameters (~out_dir, ~mav_name, ~start_position, where the
    vehicle holds until the experiment, ~experiment_start [s sim], when the experiment starts:
    after the FSM's calibration)."""

    def __init__(self, tag, default_start):
        self.tag = tag
        self.out_dir, self.mav = node.start_driver(tag)
        self.start = node.position_param("start_position", default_start)
        self.t_go = float(node.checked_param("experiment_start", 5.0, node.is_positive,
                                             "must be > 0 (s of sim time)"))
        self.topics = bag.vehicle_topics(self.mav)
        self.bags = None
        self.real_time_factor = None

    def run(self, plan):
        """Connects the desired-trajectory publisher to the stack, calls plan(t_go) -> (desired
        trajectory from t = 0, end time [s sim]) and sends it, then loads the world (the plan
        starts at ~start_position, it needs nothing of the world's state), runs to the end and closes the flight recorders. Returns the end time, None
        on shutdown."""
        outputs.clear_stale_metrics(self.out_dir)
        traj_pub = trajectory.trajectory_publisher(self.mav)

        def planned(_starts):
            msg, end_time = plan(self.t_go)
            return {traj_pub: msg}, end_time, end_time

        ran = stack.fly_planned(self.tag, [self.mav], STACK_INPUTS, {self.mav: [traj_pub]},
                                planned, from_initial_state=False)
        if ran is None:
            return None
        end_time, self.real_time_factor = ran
        self.bags = bag.close_flight_logs(bag.flight_logs(self.out_dir, [self.mav]))
        return end_time

    def read_recording(self, status, required, end_time):
        """The flight logs of the run: `raw`, bag.VehicleTopics of (t, values) (status(msg) ->
        the status columns, the FSM state first), and on the ground-truth time base `t`:
        `position`, `true_force`, `estimated_force`, `reference` (NaN where a stream is missing)
        and `state` (zero-order hold); `max_truth_gap_s`, the longest silence of truth or status
        after the experiment's start; all up to end_time [s sim]. RuntimeError when the truth or a `required` stream
        (VehicleTopics field names) is incomplete (bag.require_recording), or when the FSM was
        not ENGAGED at the experiment's start (raise ~experiment_start)."""
        data = bag.read_topics(self.bags, bag.vehicle_extractors(self.topics, status),
                              until=end_time)
        raw = bag.VehicleTopics(*(data[topic] for topic in self.topics))
        t, position = raw.odometry
        bag.require_recording(self.bags, [t] + [getattr(raw, name)[0] for name in required],
                              self.t_go)
        t_s, v_s = raw.status
        before = t_s <= self.t_go
        state = v_s[before, 0][-1] if before.any() else None
        if state != AdmittanceStatus.ENGAGED:
            raise RuntimeError("the admittance FSM was not engaged at the experiment's start "
                               "(%.2f s sim; state %s): raise ~experiment_start"
                               % (self.t_go, "none" if state is None else int(state)))

        def on_t(stream):
            return bag.resample_or_nan(*stream, t, 3)

        return types.SimpleNamespace(
            raw=raw, t=t, position=position, true_force=on_t(raw.true_wrench),
            estimated_force=on_t(raw.wrench), reference=on_t(raw.reference),
            state=bag.step_lookup(t_s, v_s[:, 0], t),
            max_truth_gap_s=bag.largest_gap((t, raw.true_wrench[0], t_s), self.t_go, t[-1]))
