# Linear MPC for position and attitude (docs/mpc.md). Read by LinearMpcNodelet with
# ParameterReader; every key is optional (defaults in linear_mpc_parameters.h) but validated.
linear_mpc:
  horizon_steps: 20          # prediction steps
  prediction_dt: 0.1         # s per step
  # Closed-loop roll/pitch response of the autopilot: tau dphi/dt = gain * cmd - phi.
  # Identified from the MuJoCo world: scripts/identify_attitude_model.py (docs/mpc.md).
  # Output-error fit to square-wave commands, mocap, seed 7 (R^2 0.97): the motors' dead time
  # is folded into the time constant.
  attitude:
    roll_time_constant: 0.097
    roll_gain: 1.064
    pitch_time_constant: 0.109
    pitch_gain: 1.074
  # linear_drag: [kx, ky, kz]  # 1/s; default: rotor drag of firefly.yaml linearized at hover
  q_position: [40.0, 40.0, 40.0]
  q_velocity: [15.0, 15.0, 15.0]
  q_attitude: [5.0, 5.0]
  r_input: [20.0, 20.0, 0.05]       # roll_cmd [rad], pitch_cmd [rad], thrust [N]
  r_input_rate: [40.0, 40.0, 0.2]   # change per prediction step
  max_roll_deg: 25.0
  max_pitch_deg: 25.0
  thrust_min_fraction: 0.1   # of the vehicle's maximum thrust (6 k_n n_max^2)
  thrust_max_fraction: 0.9
  yaw_gain: 1.5              # 1/s, yaw_rate = gain * (yaw_ref - yaw)
  max_yaw_rate: 1.0          # rad/s
  disturbance:
    source: observer         # none | observer | external_wrench (ForceEstimator, world force)
    observer_time_constant: 0.5   # s
    max_acceleration: 6.0         # m/s^2 per axis, clamp of the estimate
    external_wrench_timeout: 0.2  # s, older wrench -> the observer takes over
    attitude_bias_time_constant: 1.0  # s, attitude-loop input bias (absorbs a gain error)
    max_attitude_bias: 0.1            # rad
    # observer source, while the admittance is engaged: its force (estimate - calibrated offset,
    # enabled axes) is a known disturbance, the observer estimates only the rest, and the
    # reference is predicted with the admittance's model (docs/control_design.md).
    admittance_known_force: true
  solver: qpoases            # qpoases | proxqp (bench_mpc measures both)
  warm_start: true
  max_solver_iterations: 200
  # Nodelet: safety and I/O.
  odometry_timeout: 0.05     # s, older odometry never reaches the motors
  # The vehicle's flight volume (every scenario): references reach 0.6 m below the floor, so
  # that a landing can be commanded as a descent below the ground beyond the slave's z
  # max_deviation (0.5 m): the MPC then presses the vehicle onto the floor and the ground
  # reaction exceeds the FSM's F_bar (docs/scenarios.md).
  flight_volume_min: [-20.0, -20.0, -0.6]
  flight_volume_max: [20.0, 20.0, 10.0]
  failsafe_hover_time: 2.0          # s at hover thrust without odometry, then descend
  failsafe_descent_thrust_fraction: 0.95   # of hover thrust while descending
  failsafe_rate: 50.0               # Hz, command rate while odometry is missing
