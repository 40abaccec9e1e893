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
uint64 impacts              # horizontal velocity innovations above the impact gate (docs/estimation.md)

# Hover offset calibration (offset_calibration in force_estimator.yaml; on only for a vehicle
# flying without the admittance FSM, which otherwise removes the offset itself).
uint8 CALIBRATION_OFF=0
uint8 CALIBRATION_WAITING=1    # waiting for a steady hover
uint8 CALIBRATION_AVERAGING=2  # averaging the estimate for T_avg
uint8 CALIBRATION_DONE=3       # external_wrench = estimate - offset
uint8 offset_calibration
float64[4] offset              # [F_x, F_y, F_z (world, N), tau_z (N m)] subtracted from the estimate
