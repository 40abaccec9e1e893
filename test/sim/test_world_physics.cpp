// Ground truth of the world against physics we know: a hanging weight's wire tension, the
// external wrench on a vehicle held by a wire (recomputed from the wire's geometry), wind, and
// the wall's peak reaction at a 1.2 m/s impact.

#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include "sim_test_support.h"

namespace passive_force_control::sim {
namespace {

using testing::sceneConfig;
using testing::SimplePositionController;
using testing::testSceneConfig;

int wireIndex(const GroundTruth& truth, const std::string& name) {
  for (std::size_t i = 0; i < truth.wires.size(); ++i) {
    if (truth.wires[i].name == name) return static_cast<int>(i);
  }
  return -1;
}

Eigen::Vector3d sitePosition(const MujocoWorld& world, const char* name) {
  const int id = mj_name2id(world.mujocoModel(), mjOBJ_SITE, name);
  const double* x = world.mujocoData()->site_xpos + 3 * id;
  return Eigen::Vector3d(x[0], x[1], x[2]);
}

TEST(WorldPhysics, HangingWeightWireTensionEqualsWeight) {
  WorldConfig config = testSceneConfig("wire_probe.xml");
  config.mass_overrides.push_back({"weight", 0.52});  // not the MJCF's 0.37: overrides work
  MujocoWorld world(config);
  const int wire = wireIndex(world.groundTruth(), "crane_wire");
  ASSERT_GE(wire, 0);
  for (int k = 0; k < 300; ++k) {
    world.setCommand(0, AttitudeThrustCommand{0, 0, 0, 1.53 * 9.81}, world.time());
    world.stepControlPeriod();
  }
  const double weight = 0.52 * 9.81;
  const WireTruth& w = world.groundTruth().wires[wire];
  EXPECT_NEAR(w.tension, weight, 0.01 * weight);
  EXPECT_GE(w.length, w.max_length - 0.01);  // taut (stretched by its elasticity)
}

TEST(WorldPhysics, SlackWireCarriesNothing) {
  MujocoWorld world(sceneConfig("transport.yaml"));
  for (int k = 0; k < 20; ++k) {
    for (int i = 0; i < 2; ++i) {
      world.setCommand(i, AttitudeThrustCommand{0, 0, 0, 1.53 * 9.81}, world.time());
    }
    world.stepControlPeriod();
  }
  for (const WireTruth& w : world.groundTruth().wires) {
    EXPECT_LT(w.length, w.max_length);
    EXPECT_EQ(w.tension, 0.0);
  }
  for (const VehicleTruth& v : world.groundTruth().vehicles) {
    EXPECT_LT(v.external_wrench.force.norm(), 1e-9);
  }
}

// The wire is tied off-centre, so it also exerts a torque; the truth (free-joint generalized
// constraint force) must equal tension * wire direction, and the torque (body frame) must be
// the lever arm's, as long as the vehicle is tilted and turning.
TEST(WorldPhysics, GroundTruthWrenchEqualsWireForce) {
  MujocoWorld world(testSceneConfig("wire_probe.xml"));
  const int wire = wireIndex(world.groundTruth(), "probe_wire");
  ASSERT_GE(wire, 0);
  int taut_steps = 0;
  double max_tilt = 0.0;
  for (int k = 0; k < 200; ++k) {
    // Pitch away from the hook (at +x) until the wire is taut and the vehicle hangs in it.
    world.setCommand(0, AttitudeThrustCommand{0.1, -0.2, 0.3, 1.53 * 9.81 * 1.05}, world.time());
    world.stepControlPeriod();
    const GroundTruth& t = world.groundTruth();
    const double tension = t.wires[wire].tension;
    const Eigen::Vector3d site = sitePosition(world, "firefly1_side");
    const Eigen::Vector3d hook = sitePosition(world, "hook_eye");
    const Eigen::Vector3d force = tension * (hook - site).normalized();
    const VehicleTruth& v = t.vehicles[0];
    const Eigen::Vector3d torque_world = (site - v.state.position).cross(force);
    const Eigen::Vector3d torque_body = v.state.orientation.conjugate() * torque_world;
    EXPECT_NEAR((v.external_wrench.force - force).norm(), 0.0, 1e-6) << "step " << k;
    EXPECT_NEAR((v.external_torque_body - torque_body).norm(), 0.0, 1e-6) << "step " << k;
    EXPECT_NEAR(v.external_wrench.yaw_torque, torque_body.z(), 1e-6);
    if (tension > 1.0) ++taut_steps;
    max_tilt =
        std::max(max_tilt, std::acos(std::min(1.0, v.state.orientation.toRotationMatrix()(2, 2))));
  }
  EXPECT_GT(taut_steps, 50);  // the comparison ran with real forces ...
  EXPECT_GT(max_tilt, 0.1);   // ... on a tilted vehicle (body frame != world frame)
}

TEST(WorldPhysics, WindIsPartOfTheExternalWrench) {
  WorldConfig config = testSceneConfig("wire_probe.xml");
  ActorConfig wind;
  wind.kind = ActorKind::kWind;
  wind.target = "firefly1";
  wind.profile.times = {0.0};
  wind.profile.values = {Eigen::Vector3d(0.8, -0.3, 0.1)};
  config.actors.push_back(wind);
  MujocoWorld world(config);
  world.setCommand(0, AttitudeThrustCommand{0, 0, 0, 1.53 * 9.81}, 0.0);
  world.stepControlPeriod();
  const VehicleTruth& v = world.groundTruth().vehicles[0];
  EXPECT_NEAR((v.external_wrench.force - Eigen::Vector3d(0.8, -0.3, 0.1)).norm(), 0.0, 1e-9);
  // ... and it moves the vehicle: ~0.8 / 1.53 m/s^2 along x.
  for (int k = 0; k < 10; ++k) {
    world.setCommand(0, AttitudeThrustCommand{0, 0, 0, 1.53 * 9.81}, world.time());
    world.stepControlPeriod();
  }
  EXPECT_NEAR(world.groundTruth().vehicles[0].state.velocity.x(), 0.11 * 0.8 / 1.53, 0.01);
}

// Wall at y = -1.94: fly at 1.2 m/s into it (test-only velocity controller, mocap-like
// estimate) and record the peak reaction. Paper: about 34.5 N.
double wallPeakForce(std::uint64_t seed, double speed) {
  WorldConfig config = sceneConfig("wall.yaml");
  config.seed = seed;
  MujocoWorld world(config);
  SimplePositionController controller(world.nominalParameters().totalMass());
  double peak = 0.0;
  double impact_speed = 0.0;
  for (int k = 0; k < 400; ++k) {
    const StateEstimate& est = world.stateEstimate(0);
    const AttitudeThrustCommand c = controller.command(
        est, Eigen::Vector3d(0.0, est.position.y(), 1.0), Eigen::Vector3d(0.0, -speed, 0.0));
    world.setCommand(0, c, est.stamp);
    const double vy_before = world.groundTruth().vehicles[0].state.velocity.y();
    world.stepControlPeriod();
    const VehicleTruth& v = world.groundTruth().vehicles[0];
    if (v.external_wrench.force.norm() > 0.0 && impact_speed == 0.0) impact_speed = -vy_before;
    peak = std::max(peak, v.external_wrench.force.norm());
  }
  EXPECT_NEAR(impact_speed, speed, 0.1 * speed) << "the vehicle must hit at the test speed";
  return peak;
}

TEST(WorldPhysics, WallPeakReactionAtImpactSpeed) {
  const double peak = wallPeakForce(1, 1.2);
  EXPECT_NEAR(peak, 34.5, 0.2 * 34.5);
  // Physics, not a constant: a slower impact gives a proportionally smaller peak.
  const double slow = wallPeakForce(1, 0.6);
  EXPECT_LT(slow, 0.7 * peak);
}

}  // namespace
}  // namespace passive_force_control::sim
