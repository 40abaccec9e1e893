# sim_wall_collision (paper VI-C, Fig. 6-7): driver parameters (launch args override some).
start_position: [0.0, 1.0, 1.0]   # m, desired pose while the FSM calibrates (the scene's start)
approach_speed: 1.2               # m/s toward the wall (-y)
approach_acceleration_time: 0.8   # s, smooth (cosine) speed-up from rest
approach_target_y: -3.0           # m, where the desired trajectory would end (behind the wall)
contact_force_threshold: 0.5      # N, |F_true| above this is contact (truth has no noise)
contact_gap: 0.2                  # s without contact that separates two impacts
observe_after_detection: 6.0      # s of flight to the safe position after the detection
settle_window: 1.0                # s, the settled position is the mean over the last window
experiment_start: 5.0             # s (sim), planned: the FSM calibrates (2 s) and engages before
