#pragma once

#include <Eigen/Core>
#include <array>
#include <string>

#include "passive_force_control/model/parameter_reader.h"

namespace passive_force_control::admittance {

/// The four independent admittance axes of paper V-B: x, y, z (eq. 25) and yaw (eq. 26).
enum AdmittanceAxisIndex : int { kAxisX = 0, kAxisY = 1, kAxisZ = 2, kAxisYaw = 3 };
constexpr int kAdmittanceAxisCount = 4;
constexpr std::array<const char*, kAdmittanceAxisCount> kAdmittanceAxisNames{"x", "y", "z", "yaw"};

/// One axis of m_v e'' + c e' + k e = F, e = Lambda_r - Lambda_d (yaw: J_v, c_psi, k_psi,
/// tau_psi). Units: N, m, s for x/y/z; N m, rad, s for yaw.
struct AdmittanceAxisParameters {
  bool enabled = true;         // false: the force is ignored, the reference is the desired pose
  double virtual_mass = 1.0;   // m_v [kg] or J_v [kg m^2], > 0
  double damping = 2.0;        // c [N s/m] or c_psi [N m s/rad], >= 0
  double stiffness = 0.0;      // k [N/m] or k_psi [N m/rad], >= 0 (0 = full compliance)
  double threshold_on = 1.0;   // |F| above this activates the axis [N | N m]
  double threshold_off = 0.7;  // |F| below this deactivates it again (hysteresis), <= on
  double max_deviation = 5.0;  // |e| limit [m | rad], safety
  double max_speed = 1.0;      // |e'| limit [m/s | rad/s], safety

  /// Throws ParameterError naming `prefix.<key>` for the first impossible value.
  void validate(const std::string& prefix) const;
};

/// Averaging of the wrench offset while hovering (paper V-C) and the automatic engagement.
struct AdmittanceCalibrationParameters {
  double duration = 2.0;                  // T_avg [s], > 0
  bool auto_engage = true;                // engage by itself once hovering
  double hover_speed = 0.15;              // |v| below this counts as hovering [m/s]
  double hover_position_tolerance = 0.3;  // |p - p_desired| below this [m]
  double hover_time = 1.0;                // hovering for this long before calibrating [s]
};

/// Landing detection (paper V-D). ENU world frame, z up: the ground pushes the vehicle UP, so
/// landing shows as a POSITIVE estimated F_z (the estimator no longer sees the weight it expects
/// the rotors to carry). Detected when F_z > force_threshold for `duration`.
struct AdmittanceLandingParameters {
  bool enabled = true;
  double force_threshold = 5.0;  // F_bar [N], > 0
  double duration = 0.5;         // T_landing [s], > 0
};

/// Collision safety (paper VI-C): |F| > force_threshold switches to a safe position reference
/// that is kept until reset.
struct AdmittanceCollisionParameters {
  enum class SafeMode { kFixed, kRetreat };
  bool enabled = true;
  double force_threshold = 20.0;  // [N], > 0
  /// kFixed: go to the pre-stored `safe_position` (world); kRetreat: move `retreat_distance`
  /// from the vehicle position at detection along the horizontal force (away from the obstacle),
  /// keeping the reference altitude.
  SafeMode safe_mode = SafeMode::kRetreat;
  Eigen::Vector3d safe_position{0.0, 0.0, 1.0};
  double retreat_distance = 0.8;  // [m], >= 0
};

struct AdmittanceParameters {
  double control_rate = 100.0;  // [Hz]: one exact ZOH step per wrench sample, > 0
  std::array<AdmittanceAxisParameters, kAdmittanceAxisCount> axes{};
  AdmittanceCalibrationParameters calibration{};
  AdmittanceLandingParameters landing{};
  AdmittanceCollisionParameters collision{};
  double stale_timeout = 0.1;  // wrench older than this freezes the reference [s], > 0
  /// Odometry counts (hover detection, collision retreat, reference lead) only while its stamp
  /// is within this of the wrench stamp [s], > 0.
  double odometry_timeout = 0.5;
  /// Limit on the norm of the x, y, z offset rate [m/s], > 0. Unlike the per-axis max_speed it
  /// keeps the direction of the motion: a strong pull is followed along the force, not at 45 deg.
  double max_translational_speed = 1.0e3;
  /// The reference never leads the vehicle (odometry position) by more than this [m], > 0, over
  /// the enabled x, y, z axes: when the position controller lags (a fast pull), the compliant
  /// reference must not run away from the vehicle and drag it past the point where the force
  /// ended. Inactive without valid odometry.
  double max_reference_lead = 1.0e3;
  /// false (paper V-C): x and y are gated each on its own |F_i|. true: one gate on the horizontal
  /// force |(F_x, F_y)| with the x thresholds (y's must be equal): a diagonal pull is admitted
  /// whole, instead of the weaker axis closing first and turning the reference toward the
  /// dominant one.
  bool horizontal_gate = false;
  /// A restarted controller resumes the offset calibration its predecessor stored in the same
  /// run, if the vehicle is airborne (AdmittanceFsm::resume; the nodelet keeps the entry on the
  /// parameter server). false: every start calibrates anew.
  bool resume_calibration = true;

  AdmittanceParameters();

  double controlPeriod() const { return 1.0 / control_rate; }

  /// Throws ParameterError naming the first impossible value.
  void validate() const;
  /// One line for the start-up log: rate, stiffnesses, enabled axes, engagement, stale timeout.
  std::string summary() const;

  /// Reads the `admittance:` mapping. The dynamics, thresholds, limits and timers are required
  /// (a config must say what it does); `enabled`, the hover detection, the safe-position details
  /// `stale_timeout` and `odometry_timeout` fall back to the defaults above. Validates before
  /// returning.
  static AdmittanceParameters fromYaml(const ParameterReader& reader);
  static AdmittanceParameters fromYamlFile(const std::string& path);
};

}  // namespace passive_force_control::admittance
