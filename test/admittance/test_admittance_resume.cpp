// A restarted controller resumes the offset calibration its predecessor stored in the same run
// (AdmittanceFsm::resume), only when the entry is sound and the vehicle is airborne.
#include <gtest/gtest.h>

#include <cstring>
#include <limits>
#include <string>

#include "admittance_test_utils.h"
#include "passive_force_control/admittance/admittance_controller.h"
#include "passive_force_control/admittance/admittance_runner.h"

using namespace passive_force_control::admittance;
using passive_force_control::admittance::test::at;
using passive_force_control::admittance::test::fsmTestParameters;
using passive_force_control::admittance::test::hoverPose;

namespace {

constexpr double kDt = 0.01;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
const std::string kRun = "7e0c1b2a-restart-test";

AdmittanceParameters testParameters() {
  AdmittanceParameters p = fsmTestParameters(kDt, /*auto_engage=*/true);  // landing: 50 steps
  p.validate();
  return p;
}

// What the first calibration measured (the transport's slave: -1.35 N in z).
AdmittanceStoredCalibration stored(std::vector<double> offset = {0.1, -0.2, -1.35, 0.01}) {
  AdmittanceStoredCalibration s;
  s.offset = std::move(offset);
  s.run_id = kRun;
  s.time = 5.23;
  return s;
}

// The estimate after the restart: the wire now carries 1.9 N more of the payload.
const Eigen::Vector4d kLoaded(0.1, -0.2, -3.25, 0.01);

// A refused entry leaves the FSM as at any start: idle, nothing pending, zero offset, and the
// automatic engagement then calibrates anew on what it measures.
void expectOrdinaryStart(AdmittanceController* c) {
  EXPECT_FALSE(c->fsm().resumePending());
  EXPECT_EQ(c->fsm().state(), AdmittanceState::kIdle);
  EXPECT_EQ(c->fsm().bias(), Eigen::Vector4d::Zero());
  const AdmittancePose d = hoverPose();
  for (int n = 0; n < 100 && c->fsm().state() == AdmittanceState::kIdle; ++n) {
    c->step(kLoaded, d, at(d));
  }
  EXPECT_EQ(c->fsm().state(), AdmittanceState::kCalibrating);
  while (c->fsm().state() == AdmittanceState::kCalibrating) c->step(kLoaded, d, at(d));
  EXPECT_EQ(c->fsm().state(), AdmittanceState::kEngaged);
  EXPECT_EQ(c->fsm().lastTransition(), AdmittanceTransition::kEngaged);
  EXPECT_NEAR(c->fsm().bias()[kAxisZ], -3.25, 1e-12);
}

}  // namespace

TEST(AdmittanceResume, AirborneResumesTheStoredOffsetAfterTlandingAndCompliesToTheNewLoad) {
  AdmittanceController c(testParameters());
  const AdmittancePose d = hoverPose();
  ASSERT_EQ(c.resume(stored(), kRun), AdmittanceResumeResult::kPending);
  EXPECT_TRUE(c.fsm().resumePending());
  // 49 steps of the 50-step check: idle, at the desired pose, no automatic calibration although
  // it hovers (hover_time 1 s would not have elapsed anyway; the pending resume blocks it).
  for (int n = 1; n < 50; ++n) {
    c.step(kLoaded, d, at(d));
    ASSERT_EQ(c.fsm().state(), AdmittanceState::kIdle) << n;
    ASSERT_EQ(c.output().resume, AdmittanceResumeResult::kNone);
  }
  EXPECT_EQ(c.output().reference.position, d.position);
  c.step(kLoaded, d, at(d));
  EXPECT_EQ(c.fsm().state(), AdmittanceState::kEngaged);
  EXPECT_EQ(c.output().transition, AdmittanceTransition::kResumed);
  EXPECT_EQ(c.output().resume, AdmittanceResumeResult::kResumed);
  EXPECT_EQ(c.fsm().lastTransition(), AdmittanceTransition::kResumed);
  EXPECT_FALSE(c.fsm().resumePending());
  EXPECT_EQ(c.fsm().bias(), Eigen::Vector4d(0.1, -0.2, -1.35, 0.01));
  EXPECT_EQ(c.output().offset, Eigen::Vector4d::Zero());  // engaged at rest
  // The extra 1.9 N of the wire's load is a force again: z complies downward.
  for (int n = 0; n < 200; ++n) c.step(kLoaded, d, at(d));
  EXPECT_NEAR(c.fsm().correctedWrench()[kAxisZ], -1.9, 1e-12);
  EXPECT_LT(c.output().reference.position.z() - d.position.z(), -0.1);

  // Control: the same stream calibrated anew takes the load for the offset and holds still.
  AdmittanceController fresh(testParameters());
  expectOrdinaryStart(&fresh);
  for (int n = 0; n < 200; ++n) fresh.step(kLoaded, d, at(d));
  EXPECT_EQ(fresh.output().reference.position, d.position);
}

TEST(AdmittanceResume, GroundReactionAtTheStartRefusesAndCalibratesAnew) {
  AdmittanceController c(testParameters());
  const AdmittancePose d = hoverPose();
  ASSERT_EQ(c.resume(stored(), kRun), AdmittanceResumeResult::kPending);
  // Standing on its pad: the ground carries the weight, F_z ~ +m g.
  c.step(Eigen::Vector4d(0.0, 0.0, 15.0, 0.0), d, at(d));
  EXPECT_EQ(c.output().resume, AdmittanceResumeResult::kOnGround);
  expectOrdinaryStart(&c);
}

TEST(AdmittanceResume, GroundReactionInTheLastStepOfTheCheckStillRefuses) {
  AdmittanceController c(testParameters());
  const AdmittancePose d = hoverPose();
  ASSERT_EQ(c.resume(stored(), kRun), AdmittanceResumeResult::kPending);
  for (int n = 1; n < 50; ++n) c.step(kLoaded, d, at(d));
  // F_z - stored offset = 3.7 + 1.35 = 5.05 N > F_bar: on the ground, judged with the offset.
  c.step(Eigen::Vector4d(0.0, 0.0, 3.7, 0.0), d, at(d));
  EXPECT_EQ(c.output().resume, AdmittanceResumeResult::kOnGround);
  EXPECT_EQ(c.fsm().state(), AdmittanceState::kIdle);
  EXPECT_FALSE(c.fsm().resumePending());
  EXPECT_EQ(c.fsm().bias(), Eigen::Vector4d::Zero());
}

TEST(AdmittanceResume, NaNIsRefused) {
  AdmittanceController c(testParameters());
  EXPECT_EQ(c.resume(stored({0.1, kNaN, -1.35, 0.0}), kRun), AdmittanceResumeResult::kNotFinite);
  expectOrdinaryStart(&c);
  AdmittanceController inf(testParameters());
  EXPECT_EQ(inf.resume(stored({0.1, 0.0, -1.35, std::numeric_limits<double>::infinity()}), kRun),
            AdmittanceResumeResult::kNotFinite);
  AdmittanceController no_time(testParameters());
  AdmittanceStoredCalibration s = stored();
  s.time = kNaN;
  EXPECT_EQ(no_time.resume(s, kRun), AdmittanceResumeResult::kNotFinite);
  EXPECT_FALSE(no_time.fsm().resumePending());
}

TEST(AdmittanceResume, WrongLengthIsRefused) {
  for (const std::vector<double>& v : {std::vector<double>{}, std::vector<double>{0.1, 0.2, -1.3},
                                       std::vector<double>{0.1, 0.2, -1.3, 0.0, 0.0}}) {
    AdmittanceController c(testParameters());
    EXPECT_EQ(c.resume(stored(v), kRun), AdmittanceResumeResult::kWrongLength) << v.size();
    expectOrdinaryStart(&c);
  }
}

TEST(AdmittanceResume, OffsetOutsideTheFsmLimitsIsRefused) {
  // |F| at the collision threshold (20 N), F_z above F_bar (5 N): no calibration gives these.
  for (const std::vector<double>& v :
       {std::vector<double>{0.0, 0.0, -20.0, 0.0}, std::vector<double>{12.0, -16.0, 0.0, 0.0},
        std::vector<double>{0.0, 0.0, 5.01, 0.0}}) {
    AdmittanceController c(testParameters());
    EXPECT_EQ(c.resume(stored(v), kRun), AdmittanceResumeResult::kOutOfLimits) << v[2];
    expectOrdinaryStart(&c);
  }
  // Just inside both limits: accepted.
  AdmittanceController c(testParameters());
  EXPECT_EQ(c.resume(stored({0.0, 0.0, -19.99, 0.0}), kRun), AdmittanceResumeResult::kPending);
  AdmittanceController up(testParameters());
  EXPECT_EQ(up.resume(stored({0.0, 0.0, 5.0, 0.0}), kRun), AdmittanceResumeResult::kPending);
}

TEST(AdmittanceResume, OtherRunIdIsRefused) {
  AdmittanceController c(testParameters());
  EXPECT_EQ(c.resume(stored(), "another-run"), AdmittanceResumeResult::kOtherRun);
  expectOrdinaryStart(&c);
  // No run id now: nothing can be matched, even an entry stored without one.
  AdmittanceController none(testParameters());
  AdmittanceStoredCalibration s = stored();
  s.run_id.clear();
  EXPECT_EQ(none.resume(s, ""), AdmittanceResumeResult::kNoRunId);
  EXPECT_FALSE(none.fsm().resumePending());
}

TEST(AdmittanceResume, DisabledByTheParameter) {
  AdmittanceParameters p = testParameters();
  p.resume_calibration = false;
  AdmittanceController c(p);
  EXPECT_EQ(c.resume(stored(), kRun), AdmittanceResumeResult::kDisabled);
  expectOrdinaryStart(&c);
}

TEST(AdmittanceResume, OnlyFromIdleAndACommandCancelsAPendingResume) {
  const AdmittancePose d = hoverPose();
  AdmittanceController c(testParameters());
  ASSERT_TRUE(c.engage().success);
  EXPECT_EQ(c.resume(stored(), kRun), AdmittanceResumeResult::kNotIdle);

  for (int cmd = 0; cmd < 3; ++cmd) {
    AdmittanceController k(testParameters());
    ASSERT_EQ(k.resume(stored(), kRun), AdmittanceResumeResult::kPending);
    EXPECT_EQ(k.resume(stored(), kRun), AdmittanceResumeResult::kNotIdle);  // one at a time
    const AdmittanceCommandResult r =
        cmd == 0 ? k.engage() : (cmd == 1 ? k.disengage() : k.recalibrate());
    EXPECT_TRUE(r.success) << cmd;
    EXPECT_FALSE(k.fsm().resumePending()) << cmd;
    for (int n = 0; n < 60; ++n) k.step(kLoaded, d, at(d));
    EXPECT_NE(k.fsm().lastTransition(), AdmittanceTransition::kResumed) << cmd;
    EXPECT_EQ(k.fsm().bias(), Eigen::Vector4d::Zero()) << cmd;
  }
}

TEST(AdmittanceResume, RunnerLogsWhichCalibrationAndFromWhenOrWhyNot) {
  const AdmittanceParameters p = testParameters();
  AdmittanceRunner r(p);
  const AdmittanceStoredCalibration s = stored();
  const AdmittanceResumeOutcome offered = r.resume(&s, kRun);
  EXPECT_EQ(offered.result, AdmittanceResumeResult::kPending);
  EXPECT_NE(std::strstr(offered.log.text.data(), "t = 5.23 s"), nullptr) << offered.log.text.data();
  EXPECT_NE(std::strstr(offered.log.text.data(), "-1.350"), nullptr) << offered.log.text.data();
  ASSERT_FALSE(r.setDesiredPose(hoverPose()).has_value());
  bool resumed = false;
  for (int n = 1; n <= 50; ++n) {
    const AdmittanceWrenchOutcome o = r.addWrench(10.0 + n * kDt, kLoaded, 10.0 + n * kDt);
    for (int i = 0; i < o.log.count; ++i) {
      if (std::strstr(o.log.lines[i].text.data(), "resumed the calibration of t = 5.23 s")) {
        resumed = true;
        EXPECT_EQ(n, 50);
      }
    }
  }
  EXPECT_TRUE(resumed);
  EXPECT_EQ(r.controller().fsm().state(), AdmittanceState::kEngaged);

  AdmittanceRunner ground(p);
  ASSERT_EQ(ground.resume(&s, kRun).result, AdmittanceResumeResult::kPending);
  ASSERT_FALSE(ground.setDesiredPose(hoverPose()).has_value());
  const AdmittanceWrenchOutcome o = ground.addWrench(10.0, Eigen::Vector4d(0, 0, 15.0, 0), 10.0);
  ASSERT_GE(o.log.count, 1);
  EXPECT_NE(std::strstr(o.log.lines[0].text.data(), "not resumed: on the ground"), nullptr)
      << o.log.lines[0].text.data();
  EXPECT_EQ(o.log.lines[0].severity, AdmittanceLogSeverity::kWarning);

  AdmittanceRunner nothing(p);
  const AdmittanceResumeOutcome none = nothing.resume(nullptr, kRun);
  EXPECT_EQ(none.result, AdmittanceResumeResult::kMissing);
  EXPECT_NE(std::strstr(none.log.text.data(), "no stored calibration"), nullptr);
  EXPECT_EQ(none.log.severity, AdmittanceLogSeverity::kInfo);

  AdmittanceRunner foreign(p);
  const AdmittanceResumeOutcome other = foreign.resume(&s, "another-run");
  EXPECT_EQ(other.result, AdmittanceResumeResult::kOtherRun);
  EXPECT_NE(std::strstr(other.log.text.data(), "another run"), nullptr);
  EXPECT_EQ(other.log.severity, AdmittanceLogSeverity::kWarning);
}
