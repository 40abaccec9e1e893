# USQUE UKF external force and torque estimator (paper IV, docs/estimation.md).
# Units SI; attitude in rad. The authors did not publish their Q/R values: these are derived
# from the sensor noise of the stand-ins and the Firefly's physics (see docs/estimation.md).
force_estimator:
  unscented:          # scaled unscented transform, lambda = alpha^2 (n + kappa) - n, n = 16
    alpha: 1.0        # (0, 1]; 1 keeps every weight >= 0
    beta: 2.0         # >= 0; 2 is optimal for Gaussian priors
    kappa: 0.0        # n + kappa > 0
  mrp_a: 1.0          # a of eq. 21-22, in [0, 1]; f = 2(a + 1)
  force_model: random_walk   # random_walk (eq. 12) or exponential_decay (eq. 13)
  decay_time_constant: 5.0   # tau_bar of eq. 13 [s], must exceed max_gap
  process_noise_density:     # continuous-time densities (variance per second): Q_k = diag(q) dt
    position: 1.0e-6         # m^2/s
    velocity: 1.0e-4         # (m/s)^2/s: thrust noise of 1 % rotor speed, (0.08 m/s^2)^2 * 10 ms
    attitude: 1.0e-5         # rad^2/s
    angular_velocity: 1.0e-3 # (rad/s)^2/s: roll/pitch torque noise, (0.38 rad/s^2)^2 * 10 ms
    force: 0.5               # N^2/s: random walk of F_ext; bandwidth vs. noise (docs)
    torque: 0.005            # (N m)^2/s: same role for tau_ext
  measurement_std:           # eq. 17
    position: 0.01           # m
    velocity: 0.02           # m/s
    attitude: 0.0087         # rad (0.5 deg)
    angular_velocity: 0.01   # rad/s
  initial_std:               # P_0; also applied after a gap reset
    position: 0.05
    velocity: 0.2
    attitude: 0.05
    angular_velocity: 0.05
    force: 5.0
    torque: 0.5
  max_gap: 0.1                    # s: a longer odometry gap restarts from the measurement
  clock_reset_threshold: 1.0      # s: a stamp this far backwards is a clock restart (filter reset)
  rotor_speed_timeout: 0.05       # s: older rotor speeds mark the estimate invalid
  quaternion_norm_tolerance: 1.0e-3
  max_rotor_speed_factor: 1.5     # rotor speeds above 1.5 n_max are rejected
  valid_force_std: 0.5            # N: valid only when every force std is below this
  valid_torque_std: 0.05          # N m
  stale_force_std: 10.0           # N: covariance floor while rotor speeds are stale
  stale_torque_std: 1.0           # N m
  impact:                         # docs/estimation.md, "Impacts"
    gate: 100.0                   # squared Mahalanobis distance (2 dof) of the horizontal velocity innovation; 0: off
    force_std: 50.0               # N: the force step an impact may bring in one interval

# Hover offset calibration (paper V-C's offset removal, HoverOffsetCalibration): model mismatch
# (mass, thrust constant, attitude bias) is a constant wrench in hover. The admittance FSM removes
# it while it runs; a vehicle flying without the admittance (vehicle.launch with_admittance:=false,
# e.g. the force-sensor experiment) has the estimator do it: once hovering steadily for
# hover_time, the mean estimate over duration (T_avg, as the FSM's) is subtracted from then on.
offset_calibration:
  enabled: false           # vehicle.launch: true exactly when no admittance FSM runs
  hover_speed: 0.15        # m/s, as the FSM's calibration
  hover_rate: 1.0          # rad/s, |omega|: excludes manoeuvres, not gyro noise (VI: p99 0.38 rad/s in hover)
  max_offset_force: 3.0    # N: a larger |F| is a load or a contact (a 5 % mass error is ~0.8 N)
  max_offset_torque: 0.3   # N m
  hover_time: 1.0          # s
  duration: 2.0            # T_avg, s

# ROS wrapper (ForceEstimator nodelet); private ROS params of the same name override.
publishing:
  diagnostics_period: 1.0         # s
  expected_odometry_rate: 100.0   # Hz, for the diagnostics frequency check
  publish_invalid_wrench: false   # false: external_wrench only while the estimate is valid
