"""The world_restart harness (docs/faults.md): the world nodelet stops itself at the fault's
step with a checkpoint (~stopped_for_restart); this unloads it (its loader, as stack.stop_world
does), waits the fault's duration in wall seconds, points ~restore_checkpoint at the checkpoint
and loads the world nodelet again (stack.start_world). The restored world continues at the
same step. Only the world nodelet restarts: its manager and the world's recorder stay up."""

import time

import rospy

from . import stack

NAME = "world_restart"


def world_restart_faults(faults):
    """[(start, duration)] of the world_restart faults (fault_outcome.run_faults dicts)."""
    out = []
    for f in faults:
        if str(f.get("name")) == NAME:
            out.append((float(f.get("start", 0.0) or 0.0), float(f.get("duration", 0.0) or 0.0)))
    return sorted(out)


class WorldRestarter:
    """on_tick(now) of the driver's run loop (stack.run_until). Once sim time stands at a
    world_restart's start, it polls the world's ~stopped_for_restart (every 50 ms wall); when
    set, it restarts the world nodelet (restart()). log: one (sim time, wall s the world was
    down) per restart."""

    def __init__(self, faults, tag):
        self.pending = world_restart_faults(faults)
        self.tag = tag
        self.world = "/" + rospy.get_param("~world_nodelet", "mujoco_world")
        self.manager = rospy.get_param("~world_manager", "/world_manager")
        self.log = []
        self._next_poll = 0.0

    def on_tick(self, now):
        if not self.pending or now < self.pending[0][0] - 1e-6:
            return
        if time.monotonic() < self._next_poll:
            return
        self._next_poll = time.monotonic() + 0.05
        if not rospy.get_param(self.world + "/stopped_for_restart", False):
            return
        start, duration = self.pending.pop(0)
        self.restart(start, duration)

    def restart(self, start, duration):
        loader = stack.current_world()
        if loader is None:
            raise RuntimeError("%s: no world loader to restart" % NAME)
        checkpoint = rospy.get_param(self.world + "/checkpoint_file")
        step = rospy.get_param(self.world + "/stopped_at_step", -1)
        wall0 = time.monotonic()
        stack.stop_world(loader.process)
        rospy.loginfo("%s: the world stopped at step %d (t = %.3f s) and is unloaded; down for "
                      "%.1f s wall", self.tag, step, rospy.Time.now().to_sec(), duration)
        time.sleep(max(0.0, duration - (time.monotonic() - wall0)))
        rospy.set_param(self.world + "/restore_checkpoint", checkpoint)
        rospy.set_param(self.world + "/stopped_for_restart", False)
        loader.replace(stack.start_world(self.manager, self.world.lstrip("/")))
        down = time.monotonic() - wall0
        rospy.loginfo("%s: the world loaded again from %s after %.2f s wall", self.tag,
                      checkpoint, down)
        self.log.append((start, down))


def chain(*ticks):
    """One on_tick calling each of `ticks` (None ones skipped) in order."""
    live = [t for t in ticks if t is not None]

    def tick(now):
        for t in live:
            t(now)
    return tick
