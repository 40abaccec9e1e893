# The default scene, in the imperfect world (docs/sim.md, "The imperfect world"): model
# mismatch, a realistic state-estimate stand-in, the autopilot on its own IMU, hardware-like
# rotor readings, battery sag, nylon wires (and a person's arm where a hand acts). The ideal
# twin, for comparison: world_config:=$(find passive_force_control)/config/scenes/ideal/transport.yaml
# Collaborative transport (paper VI-E): firefly1 (master) and firefly2 (slave) lift a 1.2 m,
# 370 g carton tube on two 1 m wires. VI estimates as in the paper.
world:
  scene: ../../sim/models/transport.xml
  firefly_parameters: ../firefly.yaml
  seed: 1
  payload_body: payload
  vehicles:
    - {name: firefly1, airborne: true}
    - {name: firefly2, airborne: true}
  # --- imperfections (docs/sim.md) ---
  mismatch: {mass: 0.045, inertia: 0.05, thrust_constant: -0.04, rotor_drag: 0.10,
             motor_time_constant: -0.2}
  estimator: {type: vi, preset: realistic}
  imu: {enabled: true, gyro_initial_bias: 0.002}   # ADIS16448 noise densities (defaults)
  rotor_speed_noise: 2.0            # rad/s
  rotor_speed_quantization: 4.0     # rad/s
  rotor_speed_rate: 50.0            # Hz
  battery_sag: 0.03                 # thrust lost per 10 min
  force_sensor: {rate: 100.0, filter_cutoff: 15.0}   # OMD-20-FE-200N as the ROS drivers run it
  body_masses:
    - {name: payload, mass: 0.37}
  wires:
    - {name: wire1, length: 1.0, stiffness: 1963, damping: 3.1}
    - {name: wire2, length: 1.0, stiffness: 1963, damping: 3.1}
  actors: []
