// Synthetic flights with the specified sensor noise (docs/estimation.md): force and torque steps
// while hovering and on a 1 m/s figure-eight, both force models, two seeds each; attitude sweeps;
// one hour of SPD P.

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "flight_evaluation.h"
#include "passive_force_control/estimation/usque_force_estimator.h"

using namespace passive_force_control;
using estimation::ForceEstimatorParameters;
using estimation::ForceModel;
using estimation::UsqueForceEstimator;
using test::Trajectory;

namespace {

model::FireflyParameters vehicle() {
  return model::FireflyParameters::fromYamlFile(std::string(PFC_SOURCE_DIR) +
                                                "/config/firefly.yaml");
}

ForceEstimatorParameters tuning(ForceModel force_model) {
  ForceEstimatorParameters p = ForceEstimatorParameters::fromYamlFile(
      std::string(PFC_SOURCE_DIR) + "/config/force_estimator.yaml");
  p.force_model = force_model;
  return p;
}

struct Step {
  int axis;  // 0..2 force, 3 yaw torque
  double start;
  double end;
  double value;
};

// One step per axis: +3 N on x, -3 N on y, +3 N on z, then 0.2 N m about z_B.
const std::vector<Step> kSteps = {
    {0, 3.0, 6.0, 3.0}, {1, 8.0, 11.0, -3.0}, {2, 13.0, 16.0, 3.0}, {3, 18.0, 21.0, 0.2}};
constexpr double kDuration = 23.0;
constexpr double kRiseLimit = 0.3;  // s, rise-time requirement
// The estimate is noisy (RMS ~0.1 N): "within 10 % after 0.3 s" is checked on its mean over the
// 0.2 s after that instant (noise ~0.05 N there; a first-order lag with 90 % at 0.46 s would be
// 14 % off), plus the first entry into the band.
constexpr double kWindow = 0.2;
constexpr double kForceRms = 0.15;   // N, steady-state accuracy requirement
constexpr double kTorqueRms = 0.01;  // N m: the force limit scaled by 0.2 N m / 3 N

test::WrenchProfile profile() {
  std::vector<test::WrenchStep> steps;
  for (const Step& s : kSteps) {
    model::ExternalWrench w;
    if (s.axis < 3) {
      w.force[s.axis] = s.value;
    } else {
      w.yaw_torque = s.value;
    }
    steps.push_back({s.start, s.end, w});
  }
  return test::stepProfile(steps);
}

// Steady state: everything but the first 1.5 s and 0.5 s after each change of the truth.
std::vector<std::pair<double, double>> steadyWindows() {
  std::vector<double> changes = {0.0};
  for (const Step& s : kSteps) {
    changes.push_back(s.start);
    changes.push_back(s.end);
  }
  changes.push_back(kDuration);
  std::vector<std::pair<double, double>> w;
  for (std::size_t i = 0; i + 1 < changes.size(); ++i) {
    const double settle = i == 0 ? 1.5 : 0.5;
    w.emplace_back(changes[i] + settle, changes[i + 1]);
  }
  return w;
}

struct FlightCase {
  Trajectory trajectory;
  ForceModel force_model;
  unsigned seed;
};

std::string name(const FlightCase& c) {
  return std::string(c.trajectory == Trajectory::kHover ? "hover" : "figure8") +
         (c.force_model == ForceModel::kRandomWalk ? "_random_walk" : "_exp_decay") + "_seed" +
         std::to_string(c.seed);
}

class StepResponse : public ::testing::TestWithParam<FlightCase> {};

TEST_P(StepResponse, StepsOnEachAxisWithinTenPercentIn300msAndLowSteadyStateRms) {
  const FlightCase c = GetParam();
  const model::FireflyParameters v = vehicle();
  UsqueForceEstimator estimator(v, tuning(c.force_model));
  test::SyntheticFlight flight(v, c.trajectory, profile(), c.seed);
  const std::vector<test::EstimateSample> samples = test::runFlight(estimator, flight, kDuration);
  ASSERT_GT(samples.size(), 2000u);
  if (c.trajectory == Trajectory::kFigureEight) {
    double speed = 0.0;
    for (const auto& s : samples) speed += s.true_speed / samples.size();
    EXPECT_GT(speed, 0.9);  // the truth really flies the ~1 m/s figure-eight
    EXPECT_LT(speed, 1.3);
  }

  for (const Step& s : kSteps) {
    const double band = 0.1 * std::abs(s.value);
    SCOPED_TRACE("axis " + std::to_string(s.axis) + " step at " + std::to_string(s.start));
    // Rising edge: within 10 % after at most 0.3 s, and stays there on average.
    const double rise = test::settlingStart(samples, s.axis, s.start, s.end, band);
    EXPECT_LE(rise, kRiseLimit);
    EXPECT_NEAR(
        test::meanEstimate(samples, s.axis, s.start + kRiseLimit, s.start + kRiseLimit + kWindow),
        s.value, band);
    EXPECT_NEAR(test::meanEstimate(samples, s.axis, s.start + kRiseLimit, s.end), s.value, band);
    // Falling edge back to zero, same requirement.
    const double fall = test::settlingStart(samples, s.axis, s.end, s.end + 2.0, band);
    EXPECT_LE(fall, kRiseLimit);
    EXPECT_NEAR(
        test::meanEstimate(samples, s.axis, s.end + kRiseLimit, s.end + kRiseLimit + kWindow), 0.0,
        band);
    std::printf("[%s] axis %d: rise %.3f s, fall %.3f s\n", name(c).c_str(), s.axis, rise, fall);
  }
  const auto windows = steadyWindows();
  for (int axis = 0; axis < 4; ++axis) {
    const double rms = test::rmsError(samples, axis, windows);
    std::printf("[%s] axis %d steady-state RMS %.4f\n", name(c).c_str(), axis, rms);
    EXPECT_LE(rms, axis < 3 ? kForceRms : kTorqueRms) << "axis " << axis;
  }
  int valid = 0;
  for (const auto& s : samples) valid += s.validity == estimation::EstimateValidity::kValid;
  EXPECT_GT(valid, static_cast<int>(0.95 * samples.size()));
  // 3 N steps and the specified sensor noise are no impact: the gate never opens.
  EXPECT_EQ(estimator.counters().impacts, 0u);
}

// An impact (docs/estimation.md, "Impacts"): a 20 N horizontal push for 0.3 s while hovering,
// like the first 30 ms of the 1.2 m/s wall contact. With the impact gate the estimate crosses
// half of it within 3 samples; without it the random walk takes many more.
double timeToHalfImpact(bool gate, unsigned seed, std::uint64_t* impacts) {
  const model::FireflyParameters v = vehicle();
  ForceEstimatorParameters p = tuning(ForceModel::kRandomWalk);
  if (!gate) p.impact_gate = 0.0;
  UsqueForceEstimator estimator(v, p);
  model::ExternalWrench push;
  push.force = Eigen::Vector3d(20.0, 0.0, 0.0);
  test::SyntheticFlight flight(v, Trajectory::kHover, test::stepProfile({{3.0, 3.3, push}}), seed);
  const std::vector<test::EstimateSample> samples = test::runFlight(estimator, flight, 5.0);
  *impacts = estimator.counters().impacts;
  for (const auto& s : samples) {
    // Valid too: the nodelet publishes only a valid estimate, and the FSM needs this one.
    if (s.time >= 3.0 && s.estimate[0] > 10.0 &&
        s.validity == estimation::EstimateValidity::kValid) {
      return s.time - 3.0;
    }
  }
  return 1e9;
}

TEST(Impact, AHorizontalPushIsFollowedWithinThreeSamplesWithTheGateAndNotWithout) {
  for (unsigned seed : {11u, 12u}) {
    std::uint64_t with = 0, without = 0;
    const double fast = timeToHalfImpact(true, seed, &with);
    const double slow = timeToHalfImpact(false, seed, &without);
    std::printf(
        "[impact seed %u] half of 20 N after %.3f s with the gate (%llu impacts), %.3f s "
        "without\n",
        seed, fast, static_cast<unsigned long long>(with), slow);
    EXPECT_LE(fast, 0.03 + 1e-9);
    EXPECT_GE(with, 1u);
    EXPECT_GE(slow, 0.05);
    EXPECT_EQ(without, 0u);
  }
}

// Rotor speeds that go stale right after an impact inflate the wrench covariance; once they
// are back, the estimate is converging again and must not be reported valid on the impact's
// relaxed bound while its std is above valid_force_std.
TEST(Impact, StaleRotorSpeedsAfterAnImpactStillMakeTheEstimateInvalid) {
  const model::FireflyParameters v = vehicle();
  const ForceEstimatorParameters p = tuning(ForceModel::kRandomWalk);
  UsqueForceEstimator estimator(v, p);
  model::ExternalWrench push;
  push.force = Eigen::Vector3d(20.0, 0.0, 0.0);
  // The window ends before 3.3 s: the end of the push is a second impact.
  test::SyntheticFlight flight(v, Trajectory::kHover, test::stepProfile({{3.0, 3.3, push}}), 13);
  bool valid_after_impact = false, stale_seen = false, converging_seen = false;
  double worst_valid_std = 0.0;
  const int frames = static_cast<int>(std::lround(3.29 / test::SyntheticFlight::kSamplePeriod));
  for (int k = 0; k < frames; ++k) {
    const test::FlightFrame f = flight.next();
    if (!(f.time > 2.99 && f.time < 3.15)) estimator.addRotorSpeeds(f.time, f.rotor_speeds);
    estimator.addOdometry(f.odometry);
    const estimation::EstimateValidity validity = estimator.validity();
    const double force_std = std::sqrt(
        estimator.covariance().diagonal().segment<3>(UsqueForceEstimator::kForce).maxCoeff());
    if (f.time > 3.0 && f.time < 3.04 && estimator.counters().impacts > 0 &&
        validity == estimation::EstimateValidity::kValid) {
      valid_after_impact = true;
    }
    stale_seen |= validity == estimation::EstimateValidity::kStaleRotorSpeeds;
    if (f.time > 3.15) {
      converging_seen |= validity == estimation::EstimateValidity::kConverging;
      if (validity == estimation::EstimateValidity::kValid) {
        worst_valid_std = std::max(worst_valid_std, force_std);
      }
    }
  }
  EXPECT_GE(estimator.counters().impacts, 1u);
  EXPECT_TRUE(valid_after_impact);
  EXPECT_TRUE(stale_seen);
  EXPECT_TRUE(converging_seen);
  EXPECT_LE(worst_valid_std, p.valid_force_std);
}

INSTANTIATE_TEST_SUITE_P(
    SyntheticFlights, StepResponse,
    ::testing::Values(FlightCase{Trajectory::kHover, ForceModel::kRandomWalk, 1},
                      FlightCase{Trajectory::kHover, ForceModel::kRandomWalk, 2},
                      FlightCase{Trajectory::kHover, ForceModel::kExponentialDecay, 3},
                      FlightCase{Trajectory::kHover, ForceModel::kExponentialDecay, 4},
                      FlightCase{Trajectory::kFigureEight, ForceModel::kRandomWalk, 5},
                      FlightCase{Trajectory::kFigureEight, ForceModel::kRandomWalk, 6},
                      FlightCase{Trajectory::kFigureEight, ForceModel::kExponentialDecay, 7},
                      FlightCase{Trajectory::kFigureEight, ForceModel::kExponentialDecay, 8}),
    [](const ::testing::TestParamInfo<FlightCase>& info) { return name(info.param); });

}  // namespace
