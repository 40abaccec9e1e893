# The ideal twin of config/scenes/transport_n.yaml (no imperfections: the flight code's model
# is the truth, white-noise VI, MuJoCo's wire limits). test/sim_transport_n.test flies it.
# The N-vehicle transport (launch/sim_transport_n.launch): 1 master + N-1 slaves carry
# a 2 m square plate of 1.5 kg (beyond twice a Firefly's rated 0.6 kg payload) on 1 m wires at
# its corners (N = 4; other N: evenly around its edge). Generated MJCF, see
# passive_force_control::sim::transportSceneXml and docs/sim.md. Vehicles are firefly1..N,
# wires wire1..N; the launcher (scripts/run_transport_n.py) sets vehicle_count and payload_mass.
world:
  transport_n:
    vehicle_count: 4
    shape: plate             # plate (payload_size) or disc (payload_radius)
    payload_size: [2.0, 2.0] # m, x and y
    payload_mass: 1.5        # kg
    payload_thickness: 0.02  # m
    wire_length: 1.0         # m
    vehicle_offset: 0.0      # m, each vehicle starts right above its attachment
    payload_height: 0.01     # m, resting on the floor at t = 0
    vehicle_height: 1.0      # m
    min_thrust_margin: 0.3   # of the vehicles' total maximum thrust, free in a shared hover
  models_directory: ../../../sim/models
  firefly_parameters: ../../firefly.yaml
  seed: 1
  estimator: {type: vi}
  rotor_speed_noise: 2.0
  mismatch: {mass: 0.0, inertia: 0.0, thrust_constant: 0.0}
