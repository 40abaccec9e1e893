#pragma once

#include <Eigen/Core>
#include <string>

#include "passive_force_control/model/firefly_parameters.h"
#include "passive_force_control/model/parameter_reader.h"

namespace passive_force_control::mpc {

/// Which QP solver library solves the condensed MPC problem (see docs/mpc.md for the choice).
enum class MpcSolverType { kQpOases, kProxQp };

/// Source of the disturbance acceleration that makes the tracking offset-free.
enum class DisturbanceSource {
  kNone,      // plain MPC, steady offsets remain under a constant force
  kObserver,  // internal observer on the residual acceleration
  kExternal,  // the ForceEstimator's world-frame force as a measured disturbance
};

/// First-order closed-loop response of the autopilot's attitude loop to a roll or pitch
/// command: tau * d(angle)/dt = gain * command - angle. Identified from the world by
/// scripts/identify_attitude_model.py.
struct AttitudeResponse {
  double time_constant = 0.25;  // s
  double gain = 0.9;            // steady angle / commanded angle
};

/// Parameters of the linear MPC (config/linear_mpc.yaml, `linear_mpc:` mapping).
struct LinearMpcParameters {
  // Prediction model and horizon.
  int horizon_steps = 20;
  double prediction_dt = 0.1;  // s
  AttitudeResponse roll;
  AttitudeResponse pitch;
  /// Linear drag [1/s] per world axis of the heading frame: dv/dt = ... - drag .* v. When the
  /// YAML has no `linear_drag`, it follows from the rotor drag of the vehicle at hover,
  /// k_drag * 6 * n_hover / m (eq. 4 linearized).
  Eigen::Vector3d linear_drag = Eigen::Vector3d::Zero();

  // Penalties (diagonals).
  Eigen::Vector3d q_position{40.0, 40.0, 40.0};
  Eigen::Vector3d q_velocity{15.0, 15.0, 15.0};
  Eigen::Vector2d q_attitude{5.0, 5.0};
  Eigen::Vector3d r_input{20.0, 20.0, 0.05};      // roll_cmd, pitch_cmd [rad], thrust [N]
  Eigen::Vector3d r_input_rate{40.0, 40.0, 0.2};  // per prediction step

  // Box limits.
  double max_roll = 25.0 * M_PI / 180.0;   // rad, |roll_cmd|
  double max_pitch = 25.0 * M_PI / 180.0;  // rad, |pitch_cmd|
  double thrust_min = 0.0;                 // N
  double thrust_max = 0.0;                 // N, <= the vehicle's maxThrust()

  // Yaw P law.
  double yaw_gain = 1.5;      // 1/s
  double max_yaw_rate = 1.0;  // rad/s

  // Offset-free tracking.
  DisturbanceSource disturbance_source = DisturbanceSource::kObserver;
  double observer_time_constant = 0.5;       // s, low-pass of the residual acceleration
  double max_disturbance_accel = 6.0;        // m/s^2 per axis, estimates are clamped to this
  double external_wrench_timeout = 0.2;      // s, older wrench -> internal observer takes over
  double attitude_bias_time_constant = 1.0;  // s, low-pass of the attitude-loop input bias
  double max_attitude_bias = 0.1;            // rad, clamp of that estimate
  /// observer source: while the admittance controller is engaged, its calibrated external
  /// force on its enabled axes is a known disturbance and the observer estimates only the
  /// remainder (docs/control_design.md). false: the observer absorbs every force.
  bool admittance_known_force = true;

  // Solver.
  MpcSolverType solver = MpcSolverType::kQpOases;
  bool warm_start = true;
  int max_solver_iterations = 200;

  /// Vehicle quantities the MPC needs (mass, gravity, hover thrust).
  double mass = 1.53;
  double gravity = 9.81;

  double hoverThrust() const { return mass * gravity; }

  /// Throws ParameterError naming the first impossible value.
  void validate() const;

  /// Reads the `linear_mpc:` mapping (or the root if it has none); the vehicle gives mass,
  /// gravity, thrust range and the default drag. Missing optional keys keep their defaults.
  static LinearMpcParameters fromYaml(const ParameterReader& reader,
                                      const model::FireflyParameters& vehicle);
  static LinearMpcParameters fromYamlFile(const std::string& path,
                                          const model::FireflyParameters& vehicle);
  /// Defaults for a vehicle (drag, thrust range derived from it).
  static LinearMpcParameters defaultsFor(const model::FireflyParameters& vehicle);
};

const char* toString(MpcSolverType type);
const char* toString(DisturbanceSource source);
/// The YAML / ROS parameter spellings (as toString); anything else is a ParameterError naming
/// `key`.
MpcSolverType parseSolverType(const std::string& text, const std::string& key);
DisturbanceSource parseDisturbanceSource(const std::string& text, const std::string& key);

}  // namespace passive_force_control::mpc
