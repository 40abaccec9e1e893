# Held-out check of the one vehicle configuration: the hover, the force accuracy, the wall and
# the landing on seeds that no test or other sweep uses, with both estimate sources, in each
# scenario's default (imperfect) scene.
#   scripts/sweep run config/sweeps/held_out.yaml -o DIR
# Success: the bounds each scenario's rostest asserts. The hover uses the VI rostest's bounds
# (on the estimate, RMS debiased) for both sources: the mocap rostest's bounds are on the truth.
scenarios: [hover, force_accuracy, wall_collision, landing]
seeds: [41, 42, 43]
axes:
  estimate_source: [vi, mocap]
timeout: 1800
jobs: 2
success:
  hover: {estimator_impacts: {at_most: 0}, hover_pos_rms_debiased_m: {at_most: 0.05}, step_settle_est_s: {at_most: 3.0},
          step_overshoot_est_frac: {at_most: 0.10}, pull_steady_error_est_m: {at_most: 0.02}}
  force_accuracy: {estimator_impacts: {at_most: 0}, rms_fx_N: {at_most: 0.43}, rms_fy_N: {at_most: 0.49},
                   rms_fz_N: {at_most: 0.57}, estimate_coverage: {at_least: 0.95},
                   calibrated_before_analysis: {at_least: 1}}
  wall_collision: {detection_latency_stamp_s: {at_most: 0.05}, detection_latency_s: {at_most: 0.030},
                   settle_error_m: {at_most: 0.1}, estimator_impacts: {at_least: 1},
                   safe_retreat_m: {at_least: 0.3}, second_impact: {at_most: 0},
                   collision_held: {at_least: 1}}
  landing: {stayed_idle: {at_least: 1}, estimator_impacts: {at_most: 0}, max_climb_after_disengage_m: {at_most: 0.05},
            max_truth_gap_s: {at_most: 0.05}}
metrics: [hover_pos_rms_debiased_m, step_settle_est_s, pull_steady_error_est_m, rms_fx_N,
          rms_fy_N, rms_fz_N, detection_latency_s, peak_force_N, disengage_delay_s]
