# Command to the autopilot's attitude loop (as the AscTec Firefly's serial interface takes it).
Header header
float64 roll      # rad, ZYX Euler roll of the body in the world frame
float64 pitch     # rad, ZYX Euler pitch
float64 yaw_rate  # rad/s, about z_B
float64 thrust    # N, total collective thrust along z_B
