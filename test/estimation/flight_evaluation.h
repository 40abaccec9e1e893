#pragma once

// Runs the estimator over a synthetic flight and measures it against the truth.

#include <vector>

#include "passive_force_control/estimation/usque_force_estimator.h"
#include "synthetic_flight.h"

namespace passive_force_control::test {

struct EstimateSample {
  double time = 0.0;
  Eigen::Vector4d estimate = Eigen::Vector4d::Zero();  // F_x, F_y, F_z, tau_z
  Eigen::Vector4d truth = Eigen::Vector4d::Zero();
  double attitude_error = 0.0;  // rad, angle between estimated and true attitude
  double true_speed = 0.0;      // m/s
  estimation::EstimateValidity validity = estimation::EstimateValidity::kUninitialized;
};

/// Feeds rotor speeds and odometry of every frame (rotor speeds first, as the bridge does).
std::vector<EstimateSample> runFlight(estimation::UsqueForceEstimator& estimator,
                                      SyntheticFlight& flight, double duration);

/// First time after `t_step` at which the estimate of component `axis` is within `tolerance`
/// of the truth (minus t_step); +inf when never.
double settlingStart(const std::vector<EstimateSample>& samples, int axis, double t_step,
                     double t_end, double tolerance);

/// Mean of the estimate of `axis` over [t0, t1).
double meanEstimate(const std::vector<EstimateSample>& samples, int axis, double t0, double t1);

/// RMS error of `axis` over the samples whose time is in one of the windows [t0, t1).
double rmsError(const std::vector<EstimateSample>& samples, int axis,
                const std::vector<std::pair<double, double>>& windows);

}  // namespace passive_force_control::test
