"""Unit tests of pfc_scenario.stack.ComponentRefusals without a ROS master: status names as
diagnostic_updater writes them ("<node without its leading slash>: <task>"), refusals found,
named and told apart from the world's."""
import unittest

from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue

from pfc_scenario import stack


def listener():
    """A ComponentRefusals whose subscription is never made (its _on is fed by hand)."""
    r = stack.ComponentRefusals.__new__(stack.ComponentRefusals)
    r.refusals = {}
    r.heard = set()
    return r


def array(*statuses):
    msg = DiagnosticArray()
    for name, message, error in statuses:
        st = DiagnosticStatus(name=name, message=message)
        if error is not None:
            st.values = [KeyValue(key="error", value=error)]
        msg.status.append(st)
    return msg


class ComponentRefusalsTest(unittest.TestCase):
    def test_node_of_restores_the_leading_slash(self):
        self.assertEqual(stack.ComponentRefusals.node_of("firefly1/linear_mpc: LinearMpc"),
                         "/firefly1/linear_mpc")
        self.assertEqual(stack.ComponentRefusals.node_of("/firefly1/force_estimator: x"),
                         "/firefly1/force_estimator")
        self.assertEqual(stack.ComponentRefusals.node_of("mujoco_world: MuJoCo world"),
                         "/mujoco_world")

    def test_a_healthy_stack_is_heard_and_not_refused(self):
        r = listener()
        r._on(array(("firefly1/linear_mpc: LinearMpc", "ok", None),
                    ("firefly1/force_estimator: ForceEstimator", "ok", None)))
        self.assertEqual({stack.ComponentRefusals.node_of(n) for n in r.heard},
                         {"/firefly1/linear_mpc", "/firefly1/force_estimator"})
        r.check()  # no refusal: no error
        self.assertIsNone(r.reason(stack.WORLD_DIAGNOSTIC))

    def test_a_refusal_names_the_component_and_the_reason(self):
        r = listener()
        r._on(array(("firefly1/admittance_controller: AdmittanceController", stack.REFUSED,
                     "parameter 'admittance.axes.x.virtual_mass': missing")))
        with self.assertRaisesRegex(RuntimeError,
                                    "admittance_controller.*axes.x.virtual_mass"):
            r.check()
        # Not the world's refusal.
        self.assertIsNone(r.reason(stack.WORLD_DIAGNOSTIC))

    def test_the_world_refusal_is_found_by_its_status_name(self):
        r = listener()
        r._on(array(("mujoco_world: " + stack.WORLD_DIAGNOSTIC, stack.REFUSED,
                     "world.mismatch.mass: must be > -1")))
        self.assertEqual(r.reason(stack.WORLD_DIAGNOSTIC), "world.mismatch.mass: must be > -1")

    def test_the_first_reason_is_kept(self):
        r = listener()
        name = "firefly2/linear_mpc: LinearMpc"
        r._on(array((name, stack.REFUSED, "first")))
        r._on(array((name, stack.REFUSED, "second")))
        self.assertEqual(r.refusals[name], "first")

    def test_an_error_that_is_not_a_refusal_is_heard_only(self):
        r = listener()
        r._on(array(("firefly1/linear_mpc: LinearMpc", "odometry stale", "no odometry")))
        r.check()
        self.assertIn("firefly1/linear_mpc: LinearMpc", r.heard)


if __name__ == "__main__":
    unittest.main()
