// AdmittanceRunner: the stamp-to-step phase accumulator, the clock-reset rebase, the stale
// hold and its release, the odometry freshness limit, the desired selection, the one last
// reference, the log lines and the spring polyline.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <string>

#include "admittance_test_utils.h"
#include "passive_force_control/admittance/admittance_runner.h"

using namespace passive_force_control::admittance;

namespace {

constexpr double kDt = 0.01;
constexpr double kT0 = 100.0;
const double kNaN = std::numeric_limits<double>::quiet_NaN();

// The rostest's parameters: compliant x/y, a spring on z, stale after 0.1 s, no auto-engage.
AdmittanceParameters parameters() {
  return AdmittanceParameters::fromYamlFile(test::kSourceDir +
                                            "/test/admittance/nodelet_test.yaml");
}

AdmittancePose desired() {
  AdmittancePose d;
  d.position = Eigen::Vector3d(0.5, -1.0, 1.6);
  d.yaw = 0.4;
  return d;
}

const Eigen::Vector4d kBias(0.3, -0.3, 0.3, 0.02);
const Eigen::Vector4d kPull = kBias + Eigen::Vector4d(2.0, -1.5, 0.0, 0.3);

void expectSame(const AdmittancePose& a, const AdmittancePose& b) {
  EXPECT_EQ(a.position, b.position);
  EXPECT_EQ(a.yaw, b.yaw);
}

// A runner and a bare controller side by side, both engaged on the same calibration samples;
// the runner's stream is at exactly the control rate up to `*t`.
struct Pair {
  AdmittanceRunner runner{parameters()};
  AdmittanceController core{parameters()};
  double t = kT0;

  Pair() {
    EXPECT_FALSE(runner.setDesiredPose(desired()).has_value());
    EXPECT_TRUE(runner.command(AdmittanceCommand::kEngage, t).success);
    EXPECT_TRUE(core.engage().success);
    while (core.fsm().state() == AdmittanceState::kCalibrating) step(kBias);
    EXPECT_EQ(runner.controller().fsm().state(), AdmittanceState::kEngaged);
  }
  AdmittanceWrenchOutcome step(const Eigen::Vector4d& w) {
    t += kDt;
    const AdmittanceWrenchOutcome out = runner.addWrench(t, w, t);
    core.step(w, desired(), {});
    return out;
  }
};

TEST(AdmittanceRunner, StreamAtTheControlRateStepsOncePerSample) {
  Pair p;
  for (int i = 0; i < 100; ++i) {
    const AdmittanceWrenchOutcome out = p.step(kPull);
    ASSERT_EQ(out.result, AdmittanceWrenchResult::kStepped);
    ASSERT_EQ(out.steps, 1);
    expectSame(out.reference, p.core.output().reference);
  }
  EXPECT_GT(p.core.output().offset[kAxisX], 0.1);  // it did move
}

TEST(AdmittanceRunner, SlowerStreamStepsTwicePerSampleExactlyLikeTheCore) {
  Pair p;
  for (int i = 0; i < 50; ++i) {
    p.t += 2 * kDt;
    const AdmittanceWrenchOutcome out = p.runner.addWrench(p.t, kPull, p.t);
    ASSERT_EQ(out.steps, 2) << i;
    p.core.step(kPull, desired(), {});
    p.core.step(kPull, desired(), {});
    expectSame(out.reference, p.core.output().reference);
  }
}

TEST(AdmittanceRunner, FasterStreamStepsEveryOtherSampleAndKeepsTheTimeScale) {
  Pair p;
  int steps = 0;
  for (int i = 0; i < 200; ++i) {  // 200 Hz for one second
    p.t += 0.5 * kDt;
    const AdmittanceWrenchOutcome out = p.runner.addWrench(p.t, kPull, p.t);
    ASSERT_EQ(out.result, AdmittanceWrenchResult::kStepped);
    ASSERT_TRUE(out.steps == 0 || out.steps == 1) << out.steps;
    steps += out.steps;
    for (int k = 0; k < out.steps; ++k) p.core.step(kPull, desired(), {});
    // A sample that completes no period republishes the last reference.
    expectSame(out.reference, p.core.output().reference);
  }
  EXPECT_EQ(steps, 100);
}

TEST(AdmittanceRunner, JitteryStreamNeverDriftsMoreThanHalfAPeriod) {
  AdmittanceRunner r(parameters());
  ASSERT_FALSE(r.setDesiredPose(desired()).has_value());
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> gap(0.1 * kDt, 1.9 * kDt);
  double t = kT0;
  ASSERT_EQ(r.addWrench(t, kBias, t).steps, 1);  // the first sample is one step
  long steps = 1;
  int idle_samples = 0;
  for (int i = 0; i < 5000; ++i) {
    t += gap(rng);
    const AdmittanceWrenchOutcome out = r.addWrench(t, kBias, t);
    ASSERT_EQ(out.result, AdmittanceWrenchResult::kStepped);
    steps += out.steps;
    idle_samples += out.steps == 0;
    // Phase accumulator: the steps taken follow the elapsed stamp time to within T/2.
    ASSERT_LE(std::abs(1.0 + (t - kT0) / kDt - steps), 0.5 + 1e-6) << i;
  }
  EXPECT_GT(idle_samples, 100);  // the jitter did produce samples without a step
}

TEST(AdmittanceRunner, ClockResetRestartsTheTimeBase) {
  Pair p;
  for (int i = 0; i < 10; ++i) p.step(kPull);
  const AdmittanceWrenchOutcome reset = p.runner.addWrench(10.0, kPull, 10.0);
  EXPECT_EQ(reset.result, AdmittanceWrenchResult::kStepped);
  EXPECT_TRUE(reset.clock_reset);
  EXPECT_NEAR(reset.stamp_jump, p.t - 10.0, 1e-9);
  EXPECT_EQ(reset.steps, 1);
  EXPECT_EQ(p.runner.counters().clock_resets, 1u);
  EXPECT_EQ(p.runner.counters().rejected_wrench, 0u);
  ASSERT_GE(reset.log.count, 1);
  EXPECT_EQ(reset.log.lines[0].kind, AdmittanceLogKind::kClockReset);
  EXPECT_TRUE(reset.log.lines[0].repeats);
  p.core.step(kPull, desired(), {});
  expectSame(reset.reference, p.core.output().reference);
  // The new time base runs on: the next period is one step.
  const AdmittanceWrenchOutcome next = p.runner.addWrench(10.0 + kDt, kPull, 10.0 + kDt);
  EXPECT_FALSE(next.clock_reset);
  EXPECT_EQ(next.steps, 1);
}

TEST(AdmittanceRunner, BadStampsAndValuesAreRejectedAndChangeNothing) {
  Pair p;
  for (int i = 0; i < 5; ++i) p.step(kPull);
  const AdmittancePose before = p.runner.controller().output().reference;
  const double t = p.t;
  EXPECT_EQ(p.runner.addWrench(t - 0.5, kPull, t).result, AdmittanceWrenchResult::kNotAfter);
  EXPECT_EQ(p.runner.addWrench(t, kPull, t).result, AdmittanceWrenchResult::kNotAfter);
  EXPECT_EQ(p.runner.addWrench(0.0, kPull, t).result, AdmittanceWrenchResult::kNoStamp);
  EXPECT_EQ(p.runner.addWrench(-3.0, kPull, t).result, AdmittanceWrenchResult::kNoStamp);
  EXPECT_EQ(p.runner.addWrench(kNaN, kPull, t).result, AdmittanceWrenchResult::kNoStamp);
  const AdmittanceWrenchOutcome nan =
      p.runner.addWrench(t + kDt, Eigen::Vector4d(kNaN, 0, 0, 0), t);
  EXPECT_EQ(nan.result, AdmittanceWrenchResult::kNotFinite);
  EXPECT_TRUE(nan.rejected());
  ASSERT_EQ(nan.log.count, 1);
  EXPECT_EQ(nan.log.lines[0].kind, AdmittanceLogKind::kRejectedWrench);
  EXPECT_NE(std::string(nan.log.lines[0].text.data()).find("(6 so far)"), std::string::npos)
      << nan.log.lines[0].text.data();
  EXPECT_EQ(p.runner.counters().rejected_wrench, 6u);
  EXPECT_EQ(p.runner.counters().clock_resets, 0u);
  expectSame(p.runner.controller().output().reference, before);
  // The time base is intact: the next period is exactly one step, as in the core.
  const AdmittanceWrenchOutcome out = p.step(kPull);
  EXPECT_EQ(out.steps, 1);
  expectSame(out.reference, p.core.output().reference);
}

TEST(AdmittanceRunner, GapLongerThanTheStaleTimeoutResumesWithOneStep) {
  Pair p;
  p.step(kPull);
  p.t += 0.35;  // 35 periods without a sample
  const AdmittanceWrenchOutcome out = p.runner.addWrench(p.t, kPull, p.t);
  EXPECT_EQ(out.steps, 1);
  EXPECT_FALSE(out.clock_reset);
}

TEST(AdmittanceRunner, WaitingForTheFirstWrenchPublishesTheDesiredPose) {
  AdmittanceRunner r(parameters());
  AdmittanceTickOutcome tick = r.tick(kT0);
  EXPECT_TRUE(tick.waiting);
  EXPECT_TRUE(tick.stale);
  EXPECT_FALSE(tick.publish);  // no desired pose yet either
  ASSERT_EQ(tick.log.count, 1);
  EXPECT_EQ(tick.log.lines[0].kind, AdmittanceLogKind::kWaiting);
  EXPECT_TRUE(r.stale());
  ASSERT_FALSE(r.setDesiredPose(desired()).has_value());
  tick = r.tick(kT0 + kDt);
  ASSERT_TRUE(tick.publish);
  expectSame(tick.reference, desired());
  EXPECT_EQ(r.counters().stale_events, 0u);  // waiting is not a stale event
  // The first wrench releases the stream.
  const AdmittanceWrenchOutcome first = r.addWrench(kT0 + kDt, kBias, kT0 + kDt);
  EXPECT_TRUE(first.released);
  EXPECT_FALSE(r.stale());
  expectSame(first.reference, desired());  // idle: desired + zero offset (wrap(0.4) = 0.4)
}

TEST(AdmittanceRunner, StaleStreamHoldsTheLastReferenceAndReleasesOnTheNextSample) {
  Pair p;
  for (int i = 0; i < 100; ++i) p.step(kPull);
  const AdmittancePose last = p.runner.controller().output().reference;
  ASSERT_GT(std::abs(p.runner.controller().axis(kAxisX).rate()), 0.01);
  const double arrival = p.t;

  AdmittanceTickOutcome tick = p.runner.tick(arrival + 0.05);
  EXPECT_FALSE(tick.stale);
  EXPECT_FALSE(tick.publish);
  // Exactly stale_timeout on a simulated clock is not stale yet (ROS duration arithmetic).
  tick = p.runner.tick(arrival + 0.1);
  EXPECT_FALSE(tick.stale) << tick.wrench_age;
  tick = p.runner.tick(arrival + 0.11);
  EXPECT_TRUE(tick.stale);
  EXPECT_TRUE(tick.went_stale);
  EXPECT_TRUE(p.runner.stale());
  ASSERT_TRUE(tick.publish);
  expectSame(tick.reference, last);
  EXPECT_EQ(p.runner.counters().stale_events, 1u);
  ASSERT_EQ(tick.log.count, 1);
  EXPECT_EQ(tick.log.lines[0].kind, AdmittanceLogKind::kWentStale);
  // The hold zeroed the rates: the offset stays where it is.
  for (int i = 0; i < kAdmittanceAxisCount; ++i) {
    EXPECT_EQ(p.runner.controller().axis(i).rate(), 0.0) << i;
  }
  tick = p.runner.tick(arrival + 0.12);
  EXPECT_TRUE(tick.stale);
  EXPECT_FALSE(tick.went_stale);
  ASSERT_TRUE(tick.publish);
  expectSame(tick.reference, last);
  EXPECT_EQ(tick.log.lines[0].kind, AdmittanceLogKind::kHolding);
  EXPECT_EQ(p.runner.counters().stale_events, 1u);

  // Resumed: released, the law continues from rest exactly like a held core.
  p.core.hold();
  const AdmittanceWrenchOutcome out = p.step(kPull);
  EXPECT_TRUE(out.released);
  EXPECT_FALSE(p.runner.stale());
  expectSame(out.reference, p.core.output().reference);
  tick = p.runner.tick(p.t + kDt);
  EXPECT_FALSE(tick.stale);
  EXPECT_FALSE(tick.publish);
}

// The nodelet's watchdog sleeps until staleDeadline(): a tick just after it finds the stream
// stale, a tick just before it does not; none while waiting or stale (every tick counts then).
TEST(AdmittanceRunner, StaleDeadlineIsWhereTheTickFindsTheStreamStale) {
  AdmittanceRunner waiting{parameters()};
  EXPECT_FALSE(waiting.staleDeadline().has_value());
  waiting.tick(kT0);
  EXPECT_FALSE(waiting.staleDeadline().has_value()) << "waiting for the first wrench";

  Pair p;
  p.step(kPull);
  const double arrival = p.t;
  ASSERT_TRUE(p.runner.staleDeadline().has_value());
  const double deadline = *p.runner.staleDeadline();
  EXPECT_DOUBLE_EQ(deadline, arrival + p.runner.parameters().stale_timeout);
  EXPECT_FALSE(p.runner.tick(deadline - 1e-3).stale);
  EXPECT_EQ(*p.runner.staleDeadline(), deadline) << "a tick does not move it";
  // A wrench arriving later (its arrival, not its stamp) moves the deadline.
  const double second = deadline - 5e-4;
  p.t += kDt;
  p.runner.addWrench(p.t, kPull, second);
  ASSERT_TRUE(p.runner.staleDeadline().has_value());
  EXPECT_DOUBLE_EQ(*p.runner.staleDeadline(), second + p.runner.parameters().stale_timeout);
  const double later = *p.runner.staleDeadline();
  EXPECT_FALSE(p.runner.tick(later - 1e-3).stale);
  EXPECT_TRUE(p.runner.tick(later + 1e-3).went_stale);
  EXPECT_FALSE(p.runner.staleDeadline().has_value()) << "stale: the hold ticks every period";
  p.t += kDt;
  p.runner.addWrench(p.t, kPull, later + 0.02);
  ASSERT_TRUE(p.runner.staleDeadline().has_value()) << "released";
  EXPECT_DOUBLE_EQ(*p.runner.staleDeadline(), later + 0.02 + p.runner.parameters().stale_timeout);
}

TEST(AdmittanceRunner, NodeClockResetDoesNotMakeTheStreamStale) {
  Pair p;
  p.step(kPull);
  // The node's clock went back (simulation restarted): the arrival is clamped to it.
  EXPECT_FALSE(p.runner.tick(5.0).stale);
  EXPECT_FALSE(p.runner.tick(5.05).stale);
  EXPECT_TRUE(p.runner.tick(5.2).stale);
}

// What a lockstep step is answered with before any wrench (docs/bridge.md "Protocol"): nothing
// at all until a start pose or a desired pose exists (the nodelet's ~wait_for_desired skips the
// start pose, so the world waits for the scenario's input), then the start pose, then the
// desired pose once it came.
TEST(AdmittanceRunner, HeldReferenceBeforeAnyWrench) {
  AdmittanceRunner r(parameters());
  AdmittancePose held;
  EXPECT_FALSE(r.heldReference(kT0, &held));
  // A start pose that is not finite is refused: still nothing to answer with.
  r.holdStartPose({Eigen::Vector3d(std::nan(""), 0.0, 1.0), 0.0});
  EXPECT_FALSE(r.heldReference(kT0, &held));
  r.holdStartPose({Eigen::Vector3d(0.5, 0.0, 0.2), 0.0});
  ASSERT_TRUE(r.heldReference(kT0, &held));
  EXPECT_EQ(held.position, Eigen::Vector3d(0.5, 0.0, 0.2));
  // Only the first odometry's pose counts.
  r.holdStartPose({Eigen::Vector3d(9.0, 9.0, 9.0), 0.0});
  ASSERT_TRUE(r.heldReference(kT0, &held));
  EXPECT_EQ(held.position, Eigen::Vector3d(0.5, 0.0, 0.2));
  ASSERT_FALSE(r.setDesiredPose(desired()).has_value());
  ASSERT_TRUE(r.heldReference(kT0, &held));
  expectSame(held, desired());
}

TEST(AdmittanceRunner, OdometryCountsOnlyWithinTheFreshnessLimit) {
  AdmittanceParameters params = parameters();
  EXPECT_EQ(params.odometry_timeout, 0.5);  // the default
  AdmittanceRunner r(params);
  EXPECT_FALSE(r.vehicleAt(kT0).valid);  // none yet
  ASSERT_FALSE(
      r.setOdometry(kT0, Eigen::Vector3d(1, 2, 3), Eigen::Vector3d(0.1, 0, 0)).has_value());
  EXPECT_TRUE(r.vehicleAt(kT0 + 0.49).valid);
  EXPECT_TRUE(r.vehicleAt(kT0 - 0.49).valid);
  EXPECT_FALSE(r.vehicleAt(kT0 + 0.5).valid);
  EXPECT_FALSE(r.vehicleAt(kT0 - 0.51).valid);
  EXPECT_EQ(r.vehicleAt(kT0).position, Eigen::Vector3d(1, 2, 3));
  EXPECT_EQ(r.vehicleAt(kT0).velocity, Eigen::Vector3d(0.1, 0, 0));

  params.odometry_timeout = 2.0;
  AdmittanceRunner longer(params);
  ASSERT_FALSE(
      longer.setOdometry(kT0, Eigen::Vector3d(1, 2, 3), Eigen::Vector3d::Zero()).has_value());
  EXPECT_TRUE(longer.vehicleAt(kT0 + 1.9).valid);
  EXPECT_FALSE(longer.vehicleAt(kT0 + 2.0).valid);

  // Bad odometry is refused and counted; the previous one stays.
  const auto refused = r.setOdometry(kT0 + 0.1, Eigen::Vector3d(kNaN, 0, 0), Eigen::Vector3d());
  ASSERT_TRUE(refused.has_value());
  EXPECT_EQ(refused->kind, AdmittanceLogKind::kRejectedOdometry);
  EXPECT_TRUE(r.setOdometry(kNaN, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()).has_value());
  EXPECT_EQ(r.counters().rejected_odometry, 2u);
  EXPECT_EQ(r.vehicleAt(kT0).position, Eigen::Vector3d(1, 2, 3));
}

TEST(AdmittanceRunner, StaleOdometryIsNotUsedForTheCollisionRetreat) {
  for (const double age : {0.2, 0.7}) {
    Pair p;
    for (int i = 0; i < 10; ++i) p.step(kBias);
    const Eigen::Vector3d vehicle(1.0, -1.9, 1.6);
    ASSERT_FALSE(
        p.runner.setOdometry(p.t + kDt - age, vehicle, Eigen::Vector3d::Zero()).has_value());
    const AdmittancePose before = p.runner.controller().lastReference();
    const AdmittanceWrenchOutcome out = p.step(kBias + Eigen::Vector4d(0.0, 30.0, 0.0, 0.0));
    ASSERT_EQ(out.transition_count, 1);
    EXPECT_EQ(out.transitions[0], AdmittanceTransition::kCollision);
    ASSERT_GE(out.log.count, 1);
    const AdmittanceLogLine& line = out.log.lines[out.log.count - 1];
    EXPECT_EQ(line.severity, AdmittanceLogSeverity::kError);
    EXPECT_NE(std::string(line.text.data()).find("COLLISION"), std::string::npos);
    // Retreat 0.8 m along +y from the vehicle if its odometry is fresh, else from the reference.
    const Eigen::Vector3d base = age < 0.5 ? vehicle : before.position;
    EXPECT_NEAR(out.reference.position.x(), base.x(), 1e-9) << age;
    EXPECT_NEAR(out.reference.position.y(), base.y() + 0.8, 1e-9) << age;
  }
}

TEST(AdmittanceRunner, NoDesiredMeansNoReferenceButTheTimeBaseRuns) {
  AdmittanceRunner r(parameters());
  const AdmittanceWrenchOutcome first = r.addWrench(kT0, kBias, kT0);
  EXPECT_EQ(first.result, AdmittanceWrenchResult::kNoDesired);
  EXPECT_FALSE(first.rejected());
  ASSERT_EQ(first.log.count, 1);
  EXPECT_EQ(first.log.lines[0].kind, AdmittanceLogKind::kNoDesired);
  EXPECT_FALSE(r.controller().hasReference());
  ASSERT_FALSE(r.setDesiredPose(desired()).has_value());
  // 4 ms later: no period completed and the law never ran: the idle reference, never the zero
  // pose of an unstepped controller.
  const AdmittanceWrenchOutcome early = r.addWrench(kT0 + 0.004, kBias, kT0 + 0.004);
  EXPECT_EQ(early.result, AdmittanceWrenchResult::kStepped);
  EXPECT_EQ(early.steps, 0);
  expectSame(early.reference, desired());
  const AdmittanceWrenchOutcome next = r.addWrench(kT0 + 0.01, kBias, kT0 + 0.01);
  EXPECT_EQ(next.steps, 1);
  expectSame(next.reference, desired());
}

TEST(AdmittanceRunner, LastDesiredPoseOrTrajectoryIsTheOneInUse) {
  AdmittanceRunner r(parameters());
  AdmittancePose d;
  EXPECT_FALSE(r.desiredAt(kT0, &d));
  ASSERT_FALSE(r.setDesiredPose(desired()).has_value());
  ASSERT_TRUE(r.desiredAt(kT0, &d));
  expectSame(d, desired());

  std::vector<AdmittanceDesiredTrajectory::Point> points(2);
  points[0].time = kT0;
  points[0].pose = desired();
  points[1].time = kT0 + 1.0;
  points[1].pose = desired();
  points[1].pose.position.x() += 1.0;
  ASSERT_FALSE(r.setDesiredTrajectory(points).has_value());
  ASSERT_TRUE(r.desiredAt(kT0 + 0.5, &d));
  EXPECT_NEAR(d.position.x(), desired().position.x() + 0.5, 1e-12);
  // The wrench step uses the trajectory sampled at the wrench stamp.
  const AdmittanceWrenchOutcome out = r.addWrench(kT0 + 0.25, kBias, kT0 + 0.25);
  EXPECT_NEAR(out.reference.position.x(), desired().position.x() + 0.25, 1e-12);

  // A refused trajectory (times do not increase) is counted, the previous one stays.
  auto bad = points;
  bad[1].time = kT0;
  const auto refused = r.setDesiredTrajectory(bad);
  ASSERT_TRUE(refused.has_value());
  EXPECT_EQ(refused->kind, AdmittanceLogKind::kRejectedDesired);
  EXPECT_NE(std::string(refused->text.data()).find("does not increase"), std::string::npos);
  ASSERT_TRUE(r.desiredAt(kT0 + 0.5, &d));
  EXPECT_NEAR(d.position.x(), desired().position.x() + 0.5, 1e-12);

  // A NaN pose is refused; a good pose replaces the trajectory.
  AdmittancePose nan = desired();
  nan.yaw = kNaN;
  EXPECT_TRUE(r.setDesiredPose(nan).has_value());
  ASSERT_TRUE(r.desiredAt(kT0 + 0.5, &d));
  EXPECT_NEAR(d.position.x(), desired().position.x() + 0.5, 1e-12);
  AdmittancePose moved = desired();
  moved.position.z() = 2.0;
  ASSERT_FALSE(r.setDesiredPose(moved).has_value());
  ASSERT_TRUE(r.desiredAt(kT0 + 0.5, &d));
  expectSame(d, moved);
  EXPECT_EQ(r.counters().rejected_desired, 2u);
}

TEST(AdmittanceRunner, CallerRejectionsAreCountedPerInput) {
  AdmittanceRunner r(parameters());
  const AdmittanceLogLine w = r.reject(AdmittanceInput::kWrench, "wrong frame");
  EXPECT_EQ(w.kind, AdmittanceLogKind::kRejectedWrench);
  EXPECT_EQ(w.severity, AdmittanceLogSeverity::kWarning);
  EXPECT_TRUE(w.repeats);
  EXPECT_STREQ(w.text.data(), "wrong frame (1 so far)");
  r.reject(AdmittanceInput::kDesired, "x");
  r.reject(AdmittanceInput::kOdometry, "y");
  const AdmittanceLogLine o = r.reject(AdmittanceInput::kOdometry, "z");
  EXPECT_STREQ(o.text.data(), "z (2 so far)");
  EXPECT_EQ(r.counters().rejected_wrench, 1u);
  EXPECT_EQ(r.counters().rejected_desired, 1u);
  EXPECT_EQ(r.counters().rejected_odometry, 2u);
}

TEST(AdmittanceRunner, ResetLeavesCollisionAtTheSafeReference) {
  Pair p;
  EXPECT_FALSE(p.runner.command(AdmittanceCommand::kReset, p.t).success);  // not in collision
  for (int i = 0; i < 5; ++i) p.step(kPull);
  const AdmittanceWrenchOutcome hit = p.step(kBias + Eigen::Vector4d(0.0, 30.0, 0.0, 0.0));
  ASSERT_EQ(p.runner.controller().fsm().state(), AdmittanceState::kCollision);
  const AdmittancePose safe = p.runner.controller().safeReference();
  expectSame(hit.reference, safe);
  EXPECT_FALSE(p.runner.command(AdmittanceCommand::kEngage, p.t).success);
  const char* summary = nullptr;
  EXPECT_EQ(p.runner.health(&summary), AdmittanceLogSeverity::kError);
  ASSERT_TRUE(p.runner.command(AdmittanceCommand::kReset, p.t).success);
  EXPECT_EQ(p.runner.controller().fsm().state(), AdmittanceState::kIdle);
  EXPECT_NEAR((p.runner.controller().lastReference().position - safe.position).norm(), 0.0, 1e-12);
  EXPECT_EQ(p.runner.health(&summary), AdmittanceLogSeverity::kInfo);
  EXPECT_STREQ(summary, "idle");
  // A stale hold after the reset keeps the reference at the safe point.
  const AdmittanceTickOutcome tick = p.runner.tick(p.t + 0.2);
  ASSERT_TRUE(tick.publish);
  EXPECT_NEAR((tick.reference.position - safe.position).norm(), 0.0, 1e-12);
  EXPECT_EQ(p.runner.health(&summary), AdmittanceLogSeverity::kWarning);
}

TEST(AdmittanceRunner, CommandsAreNamedLikeTheServices) {
  EXPECT_STREQ(toString(AdmittanceCommand::kEngage), "engage");
  EXPECT_STREQ(toString(AdmittanceCommand::kDisengage), "disengage");
  EXPECT_STREQ(toString(AdmittanceCommand::kRecalibrate), "recalibrate");
  EXPECT_STREQ(toString(AdmittanceCommand::kReset), "reset");
}

TEST(AdmittanceRunner, LogOfABurstKeepsTheFirstLinesAndTheNewest) {
  AdmittanceLog log;
  for (int i = 0; i < AdmittanceLog::kCapacity + 3; ++i) {
    log.add(AdmittanceLogKind::kTransition, AdmittanceLogSeverity::kInfo, false, "line %d", i);
  }
  EXPECT_EQ(log.count, AdmittanceLog::kCapacity);
  EXPECT_STREQ(log.lines[0].text.data(), "line 0");
  EXPECT_STREQ(log.lines[AdmittanceLog::kCapacity - 2].text.data(), "line 10");
  EXPECT_STREQ(log.lines[AdmittanceLog::kCapacity - 1].text.data(), "line 14");
  // A long line is cut, never overflows.
  const std::string long_text(500, 'x');
  const AdmittanceLogLine& l = log.add(AdmittanceLogKind::kTransition, AdmittanceLogSeverity::kInfo,
                                       false, "%s", long_text.c_str());
  EXPECT_EQ(std::string(l.text.data()).size(), l.text.size() - 1);
}

}  // namespace
