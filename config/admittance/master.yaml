# Role overlay on config/admittance.yaml: the transport MASTER (paper V): every axis disabled,
# so the reference is the desired trajectory and the master flies it as if alone. The same FSM
# runs: landing detection and collision safety stay active.
admittance:
  axes:
    x: {enabled: false}
    y: {enabled: false}
    z: {enabled: false}
    yaw: {enabled: false}
