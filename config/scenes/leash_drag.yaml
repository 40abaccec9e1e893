# The default scene, in the imperfect world (docs/sim.md, "The imperfect world"): model
# mismatch, a realistic state-estimate stand-in, the autopilot on its own IMU, hardware-like
# rotor readings, battery sag, nylon wires (and a person's arm where a hand acts). The ideal
# twin, for comparison: world_config:=$(find passive_force_control)/config/scenes/ideal/leash_drag.yaml
# Drone on a leash, the drag (paper VI-D), for launch/sim_leash.launch. The world's
# leash model (sim/models/leash_person.xml: a 1 m string from the vehicle's bottom to a mocap "hand").
# The vehicle hovers at (0, 0, 1.6); the hand holds the string nearly taut (0.93 m horizontal,
# 0.35 m below the vehicle's bottom) along the drag direction, then at t = 12 s walks 2 m along
# x and 1 m along y (2.236 m straight, cosine speed profile, mean 0.6 m/s, peak
# 0.94 m/s) until t = 15.73 s, stops, and at t = 18.73 s steps 0.3 m back
# toward the vehicle so that the string goes slack (released at t = 19.73 s).
# scripts/sim_leash.py reads the drag timing and the hand path from this profile (the first and
# last keyframes of the moving part), so a changed profile changes the metrics' windows with it.
# Regenerate with other numbers by editing the keyframes (times strictly increasing, values in m).
world:
  scene: ../../sim/models/leash_person.xml
  firefly_parameters: ../firefly.yaml
  seed: 1
  vehicles:
    - {name: firefly1, airborne: true, initial_position: [0.0, 0.0, 1.6]}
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
  wires:
    - {name: leash, length: 1.0, stiffness: 1963, damping: 3.1}
  actors:
    - kind: hand
      target: hand
      arm: {mass: 0.55, stiffness: 135.0, damping: 6.5}   # a person (van Beek et al. 2015)
      profile:
        times:  [0.000, 12.000, 12.098, 12.196, 12.294, 12.392, 12.490, 12.588, 12.687, 12.785, 12.883, 12.981, 13.079, 13.177, 13.275, 13.373, 13.471, 13.569, 13.667, 13.765, 13.863, 13.961, 14.060, 14.158, 14.256, 14.354, 14.452, 14.550, 14.648, 14.746, 14.844, 14.942, 15.040, 15.138, 15.236, 15.334, 15.433, 15.531, 15.629, 15.727, 18.727, 19.727]
        values: [[0.8318, 0.4159, 1.20],
                 [0.8318, 0.4159, 1.20],
                 [0.8352, 0.4176, 1.20],
                 [0.8455, 0.4227, 1.20],
                 [0.8624, 0.4312, 1.20],
                 [0.8860, 0.4430, 1.20],
                 [0.9160, 0.4580, 1.20],
                 [0.9523, 0.4762, 1.20],
                 [0.9947, 0.4973, 1.20],
                 [1.0427, 0.5213, 1.20],
                 [1.0961, 0.5480, 1.20],
                 [1.1545, 0.5773, 1.20],
                 [1.2176, 0.6088, 1.20],
                 [1.2849, 0.6424, 1.20],
                 [1.3559, 0.6779, 1.20],
                 [1.4301, 0.7151, 1.20],
                 [1.5071, 0.7536, 1.20],
                 [1.5863, 0.7932, 1.20],
                 [1.6672, 0.8336, 1.20],
                 [1.7492, 0.8746, 1.20],
                 [1.8318, 0.9159, 1.20],
                 [1.9144, 0.9572, 1.20],
                 [1.9964, 0.9982, 1.20],
                 [2.0773, 1.0387, 1.20],
                 [2.1565, 1.0783, 1.20],
                 [2.2335, 1.1168, 1.20],
                 [2.3078, 1.1539, 1.20],
                 [2.3788, 1.1894, 1.20],
                 [2.4460, 1.2230, 1.20],
                 [2.5091, 1.2545, 1.20],
                 [2.5675, 1.2838, 1.20],
                 [2.6210, 1.3105, 1.20],
                 [2.6690, 1.3345, 1.20],
                 [2.7113, 1.3556, 1.20],
                 [2.7476, 1.3738, 1.20],
                 [2.7776, 1.3888, 1.20],
                 [2.8012, 1.4006, 1.20],
                 [2.8182, 1.4091, 1.20],
                 [2.8284, 1.4142, 1.20],
                 [2.8318, 1.4159, 1.20],
                 [2.8318, 1.4159, 1.20],
                 [2.5635, 1.2817, 1.20]]
