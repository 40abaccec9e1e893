// Link faults through the real LCM link, run by bridge::LockstepWorld (the world nodelet's
// runner): an odometry_dropout withholds exactly its window of states and the world does not
// wait for answers to them; lcm_loss loses exactly the packets its seeded draw names, each
// way; lcm_delay applies the answers late. Every case runs twice with one seed: bit-identical.
#include <gtest/gtest.h>

#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include "hover_link_vehicle.h"
#include "hover_world_setup.h"
#include "lcm_test_util.h"
#include "passive_force_control/bridge/lockstep_world.h"
#include "passive_force_control/sim/mujoco_world.h"

namespace bridge = passive_force_control::bridge;
namespace sim = passive_force_control::sim;
using passive_force_control::bridge::test::HoverLinkVehicle;

namespace {

constexpr int kSteps = 300;  // 3 s

class TruthLog : public bridge::LockstepListener {
 public:
  void onStepped(const sim::MujocoWorld& world) override {
    bridge::test::appendVehicleTruth(world, &log);
    modes.push_back(world.autopilotMode(0));
  }
  std::vector<double> log;  // 10 numbers per step
  std::vector<sim::AutopilotMode> modes;
};

struct Flight {
  std::vector<double> log;
  std::vector<sim::AutopilotMode> modes;
  std::vector<int64_t> received;  // steps whose state reached the vehicle
  bridge::LockstepStatus status;
};

sim::FaultConfig fault(sim::FaultKind kind, double start, double duration, double magnitude) {
  sim::FaultConfig f;
  f.kind = kind;
  f.start = start;
  f.duration = duration;
  f.magnitude = magnitude;
  return f;
}

Flight fly(std::uint64_t seed, const std::vector<sim::FaultConfig>& faults) {
  sim::WorldConfig config = bridge::test::hoverWorldConfig();
  config.seed = seed;
  config.faults = faults;
  sim::MujocoWorld world(config);
  const std::string url = bridge::test::privateLcmUrl();
  const bridge::WorldServerConfig wc = bridge::test::worldServerConfig(url, world);
  bridge::LcmWorldServer server(wc);
  HoverLinkVehicle vehicle(url, world.vehicleNames()[0]);
  bridge::LockstepConfig run;
  run.lockstep_timeout = 5.0;
  run.end_time = kSteps * world.controlPeriod();
  TruthLog truth;
  bridge::LockstepWorld runner(&world, &server, run, &truth);
  const bridge::LockstepOutcome outcome = runner.run([] { return true; });
  EXPECT_FALSE(outcome.failed()) << outcome.reason;
  EXPECT_EQ(world.step(), static_cast<uint64_t>(kSteps));
  // The state of the end step is sent but not awaited: only the steps the world waited for.
  Flight f{truth.log, truth.modes, {}, runner.status()};
  for (const int64_t k : vehicle.distinctSteps()) {
    if (k < kSteps) f.received.push_back(k);
  }
  return f;
}

bool sameBits(const std::vector<double>& a, const std::vector<double>& b, std::size_t n) {
  return a.size() >= n && b.size() >= n && std::memcmp(a.data(), b.data(), n * sizeof(double)) == 0;
}

}  // namespace

TEST(LinkFaults, OneSecondDropoutWithholdsExactlyItsWindowDeterministically) {
  const std::vector<sim::FaultConfig> faults = {
      fault(sim::FaultKind::kOdometryDropout, 1.0, 1.0, 0.0)};
  const Flight a = fly(3, faults);
  const Flight b = fly(3, faults);
  const Flight ideal = fly(3, {});
  EXPECT_EQ(a.status.link_faults[0].states_withheld, 100u);
  EXPECT_EQ(ideal.status.link_faults[0].states_withheld, 0u);
  // Steps 100..199 never reached the vehicle, every other one did (0..299).
  std::vector<int64_t> expected;
  for (int64_t k = 0; k < kSteps; ++k) {
    if (k < 100 || k >= 200) expected.push_back(k);
  }
  EXPECT_EQ(a.received, expected);
  EXPECT_EQ(a.status.link[0].lockstep_timeouts, 0u);
  // Flying on its last command, the autopilot failed safe during the window (level hold).
  bool failsafe = false;
  for (int k = 100; k < 200; ++k) failsafe = failsafe || a.modes[k] != sim::AutopilotMode::kNormal;
  EXPECT_TRUE(failsafe);
  EXPECT_EQ(a.modes.back(), sim::AutopilotMode::kNormal) << "commands after the window";
  ASSERT_EQ(a.log.size(), b.log.size());
  EXPECT_TRUE(sameBits(a.log, b.log, a.log.size())) << "same seed, different truth";
  // Unchanged before the fault (the truth of steps 1..100), changed after it.
  EXPECT_TRUE(sameBits(a.log, ideal.log, 100 * 10));
  EXPECT_FALSE(sameBits(a.log, ideal.log, a.log.size()));
}

TEST(LinkFaults, LcmLossLosesExactlyTheSeededPacketsEachWay) {
  const std::vector<sim::FaultConfig> faults = {fault(sim::FaultKind::kLcmLoss, 0.0, 0.0, 0.1)};
  const Flight a = fly(3, faults);
  const Flight b = fly(3, faults);
  // The draws are a function of (seed, vehicle, step, direction): recount them here.
  std::vector<int64_t> expected{0};  // step 0 is the start-up handshake: always sent
  uint64_t lost_states = 0;
  uint64_t lost_commands = 0;
  // States 1..300 are drawn (300: sent as the run ends, not awaited); answers 1..299 applied.
  for (uint64_t k = 1; k <= kSteps; ++k) {
    if (sim::linkPacketLost(3, 0, k, sim::LinkDirection::kState, 0.1)) {
      ++lost_states;
      continue;
    }
    if (k == kSteps) break;
    expected.push_back(static_cast<int64_t>(k));
    if (sim::linkPacketLost(3, 0, k, sim::LinkDirection::kCommand, 0.1)) ++lost_commands;
  }
  EXPECT_GT(lost_states, 10u);  // about 30 of 299
  EXPECT_LT(lost_states, 60u);
  EXPECT_GT(lost_commands, 10u);
  EXPECT_EQ(a.status.link_faults[0].states_withheld, lost_states);
  EXPECT_EQ(a.status.link_faults[0].commands_lost, lost_commands);
  EXPECT_EQ(a.received, expected);
  EXPECT_EQ(a.status.link[0].lockstep_timeouts, 0u);
  EXPECT_TRUE(sameBits(a.log, b.log, a.log.size())) << "same seed, different truth";
  // The vehicle still reached its target: 10 % loss is a disturbance, not a failure.
  const std::size_t last = a.log.size() - 10;
  EXPECT_NEAR(a.log[last + 0], 0.2, 0.1);
  EXPECT_NEAR(a.log[last + 2], 1.8, 0.1);
  // Another seed draws other packets.
  const Flight c = fly(4, faults);
  EXPECT_NE(c.received, a.received);
}

TEST(LinkFaults, LcmDelayAppliesTheAnswersLateDeterministically) {
  const std::vector<sim::FaultConfig> faults = {fault(sim::FaultKind::kLcmDelay, 1.0, 1.0, 0.2)};
  const Flight a = fly(3, faults);
  const Flight b = fly(3, faults);
  const Flight ideal = fly(3, {});
  // Every answer to steps 100..199 was delayed, and nothing was lost or withheld.
  EXPECT_EQ(a.status.link_faults[0].commands_delayed, 100u);
  EXPECT_EQ(a.status.link_faults[0].commands_lost, 0u);
  EXPECT_EQ(a.status.link_faults[0].states_withheld, 0u);
  // 0.2 s without a command at the window's start: the autopilot's failsafe (50 ms) held level,
  // and it was back on commands once they arrived.
  bool failsafe = false;
  for (int k = 100; k < 125; ++k) failsafe = failsafe || a.modes[k] != sim::AutopilotMode::kNormal;
  EXPECT_TRUE(failsafe);
  EXPECT_EQ(a.modes[150], sim::AutopilotMode::kNormal);
  EXPECT_EQ(a.modes.back(), sim::AutopilotMode::kNormal);
  EXPECT_TRUE(sameBits(a.log, b.log, a.log.size())) << "same seed, different truth";
  EXPECT_TRUE(sameBits(a.log, ideal.log, 100 * 10));
  EXPECT_FALSE(sameBits(a.log, ideal.log, a.log.size()));
}

TEST(LinkFaults, PacketDrawIsAPureFunctionWithTheGivenRate) {
  int lost = 0;
  for (uint64_t k = 0; k < 20000; ++k) {
    lost += sim::linkPacketLost(7, 1, k, sim::LinkDirection::kCommand, 0.1) ? 1 : 0;
    EXPECT_FALSE(sim::linkPacketLost(7, 1, k, sim::LinkDirection::kCommand, 0.0));
    EXPECT_TRUE(sim::linkPacketLost(7, 1, k, sim::LinkDirection::kCommand, 1.0));
  }
  EXPECT_GT(lost, 1800);  // 2000 expected, sd 42
  EXPECT_LT(lost, 2200);
  int same = 0;
  int other_way = 0;
  for (uint64_t k = 0; k < 2000; ++k) {
    const bool a = sim::linkPacketLost(7, 1, k, sim::LinkDirection::kState, 0.5);
    same += a == sim::linkPacketLost(7, 1, k, sim::LinkDirection::kState, 0.5) ? 1 : 0;
    other_way += a == sim::linkPacketLost(7, 1, k, sim::LinkDirection::kCommand, 0.5) ? 1 : 0;
  }
  EXPECT_EQ(same, 2000);
  EXPECT_GT(other_way, 850);  // independent draws agree about half the time
  EXPECT_LT(other_way, 1150);
}

namespace {

/// stack_restart through the link: the vehicle process (its link and controller) is destroyed
/// when the world reaches the window's start, and a new one is created once the world has
/// re-sent the first step after the window `resends_before_restart` times, i.e. after
/// however long the "respawn" took in wall time.
class RestartingFleet : public TruthLog {
 public:
  RestartingFleet(std::string url, std::string name, double kill_time, int resends_before_restart)
      : url_(std::move(url)),
        name_(std::move(name)),
        kill_time_(kill_time),
        resends_before_restart_(resends_before_restart) {
    first_ = std::make_unique<HoverLinkVehicle>(url_, name_);
  }
  void onTime(const sim::MujocoWorld& world) override {
    if (!killed_ && world.time() >= kill_time_ - 1e-9) {
      first_steps_ = first_->distinctSteps();
      first_.reset();  // the process is gone: its link closes, nothing answers
      killed_ = true;
    }
  }
  void onWaitingForRestart(const std::vector<std::string>& missing, uint64_t step) override {
    waited_steps.push_back(step);
    missing_names = missing;
    if (static_cast<int>(waited_steps.size()) == resends_before_restart_) {
      second_ = std::make_unique<HoverLinkVehicle>(url_, name_);
    }
  }
  void onRestarted(const std::vector<std::string>& vehicles, double) override {
    restarted = vehicles;
  }
  std::vector<int64_t> firstSteps() const { return first_steps_; }
  std::vector<int64_t> secondSteps() const {
    return second_ ? second_->distinctSteps() : std::vector<int64_t>{};
  }

  std::vector<uint64_t> waited_steps;
  std::vector<std::string> missing_names;
  std::vector<std::string> restarted;

 private:
  std::string url_;
  std::string name_;
  double kill_time_;
  int resends_before_restart_;
  bool killed_ = false;
  std::unique_ptr<HoverLinkVehicle> first_;
  std::unique_ptr<HoverLinkVehicle> second_;
  std::vector<int64_t> first_steps_;
};

struct RestartFlight {
  bridge::LockstepOutcome outcome;
  std::vector<double> log;
  std::vector<sim::AutopilotMode> modes;
  std::vector<int64_t> first;   // steps the first stack received
  std::vector<int64_t> second;  // steps the restarted stack received (below kSteps)
  std::vector<uint64_t> waited_steps;
  std::vector<std::string> missing;
  std::vector<std::string> restarted;
  bridge::LockstepStatus status;
};

RestartFlight flyRestart(int resends_before_restart, double startup_timeout = 20.0) {
  sim::WorldConfig config = bridge::test::hoverWorldConfig();
  config.seed = 3;
  config.faults = {fault(sim::FaultKind::kStackRestart, 1.0, 1.0, 0.0)};
  sim::MujocoWorld world(config);
  const std::string url = bridge::test::privateLcmUrl();
  bridge::LcmWorldServer server(bridge::test::worldServerConfig(url, world));
  RestartingFleet fleet(url, world.vehicleNames()[0], 1.0, resends_before_restart);
  bridge::LockstepConfig run;
  run.lockstep_timeout = 5.0;
  run.startup_resend = 0.05;
  run.startup_timeout = startup_timeout;
  run.end_time = kSteps * world.controlPeriod();
  bridge::LockstepWorld runner(&world, &server, run, &fleet);
  RestartFlight f;
  f.outcome = runner.run([] { return true; });
  f.log = fleet.log;
  f.modes = fleet.modes;
  f.first = fleet.firstSteps();
  for (const int64_t k : fleet.secondSteps()) {
    if (k < kSteps) f.second.push_back(k);
  }
  f.waited_steps = fleet.waited_steps;
  f.missing = fleet.missing_names;
  f.restarted = fleet.restarted;
  f.status = runner.status();
  return f;
}

}  // namespace

TEST(LinkFaults, StackRestartStepsOnWithoutTheVehicleThenWaitsForTheNewStack) {
  // The new stack comes up after 1 and after 6 re-sends (0.05 s and 0.3 s of waiting).
  const RestartFlight a = flyRestart(1);
  const RestartFlight b = flyRestart(6);
  ASSERT_FALSE(a.outcome.failed()) << a.outcome.reason;
  ASSERT_FALSE(b.outcome.failed()) << b.outcome.reason;
  // The first stack got steps 0..99, the world stepped through the window (100..199) without
  // sending or waiting, and then waited at step 200 until the new stack answered it.
  std::vector<int64_t> before;
  std::vector<int64_t> after;
  for (int64_t k = 0; k < 100; ++k) before.push_back(k);
  for (int64_t k = 200; k < kSteps; ++k) after.push_back(k);
  EXPECT_EQ(a.first, before);
  EXPECT_EQ(a.second, after);
  EXPECT_EQ(b.second, after);
  EXPECT_EQ(a.waited_steps, std::vector<uint64_t>(1, 200));
  EXPECT_EQ(b.waited_steps, std::vector<uint64_t>(6, 200));
  EXPECT_EQ(a.missing, std::vector<std::string>{"firefly1"});
  EXPECT_EQ(a.restarted, std::vector<std::string>{"firefly1"});
  EXPECT_EQ(a.status.link_faults[0].states_withheld, 100u);
  EXPECT_EQ(a.status.link_faults[0].restarts, 1u);
  EXPECT_GT(b.status.link_faults[0].restart_wait_s, a.status.link_faults[0].restart_wait_s);
  // No lockstep timeout; the new stack's command stream is a new sequence, not reordered.
  EXPECT_EQ(a.status.link[0].lockstep_timeouts, 0u);
  EXPECT_EQ(a.status.link[0].out_of_order, 0u);
  EXPECT_EQ(a.status.link[0].late + a.status.link[0].duplicate, 0u);
  // The autopilot failed safe in the window and flew the new stack's commands after it.
  bool failsafe = false;
  for (int k = 100; k < 200; ++k) failsafe = failsafe || a.modes[k] != sim::AutopilotMode::kNormal;
  EXPECT_TRUE(failsafe);
  EXPECT_EQ(a.modes.back(), sim::AutopilotMode::kNormal);
  // When the new process came up changed nothing: the same truth, bit for bit.
  ASSERT_EQ(a.log.size(), static_cast<std::size_t>(kSteps) * 10);
  EXPECT_TRUE(sameBits(a.log, b.log, a.log.size())) << "restart timing changed the flight";
  // Before the fault, the run is the ideal one.
  const Flight ideal = fly(3, {});
  EXPECT_TRUE(sameBits(a.log, ideal.log, 100 * 10));
  EXPECT_FALSE(sameBits(a.log, ideal.log, a.log.size()));
}

TEST(LinkFaults, StackRestartThatNeverComesBackStopsTheWorldNamingIt) {
  const RestartFlight f = flyRestart(1000000, 0.3);  // never restarted
  ASSERT_TRUE(f.outcome.failed());
  const int timeout_state = pfc_lcm::world_status_t::STOPPED_LOCKSTEP_TIMEOUT;
  EXPECT_EQ(static_cast<int>(f.outcome.state), timeout_state);
  EXPECT_NE(f.outcome.reason.find("stack_restart"), std::string::npos) << f.outcome.reason;
  EXPECT_NE(f.outcome.reason.find("firefly"), std::string::npos) << f.outcome.reason;
  EXPECT_NE(f.outcome.reason.find("step 200"), std::string::npos) << f.outcome.reason;
  EXPECT_EQ(f.status.step, 200u);
  EXPECT_TRUE(f.second.empty());
}
