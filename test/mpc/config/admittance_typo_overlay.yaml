# An admittance role overlay with a typo, given to the MPC (~admittance_config_files).
admittance:
  axes:
    x: {virtual_mas: 2.0}
