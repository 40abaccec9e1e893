# An impossible estimator configuration: the nodelet must refuse it and name the key.
force_estimator:
  unscented:
    alpha: 1.0
  process_noise_density:
    force: -0.5
