# Force-sensor experiment (paper VI-B, Fig. 5, Table I) for launch/sim_force_accuracy.launch, in
# the imperfect world (docs/sim.md, "The imperfect world"): model mismatch, a realistic VI
# stand-in, the autopilot on its own IMU, hardware-like rotor readings, battery sag, a nylon wire
# and a person's arm. One Firefly hovers at 1.6 m; an OptoForce OMD-20-FE-200N-like sensor at its
# bottom holds a 1.3 m nylon wire that a person pulls: down (z), then at ~45 deg off vertical in x
# and in y (paper Fig. 5: several newtons on each axis). Relative paths: against this file.
world:
  scene: ../../sim/models/hover_wire_person.xml
  firefly_parameters: ../firefly.yaml
  seed: 1
  vehicles:
    - name: firefly1
      airborne: true          # rotors at hover speed at t = 0
  # --- imperfections (docs/sim.md): heavier, weaker rotors; no scene is the lucky case ---
  mismatch: {mass: 0.045, inertia: 0.05, thrust_constant: -0.04, rotor_drag: 0.10,
             motor_time_constant: -0.2}
  estimator: {type: vi, preset: realistic}
  imu: {enabled: true, gyro_initial_bias: 0.002}   # ADIS16448 noise densities (defaults)
  rotor_speed_noise: 2.0            # rad/s
  rotor_speed_quantization: 4.0     # rad/s
  rotor_speed_rate: 50.0            # Hz
  battery_sag: 0.03                 # thrust lost per 10 min
  force_sensor: {rate: 100.0, filter_cutoff: 15.0}   # OMD-20-FE-200N as the ROS drivers run it
  wires:
    - {name: wire, length: 1.3, stiffness: 1510, damping: 2.4}
  actors:
    # The vehicle's bottom is at ~1.55 m: the wire is taut 1.3 m from it. The hand's path is
    # slack (>= 5 cm) until 6 s while the estimator calibrates its hover offset, pulls down to
    # 8 cm past taut (6-12 s), goes slack (10 cm), moves out to 45 deg in x and pulls 6 cm past
    # taut along the wire (16-22 s), goes round to y on a slack arc and pulls there (26.5-32.5 s),
    # then returns under the vehicle. The person's arm (spring-damper) gives way by tension / K,
    # and the MPC's offset-free observer pulls the vehicle back over seconds: the tension rises
    # during each hold, to several newtons.
    - kind: hand
      target: hand
      arm: {mass: 0.55, stiffness: 135.0, damping: 6.5}   # a person (van Beek et al. 2015)
      profile:
        times:  [0.0, 6.0, 8.0, 12.0, 13.5, 16.0, 18.0, 22.0, 23.5, 25.0, 26.5, 28.5, 32.5,
                 34.0, 36.5]
        values: [[0, 0, 0.30], [0, 0, 0.30], [0, 0, 0.17], [0, 0, 0.17], [0, 0, 0.35],
                 [0.75, 0, 0.62], [1.00, 0, 0.58], [1.00, 0, 0.58], [0.75, 0, 0.62],
                 [0.53, 0.53, 0.62], [0, 0.75, 0.62], [0, 1.00, 0.58], [0, 1.00, 0.58],
                 [0, 0.75, 0.62], [0, 0, 0.35]]
