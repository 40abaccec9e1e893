"""Following a vehicle's admittance FSM through its `/<mav>/status` topic."""
import rospy

from passive_force_control.msg import AdmittanceStatus

from . import stack


class FsmWatch:
    """Subscribes `/<mav>/status`; keeps the latest AdmittanceStatus and, for each watched
    state, the stamp of the first message in that state stamped after a given time (the status
    stamp is the wrench stamp the FSM decided on)."""

    def __init__(self, mav, watch=(), queue_size=10):
        self.latest = None
        self._after = {}
        self._first = {}
        for state in watch:
            self.watch(state)
        self._sub = rospy.Subscriber("/%s/status" % mav, AdmittanceStatus, self._on_status,
                                     queue_size=queue_size)

    def watch(self, state, after=float("-inf")):
        """Starts recording the first message in `state` stamped after `after` [s, sim]."""
        self._first.pop(state, None)
        self._after[state] = after

    def first(self, state):
        """Stamp [s] of the first watched message in `state`, None before it arrived."""
        return self._first.get(state)

    def is_in(self, state):
        """True when the latest status is in `state`."""
        return self.latest is not None and self.latest.state == state

    def state_name(self):
        """The latest state's name, "none" before the first status."""
        return self.latest.state_name if self.latest is not None else "none"

    def wait_for_state(self, state, timeout, world, what):
        """Blocks until the FSM is in `state` (RuntimeError after `timeout` s of sim time, with
        the state it was left in, or if the world loader exits)."""
        stack.wait_for(lambda: self.is_in(state), timeout, world, what,
                       detail=lambda: "state %s" % self.state_name())

    def _on_status(self, msg):
        self.latest = msg
        stamp = msg.header.stamp.to_sec()
        after = self._after.get(msg.state)
        if after is not None and msg.state not in self._first and stamp > after:
            self._first[msg.state] = stamp
