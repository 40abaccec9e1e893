#include <gtest/gtest.h>

#include "passive_force_control/model/firefly_dynamics.h"
#include "passive_force_control/model/quaternion_utils.h"

using namespace passive_force_control::model;

namespace {
RotorVector hover(const FireflyParameters& p) {
  return RotorVector::Constant(p.hoverRotorSpeed());
}
}  // namespace

TEST(FireflyDynamics, HoverHasZeroAcceleration) {
  const FireflyParameters p;
  const FireflyDynamics dyn(p);
  const StateDerivative d = dyn.derivative(RigidBodyState{}, hover(p), ExternalWrench{});
  EXPECT_LT(d.linear_acceleration.norm(), 1e-12);
  EXPECT_LT(d.angular_acceleration.norm(), 1e-12);
}

TEST(FireflyDynamics, FreeFall) {
  const FireflyParameters p;
  const FireflyDynamics dyn(p);
  RigidBodyState s;
  const RotorVector off = RotorVector::Zero();
  const double dt = 0.001;
  for (int k = 0; k < 1000; ++k) s = dyn.step(s, off, ExternalWrench{}, dt);
  EXPECT_NEAR(s.velocity.z(), -p.gravity * 1.0, 1e-9);
  // Forward Euler on p: sum_{k<N} v_k dt = -g dt^2 N(N-1)/2.
  EXPECT_NEAR(s.position.z(), -p.gravity * dt * dt * 1000 * 999 / 2.0, 1e-9);
}

TEST(FireflyDynamics, ExternalForceGivesForceOverMass) {
  const FireflyParameters p;
  const FireflyDynamics dyn(p);
  ExternalWrench ext;
  ext.force = Eigen::Vector3d(3.0, -2.0, 1.0);
  ext.yaw_torque = 0.2;
  RigidBodyState s;
  s.orientation = quaternionFromRollPitchYaw(0.0, 0.0, 1.0);  // yaw must not matter at hover
  const StateDerivative d = dyn.derivative(s, hover(p), ext);
  EXPECT_LT((d.linear_acceleration - ext.force / p.totalMass()).norm(), 1e-12);
  EXPECT_NEAR(d.angular_acceleration.z(), 0.2 / p.inertia.z(), 1e-12);
}

TEST(FireflyDynamics, RotorDragOpposesBodyHorizontalVelocity) {
  FireflyParameters p;
  p.drag_coefficient = 1e-3;
  const FireflyDynamics dyn(p);
  RigidBodyState s;
  s.velocity = Eigen::Vector3d(1.0, 0.0, 0.5);
  const Eigen::Vector3d drag = dyn.rotorDrag(s, hover(p));
  EXPECT_LT(drag.x(), 0.0);
  EXPECT_NEAR(drag.y(), 0.0, 1e-15);
  EXPECT_NEAR(drag.z(), 0.0, 1e-15);
  EXPECT_NEAR(drag.x(), -1e-3 * 6 * p.hoverRotorSpeed(), 1e-12);
}

TEST(FireflyDynamics, GyroscopicTorqueFromNetRotorMomentum) {
  const FireflyParameters p;
  const FireflyDynamics dyn(p);
  RotorVector n = hover(p);
  // Balanced rotors: no net angular momentum, no gyroscopic torque.
  EXPECT_LT(dyn.gyroscopicTorque(Eigen::Vector3d(1, 2, 0), n).norm(), 1e-15);
  n[0] += 100.0;  // rotor 0 spins counter-clockwise: h along +z_B
  const Eigen::Vector3d w(0.5, 0.0, 0.0);
  const Eigen::Vector3d tau = dyn.gyroscopicTorque(w, n);
  const Eigen::Vector3d expected = w.cross(Eigen::Vector3d(0, 0, p.rotor_inertia * 100.0));
  EXPECT_LT((tau - expected).norm(), 1e-15);
}

TEST(FireflyDynamics, QuaternionUnitAndTorqueFreeSpinConservesMomentum) {
  FireflyParameters p;
  p.rotor_inertia = 0.0;
  const FireflyDynamics dyn(p);
  RigidBodyState s;
  s.angular_velocity = Eigen::Vector3d(0.3, 0.05, 1.0);  // near the stable major axis
  const RotorVector off = RotorVector::Zero();
  const Eigen::Vector3d h0 = s.orientation * p.inertia.cwiseProduct(s.angular_velocity);
  const double dt = 1e-4;
  for (int k = 0; k < 100000; ++k) {
    s = dyn.step(s, off, ExternalWrench{}, dt);
    ASSERT_NEAR(s.orientation.norm(), 1.0, 1e-12);
  }
  const Eigen::Vector3d h1 = s.orientation * p.inertia.cwiseProduct(s.angular_velocity);
  // Forward Euler on omega drifts O(dt): 10 s of spin keeps |h| within 1 %.
  EXPECT_LT((h1 - h0).norm() / h0.norm(), 0.01);
}

// The pieces (rotorTerms, rotorForceWorld, rateTorques) are what derivative() and step() are
// made of: the estimator's sigma points share them, which is only exact if composing them
// gives the very same bits as the one-call forms.
TEST(FireflyDynamics, PiecesComposeBitForBitToDerivativeAndStep) {
  const FireflyParameters p;
  const FireflyDynamics dyn(p);
  RigidBodyState s;
  s.position = Eigen::Vector3d(0.3, -1.2, 2.0);
  s.velocity = Eigen::Vector3d(1.1, -0.7, 0.4);
  s.orientation = quaternionFromRollPitchYaw(0.2, -0.3, 1.1);
  s.angular_velocity = Eigen::Vector3d(0.5, -0.8, 0.3);
  ExternalWrench ext;
  ext.force = Eigen::Vector3d(0.4, -0.9, -2.5);
  ext.yaw_torque = 0.07;
  RotorVector n;
  n << 510.0, 530.0, 490.0, 505.0, 520.0, 480.0;

  const RotorTerms r = dyn.rotorTerms(n);
  EXPECT_NEAR(r.drag_gain, -p.drag_coefficient * n.sum(), 1e-12);
  EXPECT_NEAR(r.gyroscopic_gain, p.rotor_inertia * p.rotor_directions.dot(n), 1e-12);
  EXPECT_TRUE(r.wrench == dyn.allocation().wrench(n));

  const StateDerivative whole = dyn.derivative(s, n, ext);
  const StateDerivative pieces =
      dyn.derivative(r, dyn.rotorForceWorld(s, r), dyn.rateTorques(s.angular_velocity, r), ext);
  EXPECT_TRUE(whole.linear_acceleration == pieces.linear_acceleration);
  EXPECT_TRUE(whole.angular_acceleration == pieces.angular_acceleration);
  EXPECT_GT(whole.linear_acceleration.norm(), 0.1);  // a state where every term matters
  EXPECT_GT(dyn.rotorDrag(s, r).norm(), 1e-3);
  EXPECT_GT(dyn.gyroscopicTorque(s.angular_velocity, r).norm(), 1e-6);

  const RigidBodyState a = dyn.step(s, n, ext, 0.01);
  const RigidBodyState b = dyn.step(s, r, ext, 0.01);
  EXPECT_TRUE(a.position == b.position);
  EXPECT_TRUE(a.velocity == b.velocity);
  EXPECT_TRUE(a.orientation.coeffs() == b.orientation.coeffs());
  EXPECT_TRUE(a.angular_velocity == b.angular_velocity);
  EXPECT_TRUE(a.velocity == FireflyDynamics::euler(s.velocity, whole.linear_acceleration, 0.01));
}
