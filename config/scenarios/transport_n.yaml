# The N-vehicle transport (launch/sim_transport_n.launch): firefly1 (master) flies the
# path below as if alone; every other vehicle (slave, config/admittance.yaml +
# admittance/slave.yaml: k_x = k_y = 0, k_z > 0, as in the two-vehicle transport) knows only the
# shared lift schedule and follows through the plate. Each vehicle's scenario participant plans
# from its own first odometry; positions in m, world ENU; path offsets from the master's start.
transport_n:
  master: firefly1
  settle_time: 6.0          # hover with slack wires: the slaves' FSM calibrates and engages
  lift_altitude: 2.2        # m, every vehicle climbs to it (the plate leaves the floor)
  lift_speed: 0.25          # m/s
  hold_after_lift: 8.0      # s, steady carry: each slave's altitude loss is measured here
  # The master's path (it starts at the +x+y corner, its neighbours lie along -x and -y):
  # towing outward along the diagonal, a turn to +y with a climb, a turn to +x. Every leg points
  # away from the neighbours: a slave follows only through the force, behind the master, and a
  # master flying towards one would close on it (min_separation below measures it).
  path:
    - {offset: [0.8, 0.8, 0.0], speed: 0.2, hold: 3.0}
    - {offset: [0.8, 1.8, 0.2], speed: 0.2, hold: 3.0}
    - {offset: [1.8, 1.8, 0.2], speed: 0.2, hold: 6.0}
  analysis:
    goal_tolerance: 0.4      # m, final horizontal distance of the plate point the master holds from the master's goal
    min_payload_height: 0.3  # m, lowest point of the plate's centre while carried
    max_tilt_deg: 35.0       # no vehicle may tilt beyond this
    max_payload_tilt_deg: 20.0
    min_separation: 0.7      # m, vehicle centres (prop guards of 0.33 m radius touch at 0.66 m)
