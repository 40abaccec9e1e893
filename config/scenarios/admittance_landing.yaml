# Admittance controller of the landing scenario (paper V-D, launch/sim_landing.launch): the
# transport slave's (config/admittance_slave.yaml: compliant in x, y and yaw, the same FSM,
# F_bar = 5 N, T_landing = 0.5 s) except for a stiffer z axis, see below.
admittance:
  control_rate: 100.0            # Hz, one step per wrench estimate
  stale_timeout: 0.1             # s, an older wrench freezes the reference (hold)
  horizontal_gate: true          # one gate on |(F_x, F_y)| (x thresholds): pulls keep their direction
  max_translational_speed: 1.0   # m/s, norm of the x, y, z reference rate
  max_reference_lead: 0.3        # m, the reference never runs further ahead of the vehicle
  axes:
    x:   {enabled: true, virtual_mass: 1.5, damping: 4.0, stiffness: 0.0,
          threshold_on: 1.0, threshold_off: 0.6, max_deviation: 5.0, max_speed: 1.0}
    y:   {enabled: true, virtual_mass: 1.5, damping: 4.0, stiffness: 0.0,
          threshold_on: 1.0, threshold_off: 0.6, max_deviation: 5.0, max_speed: 1.0}
    # stiff in z: on the floor the reference gives way by F / k_z, so the ground reaction can
    # grow only to about k_z * (resting height - desired z), and the landing is detected only
    # above F_bar (5 N). The transport slave's k_z = 10 N/m would need the desired pose 0.5 m
    # below the resting height (its max_deviation). 200 N/m: F_bar at 2.5 cm; the descent to
    # 0.35 m below the resting height then lets the MPC press the vehicle down. Critically
    # damped: 2 sqrt(k m) = 34.64.
    z:   {enabled: true, virtual_mass: 1.5, damping: 34.64, stiffness: 200.0,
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
    force_threshold: 20.0        # N, |F|
    safe_mode: retreat           # retreat along the force, or 'fixed' (safe_position)
    retreat_distance: 0.8        # m
    safe_position: [0.0, 0.0, 1.0]
