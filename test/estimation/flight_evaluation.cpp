#include "flight_evaluation.h"

#include <cmath>
#include <limits>

namespace passive_force_control::test {

std::vector<EstimateSample> runFlight(estimation::UsqueForceEstimator& estimator,
                                      SyntheticFlight& flight, double duration) {
  std::vector<EstimateSample> out;
  const int frames = static_cast<int>(std::lround(duration / SyntheticFlight::kSamplePeriod));
  out.reserve(frames);
  for (int k = 0; k < frames; ++k) {
    const FlightFrame f = flight.next();
    estimator.addRotorSpeeds(f.time, f.rotor_speeds);
    estimator.addOdometry(f.odometry);
    if (!estimator.initialized()) continue;
    EstimateSample s;
    s.time = f.time;
    const model::ExternalWrench& w = estimator.wrench();
    s.estimate << w.force, w.yaw_torque;
    s.truth << f.truth_wrench.force, f.truth_wrench.yaw_torque;
    s.attitude_error = estimator.bodyState().orientation.angularDistance(f.truth.orientation);
    s.true_speed = f.truth.velocity.norm();
    s.validity = estimator.validity();
    out.push_back(s);
  }
  return out;
}

double settlingStart(const std::vector<EstimateSample>& samples, int axis, double t_step,
                     double t_end, double tolerance) {
  for (const EstimateSample& s : samples) {
    if (s.time < t_step || s.time >= t_end) continue;
    if (std::abs(s.estimate[axis] - s.truth[axis]) <= tolerance) return s.time - t_step;
  }
  return std::numeric_limits<double>::infinity();
}

double meanEstimate(const std::vector<EstimateSample>& samples, int axis, double t0, double t1) {
  double sum = 0.0;
  int n = 0;
  for (const EstimateSample& s : samples) {
    if (s.time >= t0 && s.time < t1) {
      sum += s.estimate[axis];
      ++n;
    }
  }
  return n > 0 ? sum / n : std::numeric_limits<double>::quiet_NaN();
}

double rmsError(const std::vector<EstimateSample>& samples, int axis,
                const std::vector<std::pair<double, double>>& windows) {
  double sum = 0.0;
  int n = 0;
  for (const EstimateSample& s : samples) {
    for (const auto& w : windows) {
      if (s.time >= w.first && s.time < w.second) {
        const double e = s.estimate[axis] - s.truth[axis];
        sum += e * e;
        ++n;
        break;
      }
    }
  }
  return n > 0 ? std::sqrt(sum / n) : std::numeric_limits<double>::quiet_NaN();
}

}  // namespace passive_force_control::test
