# What the LinearMpc needs of the admittance each step (docs/control_design.md): fixed size, so
# building it costs no string or vector allocation. Published on `coupling` beside `reference`,
# only while someone subscribes (the MPC with disturbance.admittance_known_force).
Header header
bool engaged               # FSM ENGAGED: the admittance reference is compliant
bool[3] axis_enabled       # x, y, z may move the reference
float64[3] force_offset    # calibrated wrench offset subtracted from the estimate [N, world]
float64[3] offset          # e = reference - desired [m]
float64[3] offset_rate     # e' [m/s]
float64[3] admitted_force  # what the admittance integrated (zero where the gate is closed) [N]
