// EstimatorMonitor (the wrapper's bookkeeping without ROS): refusals of the message conversion
// counted once in the filter's fields, rates per period, the health verdict, repairs between
// two counter snapshots, output settings, odometry covariances in the nav_msgs frames.

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

#include "passive_force_control/estimation/estimator_monitor.h"
#include "passive_force_control/model/parameter_error.h"
#include "passive_force_control/model/quaternion_utils.h"
#include "synthetic_flight.h"

using namespace passive_force_control;
using estimation::EstimateValidity;
using estimation::EstimatorCounters;
using estimation::EstimatorMonitor;
using estimation::HealthLevel;
using estimation::OdometryRefusal;

namespace {

const std::string kRoot(PFC_SOURCE_DIR);

TEST(EstimatorMonitor, RefusalsAddToTheFiltersCountersInTheSameFields) {
  EstimatorMonitor monitor(100.0, 0.0);
  EstimatorCounters core;
  core.odometry_non_finite = 2;
  core.odometry_quaternion_rejected = 1;
  core.odometry_stamp_rejected = 4;
  core.odometry_accepted = 50;
  core.rotor_wrong_size = 3;
  monitor.refuseOdometry(OdometryRefusal::kNonFinite);
  monitor.refuseOdometry(OdometryRefusal::kQuaternionNotUnit);
  monitor.refuseOdometry(OdometryRefusal::kQuaternionNotUnit);
  monitor.refuseOdometry(OdometryRefusal::kNoStamp);
  monitor.refuseOdometry(OdometryRefusal::kWrongFrame);
  const EstimatorCounters t = monitor.totals(core);
  EXPECT_EQ(t.odometry_non_finite, 3u);
  EXPECT_EQ(t.odometry_quaternion_rejected, 3u);
  EXPECT_EQ(t.odometry_stamp_rejected, 5u);
  EXPECT_EQ(t.odometry_wrong_frame, 1u);
  EXPECT_EQ(t.odometry_accepted, 50u);  // untouched
  EXPECT_EQ(estimation::odometryRejected(t), 12u);
  EXPECT_EQ(estimation::rotorSpeedsRejected(t), 3u);
  // The filter's own counters are not changed by the monitor.
  EXPECT_EQ(core.odometry_non_finite, 2u);
}

TEST(EstimatorMonitor, RatesArePerPeriodAndRestart) {
  EstimatorMonitor monitor(100.0, 10.0);
  for (int k = 0; k < 200; ++k) monitor.countOdometryMessage();
  for (int k = 0; k < 100; ++k) monitor.countRotorSpeedsMessage();
  auto h = monitor.assess(12.0, EstimateValidity::kValid, EstimatorCounters());
  EXPECT_DOUBLE_EQ(h.odometry_rate, 100.0);
  EXPECT_DOUBLE_EQ(h.rotor_rate, 50.0);
  EXPECT_EQ(h.level, HealthLevel::kOk);
  EXPECT_STREQ(h.summary, "valid");
  h = monitor.assess(13.0, EstimateValidity::kValid, EstimatorCounters());
  EXPECT_DOUBLE_EQ(h.odometry_rate, 0.0);
  EXPECT_EQ(h.level, HealthLevel::kWarn);
  EXPECT_STREQ(h.summary, "odometry rate low");
  // No time elapsed: rate 0, not a division by zero.
  h = monitor.assess(13.0, EstimateValidity::kValid, EstimatorCounters());
  EXPECT_TRUE(std::isfinite(h.odometry_rate));
}

TEST(EstimatorMonitor, HealthVerdicts) {
  EstimatorMonitor monitor(100.0, 0.0);
  const auto fill = [&monitor](int n) {
    for (int k = 0; k < n; ++k) monitor.countOdometryMessage();
  };
  fill(100);
  EXPECT_EQ(monitor.assess(1.0, EstimateValidity::kUninitialized, EstimatorCounters()).level,
            HealthLevel::kError);
  fill(100);
  auto h = monitor.assess(2.0, EstimateValidity::kConverging, EstimatorCounters());
  EXPECT_EQ(h.level, HealthLevel::kWarn);
  EXPECT_STREQ(h.summary, estimation::toString(EstimateValidity::kConverging));
  // Input rejected since the last report: WARN once, then OK again. A rate just at half the
  // expected one is not low.
  monitor.refuseOdometry(OdometryRefusal::kWrongFrame);
  fill(50);
  h = monitor.assess(3.0, EstimateValidity::kValid, EstimatorCounters());
  EXPECT_EQ(h.level, HealthLevel::kWarn);
  EXPECT_STREQ(h.summary, "valid, rejected input");
  fill(100);
  EXPECT_EQ(monitor.assess(4.0, EstimateValidity::kValid, EstimatorCounters()).level,
            HealthLevel::kOk);
  // Rejections the filter counted count as well.
  EstimatorCounters core;
  core.rotor_out_of_range = 1;
  fill(100);
  EXPECT_EQ(monitor.assess(5.0, EstimateValidity::kValid, core).level, HealthLevel::kWarn);
  fill(49);
  EXPECT_STREQ(monitor.assess(6.0, EstimateValidity::kValid, core).summary, "odometry rate low");
}

TEST(EstimatorMonitor, RepairsBetweenTwoSnapshots) {
  EstimatorCounters before, after;
  auto r = estimation::repairsBetween(before, after);
  EXPECT_FALSE(r.cholesky_failure || r.innovation_failure || r.clock_reset || r.gap_reset);
  after.gap_resets = 1;
  after.clock_resets = 2;
  r = estimation::repairsBetween(before, after);
  EXPECT_TRUE(r.gap_reset);
  EXPECT_TRUE(r.clock_reset);
  EXPECT_FALSE(r.cholesky_failure);
  EXPECT_FALSE(r.innovation_failure);
  before = after;
  after.cholesky_failures = 1;
  after.innovation_failures = 1;
  r = estimation::repairsBetween(before, after);
  EXPECT_TRUE(r.cholesky_failure && r.innovation_failure);
  EXPECT_FALSE(r.gap_reset || r.clock_reset);
}

TEST(EstimatorOutputSettings, ShippedConfigAndImpossibleValues) {
  const auto shipped = estimation::EstimatorOutputSettings::fromYaml(
      ParameterReader::fromFile(kRoot + "/config/force_estimator.yaml"));
  EXPECT_DOUBLE_EQ(shipped.expected_odometry_rate, 100.0);
  EXPECT_FALSE(shipped.publish_invalid_wrench);
  // No section: defaults.
  EXPECT_DOUBLE_EQ(
      estimation::EstimatorOutputSettings::fromYaml(ParameterReader(YAML::Load("a: 1")))
          .diagnostics_period,
      1.0);
  const auto refused = [](const std::string& yaml, const std::string& key) {
    try {
      estimation::EstimatorOutputSettings::fromYaml(ParameterReader(YAML::Load(yaml)));
      ADD_FAILURE() << "accepted: " << yaml;
    } catch (const ParameterError& e) {
      EXPECT_EQ(e.key(), key) << e.what();
    }
  };
  refused("publishing: {diagnostics_period: 0.0}", "publishing.diagnostics_period");
  refused("publishing: {expected_odometry_rate: .nan}", "publishing.expected_odometry_rate");
  refused("publishing: {publish_invalid_wrench: maybe}", "publishing.publish_invalid_wrench");
  estimation::EstimatorOutputSettings s;
  s.diagnostics_period = std::numeric_limits<double>::infinity();
  EXPECT_THROW(s.validate(), ParameterError);
}

TEST(EstimatorOutputs, OdometryCovariancesInTheMessageFrames) {
  const auto vehicle = model::FireflyParameters::fromYamlFile(kRoot + "/config/firefly.yaml");
  estimation::UsqueForceEstimator e(vehicle, estimation::ForceEstimatorParameters::fromYamlFile(
                                                 kRoot + "/config/force_estimator.yaml"));
  test::SyntheticFlight flight(vehicle, test::Trajectory::kHover, test::stepProfile({}), 5);
  for (int k = 0; k < 200; ++k) {
    test::FlightFrame f = flight.next();
    // A yawed vehicle so that the body and world frames differ.
    const Eigen::Quaterniond yaw(Eigen::AngleAxisd(0.8, Eigen::Vector3d::UnitZ()));
    f.odometry.orientation = yaw * f.odometry.orientation;
    e.addRotorSpeeds(f.time, f.rotor_speeds);
    e.addOdometry(f.odometry);
  }
  ASSERT_TRUE(e.initialized());
  Eigen::Matrix<double, 6, 6, Eigen::RowMajor> pose, twist;
  estimation::odometryCovariances(e, &pose, &twist);
  using E = estimation::UsqueForceEstimator;
  const E::Covariance& p = e.covariance();
  const auto block = [&p](int row, int col) -> Eigen::Matrix3d { return p.block(row, col, 3, 3); };
  const auto sub = [](const auto& m, int row, int col) -> Eigen::Matrix3d {
    return m.block(row, col, 3, 3);
  };
  EXPECT_TRUE(sub(pose, 0, 0) == block(E::kPosition, E::kPosition));
  EXPECT_TRUE(sub(pose, 0, 3) == block(E::kPosition, E::kAttitude));
  EXPECT_TRUE(sub(pose, 3, 0) == block(E::kAttitude, E::kPosition));
  EXPECT_TRUE(sub(pose, 3, 3) == block(E::kAttitude, E::kAttitude));
  EXPECT_TRUE(sub(twist, 3, 3) == block(E::kAngularVelocity, E::kAngularVelocity));
  EXPECT_TRUE(sub(twist, 0, 3).isZero(0.0));
  EXPECT_TRUE(sub(twist, 3, 0).isZero(0.0));
  // Linear twist in the body frame: R' P_vv R, the same trace, rotated.
  const Eigen::Matrix3d r = e.bodyState().orientation.toRotationMatrix();
  const Eigen::Matrix3d p_vv = block(E::kVelocity, E::kVelocity);
  const Eigen::Matrix3d v_body = sub(twist, 0, 0);
  EXPECT_TRUE(v_body.isApprox(r.transpose() * p_vv * r, 1e-12));
  EXPECT_NEAR(v_body.trace(), p_vv.trace(), 1e-12 * p_vv.trace());
  EXPECT_GT(std::abs(model::yawFromQuaternion(e.bodyState().orientation)), 0.5);
}

}  // namespace
