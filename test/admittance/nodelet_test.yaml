# Admittance parameters for the nodelet rostest: compliant x/y, a spring on z, engaged by the
# ~engage service only (no automatic engagement), so the test decides when things happen.
admittance:
  control_rate: 100.0
  stale_timeout: 0.1
  axes:
    x:   {enabled: true, virtual_mass: 1.5, damping: 3.0, stiffness: 0.0,
          threshold_on: 1.0, threshold_off: 0.6, max_deviation: 5.0, max_speed: 1.0}
    y:   {enabled: true, virtual_mass: 1.5, damping: 3.0, stiffness: 0.0,
          threshold_on: 1.0, threshold_off: 0.6, max_deviation: 5.0, max_speed: 1.0}
    z:   {enabled: true, virtual_mass: 1.5, damping: 7.75, stiffness: 10.0,
          threshold_on: 1.0, threshold_off: 0.6, max_deviation: 0.5, max_speed: 0.5}
    yaw: {enabled: true, virtual_mass: 0.1, damping: 0.4, stiffness: 0.0,
          threshold_on: 0.15, threshold_off: 0.1, max_deviation: 3.14159, max_speed: 0.5}
  calibration:
    duration: 0.5
    auto_engage: false
  landing:
    force_threshold: 5.0
    duration: 0.3
  collision:
    force_threshold: 20.0
    safe_mode: retreat
    retreat_distance: 0.8
