# Sensor overlay on config/force_estimator.yaml: a vehicle on motion capture. Only the
# measurement noise of eq. 17 differs: the mocap stand-in's (docs/sim.md: 1 mm, 5 mm/s, 2 mrad,
# 5 mrad/s) instead of the VI one. Paper VI-C flew on motion capture.
force_estimator:
  measurement_std:
    position: 0.001          # m
    velocity: 0.005          # m/s
    attitude: 0.002          # rad
    angular_velocity: 0.005  # rad/s
