# Beyond the paper: 1 master + N-1 slaves around a flat disc (generated MJCF, see
# passive_force_control::sim::transportSceneXml). Vehicles are firefly1..N, wires wire1..N.
world:
  transport_n:
    vehicle_count: 4
    payload_radius: 0.8      # m, wires attach on the rim
    payload_mass: 1.2        # kg
    payload_thickness: 0.04  # m
    wire_length: 1.0         # m
    payload_height: 0.02     # m, resting on the floor at t = 0
    vehicle_height: 1.0      # m
  models_directory: ../../sim/models
  firefly_parameters: ../firefly.yaml
  seed: 1
  estimator: {type: vi}
  rotor_speed_noise: 2.0
  mismatch: {mass: 0.0, inertia: 0.0, thrust_constant: 0.0}
