# State of the ForceEstimator after each fused odometry message, and what it refused so far.
Header header

uint8 UNINITIALIZED=0       # no odometry with rotor speeds yet
uint8 VALID=1               # rotor speeds fresh, force/torque std below the validity limits
uint8 CONVERGING=2          # after start or a gap reset: covariance still above the limits
uint8 STALE_ROTOR_SPEEDS=3  # rotor speeds older than rotor_speed_timeout: covariance inflated
uint8 validity
bool valid

float64 force_std_max       # N, largest standard deviation of F_ext over x, y, z
float64 torque_std          # N m

uint64 odometry_accepted
uint64 odometry_rejected    # NaN/Inf, non-unit quaternion, stamp not increasing
uint64 rotor_speeds_accepted
uint64 rotor_speeds_rejected  # NaN/Inf, wrong size, out of range, stamp not increasing
uint64 clock_resets         # stamps jumped back > clock_reset_threshold: restarted
uint64 gap_resets
uint64 stale_rotor_steps
uint64 cholesky_failures
