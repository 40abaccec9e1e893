"""pfc_scenario.bag's reading of the FlightRecorders' counters (no ROS master): a closed log is
complete only with nothing dropped, no write error and every received message written; a status
of a recorder still recording is not taken."""
import unittest

from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue

from pfc_scenario import bag


def status(level, message, bag_file, **counts):
    values = dict(received=10, written=10, dropped_queue_full=0, write_errors=0)
    values.update(counts)
    st = DiagnosticStatus(level=level, message=message, name="m: flight recorder /r")
    st.values = [KeyValue("bag_file", bag_file)] + [KeyValue(k, str(v)) for k, v in values.items()]
    return st


def counters():
    c = bag.RecorderCounters.__new__(bag.RecorderCounters)  # without its /diagnostics subscriber
    c.closed = {}
    return c


class RecorderCounters(unittest.TestCase):
    def test_a_closed_complete_log(self):
        c = counters()
        c._on(DiagnosticArray(status=[status(0, "closed", "/tmp/x/world.bag")]))
        self.assertIsNone(bag.incomplete(c.closed["/tmp/x/world.bag"]))

    def test_a_recording_status_is_not_taken(self):
        c = counters()
        c._on(DiagnosticArray(status=[status(0, "recording", "/tmp/x/a.bag")]))
        self.assertEqual(c.closed, {})

    def test_drops_write_errors_and_lost_messages_are_incomplete(self):
        c = counters()
        c._on(DiagnosticArray(status=[
            status(2, "messages dropped: queue full", "/tmp/x/a.bag", dropped_queue_full=3),
            status(2, "bag write errors: disk full", "/tmp/x/b.bag", write_errors=1, written=9),
            status(0, "closed", "/tmp/x/c.bag", written=9)]))
        self.assertIn("3 messages dropped", bag.incomplete(c.closed["/tmp/x/a.bag"]))
        self.assertIn("1 write errors", bag.incomplete(c.closed["/tmp/x/b.bag"]))
        self.assertIn("9 of 10 received", bag.incomplete(c.closed["/tmp/x/c.bag"]))

    def test_a_status_without_counters_is_ignored(self):
        c = counters()
        st = DiagnosticStatus(level=0, message="closed", name="other")
        st.values = [KeyValue("bag_file", "/tmp/x/d.bag"), KeyValue("written", "oops")]
        c._on(DiagnosticArray(status=[st, status(0, "closed", "/tmp/x/e.bag", received="n/a")]))
        self.assertEqual(c.closed, {})


if __name__ == "__main__":
    unittest.main()
