// Parameters and bad input of the USQUE estimator: every refused input leaves the state
// untouched and is counted; repaired input is counted too.

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>

#include "flight_evaluation.h"
#include "passive_force_control/estimation/usque_force_estimator.h"
#include "passive_force_control/model/quaternion_utils.h"

using namespace passive_force_control;
using estimation::EstimateValidity;
using estimation::ForceEstimatorParameters;
using estimation::InputVerdict;
using estimation::OdometryMeasurement;
using estimation::UsqueForceEstimator;

namespace {

const std::string kConfig = std::string(PFC_SOURCE_DIR) + "/config/force_estimator.yaml";
constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

model::FireflyParameters vehicle() {
  return model::FireflyParameters::fromYamlFile(std::string(PFC_SOURCE_DIR) +
                                                "/config/firefly.yaml");
}

// --- parameters ------------------------------------------------------------------------------

ForceEstimatorParameters fromText(const std::string& yaml) {
  return ForceEstimatorParameters::fromYaml(ParameterReader(YAML::Load(yaml)));
}

void expectRefused(const std::string& yaml, const std::string& key) {
  try {
    fromText(yaml);
    ADD_FAILURE() << "accepted: " << yaml;
  } catch (const ParameterError& e) {
    EXPECT_EQ(e.key(), key) << e.what();
  }
}

TEST(ForceEstimatorParameters, ShippedConfigIsValidAndMatchesTheCodeDefaults) {
  const ForceEstimatorParameters file = ForceEstimatorParameters::fromYamlFile(kConfig);
  const ForceEstimatorParameters code;
  EXPECT_NO_THROW(code.validate());
  EXPECT_DOUBLE_EQ(file.process_noise_density.force, code.process_noise_density.force);
  EXPECT_DOUBLE_EQ(file.process_noise_density.velocity, code.process_noise_density.velocity);
  EXPECT_DOUBLE_EQ(file.process_noise_density.torque, code.process_noise_density.torque);
  EXPECT_DOUBLE_EQ(file.measurement_std.attitude, code.measurement_std.attitude);
  EXPECT_DOUBLE_EQ(file.max_gap, 0.1);
  EXPECT_DOUBLE_EQ(file.rotor_speed_timeout, 0.05);
  EXPECT_DOUBLE_EQ(file.impact_gate, code.impact_gate);
  EXPECT_DOUBLE_EQ(file.impact_force_std, code.impact_force_std);
  EXPECT_DOUBLE_EQ(fromText("force_estimator: {impact: {gate: 0}}").impact_gate, 0.0);  // off
}

TEST(ForceEstimatorParameters, ImpossibleValuesAreRefusedWithTheKeyNamed) {
  expectRefused("force_estimator: {process_noise_density: {force: -1.0}}",
                "force_estimator.process_noise_density.force");
  expectRefused("force_estimator: {process_noise_density: {velocity: -1.0e-4}}",
                "force_estimator.process_noise_density.velocity");
  expectRefused("force_estimator: {measurement_std: {attitude: -0.1}}",
                "force_estimator.measurement_std.attitude");
  expectRefused("force_estimator: {measurement_std: {position: 0.0}}",
                "force_estimator.measurement_std.position");
  expectRefused("force_estimator: {initial_std: {torque: -0.5}}",
                "force_estimator.initial_std.torque");
  expectRefused("force_estimator: {unscented: {alpha: 0.0}}", "force_estimator.unscented.alpha");
  expectRefused("force_estimator: {unscented: {alpha: -0.5}}", "force_estimator.unscented.alpha");
  expectRefused("force_estimator: {unscented: {kappa: -16.0}}", "force_estimator.unscented.kappa");
  expectRefused("force_estimator: {unscented: {beta: -1.0}}", "force_estimator.unscented.beta");
  expectRefused("force_estimator: {mrp_a: 1.5}", "force_estimator.mrp_a");
  expectRefused("force_estimator: {mrp_a: -0.1}", "force_estimator.mrp_a");
  expectRefused("force_estimator: {force_model: spring}", "force_estimator.force_model");
  expectRefused("force_estimator: {force_model: exponential_decay, decay_time_constant: 0.05}",
                "force_estimator.decay_time_constant");
  expectRefused("force_estimator: {max_gap: 0.0}", "force_estimator.max_gap");
  expectRefused("force_estimator: {clock_reset_threshold: 0.05}",
                "force_estimator.clock_reset_threshold");
  expectRefused("force_estimator: {rotor_speed_timeout: -1}",
                "force_estimator.rotor_speed_timeout");
  expectRefused("force_estimator: {quaternion_norm_tolerance: 0}",
                "force_estimator.quaternion_norm_tolerance");
  expectRefused("force_estimator: {process_noise_density: {force: .nan}}",
                "force_estimator.process_noise_density.force");
  expectRefused("force_estimator: {mrp_a: abc}", "force_estimator.mrp_a");
  expectRefused("force_estimator: {impact: {gate: 5.0}}", "force_estimator.impact.gate");
  expectRefused("force_estimator: {impact: {gate: -1.0}}", "force_estimator.impact.gate");
  expectRefused("force_estimator: {impact: {gate: .inf}}", "force_estimator.impact.gate");
  expectRefused("force_estimator: {impact: {gate: .nan}}", "force_estimator.impact.gate");
  expectRefused("force_estimator: {impact: {force_std: 0.0}}", "force_estimator.impact.force_std");
  expectRefused("force_estimator: {impact: {force_std: .nan}}", "force_estimator.impact.force_std");
  expectRefused("force_estimator: {impact: {force_std: many}}", "force_estimator.impact.force_std");
}

TEST(ForceEstimatorParameters, MrpAInsideTheRangeIsAccepted) {
  EXPECT_DOUBLE_EQ(fromText("force_estimator: {mrp_a: 0.0}").mrp_a, 0.0);
  EXPECT_DOUBLE_EQ(fromText("force_estimator: {mrp_a: 1.0}").mrp_a, 1.0);
}

// --- conversion --------------------------------------------------------------------------------

TEST(OdometryMeasurement, BodyTwistIsRotatedToTheWorld) {
  const Eigen::Quaterniond yaw90(Eigen::AngleAxisd(M_PI / 2.0, Eigen::Vector3d::UnitZ()));
  const OdometryMeasurement m = estimation::measurementFromBodyTwist(
      1.0, Eigen::Vector3d(1, 2, 3), yaw90, Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(0, 0, 0.5));
  EXPECT_NEAR((m.velocity - Eigen::Vector3d(0, 1, 0)).norm(), 0.0, 1e-12);  // body x = world y
  EXPECT_NEAR((m.angular_velocity - Eigen::Vector3d(0, 0, 0.5)).norm(), 0.0, 1e-15);
}

// --- bad input --------------------------------------------------------------------------------

struct Snapshot {
  double time;
  model::RigidBodyState body;
  model::ExternalWrench wrench;
  UsqueForceEstimator::Covariance covariance;
};

Snapshot snapshot(const UsqueForceEstimator& e) {
  return {e.time(), e.bodyState(), e.wrench(), e.covariance()};
}

void expectUntouched(const Snapshot& s, const UsqueForceEstimator& e) {
  EXPECT_EQ(s.time, e.time());
  EXPECT_EQ(s.body.position, e.bodyState().position);
  EXPECT_EQ(s.body.velocity, e.bodyState().velocity);
  EXPECT_EQ(s.body.orientation.coeffs(), e.bodyState().orientation.coeffs());
  EXPECT_EQ(s.body.angular_velocity, e.bodyState().angular_velocity);
  EXPECT_EQ(s.wrench.force, e.wrench().force);
  EXPECT_EQ(s.wrench.yaw_torque, e.wrench().yaw_torque);
  EXPECT_EQ(s.covariance, e.covariance());
}

bool symmetricPositiveDefinite(const UsqueForceEstimator::Covariance& p) {
  if ((p - p.transpose()).cwiseAbs().maxCoeff() > 1e-12 * p.cwiseAbs().maxCoeff()) return false;
  Eigen::SelfAdjointEigenSolver<UsqueForceEstimator::Covariance> eig(p);
  return eig.info() == Eigen::Success && eig.eigenvalues().minCoeff() > 0.0;
}

class BadInput : public ::testing::Test {
 protected:
  BadInput()
      : params_(vehicle()),
        estimator_(params_, ForceEstimatorParameters::fromYamlFile(kConfig)),
        flight_(params_, test::Trajectory::kHover, test::stepProfile({}), 11) {
    for (int k = 0; k < 100; ++k) feed(flight_.next());
  }
  void feed(const test::FlightFrame& f) {
    last_ = f;
    estimator_.addRotorSpeeds(f.time, f.rotor_speeds);
    estimator_.addOdometry(f.odometry);
  }
  // The next odometry sample, for corruption.
  OdometryMeasurement nextOdometry() {
    const test::FlightFrame f = flight_.next();
    estimator_.addRotorSpeeds(f.time, f.rotor_speeds);
    return f.odometry;
  }

  model::FireflyParameters params_;
  UsqueForceEstimator estimator_;
  test::SyntheticFlight flight_;
  test::FlightFrame last_;
};

TEST_F(BadInput, NanOrInfAnywhereInOdometryIsRejectedAndCounted) {
  ASSERT_TRUE(estimator_.initialized());
  const OdometryMeasurement good = nextOdometry();
  int expected = 0;
  for (double bad : {kNan, kInf, -kInf}) {
    for (int field = 0; field < 5; ++field) {
      for (int i = 0; i < (field == 0 ? 1 : field == 3 ? 4 : 3); ++i) {
        OdometryMeasurement m = good;
        switch (field) {
          case 0:
            m.time = bad;
            break;
          case 1:
            m.position[i] = bad;
            break;
          case 2:
            m.velocity[i] = bad;
            break;
          case 3:
            m.orientation.coeffs()[i] = bad;
            break;
          default:
            m.angular_velocity[i] = bad;
            break;
        }
        const Snapshot before = snapshot(estimator_);
        EXPECT_EQ(estimator_.addOdometry(m), InputVerdict::kNonFinite);
        expectUntouched(before, estimator_);
        EXPECT_EQ(estimator_.counters().odometry_non_finite,
                  static_cast<std::uint64_t>(++expected));
      }
    }
  }
  EXPECT_EQ(estimator_.addOdometry(good), InputVerdict::kAccepted);  // the filter still runs
  EXPECT_TRUE(estimator_.valid());
}

TEST_F(BadInput, BadBodyTwistOrQuaternionReachesTheCheckerThroughTheConversion) {
  const OdometryMeasurement good = nextOdometry();
  const Eigen::Vector3d v_body = good.orientation.conjugate() * good.velocity;
  const Snapshot before = snapshot(estimator_);
  Eigen::Vector3d bad_v = v_body;
  bad_v.y() = kNan;
  EXPECT_EQ(estimator_.addOdometry(estimation::measurementFromBodyTwist(
                good.time, good.position, good.orientation, bad_v, good.angular_velocity)),
            InputVerdict::kNonFinite);
  EXPECT_EQ(
      estimator_.addOdometry(estimation::measurementFromBodyTwist(
          good.time, good.position, Eigen::Quaterniond(0, 0, 0, 0), v_body, good.angular_velocity)),
      InputVerdict::kQuaternionNotUnit);
  Eigen::Quaterniond nan_q = good.orientation;
  nan_q.x() = kNan;
  EXPECT_EQ(estimator_.addOdometry(estimation::measurementFromBodyTwist(
                good.time, good.position, nan_q, v_body, good.angular_velocity)),
            InputVerdict::kNonFinite);
  expectUntouched(before, estimator_);
}

TEST_F(BadInput, QuaternionOffUnitIsRejectedBeyondToleranceAndNormalizedWithin) {
  OdometryMeasurement m = nextOdometry();
  const Snapshot before = snapshot(estimator_);
  OdometryMeasurement far = m;
  far.orientation.coeffs() *= 1.0015;
  EXPECT_EQ(estimator_.addOdometry(far), InputVerdict::kQuaternionNotUnit);
  far.orientation.coeffs() = m.orientation.coeffs() * 0.998;
  EXPECT_EQ(estimator_.addOdometry(far), InputVerdict::kQuaternionNotUnit);
  expectUntouched(before, estimator_);
  EXPECT_EQ(estimator_.counters().odometry_quaternion_rejected, 2u);

  OdometryMeasurement near = m;
  near.orientation.coeffs() *= 1.0008;
  EXPECT_EQ(estimator_.addOdometry(near), InputVerdict::kAccepted);
  EXPECT_EQ(estimator_.counters().odometry_quaternion_normalized, 1u);
  EXPECT_NEAR(estimator_.bodyState().orientation.norm(), 1.0, 1e-12);
  EXPECT_LT(estimator_.bodyState().orientation.angularDistance(m.orientation), 0.02);
}

TEST_F(BadInput, RepeatedAndBackwardsStampsAreRejected) {
  const OdometryMeasurement m = nextOdometry();
  ASSERT_EQ(estimator_.addOdometry(m), InputVerdict::kAccepted);
  const Snapshot before = snapshot(estimator_);
  EXPECT_EQ(estimator_.addOdometry(m), InputVerdict::kStampNotIncreasing);  // repeated
  OdometryMeasurement back = m;
  back.time -= 0.005;
  EXPECT_EQ(estimator_.addOdometry(back), InputVerdict::kStampNotIncreasing);
  back.time = m.time - 0.9;  // below clock_reset_threshold (1 s): a bad stamp, not a restart
  EXPECT_EQ(estimator_.addOdometry(back), InputVerdict::kStampNotIncreasing);
  expectUntouched(before, estimator_);
  EXPECT_EQ(estimator_.counters().odometry_stamp_rejected, 3u);

  // Rotor speeds likewise.
  const std::uint64_t accepted = estimator_.counters().rotor_accepted;
  EXPECT_EQ(estimator_.addRotorSpeeds(m.time, last_.rotor_speeds),
            InputVerdict::kStampNotIncreasing);
  EXPECT_EQ(estimator_.addRotorSpeeds(m.time - 0.5, last_.rotor_speeds),
            InputVerdict::kStampNotIncreasing);
  EXPECT_EQ(estimator_.counters().rotor_stamp_rejected, 2u);
  EXPECT_EQ(estimator_.counters().rotor_accepted, accepted);
}

TEST_F(BadInput, ClockRestartResetsTheFilterInsteadOfRejectingForever) {
  ASSERT_TRUE(estimator_.valid());
  // Stamps restart near zero (e.g. the simulation was restarted); the flight goes on.
  const double shift = last_.time + 5.0;
  for (int k = 0; k < 150; ++k) {
    test::FlightFrame f = flight_.next();
    f.time -= shift;
    f.odometry.time -= shift;
    // Odometry first after the restart: the old clock's rotor samples must not be used.
    EXPECT_EQ(estimator_.addOdometry(f.odometry), InputVerdict::kAccepted) << k;
    EXPECT_EQ(estimator_.addRotorSpeeds(f.time, f.rotor_speeds), InputVerdict::kAccepted) << k;
    if (k == 0) {
      EXPECT_FALSE(estimator_.initialized());  // restarted, waiting for new-clock rotor speeds
      EXPECT_EQ(estimator_.counters().clock_resets, 1u);
    }
  }
  EXPECT_EQ(estimator_.counters().clock_resets, 1u);
  EXPECT_EQ(estimator_.counters().odometry_stamp_rejected, 0u);
  EXPECT_TRUE(estimator_.valid());
  EXPECT_LT(estimator_.wrench().force.norm(), 0.5);
  EXPECT_NEAR((estimator_.bodyState().position - Eigen::Vector3d(0, 0, 1.5)).norm(), 0.0, 0.05);
  // A backwards step below the threshold is still a rejected stamp, not a restart.
  OdometryMeasurement m = nextOdometry();
  m.time = estimator_.time() - 0.5;
  EXPECT_EQ(estimator_.addOdometry(m), InputVerdict::kStampNotIncreasing);
  EXPECT_EQ(estimator_.counters().clock_resets, 1u);
}

TEST_F(BadInput, WrongRotorArraySizeNanAndImpossibleSpeedsAreRejected) {
  const std::uint64_t accepted = estimator_.counters().rotor_accepted;
  const double t = last_.time + 0.001;
  double speeds[8] = {540, 540, 540, 540, 540, 540, 540, 540};
  EXPECT_EQ(estimator_.addRotorSpeeds(t, speeds, 5), InputVerdict::kWrongSize);
  EXPECT_EQ(estimator_.addRotorSpeeds(t, speeds, 7), InputVerdict::kWrongSize);
  EXPECT_EQ(estimator_.addRotorSpeeds(t, speeds, 0), InputVerdict::kWrongSize);
  EXPECT_EQ(estimator_.addRotorSpeeds(t, nullptr, 6), InputVerdict::kWrongSize);
  EXPECT_EQ(estimator_.counters().rotor_wrong_size, 4u);
  speeds[2] = kNan;
  EXPECT_EQ(estimator_.addRotorSpeeds(t, speeds, 6), InputVerdict::kNonFinite);
  speeds[2] = kInf;
  EXPECT_EQ(estimator_.addRotorSpeeds(t, speeds, 6), InputVerdict::kNonFinite);
  EXPECT_EQ(estimator_.addRotorSpeeds(kNan, last_.rotor_speeds), InputVerdict::kNonFinite);
  EXPECT_EQ(estimator_.counters().rotor_non_finite, 3u);
  speeds[2] = -10.0;
  EXPECT_EQ(estimator_.addRotorSpeeds(t, speeds, 6), InputVerdict::kOutOfRange);
  speeds[2] = 2.0 * params_.max_rotor_speed;
  EXPECT_EQ(estimator_.addRotorSpeeds(t, speeds, 6), InputVerdict::kOutOfRange);
  EXPECT_EQ(estimator_.counters().rotor_out_of_range, 2u);
  EXPECT_EQ(estimator_.counters().rotor_accepted, accepted);
  speeds[2] = 540.0;
  EXPECT_EQ(estimator_.addRotorSpeeds(t, speeds, 6), InputVerdict::kAccepted);
}

TEST_F(BadInput, GapRestartsFromTheMeasurementInsteadOfOneGiantStep) {
  // Apply a known force first so that the kept estimate is visible.
  test::SyntheticFlight pulled(
      params_, test::Trajectory::kHover,
      [](double) {
        model::ExternalWrench w;
        w.force = Eigen::Vector3d(2.0, 0.0, 0.0);
        return w;
      },
      12);
  UsqueForceEstimator e(params_, ForceEstimatorParameters::fromYamlFile(kConfig));
  test::FlightFrame f;
  for (int k = 0; k < 300; ++k) {
    f = pulled.next();
    e.addRotorSpeeds(f.time, f.rotor_speeds);
    e.addOdometry(f.odometry);
  }
  ASSERT_TRUE(e.valid());
  const Eigen::Vector3d force_before = e.wrench().force;
  // 0.5 s of silence on both streams, then both resume.
  for (int k = 0; k < 50; ++k) f = pulled.next();
  e.addRotorSpeeds(f.time, f.rotor_speeds);
  ASSERT_EQ(e.addOdometry(f.odometry), InputVerdict::kAccepted);
  EXPECT_EQ(e.counters().gap_resets, 1u);
  // Restarted from the measurement, not propagated over 0.5 s.
  EXPECT_EQ(e.bodyState().position, f.odometry.position);
  EXPECT_EQ(e.bodyState().velocity, f.odometry.velocity);
  EXPECT_NEAR(e.bodyState().orientation.angularDistance(f.odometry.orientation), 0.0, 1e-12);
  EXPECT_EQ(e.wrench().force, force_before);  // the force estimate is kept ...
  const double p0_force = std::pow(e.parameters().initial_std.force, 2);
  const double p0_velocity = std::pow(e.parameters().initial_std.velocity, 2);
  EXPECT_DOUBLE_EQ(e.covariance()(UsqueForceEstimator::kForce, UsqueForceEstimator::kForce),
                   p0_force);  // ... with its covariance re-initialized
  EXPECT_DOUBLE_EQ(e.covariance()(UsqueForceEstimator::kVelocity, UsqueForceEstimator::kVelocity),
                   p0_velocity);
  EXPECT_EQ(e.validity(), EstimateValidity::kConverging);
  // It converges again within a second.
  for (int k = 0; k < 100; ++k) {
    f = pulled.next();
    e.addRotorSpeeds(f.time, f.rotor_speeds);
    e.addOdometry(f.odometry);
  }
  EXPECT_TRUE(e.valid());
  EXPECT_NEAR(e.wrench().force.x(), 2.0, 0.3);
}

TEST_F(BadInput, StaleRotorSpeedsMarkTheEstimateInvalidUntilTheyReturn) {
  ASSERT_TRUE(estimator_.valid());
  // Odometry continues for 0.2 s without rotor speeds.
  bool seen_stale = false;
  for (int k = 0; k < 20; ++k) {
    const test::FlightFrame f = flight_.next();
    ASSERT_EQ(estimator_.addOdometry(f.odometry), InputVerdict::kAccepted);
    const double age = f.time - last_.time;
    if (std::abs(age - 0.05) < 1e-6) continue;  // exactly at the limit: either is right
    if (age > 0.05) {
      seen_stale = true;
      EXPECT_EQ(estimator_.validity(), EstimateValidity::kStaleRotorSpeeds) << "age " << age;
      const auto w = estimator_.wrenchCovariance();
      EXPECT_GE(w(0, 0), 0.99 * std::pow(estimator_.parameters().stale_force_std, 2));
      EXPECT_GE(w(3, 3), 0.99 * std::pow(estimator_.parameters().stale_torque_std, 2));
    } else {
      EXPECT_EQ(estimator_.validity(), EstimateValidity::kValid) << "age " << age;
    }
    EXPECT_TRUE(estimator_.wrench().force.allFinite());
  }
  EXPECT_TRUE(seen_stale);
  EXPECT_GT(estimator_.counters().stale_rotor_steps, 0u);
  // Rotor speeds return: valid again once the covariance has shrunk.
  int steps_to_valid = -1;
  for (int k = 0; k < 200 && steps_to_valid < 0; ++k) {
    const test::FlightFrame f = flight_.next();
    estimator_.addRotorSpeeds(f.time, f.rotor_speeds);
    estimator_.addOdometry(f.odometry);
    if (estimator_.valid()) steps_to_valid = k;
  }
  EXPECT_GE(steps_to_valid, 1);  // not instantly: the inflated covariance must shrink first
  EXPECT_LE(steps_to_valid, 100);
  EXPECT_LT(estimator_.wrench().force.norm(), 1.0);
}

TEST_F(BadInput, CholeskyFailureResetsTheCovarianceAndIsCounted) {
  UsqueForceEstimator::Covariance indefinite = estimator_.covariance();
  indefinite(0, 0) = -1.0;
  estimator_.setCovariance(indefinite);
  const OdometryMeasurement m = nextOdometry();
  EXPECT_EQ(estimator_.addOdometry(m), InputVerdict::kAccepted);
  EXPECT_EQ(estimator_.counters().cholesky_failures, 1u);
  EXPECT_TRUE(symmetricPositiveDefinite(estimator_.covariance()));
  EXPECT_TRUE(estimator_.wrench().force.allFinite());
  // A NaN covariance as well.
  UsqueForceEstimator::Covariance nan_p = estimator_.covariance();
  nan_p(3, 4) = nan_p(4, 3) = kNan;
  estimator_.setCovariance(nan_p);
  EXPECT_EQ(estimator_.addOdometry(nextOdometry()), InputVerdict::kAccepted);
  EXPECT_EQ(estimator_.counters().cholesky_failures, 2u);
  EXPECT_TRUE(symmetricPositiveDefinite(estimator_.covariance()));
  EXPECT_TRUE(estimator_.bodyState().position.allFinite());
}

TEST(UsqueForceEstimator, OdometryBeforeAnyRotorSpeedsDoesNotInitialize) {
  const model::FireflyParameters v = vehicle();
  UsqueForceEstimator e(v, ForceEstimatorParameters::fromYamlFile(kConfig));
  OdometryMeasurement m;
  m.time = 1.0;
  EXPECT_EQ(e.addOdometry(m), InputVerdict::kAccepted);
  EXPECT_FALSE(e.initialized());
  EXPECT_EQ(e.validity(), EstimateValidity::kUninitialized);
  EXPECT_EQ(e.counters().odometry_without_rotor_speeds, 1u);
  e.addRotorSpeeds(1.0, model::RotorVector::Constant(v.hoverRotorSpeed()));
  m.time = 1.01;
  EXPECT_EQ(e.addOdometry(m), InputVerdict::kAccepted);
  EXPECT_TRUE(e.initialized());
}

TEST(UsqueForceEstimator, ConstructorRefusesImpossibleParameters) {
  ForceEstimatorParameters p;
  p.alpha = -1.0;
  EXPECT_THROW(UsqueForceEstimator(vehicle(), p), ParameterError);
  model::FireflyParameters v = vehicle();
  v.body_mass = -1.0;
  EXPECT_THROW(UsqueForceEstimator(v, ForceEstimatorParameters{}), ParameterError);
}

// --- attitude and long runs ------------------------------------------------------------------

class AttitudeSweep : public ::testing::TestWithParam<unsigned> {};

TEST_P(AttitudeSweep, SingularityFreeThroughYawWrapAndSixtyDegreesRoll) {
  const model::FireflyParameters v = vehicle();
  UsqueForceEstimator e(v, ForceEstimatorParameters::fromYamlFile(kConfig));
  const test::WrenchProfile pull =
      test::stepProfile({{4.0, 12.0, model::ExternalWrench{Eigen::Vector3d(1.5, -1.0, 2.0), 0.1}}});
  test::SyntheticFlight flight(v, test::Trajectory::kAttitudeSweep, pull, GetParam());
  double max_roll = 0.0, min_yaw = 0.0, max_yaw = 0.0, max_attitude_error = 0.0;
  int yaw_wraps = 0;
  double previous_yaw = 0.0;
  std::vector<test::EstimateSample> samples;
  for (int k = 0; k < 1600; ++k) {
    const test::FlightFrame f = flight.next();
    e.addRotorSpeeds(f.time, f.rotor_speeds);
    e.addOdometry(f.odometry);
    const Eigen::Vector3d rpy = model::rollPitchYawFromQuaternion(f.truth.orientation);
    max_roll = std::max(max_roll, std::abs(rpy.x()));
    min_yaw = std::min(min_yaw, rpy.z());
    max_yaw = std::max(max_yaw, rpy.z());
    if (k > 0 && std::abs(rpy.z() - previous_yaw) > M_PI) ++yaw_wraps;
    previous_yaw = rpy.z();
    ASSERT_TRUE(e.bodyState().orientation.coeffs().allFinite());
    ASSERT_TRUE(e.covariance().allFinite());
    if (k > 100) {
      max_attitude_error = std::max(max_attitude_error,
                                    e.bodyState().orientation.angularDistance(f.truth.orientation));
    }
    test::EstimateSample s;
    s.time = f.time;
    s.estimate << e.wrench().force, e.wrench().yaw_torque;
    s.truth << f.truth_wrench.force, f.truth_wrench.yaw_torque;
    samples.push_back(s);
  }
  // The flight really went there.
  EXPECT_GT(max_roll, 55.0 * M_PI / 180.0);
  EXPECT_LT(min_yaw, -3.0);
  EXPECT_GT(max_yaw, 3.0);
  EXPECT_GE(yaw_wraps, 3);
  // Attitude within 1 deg of the truth (measurement noise is 0.5 deg per axis).
  EXPECT_LT(max_attitude_error, 1.0 * M_PI / 180.0);
  EXPECT_EQ(e.counters().cholesky_failures, 0u);
  // The wrench estimate stays right through the maneuver. The bound is not the hover one:
  // the forward-Euler step of eq. 8 at 10 ms holds the thrust direction over the step, and
  // here the ~25 N thrust vector turns at up to ~2 rad/s (roll rate 1.6 rad/s plus yaw rate
  // 1.5 rad/s), an error of about T w dt / 2 = 0.25 N on x and y (docs/estimation.md).
  const std::vector<std::pair<double, double>> steady = {{1.5, 4.0}, {4.5, 12.0}, {12.5, 16.0}};
  for (int axis = 0; axis < 3; ++axis) {
    const double rms = test::rmsError(samples, axis, steady);
    std::printf("attitude sweep seed %u axis %d RMS %.3f\n", GetParam(), axis, rms);
    EXPECT_LE(rms, 0.3) << "axis " << axis;
  }
  EXPECT_LE(test::rmsError(samples, 3, steady), 0.01);
}

INSTANTIATE_TEST_SUITE_P(Seeds, AttitudeSweep, ::testing::Values(21u, 22u));

TEST(UsqueForceEstimator, CovarianceStaysSymmetricPositiveDefiniteForOneHourAt100Hz) {
  const model::FireflyParameters v = vehicle();
  UsqueForceEstimator e(v, ForceEstimatorParameters::fromYamlFile(kConfig));
  // Slowly varying pulls so that the filter keeps working.
  test::SyntheticFlight flight(
      v, test::Trajectory::kFigureEight,
      [](double t) {
        model::ExternalWrench w;
        w.force = Eigen::Vector3d(std::sin(0.01 * t), 0.5, std::cos(0.013 * t));
        w.yaw_torque = 0.05 * std::sin(0.02 * t);
        return w;
      },
      31);
  const int steps = 3600 * 100;
  double worst_asymmetry = 0.0, smallest_eigenvalue = 1e9;
  for (int k = 0; k < steps; ++k) {
    const test::FlightFrame f = flight.next();
    e.addRotorSpeeds(f.time, f.rotor_speeds);
    ASSERT_EQ(e.addOdometry(f.odometry), InputVerdict::kAccepted) << "step " << k;
    if (k % 500 == 0) {
      const auto& p = e.covariance();
      worst_asymmetry = std::max(worst_asymmetry, (p - p.transpose()).cwiseAbs().maxCoeff());
      Eigen::SelfAdjointEigenSolver<UsqueForceEstimator::Covariance> eig(p);
      ASSERT_EQ(eig.info(), Eigen::Success);
      smallest_eigenvalue = std::min(smallest_eigenvalue, eig.eigenvalues().minCoeff());
      ASSERT_GT(eig.eigenvalues().minCoeff(), 0.0) << "step " << k;
    }
  }
  EXPECT_EQ(worst_asymmetry, 0.0);  // symmetrized every step
  EXPECT_GT(smallest_eigenvalue, 0.0);
  EXPECT_EQ(e.counters().cholesky_failures, 0u);
  EXPECT_EQ(e.counters().innovation_failures, 0u);
  EXPECT_TRUE(e.valid());
  EXPECT_NEAR(e.wrench().force.y(), 0.5, 0.4);
}

}  // namespace
