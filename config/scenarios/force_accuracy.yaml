# sim_force_accuracy (paper VI-B, Fig. 5, Table I): driver parameters, loaded into the driver's
# private namespace by launch/sim_force_accuracy.launch (launch args override the world, seed,
# estimator and hover position). Times are sim time [s] from the world's start.
hover_position: [0.0, 0.0, 1.6]   # m, the MPC's reference (the scene starts the vehicle there)
hover_yaw: 0.0                    # rad
analysis_start: 2.0               # s from the cycle start: converged; before the first pull (3 s)
end_margin: 3.0                   # s after the hand's last keyframe (wire slack again)
pull_force_threshold: 0.5         # N: |F_true| above this counts as "wire pulling"
truth_average_window: 0.1         # s, centred mean of the period-mean truth: a wire snapping taut swings it at ~10 Hz, beyond the estimator's ~0.2 s force bandwidth (and a force sensor's)
