# Measured (or commanded) rotor angular speeds of one vehicle.
# Rotor order as in config/firefly.yaml: rotor 0 front-left at 30 deg, counter-clockwise.
Header header
float64[] angular_velocities  # rad/s, magnitude (spin direction is a vehicle parameter)
