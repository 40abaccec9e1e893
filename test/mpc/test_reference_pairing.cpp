// ReferencePairing: the MPC computes the command for odometry k only with the reference
// stamped k (docs/bridge.md "Protocol"), with a bounded, counted fallback.
#include <gtest/gtest.h>

#include "passive_force_control/model/parameter_error.h"
#include "passive_force_control/mpc/reference_pairing.h"

namespace passive_force_control::mpc {
namespace {

model::RigidBodyState stateAt(double x) {
  model::RigidBodyState s;
  s.position = Eigen::Vector3d(x, 0.0, 1.0);
  return s;
}

ReferencePairingParameters everyStep() {
  ReferencePairingParameters p;
  p.wait_for_reference = true;
  p.reference_timeout = 0.5;
  p.startup_timeout = 10.0;
  return p;
}

TEST(ReferencePairing, NoWaitReleasesAtOnce) {
  ReferencePairing pairing{ReferencePairingParameters{}};
  const auto out = pairing.onOdometry(stateAt(1.0), 0.01, 100.0);
  ASSERT_TRUE(out.has_value());
  EXPECT_DOUBLE_EQ(out->stamp, 0.01);
  EXPECT_DOUBLE_EQ(out->state.position.x(), 1.0);
  EXPECT_EQ(out->release, PairingRelease::kPaired);
  EXPECT_FALSE(pairing.holding());
}

TEST(ReferencePairing, OdometryKWaitsForReferenceK) {
  ReferencePairing pairing(everyStep());
  EXPECT_FALSE(pairing.onOdometry(stateAt(0.0), 0.00, 1.0));  // no reference yet: held
  EXPECT_TRUE(pairing.holding());
  const auto first = pairing.onReference(0.00);
  ASSERT_TRUE(first.has_value());
  EXPECT_DOUBLE_EQ(first->stamp, 0.00);
  for (int k = 1; k < 50; ++k) {
    const double stamp = 0.01 * k;
    EXPECT_FALSE(pairing.onOdometry(stateAt(k), stamp, 1.0 + k)) << k;
    // A reference of an older step (e.g. a late one) does not release step k.
    EXPECT_FALSE(pairing.onReference(stamp - 0.01)) << k;
    const auto out = pairing.onReference(stamp);
    ASSERT_TRUE(out.has_value()) << k;
    EXPECT_DOUBLE_EQ(out->stamp, stamp);
    EXPECT_DOUBLE_EQ(out->state.position.x(), k);
    EXPECT_EQ(out->release, PairingRelease::kPaired);
  }
  EXPECT_EQ(pairing.counters().paired, 50U);
  EXPECT_EQ(pairing.counters().unmatched_references, 49U);
  EXPECT_EQ(pairing.counters().timeouts, 0U);
}

TEST(ReferencePairing, ReferenceBeforeOdometryOfSameStampReleasesAtOnce) {
  ReferencePairing pairing(everyStep());
  EXPECT_FALSE(pairing.onReference(0.02));  // nothing held
  const auto out = pairing.onOdometry(stateAt(2.0), 0.02, 5.0);
  ASSERT_TRUE(out.has_value());
  EXPECT_DOUBLE_EQ(out->stamp, 0.02);
  // The next step needs its own reference.
  EXPECT_FALSE(pairing.onOdometry(stateAt(3.0), 0.03, 5.0));
}

TEST(ReferencePairing, BoundedWaitFallsBackCounted) {
  ReferencePairing pairing(everyStep());
  pairing.onReference(0.0);
  ASSERT_FALSE(pairing.onOdometry(stateAt(1.0), 0.01, 10.0));
  EXPECT_FALSE(pairing.poll(10.4));  // within reference_timeout
  const auto out = pairing.poll(10.51);
  ASSERT_TRUE(out.has_value());
  EXPECT_EQ(out->release, PairingRelease::kTimeout);
  EXPECT_DOUBLE_EQ(out->stamp, 0.01);
  EXPECT_EQ(pairing.counters().timeouts, 1U);
  EXPECT_FALSE(pairing.poll(20.0));  // released once
  // The late reference of that step releases nothing twice.
  EXPECT_FALSE(pairing.onReference(0.01));
}

TEST(ReferencePairing, StartupWaitIsLongerAndCounted) {
  ReferencePairing pairing(everyStep());
  ASSERT_FALSE(pairing.onOdometry(stateAt(0.0), 0.0, 0.0));
  EXPECT_FALSE(pairing.poll(9.9));  // beyond reference_timeout, within startup_timeout
  const auto out = pairing.poll(10.1);
  ASSERT_TRUE(out.has_value());
  EXPECT_EQ(out->release, PairingRelease::kStartupTimeout);
}

TEST(ReferencePairing, ResentStartupStepKeepsItsWaitAndReplacesTheCopy) {
  ReferencePairing pairing(everyStep());
  ASSERT_FALSE(pairing.onOdometry(stateAt(0.0), 0.0, 0.0));
  ASSERT_FALSE(pairing.onOdometry(stateAt(0.5), 0.0, 6.0));  // the world re-sent step 0
  EXPECT_EQ(pairing.counters().superseded, 0U);
  const auto out = pairing.poll(10.1);  // measured from the first copy
  ASSERT_TRUE(out.has_value());
  EXPECT_DOUBLE_EQ(out->state.position.x(), 0.5);
}

TEST(ReferencePairing, NewerOdometrySupersedesTheHeldOne) {
  ReferencePairing pairing(everyStep());
  pairing.onReference(0.0);
  ASSERT_FALSE(pairing.onOdometry(stateAt(1.0), 0.01, 1.0));
  ASSERT_FALSE(pairing.onOdometry(stateAt(2.0), 0.02, 1.1));
  EXPECT_EQ(pairing.counters().superseded, 1U);
  EXPECT_FALSE(pairing.onReference(0.01));  // the dropped step's reference
  const auto out = pairing.onReference(0.02);
  ASSERT_TRUE(out.has_value());
  EXPECT_DOUBLE_EQ(out->state.position.x(), 2.0);
}

TEST(ReferencePairing, FirstReferenceGateThenNoPerStepWait) {
  ReferencePairingParameters p;
  p.wait_for_first_reference = true;
  ReferencePairing pairing(p);
  ASSERT_FALSE(pairing.onOdometry(stateAt(0.0), 0.0, 0.0));  // the scenario's input not in yet
  const auto out = pairing.onTrajectory();                   // a master's trajectory
  ASSERT_TRUE(out.has_value());
  EXPECT_EQ(out->release, PairingRelease::kPaired);
  EXPECT_TRUE(pairing.onOdometry(stateAt(1.0), 0.01, 0.1).has_value());
}

TEST(ReferencePairing, TrajectoryDoesNotPairAStep) {
  ReferencePairing pairing(everyStep());
  pairing.onReference(0.0);
  ASSERT_FALSE(pairing.onOdometry(stateAt(1.0), 0.01, 0.0));
  EXPECT_FALSE(pairing.onTrajectory());
  EXPECT_TRUE(pairing.holding());
}

TEST(ReferencePairing, RefusesBadTimeouts) {
  for (const double bad : {0.0, -1.0, std::nan(""), 1.0 / 0.0}) {
    ReferencePairingParameters p = everyStep();
    p.reference_timeout = bad;
    EXPECT_THROW(ReferencePairing{p}, ParameterError) << bad;
    p = everyStep();
    p.startup_timeout = bad;
    try {
      ReferencePairing pairing(p);
      ADD_FAILURE() << "accepted " << bad;
    } catch (const ParameterError& e) {
      EXPECT_NE(std::string(e.what()).find("reference_startup_timeout"), std::string::npos);
    }
  }
}

}  // namespace
}  // namespace passive_force_control::mpc
