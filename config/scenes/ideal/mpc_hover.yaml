# The ideal twin of ../mpc_hover.yaml: the flight code's model exactly, white-noise stand-ins, the
# autopilot on true attitude, stiff wires. For comparisons and tests of the ideal world only.
# sim_hover (linear MPC closed loop, launch/sim_hover.launch): one Firefly takes off from the
# floor, hovers at 1.6 m, flies a 1 m step in x and is pulled sideways with 2 N.
# The hover_wire scene's wire goes to a position-scripted hand, so through it the world can
# prescribe a position but not a force; the 2 N pull is therefore the world's force actor
# (kind: wind, no gusts) on the vehicle, and the wire is lengthened to stay slack.
# The scenario driver (scripts/scenario_hover.py) reads the pull window from this file and
# plans its whole reference from t = 0 (the first cycle; the period only lets a longer run
# repeat the pull).
world:
  scene: ../../../sim/models/hover_wire.xml
  firefly_parameters: ../../firefly.yaml
  seed: 1
  vehicles:
    - name: firefly1
      airborne: false                 # on the floor, rotors at rest
      initial_position: [0.0, 0.0, 0.05]
  estimator:
    type: mocap                       # sim_hover.launch estimator:=mocap|vi overrides
  rotor_speed_noise: 2.0
  mismatch: {mass: 0.0, inertia: 0.0, thrust_constant: 0.0}
  wires:
    - {name: wire, length: 4.0}
  actors:
    - kind: wind
      target: firefly1
      gust_noise: 0.0
      profile:
        times:  [0.0, 20.0, 20.5, 30.0, 30.5]
        values: [[0, 0, 0], [0, 0, 0], [0, 2.0, 0], [0, 2.0, 0], [0, 0, 0]]
        period: 40.0   # repeats, so the driver can start its scenario at any cycle
