# The fault matrix (docs/faults.md): each fault on the hover and the transport, one seed.
#   make faults          (= scripts/sweep run config/sweeps/faults.yaml -o out/sweep/faults)
# writes out/sweep/faults/fault_matrix.md (the table in the README). Faults start in a steady
# phase: the hover at 7 s (hover window 6-10 s, the step at 12 s), the transport at 10.5 s (the
# lift hold of config/scenarios/transport_faults.yaml, 8.96-16.96 s). Vehicle faults hit the
# hover's only vehicle and the transport's slave (firefly2); wire_break and wire_snag the slave's
# wire. wind is permanent from its start (a constant 2 m/s along +x: the launch line's direction).
# stack_restart kills the target's nodelet manager at the start (respawned by roslaunch; the
# world withholds its states for 1 s, then waits for the new stack: docs/faults.md) with SIGINT (a
# clean stop); stack_crash with SIGKILL (a crash: the first flight log is recovered by reindexing).
# world_restart stops the world at the start with a checkpoint; the world nodelet is reloaded
# from it after 2 s of wall time (nothing changes in sim time).
scenarios: [hover, transport]
seeds: [1]
timeout: 900
jobs: 1
cases:
  none:
    scenario_config: {transport: "{package}/config/scenarios/transport_faults.yaml"}
  odometry_dropout_1s:
    scenario_config: {transport: "{package}/config/scenarios/transport_faults.yaml"}
    fault: odometry_dropout
    fault_start: {hover: 7.0, transport: 10.5}
    fault_duration: 1.0
    fault_target: {hover: firefly1, transport: firefly2}
  odometry_dropout_100ms:
    scenario_config: {transport: "{package}/config/scenarios/transport_faults.yaml"}
    fault: odometry_dropout
    fault_start: {hover: 7.0, transport: 10.5}
    fault_duration: 0.1
    fault_target: {hover: firefly1, transport: firefly2}
  odometry_dropout_permanent:
    scenario_config: {transport: "{package}/config/scenarios/transport_faults.yaml"}
    fault: odometry_dropout
    fault_start: {hover: 7.0, transport: 10.5}
    fault_duration: 0.0
    fault_target: {hover: firefly1, transport: firefly2}
  lcm_loss_10pct:
    scenario_config: {transport: "{package}/config/scenarios/transport_faults.yaml"}
    fault: lcm_loss
    fault_start: {hover: 7.0, transport: 10.5}
    fault_duration: 2.0
    fault_magnitude: 0.1
    fault_target: {hover: firefly1, transport: firefly2}
  lcm_loss_50pct:
    scenario_config: {transport: "{package}/config/scenarios/transport_faults.yaml"}
    fault: lcm_loss
    fault_start: {hover: 7.0, transport: 10.5}
    fault_duration: 2.0
    fault_magnitude: 0.5
    fault_target: {hover: firefly1, transport: firefly2}
  lcm_delay_50ms:
    scenario_config: {transport: "{package}/config/scenarios/transport_faults.yaml"}
    fault: lcm_delay
    fault_start: {hover: 7.0, transport: 10.5}
    fault_duration: 1.0
    fault_magnitude: 0.05
    fault_target: {hover: firefly1, transport: firefly2}
  lcm_delay_100ms:
    scenario_config: {transport: "{package}/config/scenarios/transport_faults.yaml"}
    fault: lcm_delay
    fault_start: {hover: 7.0, transport: 10.5}
    fault_duration: 1.0
    fault_magnitude: 0.1
    fault_target: {hover: firefly1, transport: firefly2}
  rotor_80pct:
    scenario_config: {transport: "{package}/config/scenarios/transport_faults.yaml"}
    fault: rotor_efficiency
    fault_start: {hover: 7.0, transport: 10.5}
    fault_magnitude: 0.8
    fault_target: {hover: firefly1, transport: firefly2}
  rotor_60pct:
    scenario_config: {transport: "{package}/config/scenarios/transport_faults.yaml"}
    fault: rotor_efficiency
    fault_start: {hover: 7.0, transport: 10.5}
    fault_magnitude: 0.6
    fault_target: {hover: firefly1, transport: firefly2}
  rotor_failure:
    scenario_config: {transport: "{package}/config/scenarios/transport_faults.yaml"}
    fault: rotor_failure
    fault_start: {hover: 7.0, transport: 10.5}
    fault_target: {hover: firefly1, transport: firefly2}
  gust_3N_1s:
    scenario_config: {transport: "{package}/config/scenarios/transport_faults.yaml"}
    fault: gust
    fault_start: {hover: 7.0, transport: 10.5}
    fault_duration: 1.0
    fault_magnitude: 3.0
    fault_target: {hover: firefly1, transport: firefly2}
  odometry_jump_0.3m:
    scenario_config: {transport: "{package}/config/scenarios/transport_faults.yaml"}
    fault: odometry_jump
    fault_start: {hover: 7.0, transport: 10.5}
    fault_magnitude: 0.3
    fault_target: {hover: firefly1, transport: firefly2}
  wire_break:
    only: [transport]
    scenario_config: {transport: "{package}/config/scenarios/transport_faults.yaml"}
    fault: wire_break
    fault_start: {transport: 10.5}
    fault_target: {transport: wire2}
  wind_2ms:
    scenario_config: {transport: "{package}/config/scenarios/transport_faults.yaml"}
    fault: wind
    fault_start: {hover: 7.0, transport: 10.5}
    fault_magnitude: 2.0
    fault_target: {hover: firefly1, transport: firefly2}
  wire_snag_0.5s:
    only: [transport]
    scenario_config: {transport: "{package}/config/scenarios/transport_faults.yaml"}
    fault: wire_snag
    fault_start: {transport: 10.5}
    fault_duration: 0.5
    fault_target: {transport: wire2}
  stack_restart_1s:
    scenario_config: {transport: "{package}/config/scenarios/transport_faults.yaml"}
    fault: stack_restart
    fault_start: {hover: 7.0, transport: 10.5}
    fault_duration: 1.0
    fault_target: {hover: firefly1, transport: firefly2}
  stack_crash_1s:
    scenario_config: {transport: "{package}/config/scenarios/transport_faults.yaml"}
    fault: stack_restart
    fault_start: {hover: 7.0, transport: 10.5}
    fault_duration: 1.0
    fault_target: {hover: firefly1, transport: firefly2}
    stack_restart_signal: KILL
  world_restart_2s:
    scenario_config: {transport: "{package}/config/scenarios/transport_faults.yaml"}
    fault: world_restart
    fault_start: {hover: 7.0, transport: 10.5}
    fault_duration: 2.0
