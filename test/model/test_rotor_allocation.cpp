#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>

#include "passive_force_control/model/rotor_allocation.h"

using namespace passive_force_control::model;

TEST(RotorAllocation, RowsEqualRotorGeometry) {
  const FireflyParameters p;
  const RotorAllocation alloc(p);
  const double s = std::sin(M_PI / 6.0), c = std::cos(M_PI / 6.0);
  Eigen::Matrix<double, 4, 6> expected;
  // Row 0 ends in -s (the paper prints s; the rotor at 330 deg has y = -l s).
  expected << s, 1, s, -s, -1, -s,  //
      -c, 0, c, c, 0, -c,           //
      -1, 1, -1, 1, -1, 1,          //
      1, 1, 1, 1, 1, 1;
  EXPECT_LT((alloc.geometry() - expected).cwiseAbs().maxCoeff(), 1e-12);
  // Each column is the rotor's own position: torque = r x (0, 0, T).
  for (int i = 0; i < kRotorCount; ++i) {
    const Eigen::Vector3d r(p.arm_length * std::cos(p.rotor_angles[i]),
                            p.arm_length * std::sin(p.rotor_angles[i]), 0.0);
    const Eigen::Vector3d torque = r.cross(Eigen::Vector3d(0, 0, 1.0));
    EXPECT_NEAR(alloc.allocation()(0, i) / p.thrust_constant, torque.x(), 1e-12);
    EXPECT_NEAR(alloc.allocation()(1, i) / p.thrust_constant, torque.y(), 1e-12);
    EXPECT_NEAR(alloc.allocation()(2, i),
                -p.rotor_directions[i] * p.moment_constant * p.thrust_constant, 1e-18);
  }
}

TEST(RotorAllocation, HoverSpeedAbout541) {
  const FireflyParameters p;
  EXPECT_NEAR(p.hoverRotorSpeed(), 541.0, 1.0);
  const RotorAllocation alloc(p);
  const RotorVector n = RotorVector::Constant(p.hoverRotorSpeed());
  const RotorWrench u = alloc.wrench(n);
  EXPECT_NEAR(u[3], p.totalMass() * p.gravity, 1e-9);
  EXPECT_NEAR(u.head<3>().norm(), 0.0, 1e-12);
}

TEST(RotorAllocation, PureYawTorqueChangesOnlyU3) {
  const FireflyParameters p;
  const RotorAllocation alloc(p);
  const RotorWrench hover(0, 0, 0, p.totalMass() * p.gravity);
  RotorWrench yaw = hover;
  yaw[2] = 0.1;
  const RotorWrench achieved = alloc.wrench(alloc.rotorSpeeds(yaw));
  EXPECT_NEAR(achieved[0], 0.0, 1e-9);
  EXPECT_NEAR(achieved[1], 0.0, 1e-9);
  EXPECT_NEAR(achieved[2], 0.1, 1e-9);
  EXPECT_NEAR(achieved[3], hover[3], 1e-9);
}

TEST(RotorAllocation, InverseRoundTripAndClamp) {
  const FireflyParameters p;
  const RotorAllocation alloc(p);
  const RotorWrench u(0.3, -0.2, 0.05, 16.0);
  EXPECT_LT((alloc.wrench(alloc.rotorSpeeds(u)) - u).norm(), 1e-9);
  // Impossible requests clamp to [0, n_max], never NaN.
  const RotorVector high = alloc.rotorSpeeds(RotorWrench(0, 0, 0, 1e4));
  EXPECT_TRUE((high.array() <= p.max_rotor_speed).all());
  const RotorVector neg = alloc.rotorSpeeds(RotorWrench(50.0, 0, 0, 0));
  EXPECT_TRUE(neg.allFinite());
  EXPECT_TRUE((neg.array() >= 0.0).all());
}
