# The reproducibility sweep: the transport and the leash over 20 seeds x 3 mismatch settings.
#   make sweep GRID=config/sweeps/transport_leash.yaml
# mismatch maps to each scenario's `mismatch` launch arg (world.launch): one fraction f, the true
# vehicle's mass and inertia *(1+f), its thrust constant *(1-f). -0.05 is the lucky sign (lighter,
# stronger rotors), 0.05 about the scenes' default (+4.5 % mass, -4 % thrust constant), 0.10
# twice that; rotor drag, motor time constant and the other imperfections stay the scene's.
# Success: the bounds each scenario's rostest asserts. Check:
#   scripts/sweep plan config/sweeps/transport_leash.yaml -o DIR
scenarios: [transport, leash]
seeds: {first: 1, count: 20}
axes:
  mismatch: [-0.05, 0.05, 0.10]
timeout: 1800
jobs: 2
success:
  transport: {completed: {at_least: 1}, altitude_loss_prediction_error_m: {at_most: 0.05}}
  leash: {follow_rms_m: {at_most: 0.15}, displacement_error_m: {at_most: 0.2},
          drift_after_release_m: {at_most: 0.05}}
metrics: [payload_goal_error_m, altitude_loss_relative_error, follow_rms_m, drift_after_release_m]
