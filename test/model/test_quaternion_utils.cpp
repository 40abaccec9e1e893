#include <gtest/gtest.h>

#include <limits>
#include <random>

#include "passive_force_control/model/quaternion_utils.h"

using namespace passive_force_control::model;

namespace {
// Angle between two rotations, insensitive to the q / -q ambiguity.
double rotationDistance(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b) {
  return std::abs(std::abs(a.dot(b)) - 1.0);
}

Eigen::Quaterniond randomRotation(std::mt19937& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  Eigen::Quaterniond q(n(rng), n(rng), n(rng), n(rng));
  return q.normalized();
}
}  // namespace

TEST(QuaternionUtils, MrpRoundTripRandomRotations) {
  std::mt19937 rng(7);
  for (const double a : {0.0, 0.5, 1.0}) {
    for (int i = 0; i < 10000; ++i) {
      const Eigen::Quaterniond q = randomRotation(rng);
      const Eigen::Quaterniond back = quaternionFromMrp(mrpFromQuaternion(q, a), a);
      ASSERT_LT(rotationDistance(q, back), 1e-12) << "a=" << a;
      ASSERT_NEAR(back.norm(), 1.0, 1e-12);
    }
  }
}

TEST(QuaternionUtils, MrpRoundTripNearZeroAndNear180) {
  for (const double a : {0.0, 1.0}) {
    for (const double angle : {0.0, 1e-12, 1e-6, M_PI - 1e-6, M_PI - 1e-9, M_PI}) {
      const Eigen::Vector3d axis = Eigen::Vector3d(1, -2, 0.5).normalized();
      const Eigen::Quaterniond q(Eigen::AngleAxisd(angle, axis));
      const Eigen::Vector3d p = mrpFromQuaternion(q, a);
      ASSERT_TRUE(p.allFinite());
      const Eigen::Quaterniond back = quaternionFromMrp(p, a);
      EXPECT_LT(rotationDistance(q, back), 1e-12) << "a=" << a << " angle=" << angle;
    }
  }
}

TEST(QuaternionUtils, MrpSmallAngleIsRotationVector) {
  // With f = 2(a+1), p ~ angle * axis for small angles (eq. 21).
  const Eigen::Vector3d r(1e-4, -2e-4, 3e-4);
  for (const double a : {0.0, 0.3, 1.0}) {
    EXPECT_LT((mrpFromQuaternion(quaternionFromRotationVector(r), a) - r).norm(), 1e-10);
  }
}

TEST(QuaternionUtils, ExpLogRoundTrip) {
  std::mt19937 rng(3);
  for (int i = 0; i < 1000; ++i) {
    const Eigen::Quaterniond q = randomRotation(rng);
    EXPECT_LT(rotationDistance(q, quaternionFromRotationVector(rotationVectorFromQuaternion(q))),
              1e-12);
  }
}

TEST(QuaternionUtils, IntegrateBodyRateIsBodyFrame) {
  // Yaw by 90 deg, then a body roll rate: the body x axis now points along world y.
  const Eigen::Quaterniond q = quaternionFromRollPitchYaw(0, 0, M_PI / 2);
  const Eigen::Quaterniond q1 = integrateBodyRate(q, Eigen::Vector3d(M_PI / 2, 0, 0), 1.0);
  const Eigen::Vector3d body_y_in_world = q1 * Eigen::Vector3d::UnitY();
  EXPECT_LT((body_y_in_world - Eigen::Vector3d::UnitZ()).norm(), 1e-12);
}

TEST(QuaternionUtils, EulerRoundTripAndWrap) {
  const Eigen::Quaterniond q = quaternionFromRollPitchYaw(0.2, -0.3, 2.5);
  const Eigen::Vector3d rpy = rollPitchYawFromQuaternion(q);
  EXPECT_NEAR(rpy.x(), 0.2, 1e-12);
  EXPECT_NEAR(rpy.y(), -0.3, 1e-12);
  EXPECT_NEAR(rpy.z(), 2.5, 1e-12);
  EXPECT_NEAR(wrapAngle(3 * M_PI), M_PI, 1e-12);
  EXPECT_NEAR(wrapAngle(-M_PI), M_PI, 1e-12);
  EXPECT_NEAR(wrapAngle(0.5 - 4 * M_PI), 0.5, 1e-12);
}

TEST(QuaternionUtils, NormalizedUnitQuaternionRejectsNonFinite) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  const Eigen::Quaterniond untouched(0.5, 0.5, 0.5, 0.5);
  for (int i = 0; i < 4; ++i) {
    for (const double bad : {nan, inf, -inf}) {
      Eigen::Quaterniond raw(1.0, 0.0, 0.0, 0.0);
      raw.coeffs()[i] = bad;
      Eigen::Quaterniond out = untouched;
      EXPECT_FALSE(normalizedUnitQuaternion(raw, 1e-2, &out)) << "coefficient " << i;
      EXPECT_EQ(out.coeffs(), untouched.coeffs()) << "a rejected input must not write the output";
    }
  }
}

TEST(QuaternionUtils, NormalizedUnitQuaternionToleranceOnTheNorm) {
  const double tolerance = 1e-2;
  const Eigen::Quaterniond unit(
      Eigen::AngleAxisd(0.7, Eigen::Vector3d(1.0, -2.0, 0.5).normalized()));
  // Off by more than the tolerance, both ways: rejected, output untouched.
  for (const double scale : {1.0 + 2.0 * tolerance, 1.0 - 2.0 * tolerance, 0.0, 3.0}) {
    Eigen::Quaterniond out = Eigen::Quaterniond::Identity();
    EXPECT_FALSE(
        normalizedUnitQuaternion(Eigen::Quaterniond(scale * unit.coeffs()), tolerance, &out))
        << "scale " << scale;
    EXPECT_EQ(out.coeffs(), Eigen::Quaterniond::Identity().coeffs());
  }
  // Off by less than the tolerance: accepted and normalized to the same rotation.
  for (const double scale : {1.0 + 0.5 * tolerance, 1.0 - 0.5 * tolerance}) {
    Eigen::Quaterniond out;
    ASSERT_TRUE(
        normalizedUnitQuaternion(Eigen::Quaterniond(scale * unit.coeffs()), tolerance, &out))
        << "scale " << scale;
    EXPECT_NEAR(out.norm(), 1.0, 1e-15);
    EXPECT_LT((out.coeffs() - unit.coeffs()).norm(), 1e-14);
  }
  // A tighter tolerance rejects what a looser one accepts.
  Eigen::Quaterniond out;
  EXPECT_FALSE(normalizedUnitQuaternion(Eigen::Quaterniond(1.005 * unit.coeffs()), 1e-3, &out));
}

TEST(QuaternionUtils, NormalizedUnitQuaternionExactlyUnitAndAliasing) {
  Eigen::Quaterniond out;
  ASSERT_TRUE(normalizedUnitQuaternion(Eigen::Quaterniond::Identity(), 0.0, &out));
  EXPECT_EQ(out.coeffs(), Eigen::Quaterniond::Identity().coeffs());
  ASSERT_TRUE(normalizedUnitQuaternion(Eigen::Quaterniond(0.0, 0.0, -1.0, 0.0), 1e-2, &out));
  EXPECT_EQ(out.coeffs(), Eigen::Quaterniond(0.0, 0.0, -1.0, 0.0).coeffs());
  // In place, as the estimator's input checker uses it.
  Eigen::Quaterniond q(1.004, 0.0, 0.0, 0.0);
  ASSERT_TRUE(normalizedUnitQuaternion(q, 1e-2, &q));
  EXPECT_DOUBLE_EQ(q.w(), 1.0);
  EXPECT_EQ(q.vec(), Eigen::Vector3d::Zero());
}
