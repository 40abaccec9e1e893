# Impact-detection tuning (a study overlay, not the vehicle configuration), after config/estimator/mocap.yaml, used only by
# launch/sim_wall_collision.launch estimator_tuning:=mocap_impact (default none): the paper's
# VI-C vehicle flew on motion capture to detect a wall collision fast. With mocap's 4x lower
# velocity noise the force random walk can be 40x faster than the common tuning (0.5 N^2/s) at a
# hover noise of 0.24 N (std per axis): the estimate of a 1.2 m/s wall impact crosses the FSM's
# 13 N threshold on the second odometry sample with contact (docs/scenarios.md, "Detection
# latency": 0.5 -> 52 ms, 5 and 10 -> 32 ms, 15 -> 22 ms at 13.4 N, 20 -> 22 ms at 14.6 N).
# Not the common mocap tuning: with it a 0.5 m/s landing touchdown reads 22.7 N and trips the
# same collision threshold (sim_landing, measured). The validity bound follows the wider
# steady-state std (0.58 N at 20 N^2/s; the base bound of 0.5 N would withhold the wrench).
force_estimator:
  process_noise_density:
    force: 20.0              # N^2/s
  valid_force_std: 1.0       # N
