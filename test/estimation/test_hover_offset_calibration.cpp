// HoverOffsetCalibration: the estimator's own offset removal (paper V-C) for a vehicle flying
// without the admittance FSM.
#include <gtest/gtest.h>

#include <limits>

#include "passive_force_control/estimation/hover_offset_calibration.h"
#include "passive_force_control/model/layered_config.h"

namespace passive_force_control::estimation {
namespace {

constexpr double kDt = 0.01;
const Eigen::Vector3d kStill = Eigen::Vector3d::Zero();

HoverOffsetCalibrationParameters enabled() {
  HoverOffsetCalibrationParameters p;
  p.enabled = true;
  p.hover_time = 0.5;
  p.duration = 1.0;
  return p;
}

// Steps from t0 for `seconds` with the given inputs; returns the stamp after the last step.
double run(HoverOffsetCalibration* c, double t0, double seconds, const Eigen::Vector4d& w,
           const Eigen::Vector3d& v = kStill, bool valid = true) {
  const int n = static_cast<int>(std::lround(seconds / kDt));
  for (int i = 0; i < n; ++i) c->step(t0 + i * kDt, w, valid, v, kStill);
  return t0 + n * kDt;
}

TEST(HoverOffsetCalibration, AveragesTheHoverOffsetAfterTheHoverTimeAndSubtractsIt) {
  HoverOffsetCalibration c(enabled());
  const Eigen::Vector4d offset(0.2, -0.1, -1.4, 0.02);
  double t = run(&c, 0.0, 0.49, offset);
  EXPECT_EQ(c.phase(), HoverOffsetCalibration::Phase::kWaiting);
  t = run(&c, t, 0.5, offset);
  EXPECT_EQ(c.phase(), HoverOffsetCalibration::Phase::kAveraging);
  EXPECT_GT(c.progress(), 0.0);
  EXPECT_TRUE(c.offset().isZero());  // nothing subtracted before T_avg has passed
  run(&c, t, 1.0, offset);
  ASSERT_TRUE(c.calibrated());
  EXPECT_TRUE(c.offset().isApprox(offset, 1e-12));
  const Eigen::Vector4d pull(0.0, 0.0, -5.0, 0.0);
  EXPECT_TRUE(c.corrected(pull + offset).isApprox(pull, 1e-12));
}

TEST(HoverOffsetCalibration, AMeanOfNoisySamples) {
  HoverOffsetCalibration c(enabled());
  double t = run(&c, 0.0, 0.5, Eigen::Vector4d(0, 0, -1.0, 0));
  for (int i = 0; !c.calibrated() && i < 1000; ++i, t += kDt) {
    c.step(t, Eigen::Vector4d(0, 0, i % 2 ? -0.8 : -1.2, 0), true, kStill, kStill);
  }
  ASSERT_TRUE(c.calibrated());
  EXPECT_NEAR(c.offset()[2], -1.0, 0.21 / 100.0 + 1e-12);  // 101 samples: at most one unpaired
}

TEST(HoverOffsetCalibration, APullOrMotionDuringTheAveragingStartsTheWaitAgain) {
  HoverOffsetCalibration c(enabled());
  const Eigen::Vector4d offset(0, 0, -1.0, 0);
  double t = run(&c, 0.0, 1.0, offset);
  ASSERT_EQ(c.phase(), HoverOffsetCalibration::Phase::kAveraging);
  t = run(&c, t, 0.2, Eigen::Vector4d(0, 0, -4.0, 0));  // a pull above max_offset_force
  EXPECT_EQ(c.phase(), HoverOffsetCalibration::Phase::kWaiting);
  t = run(&c, t, 0.3, offset, Eigen::Vector3d(0.3, 0, 0));  // moving
  EXPECT_EQ(c.phase(), HoverOffsetCalibration::Phase::kWaiting);
  t = run(&c, t, 0.3, offset, kStill, false);  // estimate not valid
  EXPECT_EQ(c.phase(), HoverOffsetCalibration::Phase::kWaiting);
  t = run(&c, t, 1.6, offset);
  ASSERT_TRUE(c.calibrated());
  EXPECT_NEAR(c.offset()[2], -1.0, 1e-12);  // the pull is not in the mean
}

TEST(HoverOffsetCalibration, OffNeverSubtracts) {
  HoverOffsetCalibration c(HoverOffsetCalibrationParameters{});
  run(&c, 0.0, 5.0, Eigen::Vector4d(0, 0, -1.0, 0));
  EXPECT_EQ(c.phase(), HoverOffsetCalibration::Phase::kOff);
  EXPECT_TRUE(c.offset().isZero());
}

TEST(HoverOffsetCalibration, RestartDropsTheOffsetAndCalibratesAgain) {
  HoverOffsetCalibration c(enabled());
  double t = run(&c, 0.0, 2.0, Eigen::Vector4d(0, 0, -1.0, 0));
  ASSERT_TRUE(c.calibrated());
  c.restart();
  EXPECT_TRUE(c.offset().isZero());
  run(&c, t, 2.0, Eigen::Vector4d(0.5, 0, -0.5, 0));
  ASSERT_TRUE(c.calibrated());
  EXPECT_NEAR(c.offset()[0], 0.5, 1e-12);
}

TEST(HoverOffsetCalibration, NonFiniteInputIsNotAveraged) {
  HoverOffsetCalibration c(enabled());
  double t = run(&c, 0.0, 1.0, Eigen::Vector4d(0, 0, -1.0, 0));
  const double nan = std::numeric_limits<double>::quiet_NaN();
  c.step(t, Eigen::Vector4d(nan, 0, 0, 0), true, kStill, kStill);
  EXPECT_EQ(c.phase(), HoverOffsetCalibration::Phase::kWaiting);
  c.step(nan, Eigen::Vector4d(0, 0, -1.0, 0), true, kStill, kStill);
  EXPECT_FALSE(c.calibrated());
}

TEST(HoverOffsetCalibration, AStampThatGoesBackStartsTheWaitAgain) {
  HoverOffsetCalibration c(enabled());
  const Eigen::Vector4d offset(0.0, 0.0, -1.0, 0.0);
  // Averaging for 0.9 s of the 1 s T_avg, then the clock restarts at 0 (e.g. a restarted
  // driver): the averaging so far must not complete with stamps of another time base.
  double t = run(&c, 10.0, 0.5 + 0.9, offset);
  ASSERT_EQ(c.phase(), HoverOffsetCalibration::Phase::kAveraging);
  c.step(0.0, offset, true, kStill, kStill);
  EXPECT_EQ(c.phase(), HoverOffsetCalibration::Phase::kWaiting);
  EXPECT_EQ(c.progress(), 0.0);
  // From the new time base it waits the full hover time and averages T_avg again.
  t = run(&c, 0.01, 0.5 + 0.98, offset);
  EXPECT_FALSE(c.calibrated());
  run(&c, t, 0.05, offset);
  ASSERT_TRUE(c.calibrated());
  EXPECT_NEAR(c.offset()[2], -1.0, 1e-12);
  // A non-finite stamp is ignored, not averaged.
  HoverOffsetCalibration d(enabled());
  run(&d, 0.0, 0.7, offset);
  d.step(std::numeric_limits<double>::quiet_NaN(), Eigen::Vector4d::Constant(100.0), true, kStill,
         kStill);
  run(&d, 0.7, 1.0, offset);
  ASSERT_TRUE(d.calibrated());
  EXPECT_NEAR(d.offset()[2], -1.0, 1e-12);
}

TEST(HoverOffsetCalibrationParameters, RefusesImpossibleValuesNamingTheKey) {
  const char* cases[][2] = {{"hover_speed: -0.1", "offset_calibration.hover_speed"},
                            {"hover_rate: 0", "offset_calibration.hover_rate"},
                            {"max_offset_force: .nan", "offset_calibration.max_offset_force"},
                            {"max_offset_torque: -1", "offset_calibration.max_offset_torque"},
                            {"hover_time: -1", "offset_calibration.hover_time"},
                            {"duration: 0", "offset_calibration.duration"},
                            {"enabled: maybe", "offset_calibration.enabled"}};
  for (const auto& c : cases) {
    const YAML::Node node = YAML::Load(std::string("offset_calibration: {") + c[0] + "}");
    try {
      HoverOffsetCalibrationParameters::fromYaml(ParameterReader(node));
      ADD_FAILURE() << c[0] << " was accepted";
    } catch (const ParameterError& e) {
      EXPECT_NE(std::string(e.what()).find(c[1]), std::string::npos) << e.what();
    }
  }
  const auto p = HoverOffsetCalibrationParameters::fromYaml(
      ParameterReader(YAML::Load("offset_calibration: {enabled: true, duration: 3.0}")));
  EXPECT_TRUE(p.enabled);
  EXPECT_DOUBLE_EQ(p.duration, 3.0);
  EXPECT_DOUBLE_EQ(p.hover_speed, HoverOffsetCalibrationParameters{}.hover_speed);
}

}  // namespace
}  // namespace passive_force_control::estimation
