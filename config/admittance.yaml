# Admittance controller of every vehicle (paper V): the one base file. The role overlays in
# config/admittance/ (master.yaml, slave.yaml, leash.yaml) hold only their differences; the
# calibration, landing and collision blocks are written here once. The axes below are the
# transport SLAVE's (paper VI-E): compliant in x and y (k = 0), a virtual spring holds the
# altitude (k_z = 10 N/m), free in yaw. Units: N, m, s; yaw N m, rad.
# e = reference - desired obeys  virtual_mass e'' + damping e' + stiffness e = F  per axis
# (paper eq. 25-26), discretized exactly at control_rate. The MPC reads the same files to
# predict the compliant reference (docs/control_design.md).
admittance:
  control_rate: 100.0            # Hz, one step per wrench estimate
  stale_timeout: 0.1             # s, an older wrench freezes the reference (hold)
  odometry_timeout: 0.5          # s, odometry further than this from the wrench stamp is not used
  horizontal_gate: true          # one gate on |(F_x, F_y)| (x thresholds): pulls keep their direction
  max_translational_speed: 1.0   # m/s, norm of the x, y, z reference rate
  max_reference_lead: 0.3        # m, the reference never runs further ahead of the vehicle
  # A restarted stack (its manager respawned, the ROS master alive) resumes the offset its
  # predecessor calibrated in this run (~calibration on the parameter server) if it starts
  # airborne, instead of calibrating again under whatever load hangs on it then (docs/admittance.md).
  resume_calibration: true
  axes:
    # k = 0: under a constant force the reference moves at F / c. c = 2 N s/m lets the slave
    # keep up with a master flying 0.25 m/s at 0.5 N, i.e. its wire ~15 deg off vertical under
    # its ~1.8 N share of the tube's weight; thresholds sit above the VI estimate's noise
    # (~0.15 N RMS) and below that working force.
    x:   {enabled: true, virtual_mass: 1.0, damping: 2.0, stiffness: 0.0,
          threshold_on: 0.5, threshold_off: 0.3, max_deviation: 5.0, max_speed: 1.0}
    y:   {enabled: true, virtual_mass: 1.0, damping: 2.0, stiffness: 0.0,
          threshold_on: 0.5, threshold_off: 0.3, max_deviation: 5.0, max_speed: 1.0}
    # critically damped: damping = 2 sqrt(k m) = 7.75
    z:   {enabled: true, virtual_mass: 1.5, damping: 7.75, stiffness: 10.0,
          threshold_on: 1.0, threshold_off: 0.6, max_deviation: 0.5, max_speed: 0.5}
    yaw: {enabled: true, virtual_mass: 0.1, damping: 0.4, stiffness: 0.0,
          threshold_on: 0.15, threshold_off: 0.1, max_deviation: 3.14159, max_speed: 0.5}
  calibration:
    duration: 2.0                # T_avg, s: offset averaging while hovering (paper V-C)
    auto_engage: true            # start calibrating once hovering near the reference
    hover_speed: 0.15            # m/s
    hover_position_tolerance: 0.3  # m
    hover_time: 1.0              # s
  landing:                       # paper V-D; ENU: the ground pushes UP, F_z > 0
    enabled: true
    force_threshold: 5.0         # F_bar, N
    duration: 0.5                # T_landing, s
  collision:                     # paper VI-C
    enabled: true
    # N, |F - offset|, one value for every scenario: above the landing press (estimate <= 11.2 N
    # while engaged, 0.5 m/s touchdown) and the leash (<= 6.4 N), below what the estimate of a
    # 1.2 m/s wall impact reaches within 40 ms (14 N; 17.7 N peak; measured with the former wall,
    # docs/control_design.md; now 15.3 N 23 ms after the contact, docs/scenarios.md).
    force_threshold: 13.0
    safe_mode: retreat           # retreat along the force, or 'fixed' (safe_position)
    retreat_distance: 0.8        # m
    safe_position: [0.0, 0.0, 1.0]
