# A short collaborative transport (the same stacks and timeline rules as transport.yaml, one leg
# of path): the determinism check runs it three times (test/determinism/check_determinism.py).
transport:
  master: firefly1
  slaves: [firefly2]
  settle_time: 6.0
  lift_altitude: 1.8
  lift_speed: 0.25
  hold_after_lift: 4.0
  path:
    - {offset: [-1.0, 0.0, 0.0], speed: 0.25, hold: 2.0}
  analysis:
    goal_tolerance: 0.35
    min_payload_height: 0.3
    max_tilt_deg: 35.0
