# Test world of test/world_bridge.test: one Firefly hovering, the hover_wire scene with the wire
# let out to 5 m (slack: no external force) and the hand at rest, mocap estimator.
world:
  scene: ../../sim/models/hover_wire.xml
  firefly_parameters: ../../config/firefly.yaml
  seed: 3
  vehicles:
    - name: firefly1
      airborne: true
  estimator:
    type: mocap
  rotor_speed_noise: 2.0
  wires:
    - {name: wire, length: 5.0}
