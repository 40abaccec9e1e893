# Role overlay on config/admittance.yaml: drone on a leash (paper VI-D): full compliance on every
# axis (k = 0), the vehicle goes where the string pulls it. Damping sets the walking pace: the
# reference moves at F / c. The horizontal force is gated as a vector (the base's), and z needs
# 2 N: the string's downward component at walking pace stays below it, the altitude holds.
admittance:
  max_translational_speed: 1.2   # m/s, norm of the x, y, z reference rate (walking pace)
  axes:
    x:   {virtual_mass: 1.5, damping: 3.0, threshold_on: 1.0, threshold_off: 0.6, max_speed: 2.0}
    y:   {virtual_mass: 1.5, damping: 3.0, threshold_on: 1.0, threshold_off: 0.6, max_speed: 2.0}
    z:   {damping: 10.0, stiffness: 0.0, threshold_on: 2.0, threshold_off: 1.2}
