// Tests of LinearMpcSupervisor: which odometry reaches the MPC, the failsafe (entry on bad,
// stale, backwards odometry and after the watchdog timeout; exit with a reset), the initial
// hold, reference checks, and one command per odometry message even when it is refused.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "passive_force_control/model/firefly_parameters.h"
#include "passive_force_control/model/quaternion_utils.h"
#include "passive_force_control/mpc/linear_mpc_supervisor.h"

namespace passive_force_control::mpc {
namespace {

constexpr double kTimeout = 0.05;   // s, odometry_timeout
constexpr double kHoverTime = 0.5;  // s, failsafe_hover_time

LinearMpcParameters mpcParameters() {
  return LinearMpcParameters::defaultsFor(model::FireflyParameters());
}

LinearMpcSafetyParameters safetyParameters() {
  LinearMpcSafetyParameters s;
  s.odometry_timeout = kTimeout;
  s.failsafe_hover_time = kHoverTime;
  return s;
}

model::RigidBodyState at(const Eigen::Vector3d& p, double yaw = 0.0) {
  model::RigidBodyState s;
  s.position = p;
  s.orientation = model::quaternionFromRollPitchYaw(0.0, 0.0, yaw);
  return s;
}

MpcReferencePoint pose(const Eigen::Vector3d& p) {
  MpcReferencePoint r;
  r.position = p;
  return r;
}

class SupervisorTest : public ::testing::Test {
 protected:
  // Fresh odometry at time t (arrives at once, both clocks).
  SupervisorStep fresh(double t, const Eigen::Vector3d& p = Eigen::Vector3d(0, 0, 1.6)) {
    return supervisor_.onOdometry(at(p), t, t, t);
  }
  void expectFailsafe(const SupervisorStep& step, double thrust_fraction) {
    EXPECT_TRUE(step.failsafe);
    EXPECT_EQ(step.command.roll, 0.0);
    EXPECT_EQ(step.command.pitch, 0.0);
    EXPECT_EQ(step.command.yaw_rate, 0.0);
    EXPECT_NEAR(step.command.thrust, thrust_fraction * hover_, 1e-9);
  }

  LinearMpcParameters params_ = mpcParameters();
  LinearMpcSupervisor supervisor_{params_, safetyParameters()};
  const double hover_ = params_.hoverThrust();
};

TEST_F(SupervisorTest, FreshOdometryIsUsedAndCounted) {
  const SupervisorStep step = fresh(10.0);
  EXPECT_EQ(step.use, OdometryUse::kUsed);
  EXPECT_FALSE(step.failsafe);
  EXPECT_TRUE(supervisor_.hasOdometry());
  EXPECT_FALSE(supervisor_.inFailsafe());
  EXPECT_EQ(supervisor_.counters().commands, 1u);
  EXPECT_EQ(supervisor_.counters().failsafe_commands, 0u);
  EXPECT_GE(supervisor_.counters().max_solve_us, supervisor_.counters().last_solve_us);
}

TEST_F(SupervisorTest, InitialHoldAtTheFirstOdometryOnly) {
  const Eigen::Vector3d start(1.0, -2.0, 1.2);
  SupervisorStep step = supervisor_.onOdometry(at(start, 0.7), 1.0, 1.0, 1.0);
  EXPECT_TRUE(step.initial_hold);
  ASSERT_EQ(supervisor_.mpc().reference().size(), 1u);
  EXPECT_EQ(supervisor_.mpc().reference().points().front().position, start);
  EXPECT_NEAR(supervisor_.mpc().reference().points().front().yaw, 0.7, 1e-12);
  // Where it is, level: near hover thrust, no tilt.
  EXPECT_NEAR(step.command.thrust, hover_, 0.5);
  EXPECT_NEAR(step.command.pitch, 0.0, 1e-3);
  // Later messages keep the first hold, even from elsewhere.
  step = supervisor_.onOdometry(at(Eigen::Vector3d(5.0, 5.0, 3.0)), 1.01, 1.01, 1.01);
  EXPECT_FALSE(step.initial_hold);
  EXPECT_EQ(supervisor_.mpc().reference().points().front().position, start);
}

TEST_F(SupervisorTest, NoInitialHoldWhenAReferenceCameFirst) {
  ASSERT_EQ(supervisor_.setReference(pose(Eigen::Vector3d(1.0, 0.0, 1.6))),
            ReferenceCheck::kAccepted);
  const SupervisorStep step = fresh(1.0, Eigen::Vector3d(0.0, 0.0, 1.6));
  EXPECT_FALSE(step.initial_hold);
  EXPECT_EQ(supervisor_.mpc().reference().points().front().position.x(), 1.0);
  EXPECT_GT(step.command.pitch, 0.02);  // towards +x
}

TEST_F(SupervisorTest, StaleOdometryGetsTheFailsafe) {
  fresh(1.0);
  const SupervisorStep step =
      supervisor_.onOdometry(at(Eigen::Vector3d(0, 0, 1.6)), 1.01, 1.01 + 2 * kTimeout, 1.11);
  EXPECT_EQ(step.use, OdometryUse::kStale);
  EXPECT_NEAR(step.age, 2 * kTimeout, 1e-12);
  expectFailsafe(step, 1.0);
  EXPECT_EQ(supervisor_.counters().stale_odometry, 1u);
  EXPECT_TRUE(supervisor_.inFailsafe());
  EXPECT_NE(supervisor_.counters().last_rejection.find("stale"), std::string::npos);
  // Younger than the timeout is fresh again.
  EXPECT_FALSE(
      supervisor_.onOdometry(at(Eigen::Vector3d(0, 0, 1.6)), 1.2, 1.2 + 0.9 * kTimeout, 1.3)
          .failsafe);
}

TEST_F(SupervisorTest, RepeatedAndBackwardsStampsGetTheFailsafe) {
  fresh(2.0);
  SupervisorStep step = fresh(2.0);  // repeated
  EXPECT_EQ(step.use, OdometryUse::kBackwards);
  expectFailsafe(step, 1.0);
  step = supervisor_.onOdometry(at(Eigen::Vector3d(0, 0, 1.6)), 1.99, 2.0, 2.0);
  EXPECT_EQ(step.use, OdometryUse::kBackwards);
  EXPECT_EQ(supervisor_.counters().odometry_backwards, 2u);
  EXPECT_EQ(supervisor_.counters().commands, 1u);
  // The next stamp after the last used one is taken again.
  EXPECT_EQ(fresh(2.01).use, OdometryUse::kUsed);
}

TEST_F(SupervisorTest, UnusableOdometryGetsTheFailsafeEvenBeforeTheFirstGoodOne) {
  const SupervisorStep step = supervisor_.onUnusableOdometry("NaN/Inf in pose or twist", 3.0);
  EXPECT_EQ(step.use, OdometryUse::kUnusable);
  expectFailsafe(step, 1.0);
  EXPECT_EQ(supervisor_.counters().rejected_odometry, 1u);
  EXPECT_EQ(supervisor_.counters().last_rejection, "odometry NaN/Inf in pose or twist");
  EXPECT_FALSE(supervisor_.hasOdometry());
  // The failsafe clock started at the refusal: descent thrust after the hover time.
  expectFailsafe(supervisor_.onUnusableOdometry("zero stamp", 3.0 + kHoverTime + 0.01),
                 supervisor_.safety().failsafe_descent_thrust_fraction);
}

TEST_F(SupervisorTest, OneCommandPerOdometryEvenWhenRefused) {
  // Every call returns exactly one command (there is no way to get none), finite and within
  // the thrust range whatever the input's fate.
  std::vector<SupervisorStep> steps;
  steps.push_back(fresh(1.0));
  steps.push_back(supervisor_.onUnusableOdometry("bad", 1.01));
  steps.push_back(fresh(1.0));  // backwards
  steps.push_back(supervisor_.onOdometry(at(Eigen::Vector3d(0, 0, 1.6)), 1.02, 1.5, 1.5));
  steps.push_back(fresh(1.6));
  ASSERT_EQ(steps.size(), 5u);
  const OdometryUse expected[] = {OdometryUse::kUsed, OdometryUse::kUnusable,
                                  OdometryUse::kBackwards, OdometryUse::kStale, OdometryUse::kUsed};
  for (std::size_t k = 0; k < steps.size(); ++k) {
    EXPECT_EQ(steps[k].use, expected[k]) << k;
    EXPECT_EQ(steps[k].failsafe, expected[k] != OdometryUse::kUsed) << k;
    EXPECT_TRUE(std::isfinite(steps[k].command.thrust)) << k;
    EXPECT_GE(steps[k].command.thrust, params_.thrust_min) << k;
    EXPECT_LE(steps[k].command.thrust, params_.thrust_max) << k;
  }
  EXPECT_EQ(supervisor_.counters().commands + supervisor_.counters().failsafe_commands, 5u);
}

TEST_F(SupervisorTest, WatchdogWaitsForTheFirstOdometryAndForBothClocks) {
  EXPECT_FALSE(supervisor_.onWatchdog(100.0, 100.0));  // never armed
  fresh(1.0);
  EXPECT_FALSE(supervisor_.onWatchdog(1.0 + 0.9 * kTimeout, 1.0 + 0.9 * kTimeout));
  // Only the simulated clock ran ahead (lockstep): no failsafe.
  EXPECT_FALSE(supervisor_.onWatchdog(1.0 + 10 * kTimeout, 1.0 + 0.5 * kTimeout));
  // Only the wall clock ran (paused simulation): no failsafe.
  EXPECT_FALSE(supervisor_.onWatchdog(1.0 + 0.5 * kTimeout, 1.0 + 10 * kTimeout));
  EXPECT_FALSE(supervisor_.inFailsafe());
  EXPECT_EQ(supervisor_.counters().failsafe_commands, 0u);
}

// The nodelet's watchdog sleeps watchdogDelay(): just past it onWatchdog fails safe, just before
// it does not, whichever clock is the later one.
TEST_F(SupervisorTest, WatchdogDelayIsTheLaterOfTheTwoDeadlines) {
  EXPECT_EQ(supervisor_.watchdogDelay(100.0, 100.0), std::numeric_limits<double>::infinity())
      << "never armed";
  fresh(1.0);
  EXPECT_NEAR(supervisor_.watchdogDelay(1.0, 1.0), kTimeout, 1e-12);
  EXPECT_NEAR(supervisor_.watchdogDelay(1.0 + 0.3 * kTimeout, 1.0), kTimeout, 1e-12)
      << "the wall clock's deadline is the later one";
  EXPECT_NEAR(supervisor_.watchdogDelay(1.0, 1.0 + 0.4 * kTimeout), kTimeout, 1e-12);
  const double d = supervisor_.watchdogDelay(1.0 + 0.3 * kTimeout, 1.0 + 0.5 * kTimeout);
  EXPECT_NEAR(d, 0.7 * kTimeout, 1e-12);
  EXPECT_GT(
      supervisor_.watchdogDelay(1.0 + 0.3 * kTimeout + d - 1e-4, 1.0 + 0.5 * kTimeout + d - 1e-4),
      0.0);
  EXPECT_FALSE(
      supervisor_.onWatchdog(1.0 + 0.3 * kTimeout + d - 1e-4, 1.0 + 0.5 * kTimeout + d - 1e-4));
  EXPECT_LT(
      supervisor_.watchdogDelay(1.0 + 0.3 * kTimeout + d + 1e-4, 1.0 + 0.5 * kTimeout + d + 1e-4),
      0.0);
  EXPECT_TRUE(
      supervisor_.onWatchdog(1.0 + 0.3 * kTimeout + d + 1e-4, 1.0 + 0.5 * kTimeout + d + 1e-4));
  // Fresh odometry re-arms it from its stamp (ROS clock) and its handling (wall clock).
  fresh(2.0);
  EXPECT_NEAR(supervisor_.watchdogDelay(2.0, 2.0), kTimeout, 1e-12);
}

// The silence counts from the odometry's stamp, not from when it was handled: a clock that
// lagged behind the chain at handling time (a loaded machine in lockstep) cannot make fresh
// odometry look old later, and a late handling cannot hide a stream that stopped.
TEST_F(SupervisorTest, WatchdogSilenceCountsFromTheOdometryStamp) {
  // Stamped 1.0, handled while the node's clock still read 0.97 (behind the chain).
  ASSERT_FALSE(supervisor_.onOdometry(at(Eigen::Vector3d(0, 0, 1.6)), 1.0, 0.97, 5.0).failsafe);
  EXPECT_NEAR(supervisor_.silence(1.0 + 0.9 * kTimeout), 0.9 * kTimeout, 1e-12);
  EXPECT_FALSE(supervisor_.onWatchdog(1.0 + 0.9 * kTimeout, 5.0 + 10 * kTimeout));
  EXPECT_FALSE(supervisor_.inFailsafe());
  // Stamped 2.0, handled late (clock 2.04): the stream stopped at 2.0, so 2.0 + 1.1 timeout
  // is past the limit although only 0.01 s passed since it was handled.
  ASSERT_FALSE(supervisor_.onOdometry(at(Eigen::Vector3d(0, 0, 1.6)), 2.0, 2.04, 6.0).failsafe);
  EXPECT_TRUE(supervisor_.onWatchdog(2.0 + 1.1 * kTimeout, 6.0 + 10 * kTimeout));
}

TEST_F(SupervisorTest, WatchdogEntersTheFailsafeAfterTheTimeoutThenDescends) {
  fresh(1.0);
  const auto first = supervisor_.onWatchdog(1.0 + 2 * kTimeout, 1.0 + 2 * kTimeout);
  ASSERT_TRUE(first);
  EXPECT_TRUE(supervisor_.inFailsafe());
  EXPECT_EQ(first->pitch, 0.0);
  EXPECT_NEAR(first->thrust, hover_, 1e-9);
  EXPECT_NEAR(supervisor_.silence(1.0 + 2 * kTimeout), 2 * kTimeout, 1e-12);
  // The hover time counts from the last usable odometry, not from the first failsafe command.
  const auto later = supervisor_.onWatchdog(1.0 + kHoverTime + 0.01, 1.0 + kHoverTime + 0.01);
  ASSERT_TRUE(later);
  EXPECT_NEAR(later->thrust, supervisor_.safety().failsafe_descent_thrust_fraction * hover_, 1e-9);
  EXPECT_EQ(supervisor_.counters().failsafe_commands, 2u);
}

TEST_F(SupervisorTest, FreshOdometryLeavesTheFailsafeWithAReset) {
  ASSERT_EQ(supervisor_.setReference(pose(Eigen::Vector3d(1.0, 0.0, 1.6))),
            ReferenceCheck::kAccepted);
  // Build up observer / input history, then lose the stream.
  for (int k = 0; k < 50; ++k) fresh(1.0 + 0.01 * k);
  ASSERT_TRUE(supervisor_.onWatchdog(2.0, 2.0));
  const SupervisorStep back = fresh(2.5);
  EXPECT_EQ(back.use, OdometryUse::kUsed);
  EXPECT_FALSE(back.failsafe);
  EXPECT_FALSE(supervisor_.inFailsafe());
  EXPECT_NEAR(back.resumed_after, 2.5 - 1.49, 1e-9);  // since the last usable odometry
  // After the reset the MPC computes the same command as a fresh one with the same reference.
  LinearMpcSupervisor reference_run(params_, safetyParameters());
  ASSERT_EQ(reference_run.setReference(pose(Eigen::Vector3d(1.0, 0.0, 1.6))),
            ReferenceCheck::kAccepted);
  const SupervisorStep expected =
      reference_run.onOdometry(at(Eigen::Vector3d(0, 0, 1.6)), 2.5, 2.5, 2.5);
  EXPECT_NEAR(back.command.pitch, expected.command.pitch, 1e-9);
  EXPECT_NEAR(back.command.roll, expected.command.roll, 1e-9);
  EXPECT_NEAR(back.command.thrust, expected.command.thrust, 1e-9);
  // A following good message is plain again.
  EXPECT_LT(fresh(2.51).resumed_after, 0.0);
}

TEST_F(SupervisorTest, ReferencesOutsideTheVolumeOrNotFiniteAreRefusedAndTheLastOneHeld) {
  ASSERT_EQ(supervisor_.setReference(pose(Eigen::Vector3d(1.0, 0.0, 1.6))),
            ReferenceCheck::kAccepted);
  EXPECT_EQ(supervisor_.setReference(pose(Eigen::Vector3d(-100.0, 0.0, 1.6))),
            ReferenceCheck::kOutsideFlightVolume);
  EXPECT_EQ(supervisor_.setReference(
                pose(Eigen::Vector3d(std::numeric_limits<double>::quiet_NaN(), 0.0, 1.6))),
            ReferenceCheck::kNotFinite);
  EXPECT_EQ(supervisor_.counters().rejected_reference, 2u);
  EXPECT_EQ(supervisor_.mpc().reference().points().front().position.x(), 1.0);

  MpcReferenceTrajectory backwards;
  backwards.append(2.0, pose(Eigen::Vector3d(-2.0, 0.0, 1.6)));
  backwards.append(1.0, pose(Eigen::Vector3d(-2.0, 0.0, 1.6)));
  EXPECT_EQ(supervisor_.setTrajectory(backwards), ReferenceCheck::kTimesNotIncreasing);
  EXPECT_EQ(supervisor_.setTrajectory(MpcReferenceTrajectory()), ReferenceCheck::kEmptyTrajectory);
  EXPECT_EQ(supervisor_.counters().rejected_trajectory, 2u);
  EXPECT_EQ(supervisor_.mpc().reference().points().front().position.x(), 1.0);

  MpcReferenceTrajectory good;
  good.append(1.0, pose(Eigen::Vector3d(0.0, 2.0, 1.6)));
  good.append(2.0, pose(Eigen::Vector3d(0.0, 3.0, 1.6)));
  EXPECT_EQ(supervisor_.setTrajectory(good), ReferenceCheck::kAccepted);
  EXPECT_EQ(supervisor_.mpc().reference().size(), 2u);
}

TEST_F(SupervisorTest, WrapperRefusalsAreCounted) {
  supervisor_.countRejectedReference("reference frame 'x'");
  supervisor_.countRejectedTrajectory("no points");
  supervisor_.countRejectedWrench("external_wrench not finite");
  EXPECT_EQ(supervisor_.counters().rejected_reference, 1u);
  EXPECT_EQ(supervisor_.counters().rejected_trajectory, 1u);
  EXPECT_EQ(supervisor_.counters().rejected_wrench, 1u);
  EXPECT_EQ(supervisor_.counters().last_rejection, "external_wrench not finite");
}

TEST(LinearMpcSupervisor, ImpossibleSafetyParametersAreRefused) {
  LinearMpcSafetyParameters s;
  s.odometry_timeout = -1.0;
  EXPECT_THROW(LinearMpcSupervisor(mpcParameters(), s), ParameterError);
}

TEST(LinearMpcParameters, EnumSpellingsParseAndOthersNameTheKey) {
  EXPECT_EQ(parseSolverType("proxqp", "k"), MpcSolverType::kProxQp);
  EXPECT_EQ(parseSolverType("qpoases", "k"), MpcSolverType::kQpOases);
  EXPECT_EQ(parseDisturbanceSource("external_wrench", "k"), DisturbanceSource::kExternal);
  EXPECT_EQ(parseDisturbanceSource("none", "k"), DisturbanceSource::kNone);
  EXPECT_EQ(parseDisturbanceSource(toString(DisturbanceSource::kObserver), "k"),
            DisturbanceSource::kObserver);
  try {
    parseSolverType("osqp", "~solver");
    FAIL() << "osqp accepted";
  } catch (const ParameterError& e) {
    EXPECT_EQ(e.key(), "~solver");
  }
  EXPECT_THROW(parseDisturbanceSource("Observer", "~disturbance_source"), ParameterError);
}

}  // namespace
}  // namespace passive_force_control::mpc
