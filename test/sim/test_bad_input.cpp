// Untrusted input: commands with NaN/Inf or out of range, bad stamps, bad indices and names,
// scene files that do not exist or do not parse, impossible parameters, MuJoCo's own errors.

#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include <fstream>
#include <functional>
#include <limits>

#include "passive_force_control/model/quaternion_utils.h"
#include "sim_test_support.h"

namespace passive_force_control::sim {
namespace {

using testing::sceneConfig;
using testing::sourcePath;
using testing::testSceneConfig;

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

template <typename E>
std::string errorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const E& e) {
    return e.what();
  }
  return "(no exception)";
}

TEST(BadInput, NonFiniteCommandsAreRejectedAndTheOldOneStays) {
  MujocoWorld world(sceneConfig("wall.yaml"));
  const double weight = world.nominalParameters().totalMass() * 9.81;
  ASSERT_EQ(world.setCommand(0, {0.1, 0.0, 0.0, weight}, 0.0), CommandResult::kAccepted);
  const AttitudeThrustCommand bad[] = {{kNan, 0, 0, weight},
                                       {0, kNan, 0, weight},
                                       {0, 0, kInf, weight},
                                       {0, 0, 0, kNan},
                                       {0, 0, 0, -kInf}};
  for (int k = 0; k < 40; ++k) {
    for (const AttitudeThrustCommand& c : bad) {
      EXPECT_EQ(world.setCommand(0, c, world.time()), CommandResult::kRejected);
    }
    world.setCommand(0, {0.1, 0.0, 0.0, weight}, world.time());
    world.stepControlPeriod();
  }
  EXPECT_EQ(world.counters().rejected_commands, 5u * 40u);
  EXPECT_EQ(world.counters().accepted_commands, 41u);
  // The vehicle flew the valid command: rolled 0.1 rad, all numbers finite.
  const VehicleTruth& v = world.groundTruth().vehicles[0];
  EXPECT_NEAR(model::rollPitchYawFromQuaternion(v.state.orientation).x(), 0.1, 0.01);
  EXPECT_TRUE(v.state.position.allFinite() && v.rotor_speeds.allFinite());
  EXPECT_EQ(world.counters().mujoco_warnings, 0u);
}

TEST(BadInput, OutOfRangeCommandsAreClampedToAFlyableEnvelope) {
  WorldConfig config = sceneConfig("wall.yaml");
  config.autopilot.max_tilt = 0.5;
  MujocoWorld world(config);
  const double max_thrust = world.nominalParameters().maxThrust();
  EXPECT_EQ(world.setCommand(0, {3.0, -2.0, 50.0, 1e6}, 0.0), CommandResult::kClamped);
  EXPECT_EQ(world.counters().clamped_commands, 1u);
  double worst_tilt = 0.0;
  for (int k = 0; k < 30; ++k) {
    EXPECT_EQ(world.setCommand(0, {0.0, 9.0, 0.0, -5.0}, world.time()), CommandResult::kClamped);
    world.stepControlPeriod();
    const Eigen::Vector3d rpy =
        model::rollPitchYawFromQuaternion(world.groundTruth().vehicles[0].state.orientation);
    worst_tilt = std::max(worst_tilt, std::abs(rpy.y()));
  }
  // Pitch clamped to 0.5 rad (the loop may overshoot a little), thrust to 0 (motors off).
  EXPECT_LT(worst_tilt, 0.5 * 1.15);
  EXPECT_EQ(world.groundTruth().vehicles[0].rotor_speed_setpoints.norm(), 0.0);
  EXPECT_LE(world.groundTruth().vehicles[0].rotor_speeds.maxCoeff(), 838.0);
  EXPECT_GT(max_thrust, 0.0);
}

TEST(BadInput, BadStampsAreRejected) {
  MujocoWorld world(sceneConfig("wall.yaml"));
  const double weight = world.nominalParameters().totalMass() * 9.81;
  for (int k = 0; k < 5; ++k) {
    world.setCommand(0, {0, 0, 0, weight}, world.time());
    world.stepControlPeriod();
  }
  const double now = world.time();
  EXPECT_EQ(world.setCommand(0, {0, 0, 0, weight}, now + 0.5), CommandResult::kRejected);  // future
  EXPECT_EQ(world.setCommand(0, {0, 0, 0, weight}, kNan), CommandResult::kRejected);
  EXPECT_EQ(world.setCommand(0, {0, 0, 0, weight}, now - 0.02), CommandResult::kRejected);  // back
  EXPECT_EQ(world.setCommand(0, {0, 0, 0, weight}, now), CommandResult::kAccepted);
  EXPECT_EQ(world.counters().rejected_commands, 3u);
}

TEST(BadInput, BadVehicleIndexAndName) {
  MujocoWorld world(sceneConfig("wall.yaml"));
  EXPECT_THROW(world.setCommand(1, {}, 0.0), std::out_of_range);
  EXPECT_THROW(world.setCommand(-1, {}, 0.0), std::out_of_range);
  EXPECT_THROW(world.stateEstimate(3), std::out_of_range);
  EXPECT_EQ(world.vehicleIndex("firefly1"), 0);
  const std::string e = errorOf<std::invalid_argument>([&] { world.vehicleIndex("firefly9"); });
  EXPECT_NE(e.find("firefly9"), std::string::npos) << e;
  EXPECT_NE(e.find("firefly1"), std::string::npos) << e;  // says which exist

  WorldConfig config = sceneConfig("wall.yaml");
  config.vehicles[0].name = "hummingbird";
  const std::string m = errorOf<MujocoError>([&] { MujocoWorld w(config); });
  EXPECT_NE(m.find("hummingbird"), std::string::npos) << m;
  config.vehicles[0].name = "wall";  // a geom, not a body
  EXPECT_THROW(MujocoWorld w(config), MujocoError);
  WorldConfig hook = testSceneConfig("wire_probe.xml");
  hook.vehicles[0].name = "hook";  // a body without a free joint
  const std::string h = errorOf<MujocoError>([&] { MujocoWorld w(hook); });
  EXPECT_NE(h.find("free joint"), std::string::npos) << h;
}

TEST(BadInput, SceneFilesThatDoNotLoad) {
  WorldConfig config = testSceneConfig("broken.xml");
  const std::string e = errorOf<MujocoError>([&] { MujocoWorld w(config); });
  EXPECT_NE(e.find("broken.xml"), std::string::npos) << e;
  EXPECT_NE(e.find("does not load"), std::string::npos) << e;
  config.scene_file = "/nonexistent/scene.xml";
  EXPECT_NE(errorOf<MujocoError>([&] { MujocoWorld w(config); }).find("does not exist"),
            std::string::npos);
  const std::string slow =
      errorOf<MujocoError>([&] { MujocoWorld w(testSceneConfig("slow_timestep.xml")); });
  EXPECT_NE(slow.find("timestep"), std::string::npos) << slow;
}

TEST(BadInput, ImpossibleParametersNameTheirKey) {
  const auto yamlError = [](const std::string& text) {
    const std::string path = ::testing::TempDir() + "/bad_world.yaml";
    std::ofstream(path) << text;
    return errorOf<ParameterError>([&] { WorldConfig::fromYamlFile(path); });
  };
  const std::string base = "world:\n  scene: " + sourcePath("sim/models/wall.xml") +
                           "\n  firefly_parameters: " + sourcePath("config/firefly.yaml") + "\n";
  EXPECT_EQ(yamlError(base + "  vehicles: [firefly1]\n"), "(no exception)");
  EXPECT_NE(yamlError(base).find("world.vehicles"), std::string::npos);
  EXPECT_NE(yamlError(base + "  vehicles: [firefly1]\n  estimator: {type: gps}\n")
                .find("world.estimator.type"),
            std::string::npos);
  EXPECT_NE(yamlError(base + "  vehicles: [firefly1]\n  estimator: {type: vi, latency: -1}\n")
                .find("world.estimator.latency"),
            std::string::npos);
  EXPECT_NE(yamlError(base + "  vehicles: [firefly1]\n  mismatch: {mass: 2.0}\n")
                .find("world.mismatch.mass"),
            std::string::npos);
  EXPECT_NE(yamlError(base + "  vehicles: [firefly1]\n  rotor_speed_noise: .nan\n")
                .find("world.rotor_speed_noise"),
            std::string::npos);
  EXPECT_NE(yamlError(base + "  vehicles: [firefly1, firefly1]\n").find("duplicate"),
            std::string::npos);
  EXPECT_NE(yamlError(base + "  vehicles: [firefly1]\n  autopilot: {attitude_frequency: 500}\n")
                .find("world.autopilot.attitude_frequency"),
            std::string::npos);
  EXPECT_NE(yamlError(base + "  vehicles: [firefly1]\n  actors:\n    - {kind: hand, target: h, "
                             "profile: {times: [1, 0], values: [[0,0,0],[1,1,1]]}}\n")
                .find("world.actors[0].profile.times"),
            std::string::npos);
  EXPECT_NE(yamlError(base + "  vehicles: [firefly1]\n  actors:\n    - {kind: wire_length, "
                             "target: w, profile: {times: [0], values: [-1]}}\n")
                .find("wire lengths"),
            std::string::npos);
  EXPECT_NE(yamlError(base + "  vehicles: [firefly1]\n  estimator: {type: vi, latency: 0.045}\n")
                .find("failsafe_timeout"),
            std::string::npos);
  EXPECT_NE(yamlError("world: [1, 2\n").find("does not parse"), std::string::npos);
  // Actors whose target the scene does not have.
  WorldConfig config = sceneConfig("hover_wire.yaml");
  config.actors[0].target = "foot";
  EXPECT_NE(errorOf<MujocoError>([&] { MujocoWorld w(config); }).find("foot"), std::string::npos);
  // Impossible Firefly parameters.
  const std::string ff = ::testing::TempDir() + "/bad_firefly.yaml";
  std::ofstream(ff) << "firefly: {body_mass: -1}\n";
  config = sceneConfig("wall.yaml");
  config.firefly_parameters_file = ff;
  EXPECT_THROW(MujocoWorld w(config), ParameterError);
}

TEST(BadInput, MujocoErrorsBecomeExceptions) {
  installMujocoHandlers();
  EXPECT_THROW(mju_error("synthetic failure"), MujocoError);
  // A real one from inside the engine: too little stack for the scene.
  const std::string path = ::testing::TempDir() + "/tiny_stack.xml";
  std::ofstream(path) << "<mujoco><option timestep='0.001'/><size nstack='10'/><worldbody><body "
                         "name='firefly1'><freejoint/><geom type='sphere' size='0.1'/></body>"
                         "</worldbody></mujoco>\n";
  WorldConfig config = testSceneConfig("wire_probe.xml");
  config.scene_file = path;
  EXPECT_THROW(
      {
        MujocoWorld w(config);
        for (int k = 0; k < 10; ++k) w.stepControlPeriod();
      },
      MujocoError);
}

TEST(BadInput, DivergenceStopsLoudlyInsteadOfTeleporting) {
  WorldConfig config = sceneConfig("wall.yaml");
  ActorConfig storm;
  storm.kind = ActorKind::kWind;
  storm.target = "firefly1";
  storm.profile.times = {0.0, 0.05};
  storm.profile.values = {Eigen::Vector3d::Zero(), Eigen::Vector3d(0.0, 0.0, 1e13)};
  config.actors.push_back(storm);
  MujocoWorld world(config);
  const std::string e = errorOf<MujocoError>([&] {
    for (int k = 0; k < 20; ++k) world.stepControlPeriod();
  });
  EXPECT_NE(e.find("diverged"), std::string::npos) << e;
  EXPECT_GE(world.counters().mujoco_warnings, 1u);
}

TEST(Actors, WireLengthProfileReelsTheWire) {
  WorldConfig config = sceneConfig("hover_wire.yaml");
  config.actors.clear();
  ActorConfig reel;
  reel.kind = ActorKind::kWireLength;
  reel.target = "wire";
  reel.profile.times = {0.0, 1.0};
  reel.profile.values = {Eigen::Vector3d(1.3, 0, 0), Eigen::Vector3d(0.8, 0, 0)};
  config.actors.push_back(reel);
  MujocoWorld world(config);
  const double weight = world.nominalParameters().totalMass() * 9.81;
  // 10 % more thrust than weight: the tethered vehicle pulls its wire taut.
  for (int k = 0; k < 300; ++k) {
    world.setCommand(0, {0, 0, 0, 1.1 * weight}, world.time());
    world.stepControlPeriod();
  }
  // Reeled in from 1.3 m to 0.8 m: the vehicle now hangs 0.8 m above the hand (z = 0.3) plus
  // the attachment (5 cm below its centre), and the wire carries the excess thrust.
  const GroundTruth& t = world.groundTruth();
  EXPECT_NEAR(t.wires[0].max_length, 0.8, 1e-12);
  EXPECT_NEAR(t.vehicles[0].state.position.z(), 0.3 + 0.8 + 0.05, 0.02);
  EXPECT_NEAR(t.wires[0].tension, 0.1 * weight, 0.1 * 0.1 * weight);
}

}  // namespace
}  // namespace passive_force_control::sim
