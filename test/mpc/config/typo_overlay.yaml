# An overlay on config/linear_mpc.yaml with a typo: refused, the error names the key.
linear_mpc:
  horizon_stepz: 10
