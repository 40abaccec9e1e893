# Admittance controller of the wall-collision scenario (paper VI-C): a vehicle that flies its
# desired trajectory as if alone (every axis disabled, as the master), with collision safety:
# |F - offset| > force_threshold switches to the pre-stored safe position until ~reset.
# force_threshold: normal flight at 1.2 m/s sees < 2 N of estimated force (drag, manoeuvres);
# the wall's reaction peaks at ~34 N. 10 N sits in between with margin on both sides and
# above the landing threshold (5 N).
admittance:
  control_rate: 100.0
  stale_timeout: 0.1
  axes:
    x:   {enabled: false, virtual_mass: 1.5, damping: 4.0, stiffness: 50.0,
          threshold_on: 1.0, threshold_off: 0.6, max_deviation: 0.2, max_speed: 0.5}
    y:   {enabled: false, virtual_mass: 1.5, damping: 4.0, stiffness: 50.0,
          threshold_on: 1.0, threshold_off: 0.6, max_deviation: 0.2, max_speed: 0.5}
    z:   {enabled: false, virtual_mass: 1.5, damping: 4.0, stiffness: 50.0,
          threshold_on: 1.0, threshold_off: 0.6, max_deviation: 0.2, max_speed: 0.5}
    yaw: {enabled: false, virtual_mass: 0.1, damping: 0.4, stiffness: 5.0,
          threshold_on: 0.15, threshold_off: 0.1, max_deviation: 0.3, max_speed: 0.5}
  calibration:
    duration: 2.0
    auto_engage: true
    hover_speed: 0.15
    hover_position_tolerance: 0.3
    hover_time: 1.0
  landing:
    enabled: true
    force_threshold: 5.0
    duration: 0.5
  collision:
    enabled: true
    force_threshold: 10.0
    safe_mode: fixed             # the paper's pre-stored safe position reference
    retreat_distance: 0.84
    safe_position: [0.0, -0.77, 1.0]   # 0.84 m from the impact point (y = -1.61, paper Fig. 6)
