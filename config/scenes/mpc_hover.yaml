# The default scene, in the imperfect world (docs/sim.md, "The imperfect world"): model
# mismatch, a realistic state-estimate stand-in, the autopilot on its own IMU, hardware-like
# rotor readings, battery sag, nylon wires (and a person's arm where a hand acts). The ideal
# twin, for comparison: world_config:=$(find passive_force_control)/config/scenes/ideal/mpc_hover.yaml
# sim_hover (linear MPC closed loop, launch/sim_hover.launch): one Firefly takes off from the
# floor, hovers at 1.6 m, flies a 1 m step in x and is pulled sideways with 2 N.
# The hover_wire scene's wire goes to a position-scripted hand, so through it the world can
# prescribe a position but not a force; the 2 N pull is therefore the world's force actor
# (kind: wind, no gusts) on the vehicle, and the wire is lengthened to stay slack.
# The scenario driver (scripts/scenario_hover.py) reads the pull window from this file and
# plans its whole reference from t = 0 (the first cycle; the period only lets a longer run
# repeat the pull).
world:
  scene: ../../sim/models/hover_wire.xml
  firefly_parameters: ../firefly.yaml
  seed: 1
  vehicles:
    - name: firefly1
      airborne: false                 # on the floor, rotors at rest
      initial_position: [0.0, 0.0, 0.05]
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
  wires:
    - {name: wire, length: 4.0, stiffness: 491, damping: 0.8}
  actors:
    - kind: wind
      target: firefly1
      gust_noise: 0.0
      profile:
        times:  [0.0, 20.0, 20.5, 30.0, 30.5]
        values: [[0, 0, 0], [0, 0, 0], [0, 2.0, 0], [0, 2.0, 0], [0, 0, 0]]
        period: 40.0   # repeats, so the driver can start its scenario at any cycle
