# Sensor overlay on config/force_estimator.yaml: a vehicle on visual-inertial odometry. The
# base's measurement noise (eq. 17) is the VI stand-in's (docs/sim.md): nothing differs.
