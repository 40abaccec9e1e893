# State of the admittance controller and its FSM (paper V), published with every reference.
# Axis arrays are ordered [x, y, z, yaw]; units m, m, m, rad (rates per second), forces N, N, N,
# N m (world-frame force, torque about z_B).
Header header

uint8 IDLE=0          # landed or disengaged: force ignored, offset frozen
uint8 CALIBRATING=1   # hovering, averaging the wrench offset for T_avg
uint8 ENGAGED=2       # admittance running
uint8 COLLISION=3     # collision detected: safe reference until ~reset
uint8 state
string state_name
string last_transition     # why the FSM is in this state
bool stale_wrench          # no wrench for longer than stale_timeout: reference frozen (hold)

bool[4] axis_enabled       # the axis may move the reference at all
bool[4] axis_active        # the force is above the axis' hysteresis threshold right now
bool[4] axis_limited       # a safety limit (max_deviation, max_speed) acted in the last step
float64[4] offset          # e = reference - desired
float64[4] offset_rate     # e'
float64[4] wrench_offset   # calibrated offset subtracted from the estimate
float64[4] wrench          # estimate - offset (what the FSM sees)
float64[4] admitted_wrench # what the admittance integrated (zero where the gate is closed)

float64 landing_progress      # fraction of T_landing with F_z above F_bar, 0..1
float64 calibration_progress  # fraction of T_avg averaged, 0..1
geometry_msgs/Point safe_position  # valid in COLLISION

# Rejected inputs since start (also on /diagnostics).
uint32 rejected_wrench
uint32 rejected_desired
uint32 rejected_odometry
uint32 stale_events
