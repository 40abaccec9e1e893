# sim_force_accuracy (paper VI-B, Fig. 5, Table I): driver parameters, loaded into the driver's
# private namespace by launch/sim_force_accuracy.launch. Times are sim time [s] from t = 0.
hover_position: [0.0, 0.0, 1.6]   # m, the MPC's reference (the scene starts the vehicle there)
hover_yaw: 0.0                    # rad
analysis_start: 5.0               # s: the estimator's hover offset is calibrated (~3.5 s); before the first pull (6 s)
end_margin: 3.0                   # s after the hand's last keyframe (wire slack again)
