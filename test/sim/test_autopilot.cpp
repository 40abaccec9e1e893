// The autopilot as the flight code sees it through the world: attitude steps settle within
// 0.3 s, the yaw rate follows, and a lost command stream gives the failsafe (hold, descend).

#include <gtest/gtest.h>

#include "passive_force_control/model/quaternion_utils.h"
#include "passive_force_control/model/rotor_allocation.h"
#include "passive_force_control/sim/autopilot.h"
#include "sim_test_support.h"

namespace passive_force_control::sim {
namespace {

using testing::sceneConfig;

// Hover 0.2 s, then step roll/pitch; returns the worst error over [t_step + 0.3, t_step + 0.6].
struct StepResult {
  double worst_roll_error = 0.0;
  double worst_pitch_error = 0.0;
  double initial_error = 0.0;
};

StepResult attitudeStep(double roll, double pitch, std::uint64_t seed) {
  WorldConfig config = sceneConfig("wall.yaml");
  config.seed = seed;
  MujocoWorld world(config);
  const double weight = world.nominalParameters().totalMass() * 9.81;
  StepResult r;
  for (int k = 0; k < 80; ++k) {
    const double t = world.time();
    AttitudeThrustCommand c{0.0, 0.0, 0.0, weight};
    if (t >= 0.2 - 1e-9)
      c = AttitudeThrustCommand{roll, pitch, 0.0, weight / (std::cos(roll) * std::cos(pitch))};
    world.setCommand(0, c, t);
    world.stepControlPeriod();
    const Eigen::Vector3d rpy =
        model::rollPitchYawFromQuaternion(world.groundTruth().vehicles[0].state.orientation);
    const double since_step = world.time() - 0.2;
    if (std::abs(since_step - 0.01) < 1e-6)
      r.initial_error = std::abs(rpy.x() - roll) + std::abs(rpy.y() - pitch);
    if (since_step >= 0.3 - 1e-9) {
      r.worst_roll_error = std::max(r.worst_roll_error, std::abs(rpy.x() - roll));
      r.worst_pitch_error = std::max(r.worst_pitch_error, std::abs(rpy.y() - pitch));
    }
  }
  return r;
}

TEST(Autopilot, RollStepSettlesWithin300ms) {
  const StepResult r = attitudeStep(0.2, 0.0, 1);
  EXPECT_GT(r.initial_error, 0.1);            // it was a real step
  EXPECT_LT(r.worst_roll_error, 0.05 * 0.2);  // within 5 % from 0.3 s on
  EXPECT_LT(r.worst_pitch_error, 0.05 * 0.2);
}

TEST(Autopilot, PitchAndCombinedStepsSettleWithin300ms) {
  const StepResult p = attitudeStep(0.0, -0.3, 2);
  EXPECT_LT(p.worst_pitch_error, 0.05 * 0.3);
  EXPECT_LT(p.worst_roll_error, 0.05 * 0.3);
  const StepResult c = attitudeStep(-0.15, 0.25, 3);
  EXPECT_LT(c.worst_roll_error, 0.05 * 0.25);
  EXPECT_LT(c.worst_pitch_error, 0.05 * 0.25);
}

TEST(Autopilot, YawRateFollowsCommand) {
  MujocoWorld world(sceneConfig("wall.yaml"));
  const double weight = world.nominalParameters().totalMass() * 9.81;
  for (int k = 0; k < 60; ++k) {
    world.setCommand(0, AttitudeThrustCommand{0.0, 0.0, 1.0, weight}, world.time());
    world.stepControlPeriod();
  }
  const VehicleTruth& v = world.groundTruth().vehicles[0];
  EXPECT_NEAR(v.state.angular_velocity.z(), 1.0, 0.05);
  EXPECT_GT(v.state.orientation.toRotationMatrix()(2, 2), 0.999);  // stays level while turning
}

// The mixer keeps thrust and roll/pitch torque when the yaw demand exceeds what the rotors
// can give (yaw is the axis a multicopter gives up first), and is exact when it can.
TEST(Autopilot, MixerGivesUpYawFirst) {
  const auto p = model::FireflyParameters::fromYamlFile(testing::sourcePath("config/firefly.yaml"));
  const Autopilot autopilot(p, AutopilotConfig{});
  const model::RotorAllocation allocation(p);
  const model::RotorWrench feasible(0.3, -0.2, 0.05, 16.0);
  const model::RotorWrench out = allocation.wrench(autopilot.mix(feasible));
  EXPECT_NEAR((out - feasible).norm(), 0.0, 1e-9);
  const model::RotorWrench greedy(0.3, -0.2, 2.0, 16.0);  // 2 N m of yaw is impossible
  const model::RotorVector n = autopilot.mix(greedy);
  const model::RotorWrench got = allocation.wrench(n);
  EXPECT_NEAR(got[0], 0.3, 1e-9);
  EXPECT_NEAR(got[1], -0.2, 1e-9);
  EXPECT_NEAR(got[3], 16.0, 1e-9);
  EXPECT_GT(got[2], 0.05);  // as much yaw as possible, in the right direction ...
  EXPECT_LT(got[2], 2.0);   // ... but not more than the rotors have
  EXPECT_GE(n.minCoeff(), 0.0);
  EXPECT_LE(n.maxCoeff(), p.max_rotor_speed + 1e-9);
}

TEST(Autopilot, FailsafeHoldsLevelThenDescendsSlowly) {
  WorldConfig config = sceneConfig("wall.yaml");
  config.autopilot.failsafe_hold_time = 1.5;
  config.autopilot.failsafe_descent_rate = 0.4;
  MujocoWorld world(config);
  const double weight = world.nominalParameters().totalMass() * 9.81;
  // Fly tilted for a while, then the stream stops.
  for (int k = 0; k < 30; ++k) {
    world.setCommand(0, AttitudeThrustCommand{0.15, 0.1, 0.0, weight * 1.02}, world.time());
    world.stepControlPeriod();
  }
  EXPECT_EQ(world.autopilotMode(0), AutopilotMode::kNormal);
  // The last command was stamped one control period ago; 4 more periods = 50 ms of silence.
  const double t_lost = world.time() - world.controlPeriod();
  for (int k = 0; k < 4; ++k) world.stepControlPeriod();
  EXPECT_EQ(world.autopilotMode(0), AutopilotMode::kNormal);  // 50 ms: not yet
  world.stepControlPeriod();
  EXPECT_EQ(world.autopilotMode(0), AutopilotMode::kFailsafeHold);  // > 50 ms
  EXPECT_EQ(world.counters().failsafe_activations, 1u);
  EXPECT_EQ(world.groundTruth().vehicles[0].mode, AutopilotMode::kFailsafeHold);
  while (world.time() < t_lost + 1.4) world.stepControlPeriod();
  {
    const VehicleTruth& v = world.groundTruth().vehicles[0];
    const Eigen::Vector3d rpy = model::rollPitchYawFromQuaternion(v.state.orientation);
    EXPECT_LT(std::abs(rpy.x()), 0.02);  // level
    EXPECT_LT(std::abs(rpy.y()), 0.02);
    EXPECT_LT(std::abs(v.state.velocity.z()), 0.05);  // holding
  }
  while (world.time() < t_lost + 2.5) world.stepControlPeriod();
  EXPECT_EQ(world.autopilotMode(0), AutopilotMode::kFailsafeDescend);
  EXPECT_NEAR(world.groundTruth().vehicles[0].state.velocity.z(), -0.4, 0.05);
  // Down to the floor (started at ~1 m) and stays there, upright.
  while (world.time() < t_lost + 6.0) world.stepControlPeriod();
  const VehicleTruth& v = world.groundTruth().vehicles[0];
  EXPECT_LT(v.state.position.z(), 0.1);
  EXPECT_GT(v.state.orientation.toRotationMatrix()(2, 2), 0.99);
  EXPECT_EQ(world.counters().failsafe_activations, 1u);
  // A fresh command stream ends the failsafe.
  EXPECT_EQ(world.setCommand(0, AttitudeThrustCommand{0, 0, 0, weight * 1.1}, world.time()),
            CommandResult::kAccepted);
  world.stepControlPeriod();
  EXPECT_EQ(world.autopilotMode(0), AutopilotMode::kNormal);
}

TEST(Autopilot, LatentViEstimatesDoNotTripTheFailsafe) {
  // Lockstep with VI: every command answers an estimate 15 ms old and is stamped with it.
  WorldConfig config = sceneConfig("ideal/transport.yaml");
  MujocoWorld world(config);
  const double weight = world.nominalParameters().totalMass() * 9.81;
  for (int k = 0; k < 300; ++k) {
    for (int i = 0; i < world.vehicleCount(); ++i) {
      const StateEstimate& e = world.stateEstimate(i);
      EXPECT_EQ(world.setCommand(i, {0, 0, 0, weight}, e.stamp), CommandResult::kAccepted);
    }
    world.stepControlPeriod();
  }
  EXPECT_NEAR(world.time() - world.stateEstimate(0).stamp, 0.015, 1e-9);
  EXPECT_EQ(world.counters().failsafe_activations, 0u);
  EXPECT_EQ(world.autopilotMode(1), AutopilotMode::kNormal);
}

TEST(Autopilot, DisarmedVehicleStaysOnTheGround) {
  WorldConfig config = sceneConfig("wall.yaml");
  config.vehicles[0].airborne = false;
  config.vehicles[0].override_pose = true;
  config.vehicles[0].initial_position = Eigen::Vector3d(0.0, 0.0, 0.05);
  MujocoWorld world(config);
  for (int k = 0; k < 100; ++k) world.stepControlPeriod();
  EXPECT_EQ(world.autopilotMode(0), AutopilotMode::kNormal);
  EXPECT_EQ(world.groundTruth().vehicles[0].rotor_speeds.norm(), 0.0);
  // Resting on the floor: the floor carries the whole weight (external force = m g up).
  EXPECT_NEAR(world.groundTruth().vehicles[0].external_wrench.force.z(), 1.53 * 9.81, 0.01);
}

}  // namespace
}  // namespace passive_force_control::sim
