# The ideal twin of ../landing_pad.yaml: the flight code's model exactly, white-noise stand-ins, the
# autopilot on true attitude, stiff wires. For comparisons and tests of the ideal world only.
# Landing (paper V-D) for launch/sim_landing.launch: one Firefly airborne 1 m above an open
# floor (the wall scene's model: the wall is 1.94 m away and plays no part), mocap stand-in.
world:
  scene: ../../../sim/models/wall.xml
  firefly_parameters: ../../firefly.yaml
  seed: 1
  vehicles:
    - {name: firefly1, airborne: true, initial_position: [0.0, 0.0, 1.0]}
  estimator: {type: mocap}    # sim_landing.launch estimator:=vi overrides
  rotor_speed_noise: 2.0
