// The imperfect world: model mismatch, correlated VI errors and relocalisation jumps, the
// autopilot's IMU attitude, rotor-speed readings, battery sag, elastic wires, the person's
// arm and the force sensor. Each is a scene parameter, off in the ideal world.

#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include <cmath>
#include <fstream>
#include <functional>
#include <vector>

#include "passive_force_control/model/quaternion_utils.h"
#include "passive_force_control/sim/estimator_stand_in.h"
#include "passive_force_control/sim/imu_attitude.h"
#include "sim_test_support.h"

namespace passive_force_control::sim {
namespace {

using testing::sceneConfig;
using testing::SimplePositionController;
using testing::testSceneConfig;

// Velocity and attitude errors of a stand-in on a vehicle at rest, every control step.
struct ErrorSeries {
  std::vector<double> position_x;
  std::vector<double> velocity_x;
  std::vector<double> attitude_x;
  std::uint64_t jumps = 0;
  double final_position_error = 0.0;
};

ErrorSeries standInErrors(const EstimatorConfig& config, int control_steps) {
  EstimatorStandIn s(config, 0.001, NoiseSource(5, 1));
  const model::RigidBodyState truth;
  s.reset(truth, 0.0);
  ErrorSeries e;
  for (int k = 0; k < control_steps; ++k) {
    for (int i = 1; i <= 10; ++i) s.record(truth, k * 0.01 + i * 0.001);
    s.sample(0.01);
    e.position_x.push_back(s.estimate().position.x());
    e.velocity_x.push_back(s.estimate().velocity.x());
    e.attitude_x.push_back(model::rotationVectorFromQuaternion(s.estimate().orientation).x());
    e.final_position_error = s.estimate().position.norm();
  }
  e.jumps = s.relocalisationJumps();
  return e;
}

double standardDeviation(const std::vector<double>& x) {
  double sum = 0.0, sq = 0.0;
  for (double v : x) {
    sum += v;
    sq += v * v;
  }
  const double mean = sum / x.size();
  return std::sqrt(sq / x.size() - mean * mean);
}

double autocorrelation(const std::vector<double>& x, std::size_t lag) {
  double num = 0.0, den = 0.0;
  for (std::size_t i = 0; i + lag < x.size(); ++i) num += x[i] * x[i + lag];
  for (double v : x) den += v * v;
  return num / den * x.size() / (x.size() - lag);
}

TEST(Imperfections, MismatchReachesDragAndMotorTimeConstant) {
  WorldConfig config = sceneConfig("hover_wire.yaml");
  config.mismatch.rotor_drag = 0.2;
  config.mismatch.motor_time_constant = -0.3;
  MujocoWorld world(config);
  const model::FireflyParameters& nominal = world.nominalParameters();
  const model::FireflyParameters& truth = world.trueParameters(0);
  EXPECT_NEAR(truth.drag_coefficient, nominal.drag_coefficient * 1.2, 1e-15);
  EXPECT_NEAR(truth.motor_time_constant, nominal.motor_time_constant * 0.7, 1e-15);
  // The faster motors reach a step of the set points sooner: after 10 ms of a thrust step the
  // true rotor speed has moved 1 - exp(-10/17.5) of the way, not 1 - exp(-10/25).
  const double hover = truth.hoverRotorSpeed();
  world.setCommand(0, {0, 0, 0, 1.2 * truth.totalMass() * 9.81}, 0.0);
  world.stepControlPeriod();
  const double target = world.groundTruth().vehicles[0].rotor_speed_setpoints[0];
  const double moved = (world.groundTruth().vehicles[0].rotor_speeds[0] - hover) / (target - hover);
  EXPECT_NEAR(moved, 1.0 - std::exp(-0.010 / 0.0175), 0.05);
}

TEST(Imperfections, ViVelocityErrorIsTheDerivativeOfItsPositionError) {
  EstimatorConfig c = EstimatorConfig::defaults(EstimatorType::kVi);
  c.velocity_noise = 0.0;
  c.position_noise = 0.0;
  c.position_drift = 0.0;
  c.velocity_error = 0.05;
  c.velocity_error_time_constant = 1.0;
  const ErrorSeries e = standInErrors(c, 40000);  // 400 s, 400 correlation times
  EXPECT_NEAR(standardDeviation(e.velocity_x), 0.05, 0.1 * 0.05);
  // Critically damped second-order law: s_p = s_v tau, and the velocity's autocorrelation
  // exp(-t / tau) (1 - t / tau): 0.30 at 0.5 s, 0 at 1 s, -0.14 at 2 s.
  EXPECT_NEAR(standardDeviation(e.position_x), 0.05 * 1.0, 0.15 * 0.05);
  EXPECT_NEAR(autocorrelation(e.velocity_x, 50), 0.5 * std::exp(-0.5), 0.1);
  EXPECT_NEAR(autocorrelation(e.velocity_x, 100), 0.0, 0.1);
  EXPECT_NEAR(autocorrelation(e.velocity_x, 200), -std::exp(-2.0), 0.1);
  // Kinematically consistent: the position error's finite difference is the velocity error
  // (within the O(dt / tau) of a difference quotient), unlike two independent errors.
  double mismatch = 0.0, signal = 0.0;
  for (std::size_t k = 1; k < e.position_x.size(); ++k) {
    const double rate = (e.position_x[k] - e.position_x[k - 1]) / 0.01;
    const double mean_velocity = 0.5 * (e.velocity_x[k] + e.velocity_x[k - 1]);
    mismatch += (rate - mean_velocity) * (rate - mean_velocity);
    signal += mean_velocity * mean_velocity;
  }
  EXPECT_LT(std::sqrt(mismatch / signal), 0.2);
  // White noise alone (the ideal stand-in) is uncorrelated after one step.
  EstimatorConfig white = EstimatorConfig::defaults(EstimatorType::kVi);
  const ErrorSeries w = standInErrors(white, 20000);
  EXPECT_LT(std::abs(autocorrelation(w.velocity_x, 50)), 0.05);
}

TEST(Imperfections, ViAttitudeErrorIsGaussMarkov) {
  EstimatorConfig c = EstimatorConfig::defaults(EstimatorType::kVi);
  c.attitude_noise = 0.0;
  c.yaw_drift = 0.0;
  c.attitude_error = 0.01;
  c.attitude_error_time_constant = 2.0;
  const ErrorSeries e = standInErrors(c, 60000);  // 600 s, 300 correlation times
  EXPECT_NEAR(standardDeviation(e.attitude_x), 0.01, 0.12 * 0.01);
  EXPECT_NEAR(autocorrelation(e.attitude_x, 200), std::exp(-1.0), 0.12);
}

TEST(Imperfections, RelocalisationJumpsArePoissonAndOffByDefault) {
  EstimatorConfig c = EstimatorConfig::realistic(EstimatorType::kVi);
  EXPECT_EQ(c.preset, EstimatorPreset::kRealistic);
  EXPECT_EQ(
      EstimatorConfig::fromPreset(EstimatorType::kVi, EstimatorPreset::kRealistic).velocity_error,
      c.velocity_error);
  EXPECT_EQ(EstimatorConfig::fromPreset(EstimatorType::kVi, EstimatorPreset::kIdeal).velocity_error,
            0.0);
  EXPECT_EQ(c.jump_rate, 0.0);
  EXPECT_EQ(standInErrors(c, 2000).jumps, 0u);
  c.position_drift = 0.0;
  c.jump_rate = 0.5;
  c.jump_position = 0.2;
  const ErrorSeries e = standInErrors(c, 20000);  // 200 s: 100 jumps expected
  EXPECT_GT(e.jumps, 70u);
  EXPECT_LT(e.jumps, 130u);
  // The position offset is now a random walk of 0.2 m steps: far off after 100 of them.
  EXPECT_GT(e.final_position_error, 0.2);
}

TEST(Imperfections, ImuAttitudeErrorIsBiasTimesFilterTimeConstant) {
  ImuConfig c;
  c.enabled = true;
  c.gyro_noise_density = 0.0;
  c.gyro_bias_random_walk = 0.0;
  c.gyro_initial_bias = 0.01;
  c.attitude_reference_noise = 0.0;
  c.filter_time_constant = 0.5;
  ImuAttitude imu(c, 0.001, NoiseSource(3, 4000));
  model::RigidBodyState truth;
  imu.reset(truth.orientation);
  for (int i = 0; i < 5000; ++i) imu.update(truth);  // 10 filter time constants
  const Eigen::Vector3d error = model::rotationVectorFromQuaternion(imu.attitude());
  ASSERT_GT(imu.gyroBias().norm(), 1e-4);
  // Steady state of q' = b - e / tau: e = b tau.
  EXPECT_NEAR((error - imu.gyroBias() * c.filter_time_constant).norm(), 0.0,
              0.02 * imu.gyroBias().norm() * c.filter_time_constant);
  // The rate it reports carries the bias.
  EXPECT_NEAR((imu.update(truth).angular_velocity - imu.gyroBias()).norm(), 0.0, 1e-12);
}

// Hovers firefly1 at (0, 0, 1.6) for `steps` control periods on the stand-in's estimate.
void hover(MujocoWorld& world, int steps, const std::function<void()>& each = {}) {
  SimplePositionController controller(world.nominalParameters().totalMass());
  for (int k = 0; k < steps; ++k) {
    const StateEstimate& est = world.stateEstimate(0);
    world.setCommand(
        0, controller.command(est, Eigen::Vector3d(0, 0, 1.6), Eigen::Vector3d::Zero()), est.stamp);
    world.stepControlPeriod();
    if (each) each();
  }
}

TEST(Imperfections, AutopilotFliesOnItsImuNotOnTheTruth) {
  WorldConfig config = sceneConfig("hover_wire.yaml");
  config.estimator = EstimatorConfig::defaults(EstimatorType::kMocap);
  MujocoWorld ideal(config);
  hover(ideal, 50);
  // It saw the true attitude of the period's last physics step (1 ms before t_k).
  const VehicleTruth& ti = ideal.groundTruth().vehicles[0];
  EXPECT_LT(ti.autopilot_attitude.angularDistance(ti.state.orientation), 1e-3);

  config.imu.enabled = true;
  config.imu.gyro_initial_bias = 0.02;
  MujocoWorld world(config);
  double worst = 0.0;
  hover(world, 300, [&] {
    const VehicleTruth& t = world.groundTruth().vehicles[0];
    worst = std::max(worst, t.autopilot_attitude.angularDistance(t.state.orientation));
  });
  // Its attitude is off by ~ bias * tau (0.02 rad/s * 1 s per axis), yet it hovers.
  EXPECT_GT(worst, 0.005);
  EXPECT_LT(worst, 0.1);
  EXPECT_NEAR(world.groundTruth().vehicles[0].state.position.z(), 1.6, 0.1);
}

TEST(Imperfections, RotorReadingsAreQuantisedAndHaveTheirOwnRate) {
  WorldConfig config = sceneConfig("hover_wire.yaml");
  config.rotor_speed_quantization = 5.0;
  config.rotor_speed_rate = 40.0;  // every 25 ms: held over 2 or 3 control periods
  MujocoWorld world(config);
  std::vector<double> stamps;
  hover(world, 100, [&] {
    const RotorSpeedMeasurement& m = world.measuredRotorSpeeds(0);
    for (int k = 0; k < model::kRotorCount; ++k) {
      EXPECT_NEAR(std::remainder(m.speeds[k], 5.0), 0.0, 1e-9);
    }
    if (stamps.empty() || m.stamp != stamps.back()) stamps.push_back(m.stamp);
  });
  ASSERT_GT(stamps.size(), 30u);
  for (std::size_t i = 1; i < stamps.size(); ++i) {
    EXPECT_NEAR(stamps[i] - stamps[i - 1], 0.025, 1e-6);
  }
}

TEST(Imperfections, BatterySagNeedsFasterRotorsForTheSameHover) {
  WorldConfig config = sceneConfig("hover_wire.yaml");
  config.estimator = EstimatorConfig::defaults(EstimatorType::kMocap);
  config.battery_sag = 0.3;  // 30 % per 10 min: 1.5 % over 30 s
  MujocoWorld world(config);
  hover(world, 300);
  const double early = world.groundTruth().vehicles[0].rotor_speeds.mean();
  hover(world, 2700);
  const VehicleTruth& t = world.groundTruth().vehicles[0];
  EXPECT_NEAR(t.thrust_scale, 1.0 - 0.3 * (world.time() - 0.001) / 600.0, 1e-6);
  // Same weight, 1.35 % less thrust per n^2 between the two instants: n up by ~0.68 %.
  EXPECT_NEAR(t.rotor_speeds.mean() / early, 1.0 / std::sqrt(1.0 - 0.3 * 27.0 / 600.0), 0.002);
  EXPECT_NEAR(t.state.position.z(), 1.6, 0.05);
}

TEST(Imperfections, ElasticWireStretchesByWeightOverStiffnessAndNeverPushes) {
  WorldConfig config = testSceneConfig("hanging_weight.xml");
  config.estimator = EstimatorConfig::defaults(EstimatorType::kMocap);
  config.wire_overrides.push_back({"hang_wire", 0.6, 1500.0, 3.0});
  MujocoWorld world(config);
  double min_tension = 1e9;
  hover(world, 800,
        [&] { min_tension = std::min(min_tension, world.groundTruth().wires[0].tension_instant); });
  const WireTruth& w = world.groundTruth().wires[0];
  const double weight = 0.4 * 9.81;
  EXPECT_NEAR(w.tension, weight, 0.03 * weight);
  EXPECT_NEAR(w.length - w.max_length, weight / 1500.0, 0.1 * weight / 1500.0);
  EXPECT_GE(min_tension, 0.0);  // dropping 2 cm, the wire went slack at the start: 0, not < 0
  EXPECT_EQ(min_tension, 0.0);
  // The vehicle carries the weight through the wire: its external force is the tension.
  EXPECT_NEAR(world.groundTruth().vehicles[0].external_wrench.force.z(), -w.tension, 0.05);
}

// The hand walks to 0.4 m below the floor's level and 0.3 m aside (hover_wire's wire: taut
// at 1.3 m): against the test controller's ~6 N/m, a pull of a few newtons.
Profile lowHand() {
  Profile p;
  p.times = {0.0, 2.0};
  p.values = {Eigen::Vector3d(0, 0, 0.3), Eigen::Vector3d(0.3, 0, -0.1)};
  return p;
}

TEST(Imperfections, PersonsArmGivesWayByForceOverStiffness) {
  WorldConfig config = sceneConfig("hover_wire.yaml");
  config.scene_file = testing::sourcePath("sim/models/hover_wire_person.xml");
  config.estimator = EstimatorConfig::defaults(EstimatorType::kMocap);
  config.wire_overrides[0].stiffness = 1500.0;
  config.wire_overrides[0].damping = 3.0;
  config.actors[0].arm = true;
  config.actors[0].arm_mass = 0.55;
  config.actors[0].profile = lowHand();
  MujocoWorld world(config);
  const int hand = mj_name2id(world.mujocoModel(), mjOBJ_BODY, "hand");
  ASSERT_GE(hand, 0);
  EXPECT_NEAR(world.mujocoModel()->body_mass[hand], 0.55, 1e-12);
  EXPECT_NEAR(world.mujocoData()->xpos[3 * hand + 2], 0.30, 1e-9);  // starts on the path
  hover(world, 1000);  // the hand holds z = -0.1 since t = 2 s
  const double tension = world.groundTruth().wires[0].tension;
  ASSERT_GT(tension, 1.0);
  // Static: K (z_ref - z) = -T (the wire pulls the hand up): the hand is T / K above -0.1.
  const double z = world.mujocoData()->xpos[3 * hand + 2];
  EXPECT_NEAR(z + 0.1, tension / 135.0, 0.1 * tension / 135.0);
}

TEST(Imperfections, ForceSensorReadsTheWirePullInBodyAxes) {
  WorldConfig config = sceneConfig("hover_wire.yaml");
  config.estimator = EstimatorConfig::defaults(EstimatorType::kMocap);
  config.actors[0].profile = lowHand();
  MujocoWorld world(config);
  std::uint64_t last_samples = 0;
  int new_samples = 0;
  hover(world, 750, [&] {
    const ForceSensorReading& s = world.groundTruth().vehicles[0].force_sensor;
    ASSERT_TRUE(s.present);
    new_samples += s.samples != last_samples;
    last_samples = s.samples;
    EXPECT_NEAR(std::remainder(s.force.x(), 0.0021), 0.0, 1e-9);
    EXPECT_NEAR(std::remainder(s.force.z(), 0.0125), 0.0, 1e-9);
  });
  EXPECT_EQ(new_samples, 750);  // 100 Hz: a sample every control period
  const VehicleTruth& t = world.groundTruth().vehicles[0];
  // Pulled down and to the side steadily: the sensor agrees with the truth's external force
  // (only the wire acts), rotated into the body axes, within noise and resolution.
  const Eigen::Vector3d body_force = t.state.orientation.conjugate() * t.external_wrench.force;
  ASSERT_LT(body_force.z(), -1.0);
  EXPECT_NEAR((t.force_sensor.force - body_force).norm(), 0.0, 0.1);
  EXPECT_NEAR((t.force_sensor.true_force - body_force).norm(), 0.0, 0.1);

  // Its range: a 1 N tension limit clips the pull; a disabled sensor is absent.
  config.force_sensor.range_z_tension = 1.0;
  MujocoWorld clipped(config);
  hover(clipped, 750);
  EXPECT_EQ(clipped.groundTruth().vehicles[0].force_sensor.force.z(), -1.0);
  config.force_sensor.enabled = false;
  MujocoWorld none(config);
  EXPECT_FALSE(none.groundTruth().vehicles[0].force_sensor.present);
}

TEST(Imperfections, EveryImperfectSceneLoadsAndFlies) {
  // The scenario scenes are the imperfect world by default.
  for (const char* name :
       {"force_accuracy", "mpc_hover", "landing_pad", "leash_drag", "transport", "wall_runup"}) {
    SCOPED_TRACE(name);
    const WorldConfig config = sceneConfig(std::string(name) + ".yaml");
    EXPECT_TRUE(config.imu.enabled);
    EXPECT_GT(config.battery_sag, 0.0);
    EXPECT_NE(config.mismatch.thrust_constant, 0.0);
    MujocoWorld world(config);
    for (int k = 0; k < 20; ++k) {
      for (int i = 0; i < world.vehicleCount(); ++i) {
        const double hover = world.nominalParameters().totalMass() * 9.81;
        world.setCommand(i, {0, 0, 0, hover}, world.stateEstimate(i).stamp);
      }
      world.stepControlPeriod();
    }
    for (const VehicleTruth& v : world.groundTruth().vehicles) {
      EXPECT_TRUE(v.state.position.allFinite());
      EXPECT_TRUE(v.force_sensor.present);
    }
    EXPECT_EQ(world.counters().mujoco_warnings, 0u);
  }
}

TEST(Imperfections, IdealWorldIsUnchangedByTheNewCode) {
  // Every imperfection off: the realistic presets are not the defaults.
  const WorldConfig c = sceneConfig("wall.yaml");
  EXPECT_FALSE(c.imu.enabled);
  EXPECT_EQ(c.battery_sag, 0.0);
  EXPECT_EQ(c.rotor_speed_quantization, 0.0);
  EXPECT_EQ(c.estimator.velocity_error, 0.0);
  EXPECT_EQ(c.estimator.attitude_error, 0.0);
  EXPECT_EQ(c.estimator.jump_rate, 0.0);
  for (const WireOverride& w : sceneConfig("hover_wire.yaml").wire_overrides) {
    EXPECT_EQ(w.stiffness, 0.0);
  }
}

// Every new parameter of the imperfect world, given an impossible value, is refused with an
// error naming its key (YAML path); one case per parameter and kind of bad value.
struct BadCase {
  const char* yaml;  // lines under `world:` (after the vehicle)
  const char* key;   // expected in the error
};

class BadImperfection : public ::testing::TestWithParam<BadCase> {};

TEST_P(BadImperfection, IsRefusedNamingItsKey) {
  const std::string path = ::testing::TempDir() + "/bad_imperfection.yaml";
  std::ofstream(path) << "world:\n  scene: " << testing::sourcePath("sim/models/hover_wire.xml")
                      << "\n  firefly_parameters: " << testing::sourcePath("config/firefly.yaml")
                      << "\n  vehicles: [firefly1]\n"
                      << GetParam().yaml;
  try {
    WorldConfig::fromYamlFile(path);
    ADD_FAILURE() << GetParam().yaml << " was accepted";
  } catch (const ParameterError& e) {
    EXPECT_NE(std::string(e.what()).find(GetParam().key), std::string::npos) << e.what();
  }
}

INSTANTIATE_TEST_SUITE_P(
    EveryNewParameter, BadImperfection,
    ::testing::Values(
        BadCase{"  mismatch: {rotor_drag: 0.5}\n", "world.mismatch.rotor_drag"},
        BadCase{"  mismatch: {rotor_drag: -0.5}\n", "world.mismatch.rotor_drag"},
        BadCase{"  mismatch: {motor_time_constant: -0.7}\n", "world.mismatch.motor_time_constant"},
        BadCase{"  mismatch: {thrust_constant: 0.5}\n", "world.mismatch.thrust_constant"},
        BadCase{"  mismatch: {inertia: -0.5}\n", "world.mismatch.inertia"},
        BadCase{"  estimator: {type: vi, preset: perfect}\n", "world.estimator.preset"},
        BadCase{"  estimator: {type: vi, velocity_error: -0.1}\n",
                "world.estimator.velocity_error"},
        BadCase{"  estimator: {type: vi, velocity_error_time_constant: 0}\n",
                "world.estimator.velocity_error_time_constant"},
        BadCase{"  estimator: {type: vi, velocity_error_time_constant: -1}\n",
                "world.estimator.velocity_error_time_constant"},
        BadCase{"  estimator: {type: vi, attitude_error: -0.01}\n",
                "world.estimator.attitude_error"},
        BadCase{"  estimator: {type: vi, attitude_error_time_constant: 0}\n",
                "world.estimator.attitude_error_time_constant"},
        BadCase{"  estimator: {type: vi, jump_rate: -1}\n", "world.estimator.jump_rate"},
        BadCase{"  estimator: {type: vi, jump_position: -0.1}\n", "world.estimator.jump_position"},
        BadCase{"  estimator: {type: vi, jump_yaw: -0.1}\n", "world.estimator.jump_yaw"},
        BadCase{"  estimator: {type: mocap, position_noise: -0.001}\n",
                "world.estimator.position_noise"},
        BadCase{"  imu: {gyro_noise_density: -1e-4}\n", "world.imu.gyro_noise_density"},
        BadCase{"  imu: {gyro_bias_random_walk: -1e-5}\n", "world.imu.gyro_bias_random_walk"},
        BadCase{"  imu: {gyro_initial_bias: -0.01}\n", "world.imu.gyro_initial_bias"},
        BadCase{"  imu: {attitude_reference_noise: -0.01}\n", "world.imu.attitude_reference_noise"},
        BadCase{"  imu: {filter_time_constant: 0}\n", "world.imu.filter_time_constant"},
        BadCase{"  imu: {filter_time_constant: -2}\n", "world.imu.filter_time_constant"},
        BadCase{"  rotor_speed_quantization: -1\n", "world.rotor_speed_quantization"},
        BadCase{"  rotor_speed_rate: 0\n", "world.rotor_speed_rate"},
        BadCase{"  rotor_speed_rate: 5000\n", "world.rotor_speed_rate"},
        BadCase{"  battery_sag: -0.01\n", "world.battery_sag"},
        BadCase{"  battery_sag: 0.5\n", "world.battery_sag"},
        BadCase{"  force_sensor: {rate: 0}\n", "world.force_sensor.rate"},
        BadCase{"  force_sensor: {rate: 2000}\n", "world.force_sensor.rate"},
        BadCase{"  force_sensor: {filter_cutoff: -15}\n", "world.force_sensor.filter_cutoff"},
        BadCase{"  force_sensor: {noise_xy: -0.1}\n", "world.force_sensor.noise_xy"},
        BadCase{"  force_sensor: {noise_z: -0.1}\n", "world.force_sensor.noise_z"},
        BadCase{"  force_sensor: {resolution_xy: -0.1}\n", "world.force_sensor.resolution_xy"},
        BadCase{"  force_sensor: {resolution_z: -0.1}\n", "world.force_sensor.resolution_z"},
        BadCase{"  force_sensor: {range_xy: 0}\n", "world.force_sensor.range_xy"},
        BadCase{"  force_sensor: {range_z_tension: -1}\n", "world.force_sensor.range_z_tension"},
        BadCase{"  force_sensor: {range_z_compression: 0}\n",
                "world.force_sensor.range_z_compression"},
        BadCase{"  wires: [{name: wire, length: 1.3, stiffness: -5}]\n",
                "world.wires[0].stiffness"},
        BadCase{"  wires: [{name: wire, length: 1.3, stiffness: 1e6}]\n",
                "world.wires[0].stiffness"},
        BadCase{"  wires: [{name: wire, length: 1.3, stiffness: 1500, damping: -1}]\n",
                "world.wires[0].damping"},
        BadCase{"  wires: [{name: wire, length: 1.3, damping: 2}]\n", "world.wires[0].damping"},
        BadCase{"  actors:\n    - {kind: hand, target: hand, arm: {stiffness: 0}, "
                "profile: {times: [0], values: [[0, 0, 0.3]]}}\n",
                "world.actors[0].arm.stiffness"},
        BadCase{"  actors:\n    - {kind: hand, target: hand, arm: {damping: -6.5}, "
                "profile: {times: [0], values: [[0, 0, 0.3]]}}\n",
                "world.actors[0].arm.damping"},
        BadCase{"  actors:\n    - {kind: hand, target: hand, arm: {mass: -0.5}, "
                "profile: {times: [0], values: [[0, 0, 0.3]]}}\n",
                "world.actors[0].arm.mass"},
        BadCase{"  actors:\n    - {kind: hand, target: hand, arm: {mass: 0.01}, "
                "profile: {times: [0], values: [[0, 0, 0.3]]}}\n",
                "world.actors[0].arm.mass"},
        BadCase{"  actors:\n    - {kind: wind, target: firefly1, arm: {}, "
                "profile: {times: [0], values: [[0, 0, 0]]}}\n",
                "world.actors[0].arm"}));

TEST(Imperfections, AnArmNeedsAJointedHandAndAMocapHandNoArm) {
  // The ideal scene's hand is a mocap body: an arm on it is refused, naming the actor.
  WorldConfig config = sceneConfig("hover_wire.yaml");
  config.actors[0].arm = true;
  try {
    MujocoWorld world(config);
    ADD_FAILURE() << "an arm on a mocap body was accepted";
  } catch (const MujocoError& e) {
    EXPECT_NE(std::string(e.what()).find("actors[0]"), std::string::npos) << e.what();
  }
  // The person scene's hand has joints: without an arm it is not a mocap body either.
  config.actors[0].arm = false;
  config.scene_file = testing::sourcePath("sim/models/hover_wire_person.xml");
  EXPECT_THROW(MujocoWorld world(config), MujocoError);
}

}  // namespace
}  // namespace passive_force_control::sim
