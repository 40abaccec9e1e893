"""pfc_scenario.world_restart and the judges' view of it: which faults are world restarts, the
zero-length sim-time window (the outage is wall time), the run loop's chained ticks and the
replaceable world loader."""
import subprocess
import unittest

from pfc_scenario import fault_outcome
from pfc_scenario import stack
from pfc_scenario import world_restart


class WorldRestartFaults(unittest.TestCase):
    def test_only_world_restarts_in_start_order(self):
        faults = [{"name": "world_restart", "start": 9.0, "duration": 1.0},
                  {"name": "stack_restart", "start": 7.0, "duration": 2.0, "target": ""},
                  {"name": "world_restart", "start": 7.0, "duration": 2.0}]
        self.assertEqual(world_restart.world_restart_faults(faults), [(7.0, 2.0), (9.0, 1.0)])
        self.assertEqual(world_restart.world_restart_faults(faults[1:2]), [])

    def test_window_is_zero_length_in_sim_time(self):
        faults = [{"name": "world_restart", "start": 7.0, "duration": 2.0}]
        self.assertEqual(fault_outcome.fault_window(faults, 20.0), (7.0, 7.0))
        faults.append({"name": "gust", "start": 7.5, "duration": 1.0})
        self.assertEqual(fault_outcome.fault_window(faults, 20.0), (7.0, 8.5))

    def test_chain_calls_every_tick_in_order_and_skips_none(self):
        calls = []
        tick = world_restart.chain(lambda t: calls.append(("a", t)), None,
                                   lambda t: calls.append(("b", t)))
        tick(1.5)
        self.assertEqual(calls, [("a", 1.5), ("b", 1.5)])


class WorldLoaderSwap(unittest.TestCase):
    def test_poll_follows_the_replacement(self):
        first = subprocess.Popen(["true"])
        first.wait()
        loader = stack.WorldLoader(first)
        self.assertEqual(loader.poll(), 0)
        second = subprocess.Popen(["sleep", "30"])
        try:
            loader.replace(second)
            self.assertIsNone(loader.poll())
        finally:
            second.kill()
            second.wait()
        self.assertIsNotNone(loader.returncode)


if __name__ == "__main__":
    unittest.main()
