# Role overlay on config/admittance.yaml: the transport SLAVE (paper VI-E). The base's axes are
# the slave's (k_x = k_y = 0, k_z = 10 N/m): nothing differs.
