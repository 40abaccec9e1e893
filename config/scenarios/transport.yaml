# Collaborative transport (paper VI-E): firefly1 (master) flies the path below as if alone;
# firefly2 (slave) only knows the shared lift schedule and follows the master through the tube
# (admittance k_x = k_y = 0, k_z = 10 N/m, config/admittance.yaml + admittance/slave.yaml). Positions in m, world
# ENU; path offsets are relative to the master's start. Times in s of sim time.
transport:
  master: firefly1
  slaves: [firefly2]
  settle_time: 6.0          # hover with slack wires: the slaves' FSM calibrates and engages
  lift_altitude: 1.8        # m, both vehicles climb to it (the tube leaves the floor)
  lift_speed: 0.25          # m/s
  hold_after_lift: 8.0      # s, steady carry: the slave's altitude loss is measured here
  # The master's path, offsets from its start (x, y, z). The master starts at the -x end of the
  # tube and pulls: first away from the slave, then sideways (the tube swings round), then on.
  path:
    - {offset: [-1.5, 0.0, 0.0], speed: 0.25, hold: 4.0}
    - {offset: [-1.5, 1.0, 0.0], speed: 0.25, hold: 4.0}
    - {offset: [-2.5, 1.0, 0.0], speed: 0.25, hold: 8.0}
  analysis:
    goal_tolerance: 0.35    # m, final horizontal distance of the tube point the master holds from the master's goal (pfc_scenario/payload.py)
    min_payload_height: 0.3 # m, the tube must be carried, not dragged
    max_tilt_deg: 35.0      # no vehicle may tilt beyond this
