# The ideal twin of ../transport.yaml: the flight code's model exactly, white-noise stand-ins, the
# autopilot on true attitude, stiff wires. For comparisons and tests of the ideal world only.
# Collaborative transport (paper VI-E): firefly1 (master) and firefly2 (slave) lift a 1.2 m,
# 370 g carton tube on two 1 m wires. VI estimates as in the paper.
world:
  scene: ../../../sim/models/transport.xml
  firefly_parameters: ../../firefly.yaml
  seed: 1
  payload_body: payload
  vehicles:
    - {name: firefly1, airborne: true}
    - {name: firefly2, airborne: true}
  estimator: {type: vi}
  rotor_speed_noise: 2.0
  mismatch: {mass: 0.0, inertia: 0.0, thrust_constant: 0.0}
  body_masses:
    - {name: payload, mass: 0.37}
  wires:
    - {name: wire1, length: 1.0}
    - {name: wire2, length: 1.0}
  actors: []
