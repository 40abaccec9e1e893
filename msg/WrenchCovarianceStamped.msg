# Covariance of the estimated external wrench of the ForceEstimator, row-major 4x4 over
# [F_x, F_y, F_z (world frame, N), tau_z (about z_B, N m)]. header.frame_id is the world frame.
Header header
float64[16] covariance
