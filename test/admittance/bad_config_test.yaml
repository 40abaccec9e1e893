# An impossible admittance config (negative damping): the nodelet must refuse it at load.
admittance:
  control_rate: 100.0
  axes:
    x:   {virtual_mass: 1.5, damping: -3.0, stiffness: 0.0,
          threshold_on: 1.0, threshold_off: 0.6, max_deviation: 5.0, max_speed: 1.0}
    y:   {virtual_mass: 1.5, damping: 3.0, stiffness: 0.0,
          threshold_on: 1.0, threshold_off: 0.6, max_deviation: 5.0, max_speed: 1.0}
    z:   {virtual_mass: 1.5, damping: 3.0, stiffness: 0.0,
          threshold_on: 1.0, threshold_off: 0.6, max_deviation: 5.0, max_speed: 1.0}
    yaw: {virtual_mass: 0.1, damping: 0.4, stiffness: 0.0,
          threshold_on: 0.15, threshold_off: 0.1, max_deviation: 3.0, max_speed: 0.5}
  calibration: {duration: 1.0}
  landing: {force_threshold: 5.0, duration: 0.3}
  collision: {force_threshold: 20.0}
