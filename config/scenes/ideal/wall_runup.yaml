# The ideal twin of ../wall_runup.yaml: the flight code's model exactly, white-noise stand-ins, the
# autopilot on true attitude, stiff wires. For comparisons and tests of the ideal world only.
# Wall collision (paper VI-C) for launch/sim_wall_collision.launch: the wall.yaml scene with the
# vehicle starting 1 m further from the wall (y = +1.0, 1 m up), so that the MPC has reached the
# approach speed (1.2 m/s) well before the contact at y = -1.94 + 0.33 (prop-guard radius).
world:
  scene: ../../../sim/models/wall.xml
  firefly_parameters: ../../firefly.yaml
  seed: 1
  vehicles:
    - {name: firefly1, airborne: true, initial_position: [0.0, 1.0, 1.0]}
  estimator: {type: mocap}
  rotor_speed_noise: 2.0
