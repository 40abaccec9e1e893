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
  models_directory: ../../sim/models
  firefly_parameters: ../firefly.yaml
  seed: 1
  # --- imperfections, as in the two-vehicle transport (docs/sim.md); every vehicle alike ---
  mismatch: {mass: 0.045, inertia: 0.05, thrust_constant: -0.04, rotor_drag: 0.10,
             motor_time_constant: -0.2}
  estimator: {type: vi, preset: realistic}
  imu: {enabled: true, gyro_initial_bias: 0.002}   # ADIS16448 noise densities (defaults)
  rotor_speed_noise: 2.0            # rad/s
  rotor_speed_quantization: 4.0     # rad/s
  rotor_speed_rate: 50.0            # Hz
  battery_sag: 0.03                 # thrust lost per 10 min
# Nylon wires (docs/sim.md, "Nylon wires"): the launcher turns this into each generated wire's
# tension-only spring, k = EA / L0 and c = loss_factor k / (2 pi frequency), so another
# wire_length keeps the material (1 m: 1963 N/m, 3.1 N s/m, as the two-vehicle transport's).
wire_material: {axial_stiffness: 1963.0, loss_factor: 0.05, frequency: 5.0}
