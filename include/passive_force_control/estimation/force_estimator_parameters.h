#pragma once

#include <string>

#include "passive_force_control/model/parameter_reader.h"

namespace passive_force_control::estimation {

/// How the external wrench evolves between two measurements.
enum class ForceModel {
  kRandomWalk,        // eq. 12: F_{k+1} = F_k, driven by process noise only
  kExponentialDecay,  // eq. 13: F_{k+1} = F_k (1 - T_s / tau_bar)
};

/// Per-block values of the 16-dim error state [p, v, e, omega, F_ext, tau_ext].
struct StateBlockValues {
  double position = 0.0;
  double velocity = 0.0;
  double attitude = 0.0;
  double angular_velocity = 0.0;
  double force = 0.0;
  double torque = 0.0;
};

/// Tuning and input limits of the USQUE force estimator (`config/force_estimator.yaml`).
struct ForceEstimatorParameters {
  // Scaled unscented transform (Wan & van der Merwe): lambda = alpha^2 (n + kappa) - n.
  double alpha = 1.0;
  double beta = 2.0;
  double kappa = 0.0;
  /// MRP parameter a of eq. 21-22 (f = 2(a + 1)); a = 1 gives the Gibbs-like MRP of USQUE.
  double mrp_a = 1.0;

  ForceModel force_model = ForceModel::kRandomWalk;
  double decay_time_constant = 2.0;  // tau_bar of eq. 13 [s]

  /// Continuous-time process noise densities (variance per second), Q_k = diag(q) dt.
  StateBlockValues process_noise_density;
  /// Measurement standard deviations of eq. 17 (attitude in rad).
  StateBlockValues measurement_std;
  /// Standard deviations of P_0; velocity, force and torque are also used after a gap reset.
  StateBlockValues initial_std;

  double clock_reset_threshold = 1.0;       // s: a stamp this far backwards is a clock restart
  double max_gap = 0.1;                     // s: longer odometry gaps restart the filter
  double rotor_speed_timeout = 0.05;        // s: older rotor speeds make the estimate invalid
  double quaternion_norm_tolerance = 1e-3;  // | |q| - 1 | above this is rejected
  double max_rotor_speed_factor = 1.5;      // rotor speeds above factor * n_max are rejected
  double valid_force_std = 0.5;             // N: estimate valid only below this std (each axis)
  double valid_torque_std = 0.05;           // N m
  double stale_force_std = 10.0;            // N: covariance floor while rotor speeds are stale
  double stale_torque_std = 1.0;            // N m

  /// Impacts (docs/estimation.md, "Impacts"): when the horizontal velocity innovation's
  /// squared Mahalanobis distance (2 dof) exceeds impact_gate, the force may have stepped in
  /// this interval: a horizontal force step of std impact_force_std is added to the prior
  /// before the update, so the estimate follows the impact in one sample instead of the random
  /// walk's bandwidth. 0 disables it.
  double impact_gate = 100.0;
  double impact_force_std = 50.0;  // N

  ForceEstimatorParameters();

  /// Throws ParameterError naming the first impossible value.
  void validate() const;

  /// Reads the `force_estimator:` mapping (or the root if it has none); missing keys keep the
  /// defaults, impossible ones are ParameterErrors naming the full key.
  static ForceEstimatorParameters fromYaml(const ParameterReader& reader);
  static ForceEstimatorParameters fromYamlFile(const std::string& path);
};

}  // namespace passive_force_control::estimation
