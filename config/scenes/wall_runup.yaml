# The default scene, in the imperfect world (docs/sim.md, "The imperfect world"): model
# mismatch, a realistic state-estimate stand-in, the autopilot on its own IMU, hardware-like
# rotor readings, battery sag, nylon wires (and a person's arm where a hand acts). The ideal
# twin, for comparison: world_config:=$(find passive_force_control)/config/scenes/ideal/wall_runup.yaml
# Wall collision (paper VI-C) for launch/sim_wall_collision.launch: the wall.yaml scene with the
# vehicle starting 1 m further from the wall (y = +1.0, 1 m up), so that the MPC has reached the
# approach speed (1.2 m/s) well before the contact at y = -1.94 + 0.33 (prop-guard radius).
world:
  scene: ../../sim/models/wall.xml
  firefly_parameters: ../firefly.yaml
  seed: 1
  vehicles:
    - {name: firefly1, airborne: true, initial_position: [0.0, 1.0, 1.0]}
  # --- imperfections (docs/sim.md) ---
  mismatch: {mass: 0.045, inertia: 0.05, thrust_constant: -0.04, rotor_drag: 0.10,
             motor_time_constant: -0.2}
  estimator: {type: mocap, preset: realistic}
  imu: {enabled: true, gyro_initial_bias: 0.002}   # ADIS16448 noise densities (defaults)
  rotor_speed_noise: 2.0            # rad/s
  rotor_speed_quantization: 4.0     # rad/s
  rotor_speed_rate: 50.0            # Hz
  battery_sag: 0.03                 # thrust lost per 10 min
  force_sensor: {rate: 100.0, filter_cutoff: 15.0}   # OMD-20-FE-200N as the ROS drivers run it
