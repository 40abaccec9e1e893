#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "admittance_test_utils.h"
#include "passive_force_control/admittance/admittance_controller.h"
#include "passive_force_control/model/quaternion_utils.h"

using namespace passive_force_control::admittance;
using passive_force_control::admittance::test::at;
using passive_force_control::admittance::test::fsmTestParameters;
using passive_force_control::admittance::test::hoverPose;
using passive_force_control::model::wrapAngle;

namespace {

constexpr double kDt = 0.01;

AdmittanceParameters testParameters() {
  AdmittanceParameters p = fsmTestParameters(kDt, /*auto_engage=*/false);
  p.axes[kAxisYaw].threshold_on = 0.15;
  p.axes[kAxisYaw].threshold_off = 0.1;
  p.axes[kAxisYaw].max_deviation = 10.0;
  p.validate();
  return p;
}

// Engages through the calibration with a constant wrench `bias`; returns the step count used.
int engageWith(AdmittanceController* c, const Eigen::Vector4d& bias, const AdmittancePose& d) {
  EXPECT_TRUE(c->engage().success);
  int n = 0;
  while (c->fsm().state() == AdmittanceState::kCalibrating && n < 100000) {
    c->step(bias, d, at(d));
    ++n;
  }
  EXPECT_EQ(c->fsm().state(), AdmittanceState::kEngaged);
  return n;
}

}  // namespace

TEST(AdmittanceFsm, StartsIdleAndIgnoresForces) {
  AdmittanceController c(testParameters());
  const AdmittancePose d = hoverPose();
  for (int n = 0; n < 500; ++n) c.step(Eigen::Vector4d(8.0, -8.0, 3.0, 1.0), d, at(d));
  EXPECT_EQ(c.fsm().state(), AdmittanceState::kIdle);
  EXPECT_EQ(c.output().reference.position, d.position);
  EXPECT_NEAR(c.output().reference.yaw, d.yaw, 1e-15);
}

TEST(AdmittanceFsm, CalibrationTakesTavgAndRemovesAConstantBias) {
  AdmittanceParameters p = testParameters();
  // Thresholds below the bias: without calibration the 0.5 N would drift the reference.
  for (int i = 0; i < 3; ++i) {
    p.axes[i].threshold_on = 0.3;
    p.axes[i].threshold_off = 0.2;
  }
  p.axes[kAxisYaw].threshold_on = 0.03;
  p.axes[kAxisYaw].threshold_off = 0.02;
  const AdmittancePose d = hoverPose();
  const Eigen::Vector4d bias(0.5, -0.5, 0.5, 0.05);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> noise(-0.1, 0.1);  // below the 0.2 N off-threshold
  auto noisy = [&]() {
    Eigen::Vector4d w = bias;
    for (int i = 0; i < 3; ++i) w[i] += noise(rng);
    w[3] += 0.1 * noise(rng);
    return w;
  };

  AdmittanceController c(p);
  ASSERT_TRUE(c.engage().success);
  int n = 0;
  while (c.fsm().state() == AdmittanceState::kCalibrating) {
    c.step(noisy(), d, at(d));
    ++n;
  }
  EXPECT_EQ(n, 200);  // T_avg = 2 s at 100 Hz
  ASSERT_EQ(c.fsm().state(), AdmittanceState::kEngaged);
  EXPECT_NEAR(c.fsm().bias()[0], 0.5, 0.02);
  EXPECT_NEAR(c.fsm().bias()[1], -0.5, 0.02);
  EXPECT_NEAR(c.fsm().bias()[2], 0.5, 0.02);
  EXPECT_NEAR(c.fsm().bias()[3], 0.05, 0.002);
  for (int k = 0; k < 60 * 100; ++k) c.step(noisy(), d, at(d));
  EXPECT_EQ(c.output().reference.position, d.position);
  EXPECT_NEAR(c.output().reference.yaw, d.yaw, 1e-15);

  // Control: the same stream without calibration (bias never subtracted) does drift.
  AdmittanceParameters q = p;
  q.calibration.duration = kDt;  // one sample of zero wrench as the "offset"
  AdmittanceController uncalibrated(q);
  ASSERT_TRUE(uncalibrated.engage().success);
  uncalibrated.step(Eigen::Vector4d::Zero(), d, at(d));
  ASSERT_EQ(uncalibrated.fsm().state(), AdmittanceState::kEngaged);
  for (int k = 0; k < 60 * 100; ++k) uncalibrated.step(noisy(), d, at(d));
  EXPECT_GT((uncalibrated.output().reference.position - d.position).norm(), 1.0);
}

TEST(AdmittanceFsm, NoiseBelowThresholdsNeverMovesTheReferenceInTenMinutes) {
  const AdmittanceParameters p = testParameters();
  const AdmittancePose d = hoverPose();
  AdmittanceController c(p);
  engageWith(&c, Eigen::Vector4d::Zero(), d);
  std::mt19937 rng(42);
  // Noise up to 95 % of the ON threshold: it may cross OFF but never ON.
  std::uniform_real_distribution<double> f(-0.95, 0.95);
  std::uniform_real_distribution<double> t(-0.95 * 0.15, 0.95 * 0.15);
  const int steps = 10 * 60 * 100;
  for (int n = 0; n < steps; ++n) {
    c.step(Eigen::Vector4d(f(rng), f(rng), f(rng), t(rng)), d, at(d));
    ASSERT_EQ(c.fsm().state(), AdmittanceState::kEngaged);
  }
  EXPECT_EQ(c.output().reference.position, d.position);
  EXPECT_NEAR(c.output().reference.yaw, d.yaw, 1e-15);
  EXPECT_EQ(c.output().offset, Eigen::Vector4d::Zero());

  // Control: the same noise scaled above the threshold moves it, so the gate is what held it.
  AdmittanceController loud(p);
  engageWith(&loud, Eigen::Vector4d::Zero(), d);
  for (int n = 0; n < 6000; ++n) {
    loud.step(Eigen::Vector4d(2.0 + f(rng), f(rng), f(rng), t(rng)), d, at(d));
  }
  EXPECT_GT(loud.output().reference.position.x() - d.position.x(), 1.0);
}

TEST(AdmittanceFsm, HysteresisKeepsAnAxisActiveBetweenOffAndOn) {
  AdmittanceController c(testParameters());
  const AdmittancePose d = hoverPose();
  engageWith(&c, Eigen::Vector4d::Zero(), d);
  c.step(Eigen::Vector4d(0.9, 0, 0, 0), d, at(d));  // below ON: inactive
  EXPECT_FALSE(c.output().axis_active[kAxisX]);
  EXPECT_EQ(c.output().offset[kAxisX], 0.0);
  c.step(Eigen::Vector4d(1.1, 0, 0, 0), d, at(d));  // above ON: active
  EXPECT_TRUE(c.output().axis_active[kAxisX]);
  for (int n = 0; n < 50; ++n) c.step(Eigen::Vector4d(0.7, 0, 0, 0), d, at(d));  // between
  EXPECT_TRUE(c.output().axis_active[kAxisX]);
  EXPECT_NEAR(c.output().admitted_wrench[kAxisX], 0.7, 1e-15);  // the full force, no dead band
  c.step(Eigen::Vector4d(0.5, 0, 0, 0), d, at(d));              // below OFF: inactive again
  EXPECT_FALSE(c.output().axis_active[kAxisX]);
  EXPECT_EQ(c.output().admitted_wrench[kAxisX], 0.0);
}

TEST(AdmittanceFsm, EngagedResponseIsTheAxisLaw) {
  const AdmittanceParameters p = testParameters();
  const AdmittancePose d = hoverPose();
  AdmittanceController c(p);
  engageWith(&c, Eigen::Vector4d::Zero(), d);
  const Eigen::Vector4d f(2.0, -1.5, 1.2, 0.3);
  for (int n = 1; n <= 100; ++n) {
    c.step(f, d, at(d));
    for (int i = 0; i < 3; ++i) {
      const auto e = test::analyticStep(1.5, 3.0, 0.0, f[i], n * kDt);
      ASSERT_NEAR(c.output().reference.position[i] - d.position[i], e.e, 1e-9);
    }
  }
}

TEST(AdmittanceFsm, LandingDisengagesAfterTlandingWithinOneStep) {
  for (const double t_landing : {0.5, 0.37, 1.0}) {
    AdmittanceParameters p = testParameters();
    p.landing.duration = t_landing;
    AdmittanceController c(p);
    const AdmittancePose d = hoverPose();
    engageWith(&c, Eigen::Vector4d::Zero(), d);
    for (int n = 0; n < 100; ++n) c.step(Eigen::Vector4d::Zero(), d, at(d));
    const Eigen::Vector4d before = c.output().offset;
    // Touchdown: the ground pushes UP (ENU), the estimate shows F_z > F_bar = 5 N.
    const double t_touch = 0.0;
    double t_disengaged = -1.0;
    for (int n = 1; n <= 400; ++n) {
      c.step(Eigen::Vector4d(0, 0, 9.0, 0), d, at(d));
      if (c.output().transition == AdmittanceTransition::kLanded) {
        t_disengaged = n * kDt;
        break;
      }
      ASSERT_EQ(c.fsm().state(), AdmittanceState::kEngaged) << n;
    }
    ASSERT_GT(t_disengaged, 0.0) << "no landing detected";
    EXPECT_NEAR(t_disengaged - t_touch, t_landing, kDt + 1e-12) << t_landing;
    EXPECT_EQ(c.fsm().state(), AdmittanceState::kIdle);
    // The ground reaction pushed the z reference up during T_landing; that is undone.
    EXPECT_NEAR(c.output().offset[kAxisZ], before[kAxisZ], 1e-12);
    // Idle: further ground force does nothing.
    for (int n = 0; n < 200; ++n) c.step(Eigen::Vector4d(0, 0, 9.0, 0), d, at(d));
    EXPECT_EQ(c.fsm().state(), AdmittanceState::kIdle);
    EXPECT_NEAR(c.output().offset[kAxisZ], before[kAxisZ], 1e-12);
  }
}

TEST(AdmittanceFsm, DownwardPullOrShortPushIsNoLanding) {
  AdmittanceController c(testParameters());
  const AdmittancePose d = hoverPose();
  engageWith(&c, Eigen::Vector4d::Zero(), d);
  for (int n = 0; n < 300; ++n) c.step(Eigen::Vector4d(0, 0, -9.0, 0), d, at(d));  // pulled down
  EXPECT_EQ(c.fsm().state(), AdmittanceState::kEngaged);
  for (int n = 0; n < 49; ++n) c.step(Eigen::Vector4d(0, 0, 9.0, 0), d, at(d));  // 0.49 s
  c.step(Eigen::Vector4d::Zero(), d, at(d));
  for (int n = 0; n < 49; ++n) c.step(Eigen::Vector4d(0, 0, 9.0, 0), d, at(d));
  EXPECT_EQ(c.fsm().state(), AdmittanceState::kEngaged);
}

TEST(AdmittanceFsm, CollisionTriggersInTheStepTheThresholdIsCrossed) {
  const AdmittanceParameters p = testParameters();
  const AdmittancePose d = hoverPose();
  AdmittanceController c(p);
  engageWith(&c, Eigen::Vector4d::Zero(), d);
  for (int n = 0; n < 50; ++n) c.step(Eigen::Vector4d(0, 1.5, 0, 0), d, at(d));
  // Impact ramp in y: |F| grows 0.7 N per step; it crosses 20 N between two samples.
  int crossing = -1, triggered = -1;
  for (int n = 0; n < 60; ++n) {
    const double fy = 1.5 + 0.7 * n;
    if (crossing < 0 && fy > p.collision.force_threshold) crossing = n;
    c.step(Eigen::Vector4d(0.0, fy, 0.0, 0.0), d, at(d));
    if (triggered < 0 && c.output().transition == AdmittanceTransition::kCollision) triggered = n;
  }
  ASSERT_GE(crossing, 0);
  EXPECT_EQ(triggered, crossing);
  EXPECT_EQ(c.fsm().state(), AdmittanceState::kCollision);
}

TEST(AdmittanceFsm, CollisionRetreatsAlongTheForceAndStaysUntilReset) {
  AdmittanceParameters p = testParameters();
  p.collision.retreat_distance = 0.8;
  const AdmittancePose d = hoverPose();
  AdmittanceController c(p);
  engageWith(&c, Eigen::Vector4d::Zero(), d);
  AdmittanceVehicleState vehicle = at(d);
  vehicle.position.y() = -1.9;  // the vehicle touches a wall at y = -1.94
  const double z_ref = c.output().reference.position.z();
  c.step(Eigen::Vector4d(0.0, 34.5, -1.0, 0.0), d, vehicle);  // the wall pushes +y
  ASSERT_EQ(c.fsm().state(), AdmittanceState::kCollision);
  const AdmittancePose safe = c.output().reference;
  EXPECT_NEAR(safe.position.x(), vehicle.position.x(), 1e-9);
  EXPECT_NEAR(safe.position.y(), -1.9 + 0.8, 1e-9);
  EXPECT_NEAR(safe.position.z(), z_ref, 1e-12);
  // Stays, whatever the forces and the desired pose do, and refuses engage/disengage.
  AdmittancePose elsewhere = d;
  elsewhere.position.x() += 3.0;
  for (int n = 0; n < 1000; ++n) c.step(Eigen::Vector4d(5.0, 0.0, 0.0, 0.0), elsewhere, vehicle);
  EXPECT_EQ(c.fsm().state(), AdmittanceState::kCollision);
  EXPECT_EQ(c.output().reference.position, safe.position);
  EXPECT_FALSE(c.engage().success);
  EXPECT_FALSE(c.disengage().success);
  EXPECT_FALSE(c.recalibrate().success);
  // Reset: idle, and the reference stays at the safe point (no jump back to the wall).
  ASSERT_TRUE(c.reset(elsewhere).success);
  EXPECT_EQ(c.fsm().state(), AdmittanceState::kIdle);
  c.step(Eigen::Vector4d::Zero(), elsewhere, vehicle);
  EXPECT_NEAR((c.output().reference.position - safe.position).norm(), 0.0, 1e-12);
  EXPECT_FALSE(c.reset(elsewhere).success);  // nothing to reset any more
}

TEST(AdmittanceFsm, CollisionFixedModeGoesToThePreStoredPosition) {
  AdmittanceParameters p = testParameters();
  p.collision.safe_mode = AdmittanceCollisionParameters::SafeMode::kFixed;
  p.collision.safe_position = Eigen::Vector3d(0.5, 0.0, 1.2);
  const AdmittancePose d = hoverPose();
  AdmittanceController c(p);
  engageWith(&c, Eigen::Vector4d::Zero(), d);
  c.step(Eigen::Vector4d(25.0, 0.0, 0.0, 0.0), d, at(d));
  ASSERT_EQ(c.fsm().state(), AdmittanceState::kCollision);
  EXPECT_EQ(c.output().reference.position, p.collision.safe_position);
}

TEST(AdmittanceFsm, CollisionDisabledOrIdleDoesNotTrigger) {
  AdmittanceParameters p = testParameters();
  const AdmittancePose d = hoverPose();
  AdmittanceController idle(p);
  idle.step(Eigen::Vector4d(40.0, 0.0, 0.0, 0.0), d, at(d));
  EXPECT_EQ(idle.fsm().state(), AdmittanceState::kIdle);
  p.collision.enabled = false;
  AdmittanceController off(p);
  engageWith(&off, Eigen::Vector4d::Zero(), d);
  off.step(Eigen::Vector4d(40.0, 0.0, 0.0, 0.0), d, at(d));
  EXPECT_EQ(off.fsm().state(), AdmittanceState::kEngaged);
}

TEST(AdmittanceFsm, AutoEngageOnlyWhenHoveringAndNotOnTheGround) {
  AdmittanceParameters p = testParameters();
  p.calibration.auto_engage = true;
  p.calibration.hover_time = 1.0;
  const AdmittancePose d = hoverPose();
  AdmittanceController c(p);
  AdmittanceVehicleState moving = at(d);
  moving.velocity = Eigen::Vector3d(0.5, 0.0, 0.0);
  for (int n = 0; n < 300; ++n) c.step(Eigen::Vector4d::Zero(), d, moving);
  EXPECT_EQ(c.fsm().state(), AdmittanceState::kIdle);
  AdmittanceVehicleState far = at(d);
  far.position.z() = 0.05;  // sitting on the ground below the hover point
  for (int n = 0; n < 300; ++n) c.step(Eigen::Vector4d(0, 0, 14.0, 0), d, far);
  EXPECT_EQ(c.fsm().state(), AdmittanceState::kIdle);
  // On the ground exactly at the desired pose (desired = landing spot): the ground reaction
  // still prevents calibrating on it.
  for (int n = 0; n < 300; ++n) c.step(Eigen::Vector4d(0, 0, 14.0, 0), d, at(d));
  EXPECT_EQ(c.fsm().state(), AdmittanceState::kIdle);
  int n = 0;
  while (c.fsm().state() == AdmittanceState::kIdle && n < 1000) {
    c.step(Eigen::Vector4d::Zero(), d, at(d));
    ++n;
  }
  EXPECT_EQ(n, 100);  // hover_time
  EXPECT_EQ(c.fsm().state(), AdmittanceState::kCalibrating);
  // A pilot's disengage is not overridden by the automatic engagement.
  ASSERT_TRUE(c.disengage().success);
  for (int k = 0; k < 500; ++k) c.step(Eigen::Vector4d::Zero(), d, at(d));
  EXPECT_EQ(c.fsm().state(), AdmittanceState::kIdle);
}

TEST(AdmittanceFsm, DisengageFreezesTheOffsetAndReengageContinues) {
  AdmittanceController c(testParameters());
  const AdmittancePose d = hoverPose();
  engageWith(&c, Eigen::Vector4d::Zero(), d);
  for (int n = 0; n < 200; ++n) c.step(Eigen::Vector4d(2.0, 0, 0, 0), d, at(d));
  const double x = c.output().reference.position.x();
  ASSERT_GT(x - d.position.x(), 0.5);
  ASSERT_TRUE(c.disengage().success);
  for (int n = 0; n < 200; ++n) c.step(Eigen::Vector4d(2.0, 0, 0, 0), d, at(d));
  EXPECT_EQ(c.output().reference.position.x(), x);
  engageWith(&c, Eigen::Vector4d::Zero(), d);
  EXPECT_EQ(c.output().reference.position.x(), x);
  EXPECT_EQ(c.output().offset_rate[kAxisX], 0.0);
}

TEST(AdmittanceFsm, RecalibrateReplacesTheOffset) {
  AdmittanceController c(testParameters());
  const AdmittancePose d = hoverPose();
  engageWith(&c, Eigen::Vector4d(0.2, 0, 0, 0), d);
  EXPECT_NEAR(c.fsm().bias()[0], 0.2, 1e-12);
  ASSERT_TRUE(c.recalibrate().success);
  EXPECT_EQ(c.fsm().state(), AdmittanceState::kCalibrating);
  while (c.fsm().state() == AdmittanceState::kCalibrating) {
    c.step(Eigen::Vector4d(-0.4, 0, 0, 0), d, at(d));
  }
  EXPECT_NEAR(c.fsm().bias()[0], -0.4, 1e-12);
}

TEST(AdmittanceFsm, MasterWithDisabledAxesTracksTheDesiredPose) {
  AdmittanceParameters p = testParameters();
  for (auto& a : p.axes) a.enabled = false;
  AdmittanceController c(p);
  AdmittancePose d = hoverPose();
  engageWith(&c, Eigen::Vector4d::Zero(), d);
  for (int n = 0; n < 1000; ++n) {
    d.position.x() += 0.005;
    c.step(Eigen::Vector4d(3.0, -3.0, 2.0, 0.5), d, at(d));
    ASSERT_EQ(c.output().reference.position, d.position);
  }
  EXPECT_EQ(c.fsm().state(), AdmittanceState::kEngaged);
  EXPECT_FALSE(c.output().axis_active[kAxisX]);
}

TEST(AdmittanceFsm, OffsetFollowsAMovingDesiredPose) {
  AdmittanceController c(testParameters());
  AdmittancePose d = hoverPose();
  engageWith(&c, Eigen::Vector4d::Zero(), d);
  for (int n = 0; n < 100; ++n) c.step(Eigen::Vector4d(2.0, 0, 0, 0), d, at(d));
  const double e = c.output().offset[kAxisX];
  const double rate = c.output().offset_rate[kAxisX];
  d.position.x() += 1.0;  // a step of the desired trajectory
  c.step(Eigen::Vector4d(0.0, 0, 0, 0), d, at(d));
  // The offset evolved by the law (force now gated to zero), independent of the jump.
  EXPECT_NEAR(c.output().offset[kAxisX], e + rate * (1.5 / 3.0) * (1.0 - std::exp(-kDt * 2.0)),
              1e-12);
  EXPECT_NEAR(c.output().reference.position.x(), d.position.x() + c.output().offset[kAxisX], 1e-15);
}

TEST(AdmittanceFsm, YawWrapsAcrossPi) {
  AdmittanceParameters p = testParameters();
  p.axes[kAxisYaw].max_speed = 1.0;
  AdmittanceController c(p);
  AdmittancePose d = hoverPose();
  d.yaw = M_PI - 0.05;
  engageWith(&c, Eigen::Vector4d::Zero(), d);
  double previous = c.output().reference.yaw;
  double turned = 0.0;
  for (int n = 0; n < 300; ++n) {
    c.step(Eigen::Vector4d(0, 0, 0, 0.5), d, at(d));  // torque turns the reference positively
    const double yaw = c.output().reference.yaw;
    ASSERT_GT(yaw, -M_PI);
    ASSERT_LE(yaw, M_PI);
    const double delta = wrapAngle(yaw - previous);
    ASSERT_GE(delta, 0.0);
    ASSERT_LE(delta, 1.0 * kDt + 1e-12);  // continuous on the circle, never a 2 pi jump
    turned += delta;
    previous = yaw;
  }
  EXPECT_LT(c.output().reference.yaw, 0.0);  // it went across +pi to the negative side
  EXPECT_NEAR(turned, c.output().offset[kAxisYaw], 1e-9);
  // The desired yaw itself crossing +-pi moves the reference by the small true angle.
  const double before = c.output().reference.yaw;
  const double offset_before = c.output().offset[kAxisYaw];
  d.yaw = -M_PI + 0.05;  // +0.1 rad past pi
  c.step(Eigen::Vector4d::Zero(), d, at(d));
  const double offset_change = c.output().offset[kAxisYaw] - offset_before;
  EXPECT_NEAR(wrapAngle(c.output().reference.yaw - before), 0.1 + offset_change, 1e-12);
}

TEST(AdmittanceFsm, HoldZeroesTheRates) {
  AdmittanceController c(testParameters());
  const AdmittancePose d = hoverPose();
  engageWith(&c, Eigen::Vector4d::Zero(), d);
  for (int n = 0; n < 100; ++n) c.step(Eigen::Vector4d(2.0, 0, 0, 0), d, at(d));
  c.hold();
  EXPECT_EQ(c.axis(kAxisX).rate(), 0.0);
  const double x = c.output().reference.position.x();
  EXPECT_EQ(c.referenceFor(d).position.x(), x);
}

TEST(AdmittanceFsm, TranslationalSpeedLimitKeepsTheForceDirection) {
  AdmittanceParameters p = testParameters();
  p.max_translational_speed = 1.0;  // per-axis limits are 2 m/s: only the norm acts
  AdmittanceController c(p);
  const AdmittancePose d = hoverPose();
  engageWith(&c, Eigen::Vector4d::Zero(), d);
  const Eigen::Vector3d f(7.5, 2.4, -1.2);
  Eigen::Vector3d previous = c.output().reference.position;
  for (int n = 0; n < 500; ++n) {
    c.step(Eigen::Vector4d(f.x(), f.y(), f.z(), 0.0), d, at(d));
    const Eigen::Vector3d r = c.output().reference.position;
    ASSERT_LE((r - previous).norm(), 1.0 * kDt + 1e-12) << n;
    previous = r;
  }
  const Eigen::Vector3d moved = c.output().reference.position - d.position;
  EXPECT_NEAR(moved.normalized().dot(f.normalized()), 1.0, 1e-12);  // along the force
  EXPECT_NEAR(c.output().offset_rate.head<3>().norm(), 1.0, 1e-9);
  EXPECT_TRUE(c.output().axis_limited[kAxisX]);
}

TEST(AdmittanceFsm, ReferenceNeverLeadsTheVehicleByMoreThanTheLimit) {
  AdmittanceParameters p = testParameters();
  p.max_reference_lead = 0.3;
  AdmittanceController c(p);
  const AdmittancePose d = hoverPose();
  engageWith(&c, Eigen::Vector4d::Zero(), d);
  // The vehicle lags: it stays where it is while a strong pull drives the reference.
  const AdmittanceVehicleState stuck = at(d);
  for (int n = 0; n < 500; ++n) {
    c.step(Eigen::Vector4d(6.0, 3.0, 0.0, 0.0), d, stuck);
    ASSERT_LE((c.output().reference.position - stuck.position).norm(), 0.3 + 1e-12) << n;
  }
  const Eigen::Vector3d lead = c.output().reference.position - stuck.position;
  EXPECT_NEAR(lead.norm(), 0.3, 1e-9);
  EXPECT_NEAR(lead.normalized().dot(Eigen::Vector3d(2.0, 1.0, 0.0).normalized()), 1.0, 1e-6);
  EXPECT_LE(c.output().offset_rate.head<3>().dot(lead), 1e-12);  // no outward rate kept
  // The vehicle catches up: the reference moves on with it.
  AdmittanceVehicleState moved = stuck;
  moved.position += lead;
  c.step(Eigen::Vector4d(6.0, 3.0, 0.0, 0.0), d, moved);
  EXPECT_GT((c.output().reference.position - stuck.position).norm(), 0.3);
  // Without odometry the limit cannot act (and does not invent a vehicle position).
  AdmittanceController blind(p);
  engageWith(&blind, Eigen::Vector4d::Zero(), d);
  for (int n = 0; n < 500; ++n) blind.step(Eigen::Vector4d(6.0, 3.0, 0.0, 0.0), d, {});
  EXPECT_GT((blind.output().reference.position - d.position).norm(), 1.0);
}

TEST(AdmittanceFsm, HorizontalGateAdmitsADiagonalPullWhole) {
  // |F| = 1.2 N at 30 deg: F_y = 0.6 N is below the 1.0 N threshold on its own.
  const Eigen::Vector4d diagonal(1.2 * std::cos(M_PI / 6), 1.2 * std::sin(M_PI / 6), 0.0, 0.0);
  AdmittanceParameters p = testParameters();
  AdmittanceController per_axis(p);
  p.horizontal_gate = true;
  p.validate();
  AdmittanceController joint(p);
  const AdmittancePose d = hoverPose();
  engageWith(&per_axis, Eigen::Vector4d::Zero(), d);
  engageWith(&joint, Eigen::Vector4d::Zero(), d);
  for (int n = 0; n < 200; ++n) {
    per_axis.step(diagonal, d, at(d));
    joint.step(diagonal, d, at(d));
  }
  EXPECT_EQ(per_axis.output().offset[kAxisY], 0.0);  // the paper's per-axis gate drops F_y
  EXPECT_GT(per_axis.output().offset[kAxisX], 0.1);
  const Eigen::Vector2d moved = joint.output().offset.head<2>();
  EXPECT_NEAR(std::atan2(moved.y(), moved.x()), M_PI / 6, 1e-9);  // along the force
  EXPECT_TRUE(joint.output().axis_active[kAxisY]);
  // Below the threshold as a vector: nothing moves.
  AdmittanceController quiet(p);
  engageWith(&quiet, Eigen::Vector4d::Zero(), d);
  for (int n = 0; n < 200; ++n) quiet.step(Eigen::Vector4d(0.6, 0.6, 0.0, 0.0), d, at(d));
  EXPECT_EQ(quiet.output().offset, Eigen::Vector4d::Zero());
}
