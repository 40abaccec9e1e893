// Fault injection (docs/faults.md): the schedule, the `faults:` keys' validation, and each
// fault's physical effect against the ideal run with the same config and seed.

#include <gtest/gtest.h>
#include <mujoco/mujoco.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <fstream>
#include <string>

#include "passive_force_control/sim/fault_schedule.h"
#include "sim_test_support.h"

namespace passive_force_control::sim {
namespace {

using testing::sceneConfig;
using testing::SimplePositionController;
using testing::testSceneConfig;

FaultConfig parse(const std::string& yaml) {
  return FaultConfig::fromYaml(ParameterReader(YAML::Load(yaml), "faults[0]"));
}

// The key a bad fault entry is refused with.
std::string refusedKey(const std::string& yaml) {
  try {
    parse(yaml);
  } catch (const ParameterError& e) {
    return e.key();
  }
  return "(accepted)";
}

TEST(FaultSchedule, ActiveBetweenStartAndEndPermanentWithoutDuration) {
  FaultConfig timed;
  timed.start = 1.0;
  timed.duration = 0.5;
  FaultConfig permanent;
  permanent.kind = FaultKind::kOdometryDropout;
  permanent.start = 2.0;
  const FaultSchedule s({timed, permanent});
  EXPECT_FALSE(s.active(0, 0.999));
  EXPECT_TRUE(s.active(0, 1.0));
  EXPECT_TRUE(s.active(0, 1.499));
  EXPECT_FALSE(s.active(0, 1.5));
  EXPECT_FALSE(s.active(1, 1.999));
  EXPECT_TRUE(s.active(1, 1e6));
  EXPECT_EQ(s.activeCount(1.2), 1);
  EXPECT_EQ(s.activeCount(1.7), 0);
  EXPECT_EQ(s.activeAt(3.0), std::vector<std::size_t>{1});
}

TEST(FaultSchedule, ParsesEveryField) {
  const FaultConfig f = parse(
      "{name: gust, start: 0.5, duration: 1, magnitude: 3, target: firefly2, "
      "direction: [0, 1, 0]}");
  EXPECT_EQ(f.kind, FaultKind::kGust);
  EXPECT_DOUBLE_EQ(f.start, 0.5);
  EXPECT_DOUBLE_EQ(f.duration, 1.0);
  EXPECT_DOUBLE_EQ(f.magnitude, 3.0);
  EXPECT_EQ(f.target, "firefly2");
  EXPECT_EQ(f.direction, Eigen::Vector3d(0, 1, 0));
  EXPECT_EQ(parse("{name: rotor_failure, rotor: 3}").rotor, 3);
  for (const char* name : {"gust", "rotor_efficiency", "rotor_failure", "odometry_dropout",
                           "odometry_jump", "wire_break", "lcm_loss", "lcm_delay", "wind",
                           "wire_snag", "stack_restart", "world_restart"}) {
    FaultKind kind;
    ASSERT_TRUE(faultKindFromString(name, &kind)) << name;
    EXPECT_STREQ(toString(kind), name);
  }
}

TEST(FaultSchedule, BadEntriesAreRefusedNamingTheKey) {
  EXPECT_EQ(refusedKey("{name: meteor}"), "faults[0].name");
  EXPECT_EQ(refusedKey("{start: 1}"), "faults[0].name");
  EXPECT_EQ(refusedKey("{name: gust, start: -1, magnitude: 3}"), "faults[0].start");
  EXPECT_EQ(refusedKey("{name: gust, start: .nan, magnitude: 3}"), "faults[0].start");
  EXPECT_EQ(refusedKey("{name: gust, duration: -0.1, magnitude: 3}"), "faults[0].duration");
  EXPECT_EQ(refusedKey("{name: gust, magnitude: 60}"), "faults[0].magnitude");
  EXPECT_EQ(refusedKey("{name: gust, magnitude: -1}"), "faults[0].magnitude");
  EXPECT_EQ(refusedKey("{name: gust, magnitude: 3, direction: [0, 0, 0]}"), "faults[0].direction");
  EXPECT_EQ(refusedKey("{name: gust, magnitude: 3, direction: [1, 2]}"), "faults[0].direction");
  EXPECT_EQ(refusedKey("{name: rotor_efficiency, magnitude: 1.2}"), "faults[0].magnitude");
  EXPECT_EQ(refusedKey("{name: rotor_efficiency, magnitude: 0.8, rotor: 6}"), "faults[0].rotor");
  EXPECT_EQ(refusedKey("{name: rotor_failure, rotor: -1}"), "faults[0].rotor");
  EXPECT_EQ(refusedKey("{name: rotor_failure, magnitude: 0.5}"), "faults[0].magnitude");
  EXPECT_EQ(refusedKey("{name: odometry_jump, magnitude: 11}"), "faults[0].magnitude");
  EXPECT_EQ(refusedKey("{name: odometry_dropout, magnitude: 1}"), "faults[0].magnitude");
  EXPECT_EQ(refusedKey("{name: wire_break, duration: 1}"), "faults[0].duration");
  EXPECT_EQ(refusedKey("{name: lcm_loss, magnitude: 1.5}"), "faults[0].magnitude");
  EXPECT_EQ(refusedKey("{name: lcm_loss, magnitude: -0.1}"), "faults[0].magnitude");
  EXPECT_EQ(refusedKey("{name: lcm_loss, magnitude: .nan}"), "faults[0].magnitude");
  EXPECT_EQ(refusedKey("{name: lcm_delay, magnitude: -0.05}"), "faults[0].magnitude");
  EXPECT_EQ(refusedKey("{name: lcm_delay, magnitude: 6}"), "faults[0].magnitude");
  EXPECT_EQ(refusedKey("{name: lcm_loss, magnitude: 1, duration: 10}"), "faults[0].duration");
  EXPECT_EQ(refusedKey("{name: odometry_dropout, duration: 9.5}"), "faults[0].duration");
  EXPECT_EQ(refusedKey("{name: odometry_dropout, duration: 9}"), "(accepted)");
  EXPECT_EQ(refusedKey("{name: lcm_loss, magnitude: 1}"), "(accepted)");
  EXPECT_EQ(refusedKey("{name: lcm_loss, magnitude: 0.1, duration: 1}"), "(accepted)");
  EXPECT_EQ(refusedKey("{name: lcm_delay, magnitude: 0.2, duration: 1}"), "(accepted)");
  EXPECT_EQ(refusedKey("{name: wind, magnitude: 16}"), "faults[0].magnitude");
  EXPECT_EQ(refusedKey("{name: wind, magnitude: -0.5}"), "faults[0].magnitude");
  EXPECT_EQ(refusedKey("{name: wind, magnitude: .inf}"), "faults[0].magnitude");
  EXPECT_EQ(refusedKey("{name: wind, magnitude: 2, direction: [0, 0, 0]}"), "faults[0].direction");
  EXPECT_EQ(refusedKey("{name: wind, magnitude: 2, direction: [1, .nan, 0]}"),
            "faults[0].direction");
  EXPECT_EQ(refusedKey("{name: wind, magnitude: 2, direction: [1, 0]}"), "faults[0].direction");
  EXPECT_EQ(refusedKey("{name: wind, magnitude: 2, start: -1}"), "faults[0].start");
  EXPECT_EQ(refusedKey("{name: wind, magnitude: 15, direction: [0, 1, 0]}"), "(accepted)");
  EXPECT_EQ(refusedKey("{name: wire_snag, duration: 0.5, magnitude: 1}"), "faults[0].magnitude");
  EXPECT_EQ(refusedKey("{name: wire_snag}"), "faults[0].duration");  // 0: it must let go
  EXPECT_EQ(refusedKey("{name: wire_snag, duration: 61}"), "faults[0].duration");
  EXPECT_EQ(refusedKey("{name: wire_snag, duration: .nan}"), "faults[0].duration");
  EXPECT_EQ(refusedKey("{name: wire_snag, duration: 0.5, target: wire2}"), "(accepted)");
  EXPECT_EQ(refusedKey("{name: stack_restart}"), "faults[0].duration");  // 0: it must come back
  EXPECT_EQ(refusedKey("{name: stack_restart, duration: -1}"), "faults[0].duration");
  EXPECT_EQ(refusedKey("{name: stack_restart, duration: 31}"), "faults[0].duration");
  EXPECT_EQ(refusedKey("{name: stack_restart, duration: .inf}"), "faults[0].duration");
  EXPECT_EQ(refusedKey("{name: stack_restart, duration: 2, magnitude: 1}"), "faults[0].magnitude");
  EXPECT_EQ(refusedKey("{name: stack_restart, duration: 30, target: firefly2}"), "(accepted)");
  // The world's restart: a wall-clock outage of (0, 30] s after a step the world ran, of the
  // whole world (no target, no magnitude).
  EXPECT_EQ(refusedKey("{name: world_restart, start: 7}"), "faults[0].duration");
  EXPECT_EQ(refusedKey("{name: world_restart, start: 7, duration: -1}"), "faults[0].duration");
  EXPECT_EQ(refusedKey("{name: world_restart, start: 7, duration: 30.5}"), "faults[0].duration");
  EXPECT_EQ(refusedKey("{name: world_restart, start: 7, duration: .nan}"), "faults[0].duration");
  EXPECT_EQ(refusedKey("{name: world_restart, duration: 2}"), "faults[0].start");  // start 0
  EXPECT_EQ(refusedKey("{name: world_restart, start: 7, duration: 2, magnitude: 1}"),
            "faults[0].magnitude");
  EXPECT_EQ(refusedKey("{name: world_restart, start: 7, duration: 2, target: firefly1}"),
            "faults[0].target");
  EXPECT_EQ(refusedKey("{name: world_restart, start: 7, duration: 30}"), "(accepted)");
  EXPECT_EQ(refusedKey("{name: gust, magnitude: abc}"), "faults[0].magnitude");
  EXPECT_EQ(refusedKey("{name: gust, magnitude: 3}"), "(accepted)");
}

TEST(FaultSchedule, WorldYamlFaultsListIsReadAndValidated) {
  const std::string dir = ::testing::TempDir();
  const std::string scene = testing::sourcePath("config/scenes/hover_wire.yaml");
  YAML::Node root = YAML::LoadFile(scene);
  root["world"]["scene"] = testing::sourcePath("sim/models/hover_wire.xml");
  root["world"]["firefly_parameters"] = testing::sourcePath("config/firefly.yaml");
  root["world"]["faults"] = YAML::Load("[{name: odometry_dropout, start: 1, duration: 0.1}]");
  const std::string good = dir + "/faults_good.yaml";
  std::ofstream(good) << root;
  const WorldConfig c = WorldConfig::fromYamlFile(good);
  ASSERT_EQ(c.faults.size(), 1u);
  EXPECT_EQ(c.faults[0].kind, FaultKind::kOdometryDropout);
  EXPECT_DOUBLE_EQ(c.faults[0].duration, 0.1);

  root["world"]["faults"] = YAML::Load("[{name: gust, magnitude: 3}, {name: gust, start: -2}]");
  const std::string bad = dir + "/faults_bad.yaml";
  std::ofstream(bad) << root;
  try {
    WorldConfig::fromYamlFile(bad);
    FAIL() << "a negative start was accepted";
  } catch (const ParameterError& e) {
    EXPECT_EQ(e.key(), "world.faults[1].start");
  }
  WorldConfig direct = c;
  direct.faults[0].duration = -1.0;
  try {
    direct.validate();
    FAIL() << "a negative duration was accepted";
  } catch (const ParameterError& e) {
    EXPECT_EQ(e.key(), "faults[0].duration");
  }
}

TEST(FaultSchedule, UnknownTargetIsRefusedByTheWorld) {
  WorldConfig c = testSceneConfig("wire_probe.xml");
  FaultConfig f;
  f.kind = FaultKind::kGust;
  f.magnitude = 3.0;
  f.target = "firefly9";
  c.faults.push_back(f);
  EXPECT_THROW(
      {
        try {
          MujocoWorld world(c);
        } catch (const MujocoError& e) {
          EXPECT_NE(std::string(e.what()).find("faults[0].target 'firefly9'"), std::string::npos)
              << e.what();
          throw;
        }
      },
      MujocoError);
  c.faults[0].kind = FaultKind::kWireBreak;
  c.faults[0].magnitude = 0.0;
  c.faults[0].target = "no_such_wire";
  EXPECT_THROW(MujocoWorld world(c), MujocoError);
  c.faults[0].kind = FaultKind::kWind;
  c.faults[0].magnitude = 2.0;
  c.faults[0].target = "firefly9";
  EXPECT_THROW(MujocoWorld world(c), MujocoError);
  c.faults[0].kind = FaultKind::kWireSnag;
  c.faults[0].magnitude = 0.0;
  c.faults[0].duration = 0.5;
  c.faults[0].target = "no_such_wire";
  EXPECT_THROW(MujocoWorld world(c), MujocoError);
  // probe_wire ends at a mocap hook: nothing a snag could hold.
  c.faults[0].target = "probe_wire";
  EXPECT_THROW(
      {
        try {
          MujocoWorld world(c);
        } catch (const MujocoError& e) {
          EXPECT_NE(std::string(e.what()).find("free body"), std::string::npos) << e.what();
          throw;
        }
      },
      MujocoError);
  c.faults[0].target = "crane_wire";  // ends at the free weight
  EXPECT_NO_THROW(MujocoWorld world(c));
  c.faults[0].kind = FaultKind::kStackRestart;
  c.faults[0].duration = 2.0;
  c.faults[0].target = "firefly9";
  EXPECT_THROW(MujocoWorld world(c), MujocoError);
  c.faults[0].target = "";  // the first vehicle
  EXPECT_NO_THROW(MujocoWorld world(c));
}

// One vehicle hovering at its start under the simple position controller on its state
// estimate (the last one sent during a dropout), for `steps` control steps.
struct HoverRun {
  std::vector<Eigen::Vector3d> position;  // truth, every control step
  std::vector<Eigen::Vector3d> estimate_error;
  std::vector<bool> sent;
  std::vector<double> rotor0;  // true speed of rotor 0
  std::vector<double> external_y;
  double max_deviation = 0.0;  // m, from the start position
};

HoverRun hover(const WorldConfig& config, int steps) {
  MujocoWorld world(config);
  SimplePositionController control(world.nominalParameters().totalMass());
  const Eigen::Vector3d reference = world.groundTruth().vehicles[0].state.position;
  StateEstimate last = world.stateEstimate(0);
  HoverRun r;
  for (int k = 0; k < steps; ++k) {
    if (world.stateEstimateAvailable(0)) last = world.stateEstimate(0);
    world.setCommand(0, control.command(last, reference, Eigen::Vector3d::Zero()), last.stamp);
    world.stepControlPeriod();
    const VehicleTruth& t = world.groundTruth().vehicles[0];
    r.position.push_back(t.state.position);
    r.estimate_error.push_back(world.stateEstimate(0).position - t.state.position);
    r.sent.push_back(world.stateEstimateAvailable(0));
    r.rotor0.push_back(t.rotor_speeds[0]);
    r.external_y.push_back(t.external_wrench.force.y());
    r.max_deviation = std::max(r.max_deviation, (t.state.position - reference).norm());
  }
  return r;
}

WorldConfig hoverConfig() {
  WorldConfig c = sceneConfig("hover_wire.yaml");
  c.actors.clear();  // no hand: the wire hangs slack
  c.estimator = EstimatorConfig::defaults(EstimatorType::kMocap);
  return c;
}

WorldConfig withFault(WorldConfig c, FaultKind kind, double start, double duration,
                      double magnitude, const Eigen::Vector3d& direction = Eigen::Vector3d::UnitX(),
                      int rotor = 0) {
  FaultConfig f;
  f.kind = kind;
  f.start = start;
  f.duration = duration;
  f.magnitude = magnitude;
  f.direction = direction;
  f.rotor = rotor;
  c.faults.push_back(f);
  return c;
}

TEST(Faults, GustPushesTheVehicleForItsDuration) {
  const HoverRun ideal = hover(hoverConfig(), 250);
  const HoverRun gust = hover(
      withFault(hoverConfig(), FaultKind::kGust, 0.5, 1.0, 3.0, Eigen::Vector3d(0, 2, 0)), 250);
  // Before the gust both runs are the same run.
  EXPECT_EQ(gust.position[40], ideal.position[40]);
  // During it the world reports the 3 N as an external force along +y ...
  EXPECT_NEAR(gust.external_y[100], 3.0, 1e-9);
  EXPECT_NEAR(ideal.external_y[100], 0.0, 1e-9);
  EXPECT_NEAR(gust.external_y[200], 0.0, 1e-9);  // after 1.5 s it is over
  // ... and the vehicle is pushed along +y against its controller (3 N / (4 1/s^2 * 1.7 kg)
  // ~ 0.4 m steady state).
  EXPECT_GT(gust.position[140].y() - ideal.position[140].y(), 0.2);
  EXPECT_LT(ideal.max_deviation, 0.02);
}

TEST(Faults, WindDragsTheVehicleThroughItsRotorDrag) {
  // 2 m/s along +x from 0.5 s to 2.5 s on the hovering vehicle.
  const WorldConfig windy =
      withFault(hoverConfig(), FaultKind::kWind, 0.5, 2.0, 2.0, Eigen::Vector3d(3, 0, 0));
  MujocoWorld world(windy);
  const HoverRun ideal = hover(hoverConfig(), 300);
  SimplePositionController control(world.nominalParameters().totalMass());
  const Eigen::Vector3d reference = world.groundTruth().vehicles[0].state.position;
  const double k_drag = world.trueParameters(0).drag_coefficient;
  double windward_force = 0.0;
  for (int k = 0; k < 300; ++k) {
    const StateEstimate& est = world.stateEstimate(0);
    world.setCommand(0, control.command(est, reference, Eigen::Vector3d::Zero()), est.stamp);
    world.stepControlPeriod();
    const VehicleTruth& t = world.groundTruth().vehicles[0];
    const double time = world.time();
    // The documented force: F = R k_drag sum|n_i| [w_Bx, w_By, 0], w_B = R^T w (world.h).
    const Eigen::Matrix3d r = t.state.orientation.toRotationMatrix();
    const Eigen::Vector3d w_body = r.transpose() * Eigen::Vector3d(2.0, 0.0, 0.0);
    const Eigen::Vector3d expected =
        r * (k_drag * t.rotor_speeds.cwiseAbs().sum() * Eigen::Vector3d(w_body.x(), w_body.y(), 0));
    // The schedule's own rule (on the accumulated world time; FaultSchedule tests it).
    const bool in_wind = windy.faults[0].activeAt(time);
    const Eigen::Vector3d reported = t.external_wrench_instant.force;
    if (in_wind) {
      EXPECT_NEAR((reported - expected).norm(), 0.0, 1e-9) << "t = " << time;
    } else {
      EXPECT_NEAR(reported.norm(), 0.0, 1e-9) << "t = " << time;
    }
    if (k < 45) {
      EXPECT_EQ(t.state.position, ideal.position[k]) << "t = " << time;
    }
    if (k == 200) windward_force = t.external_wrench.force.x();
    if (k == 240) {
      // Pushed downwind against the controller (0.52 N / (4 1/s^2 * 1.7 kg) ~ 8 cm steady).
      EXPECT_GT(t.state.position.x() - ideal.position[k].x(), 0.04);
    }
  }
  // At hover, 6 rotors at ~ 540 rad/s: ~ 0.26 N/(m/s) (docs/faults.md): ~ 0.52 N at 2 m/s (the
  // period mean, also what a wrench estimator sees).
  const double hover_speed = world.trueParameters(0).hoverRotorSpeed();
  EXPECT_NEAR(windward_force, 6.0 * k_drag * hover_speed * 2.0, 0.03);
  EXPECT_GT(windward_force, 0.5);
  EXPECT_LT(windward_force, 0.7);
  RecordProperty("windward_force_N", std::to_string(windward_force));
}

TEST(Faults, WireSnagHoldsThePayloadEndThenLetsGo) {
  // The 0.4 kg weight hangs from the vehicle; at 2 s the vehicle is asked to climb 0.3 m. A
  // snag from 2 s to 2.5 s holds the weight where it hangs: the wire pulls on it instead.
  const auto run = [](bool snag, std::vector<Eigen::Vector3d>* weight_path,
                      std::vector<double>* tension) {
    WorldConfig c = testSceneConfig("hanging_weight.xml");
    if (snag) {
      FaultConfig f;
      f.kind = FaultKind::kWireSnag;
      f.start = 2.0;
      f.duration = 0.5;
      f.target = "hang_wire";
      c.faults.push_back(f);
    }
    MujocoWorld world(c);
    const int weight = mj_name2id(world.mujocoModel(), mjOBJ_BODY, "weight");
    SimplePositionController control(world.nominalParameters().totalMass() + 0.4);
    const Eigen::Vector3d start = world.groundTruth().vehicles[0].state.position;
    for (int k = 0; k < 320; ++k) {
      const StateEstimate& est = world.stateEstimate(0);
      const Eigen::Vector3d reference =
          start +
          (world.time() >= 2.0 - 1e-9 ? Eigen::Vector3d(0, 0, 0.3) : Eigen::Vector3d::Zero());
      world.setCommand(0, control.command(est, reference, Eigen::Vector3d::Zero()), est.stamp);
      world.stepControlPeriod();
      const double* x = world.mujocoData()->xpos + 3 * weight;
      weight_path->emplace_back(x[0], x[1], x[2]);
      tension->push_back(world.groundTruth().wires[0].tension);
    }
  };
  std::vector<Eigen::Vector3d> free_path, held_path;
  std::vector<double> free_tension, held_tension;
  run(false, &free_path, &free_tension);
  run(true, &held_path, &held_tension);
  const int caught = 199;                                   // step 199 ends at t = 2.0 s
  EXPECT_EQ(held_path[caught - 1], free_path[caught - 1]);  // one run until the snag
  double held_motion = 0.0, free_motion = 0.0, max_held_tension = 0.0;
  for (int k = caught; k < 249; ++k) {  // t in (2.0, 2.5)
    held_motion = std::max(held_motion, (held_path[k] - held_path[caught]).norm());
    free_motion = std::max(free_motion, (free_path[k] - free_path[caught]).norm());
    max_held_tension = std::max(max_held_tension, held_tension[k]);
  }
  EXPECT_LT(held_motion, 0.01);  // held in place (< 1 cm) ...
  EXPECT_GT(free_motion, 0.05);  // ... where the free weight follows the climbing vehicle
  // The vehicle pulls on the held weight: the wire carries more than its 3.9 N weight.
  EXPECT_GT(max_held_tension, 0.4 * 9.81 + 1.0);
  EXPECT_NEAR(held_tension[caught - 1], 0.4 * 9.81, 0.5);
  // Released at 2.5 s, it moves again (up, after the vehicle).
  EXPECT_GT(held_path[319].z() - held_path[caught].z(), 0.05);
}

TEST(Faults, RotorEfficiencyLowersOneRotorsThrust) {
  const HoverRun ideal = hover(hoverConfig(), 200);
  const HoverRun weak = hover(withFault(hoverConfig(), FaultKind::kRotorEfficiency, 0.5, 0.0, 0.8,
                                        Eigen::Vector3d::UnitX(), 2),
                              200);
  EXPECT_EQ(weak.position[40], ideal.position[40]);
  // The attitude loop makes up for the weak rotor only after the vehicle has been knocked off
  // its hover point, by more than the ideal run ever deviates.
  EXPECT_GT(weak.max_deviation, 3.0 * ideal.max_deviation);
  EXPECT_GT(weak.max_deviation, 0.01);
}

TEST(Faults, RotorFailureStopsTheRotor) {
  const HoverRun ideal = hover(hoverConfig(), 150);
  const HoverRun failed = hover(withFault(hoverConfig(), FaultKind::kRotorFailure, 0.5, 0.0, 0.0,
                                          Eigen::Vector3d::UnitX(), 0),
                                150);
  EXPECT_EQ(failed.rotor0[40], ideal.rotor0[40]);
  // 0.3 s after the failure (12 motor time constants) the rotor has stopped; in the ideal
  // run it spins at about hover speed.
  EXPECT_LT(failed.rotor0[80], 0.01 * ideal.rotor0[80]);
  EXPECT_GT(ideal.rotor0[80], 300.0);
  EXPECT_GT(failed.max_deviation, 3.0 * ideal.max_deviation);
}

TEST(Faults, OdometryDropoutWithholdsTheEstimateForItsDuration) {
  const HoverRun ideal = hover(hoverConfig(), 200);
  const HoverRun drop =
      hover(withFault(hoverConfig(), FaultKind::kOdometryDropout, 0.5, 1.0, 0.0), 200);
  int withheld = 0;
  for (std::size_t k = 0; k < drop.sent.size(); ++k) {
    EXPECT_TRUE(ideal.sent[k]);
    const double t = 0.01 * static_cast<double>(k + 1);  // output time of step k
    const bool in_fault = t >= 0.5 - 1e-9 && t < 1.5 - 1e-9;
    EXPECT_EQ(drop.sent[k], !in_fault) << "t = " << t;
    withheld += drop.sent[k] ? 0 : 1;
  }
  EXPECT_EQ(withheld, 100);
  // Until the dropout both runs are one run; flying on the last estimate sent, the vehicle
  // then takes another path.
  EXPECT_EQ(drop.position[45], ideal.position[45]);
  EXPECT_NE(drop.position[149], ideal.position[149]);
}

TEST(Faults, OdometryJumpOffsetsTheEstimateNotTheVehicle) {
  const HoverRun ideal = hover(hoverConfig(), 250);
  const HoverRun jump = hover(
      withFault(hoverConfig(), FaultKind::kOdometryJump, 0.5, 0.0, 0.3, Eigen::Vector3d::UnitZ()),
      250);
  const auto near = [](const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
    return (a - b).norm() < 0.01;  // mocap noise 1 mm, latency 0
  };
  EXPECT_TRUE(near(jump.estimate_error[40], Eigen::Vector3d::Zero()));
  EXPECT_TRUE(near(jump.estimate_error[60], Eigen::Vector3d(0, 0, 0.3)));
  EXPECT_TRUE(near(jump.estimate_error[249], Eigen::Vector3d(0, 0, 0.3)));  // permanent
  EXPECT_TRUE(near(ideal.estimate_error[60], Eigen::Vector3d::Zero()));
  // The controller believes it is 0.3 m too high and descends by (nearly) 0.3 m in 2 s.
  EXPECT_LT(jump.position[249].z() - ideal.position[249].z(), -0.25);
  EXPECT_GT(jump.position[249].z() - ideal.position[249].z(), -0.35);
}

TEST(Faults, WireBreakDropsTheWeight) {
  WorldConfig c = testSceneConfig("wire_probe.xml");
  const auto run = [](const WorldConfig& config, double* tension, double* weight_speed) {
    MujocoWorld world(config);
    const int weight = mj_name2id(world.mujocoModel(), mjOBJ_BODY, "weight");
    for (int k = 0; k < 150; ++k) {
      world.setCommand(0, AttitudeThrustCommand{0, 0, 0, 1.53 * 9.81}, world.time());
      world.stepControlPeriod();
    }
    int wire = -1;
    for (std::size_t i = 0; i < world.groundTruth().wires.size(); ++i) {
      if (world.groundTruth().wires[i].name == "crane_wire") wire = static_cast<int>(i);
    }
    ASSERT_GE(wire, 0);
    *tension = world.groundTruth().wires[wire].tension;
    const int dof = world.mujocoModel()->jnt_dofadr[world.mujocoModel()->body_jntadr[weight]];
    *weight_speed = world.mujocoData()->qvel[dof + 2];
  };
  double ideal_tension = 0.0, ideal_speed = 0.0, broken_tension = 0.0, broken_speed = 0.0;
  run(c, &ideal_tension, &ideal_speed);
  FaultConfig f;
  f.kind = FaultKind::kWireBreak;
  f.start = 1.0;
  f.target = "crane_wire";
  c.faults.push_back(f);
  run(c, &broken_tension, &broken_speed);
  EXPECT_GT(ideal_tension, 0.3 * 9.81);
  EXPECT_NEAR(ideal_speed, 0.0, 0.05);
  EXPECT_EQ(broken_tension, 0.0);
  // 0.5 s of free fall: -4.9 m/s (the weight may hit nothing above the floor in that time).
  EXPECT_NEAR(broken_speed, -9.81 * 0.5, 0.3);
}

}  // namespace
}  // namespace passive_force_control::sim
