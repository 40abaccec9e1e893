// The same config and seed give a bit-identical run; another seed gives different noise but
// (noise being noise) the same physics up to the controller's reaction to it.

#include <gtest/gtest.h>

#include <cstring>
#include <fstream>
#include <vector>

#include <mujoco/mujoco.h>

#include "passive_force_control/sim/scene_generator.h"
#include "sim_test_support.h"

namespace passive_force_control::sim {
namespace {

using testing::sceneConfig;
using testing::SimplePositionController;

// Flies the transport scene (lift the tube, move sideways) on the stand-in estimates for
// `steps` control periods and logs every truth and estimate number.
std::vector<double> flyTransport(std::uint64_t seed, int steps, std::vector<double>* estimates,
                                 bool imperfect = false) {
  WorldConfig config = sceneConfig("ideal/transport.yaml");
  config.seed = seed;
  if (imperfect) {
    // Every imperfection of the world on at once (jumps too, often).
    config.mismatch = ModelMismatch{0.05, -0.04, -0.04, 0.1, 0.08};
    config.estimator = EstimatorConfig::realistic(EstimatorType::kVi);
    config.estimator.jump_rate = 2.0;
    config.imu.enabled = true;
    config.imu.gyro_initial_bias = 0.005;
    config.rotor_speed_quantization = 1.0;
    config.rotor_speed_rate = 75.0;
    config.battery_sag = 0.03;
    for (WireOverride& w : config.wire_overrides) {
      w.stiffness = 1900.0;
      w.damping = 3.0;
    }
  }
  ActorConfig wind;
  wind.kind = ActorKind::kWind;
  wind.target = "firefly2";
  wind.profile.times = {0.0, 1.0};
  wind.profile.values = {Eigen::Vector3d::Zero(), Eigen::Vector3d(0.5, 0.0, 0.0)};
  wind.gust_noise = 0.3;
  config.actors.push_back(wind);
  MujocoWorld world(config);
  std::vector<SimplePositionController> controllers(
      2, SimplePositionController(world.nominalParameters().totalMass() + 0.185));
  std::vector<double> log;
  for (int k = 0; k < steps; ++k) {
    for (int i = 0; i < 2; ++i) {
      const StateEstimate& est = world.stateEstimate(i);
      const double x0 = i == 0 ? -0.6 : 0.6;
      const Eigen::Vector3d ref(x0 + 0.3 * std::min(1.0, world.time()), 0.0, 1.6);
      world.setCommand(i, controllers[i].command(est, ref, Eigen::Vector3d::Zero()), est.stamp);
      if (estimates) {
        estimates->push_back(est.position.x());
        estimates->push_back(est.orientation.z());
        estimates->push_back(world.measuredRotorSpeeds(i).speeds[0]);
      }
    }
    world.stepControlPeriod();
    const GroundTruth& t = world.groundTruth();
    log.push_back(t.time);
    for (const VehicleTruth& v : t.vehicles) {
      for (int j = 0; j < 3; ++j) {
        log.push_back(v.state.position[j]);
        log.push_back(v.state.velocity[j]);
        log.push_back(v.external_wrench.force[j]);
        log.push_back(v.external_wrench_instant.force[j]);
      }
      log.push_back(v.state.orientation.w());
      log.push_back(v.rotor_speeds[3]);
      log.push_back(v.autopilot_attitude.x());
      log.push_back(v.thrust_scale);
      for (int j = 0; j < 3; ++j) log.push_back(v.force_sensor.force[j]);
    }
    for (int j = 0; j < 3; ++j) log.push_back(t.payload.position[j]);
    for (const WireTruth& w : t.wires) {
      log.push_back(w.tension);
      log.push_back(w.tension_instant);
    }
  }
  return log;
}

bool bitIdentical(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
}

TEST(Determinism, SameSeedSameRunBitForBit) {
  std::vector<double> est_a, est_b;
  const std::vector<double> a = flyTransport(7, 250, &est_a);
  const std::vector<double> b = flyTransport(7, 250, &est_b);
  EXPECT_TRUE(bitIdentical(a, b));
  EXPECT_TRUE(bitIdentical(est_a, est_b));
}

TEST(Determinism, SameSeedSameRunBitForBitWithEveryImperfectionOn) {
  std::vector<double> est_a, est_b;
  const std::vector<double> a = flyTransport(7, 250, &est_a, true);
  const std::vector<double> b = flyTransport(7, 250, &est_b, true);
  EXPECT_TRUE(bitIdentical(a, b));
  EXPECT_TRUE(bitIdentical(est_a, est_b));
  // ... and the imperfect run is another run than the ideal one.
  EXPECT_FALSE(bitIdentical(a, flyTransport(7, 250, nullptr)));
}

TEST(Determinism, OtherSeedOtherNoise) {
  std::vector<double> est_a, est_b;
  const std::vector<double> a = flyTransport(7, 250, &est_a);
  const std::vector<double> b = flyTransport(8, 250, &est_b);
  ASSERT_EQ(est_a.size(), est_b.size());
  int differing = 0;
  for (std::size_t i = 0; i < est_a.size(); ++i) differing += est_a[i] != est_b[i];
  EXPECT_GT(differing, static_cast<int>(est_a.size()) / 2);
  EXPECT_FALSE(bitIdentical(a, b));
}

TEST(Determinism, TransportLiftsThePayload) {
  // The log of the deterministic run is physics, not zeros: both wires taut, tube in the air.
  WorldConfig config = sceneConfig("ideal/transport.yaml");
  MujocoWorld world(config);
  std::vector<SimplePositionController> controllers(
      2, SimplePositionController(world.nominalParameters().totalMass() + 0.185));
  for (int k = 0; k < 400; ++k) {
    for (int i = 0; i < 2; ++i) {
      const StateEstimate& est = world.stateEstimate(i);
      const Eigen::Vector3d ref(i == 0 ? -0.6 : 0.6, 0.0, 1.6);
      world.setCommand(i, controllers[i].command(est, ref, Eigen::Vector3d::Zero()), est.stamp);
    }
    world.stepControlPeriod();
  }
  const GroundTruth& t = world.groundTruth();
  EXPECT_GT(t.payload.position.z(), 0.3);
  double vertical = 0.0;
  for (const VehicleTruth& v : t.vehicles) vertical += v.external_wrench.force.z();
  // The vehicles carry the tube: their external vertical forces sum to its weight (hovering).
  EXPECT_NEAR(vertical, -0.37 * 9.81, 0.1 * 0.37 * 9.81);
  for (const WireTruth& w : t.wires) EXPECT_GT(w.tension, 0.5);
}

TEST(SceneGenerator, TransportNLoadsAndHovers) {
  TransportSceneSpec spec;
  spec.vehicle_count = 4;
  spec.payload_mass = 1.2;
  const std::string path = ::testing::TempDir() + "/transport_4.xml";
  writeTransportScene(spec, testing::sourcePath("sim/models"), path);
  WorldConfig config;
  config.scene_file = path;
  config.firefly_parameters_file = testing::sourcePath("config/firefly.yaml");
  config.payload_body = "payload";
  for (int i = 1; i <= 4; ++i) {
    VehicleConfig v;
    v.name = "firefly" + std::to_string(i);
    config.vehicles.push_back(v);
  }
  MujocoWorld world(config);
  EXPECT_EQ(world.vehicleCount(), 4);
  EXPECT_EQ(world.groundTruth().wires.size(), 4u);
  EXPECT_NEAR(
      world.mujocoModel()->body_mass[mj_name2id(world.mujocoModel(), mjOBJ_BODY, "payload")], 1.2,
      1e-12);
  for (int k = 0; k < 50; ++k) {
    for (int i = 0; i < 4; ++i) {
      world.setCommand(i, AttitudeThrustCommand{0, 0, 0, 1.53 * 9.81}, world.time());
    }
    world.stepControlPeriod();
  }
  for (const VehicleTruth& v : world.groundTruth().vehicles) {
    EXPECT_NEAR(v.state.position.z(), spec.vehicle_height, 1e-3);
  }
  spec.vehicle_count = 0;
  EXPECT_THROW(transportSceneXml(spec, "."), std::invalid_argument);
  spec.vehicle_count = 6;
  spec.payload_radius = 0.6;  // 0.6 m apart on the rim: guards would overlap
  EXPECT_THROW(transportSceneXml(spec, "."), std::invalid_argument);
}

TEST(SceneGenerator, TransportNFromYaml) {
  MujocoWorld world(sceneConfig("transport_n.yaml"));
  EXPECT_EQ(world.vehicleCount(), 4);
  EXPECT_EQ(world.vehicleNames().back(), "firefly4");
  EXPECT_TRUE(world.groundTruth().payload.present);
  EXPECT_EQ(world.groundTruth().wires.size(), 4u);
  EXPECT_NEAR(world.groundTruth().payload.position.z(), 0.01, 1e-3);

  const std::string path = ::testing::TempDir() + "/transport_bad.yaml";
  std::ofstream(path) << "world:\n  transport_n: {vehicle_count: 0}\n  models_directory: "
                      << testing::sourcePath("sim/models")
                      << "\n  firefly_parameters: " << testing::sourcePath("config/firefly.yaml")
                      << "\n";
  try {
    WorldConfig::fromYamlFile(path);
    ADD_FAILURE() << "vehicle_count 0 must be refused";
  } catch (const ParameterError& e) {
    EXPECT_NE(std::string(e.what()).find("world.transport_n.vehicle_count"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace passive_force_control::sim
