# The transport of the fault matrix (config/sweeps/faults.yaml, docs/faults.md): the timeline
# of transport.yaml up to the lift hold (lift ends at 8.96 s from the 1.06 m start; the master's
# path starts at 16.96 s), then one short leg. Faults act in the hold, from 10.5 s, so the
# outcome (judged up to the fault's end + 4 s, before the path) sees a steady carry.
transport:
  master: firefly1
  slaves: [firefly2]
  settle_time: 6.0
  lift_altitude: 1.8
  lift_speed: 0.25
  hold_after_lift: 8.0
  path:
    - {offset: [-1.0, 0.0, 0.0], speed: 0.25, hold: 2.0}
  analysis:
    goal_tolerance: 0.35
    min_payload_height: 0.3
    max_tilt_deg: 35.0
