// bridge::LockstepWorld, the world's runner over the real LCM link (private multicast port,
// ttl=0), with the hover test world: start-up handshake with a vehicle that comes up late
// (re-sent step 0), a vehicle that goes silent (stop naming it and the step, on LCM too),
// start-up timeout, end time, shutdown, real-time pacing without lockstep, and the pure parts:
// configuration checks, the wait/pacing decision, the pacer and the ground-truth packing.
// The wall-time limits below only bound how long a test may wait; nothing asserts on timing.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <atomic>
#include <condition_variable>
#include <limits>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "hover_world_setup.h"
#include "lcm_test_util.h"
#include "passive_force_control/bridge/lcm_vehicle_link.h"
#include "passive_force_control/bridge/lockstep_world.h"
#include "passive_force_control/model/parameter_error.h"

namespace bridge = passive_force_control::bridge;
namespace sim = passive_force_control::sim;
using passive_force_control::ParameterError;
using passive_force_control::ParameterReader;
using passive_force_control::model::FireflyParameters;
using Clock = bridge::Pacer::Clock;

namespace {

using bridge::test::hoverWorldConfig;
using bridge::test::worldServerConfig;

/// A vehicle that answers each new state with hover thrust until step `silent_from`, in its own
/// thread; it records the world status it hears.
class Vehicle : public bridge::VehicleLinkListener {
 public:
  Vehicle(const std::string& url, const std::string& name, int64_t silent_from = -1)
      : silent_from_(silent_from) {
    bridge::VehicleLinkConfig c;
    c.url = url;
    c.vehicle = name;
    c.limits = bridge::CommandLimits::forVehicle(FireflyParameters(), 0.6, 3.0);
    link_ = std::make_unique<bridge::LcmVehicleLink>(c, this);
    thread_ = std::thread([this] {
      while (running_) link_->handle(0.01);
    });
  }
  ~Vehicle() override {
    running_ = false;
    thread_.join();
  }
  void onState(const pfc_lcm::vehicle_state_t& s) override {
    if (first_step_ < 0) first_step_ = s.step;
    if (silent_from_ >= 0 && s.step >= silent_from_) return;
    const FireflyParameters p;
    link_->sendCommand({0.0, 0.0, 0.0, p.totalMass() * p.gravity}, s.stamp);
    ++answers_;
  }
  void onRotorSpeeds(const pfc_lcm::rotor_speeds_t&) override {}
  void onWorldStatus(const pfc_lcm::world_status_t& s) override {
    std::lock_guard<std::mutex> lock(mutex_);
    if (s.state != pfc_lcm::world_status_t::RUNNING) {
      final_state_ = s.state;
      final_detail_ = s.detail;
    }
  }
  void onLinkProblem(bridge::LinkProblem, const std::string&) override {}

  int finalState() {
    std::lock_guard<std::mutex> lock(mutex_);
    return final_state_;
  }
  std::string finalDetail() {
    std::lock_guard<std::mutex> lock(mutex_);
    return final_detail_;
  }
  std::atomic<int64_t> first_step_{-1};
  std::atomic<int> answers_{0};

 private:
  int64_t silent_from_;
  std::unique_ptr<bridge::LcmVehicleLink> link_;
  std::atomic<bool> running_{true};
  std::thread thread_;
  std::mutex mutex_;
  int final_state_ = -1;
  std::string final_detail_;
};

/// Counts what the runner reports.
class Recorder : public bridge::LockstepListener {
 public:
  void onStepped(const sim::MujocoWorld& world) override { stepped_.push_back(world.step()); }
  void onWaitingForStart(const std::vector<std::string>& missing) override {
    std::lock_guard<std::mutex> lock(mutex_);
    ++waits_;
    last_missing_ = missing;
    cv_.notify_all();
  }
  void onStarted(double) override { ++started_; }
  void onAutopilotMode(int vehicle, sim::AutopilotMode mode) override {
    modes_.emplace_back(vehicle, mode);
  }
  /// Blocks until the runner re-sent step 0 `n` times (bounded: false after 30 s).
  bool waitForResends(int n) {
    std::unique_lock<std::mutex> lock(mutex_);
    return cv_.wait_for(lock, std::chrono::seconds(30), [&] { return waits_ >= n; });
  }
  int waits() {
    std::lock_guard<std::mutex> lock(mutex_);
    return waits_;
  }
  std::vector<uint64_t> stepped_;
  std::vector<std::pair<int, sim::AutopilotMode>> modes_;
  std::atomic<int> started_{0};
  std::vector<std::string> last_missing_;

 private:
  std::mutex mutex_;
  std::condition_variable cv_;
  int waits_ = 0;
};

const auto kForever = [] { return true; };

}  // namespace

TEST(LockstepWorld, LateVehicleGetsStepZeroResentThenRunsToEndTime) {
  const std::string url = bridge::test::privateLcmUrl();
  sim::MujocoWorld world(hoverWorldConfig());
  bridge::LcmWorldServer server(worldServerConfig(url, world));
  bridge::LockstepConfig config;
  config.startup_resend = 0.05;
  config.end_time = 0.1;
  Recorder recorder;
  bridge::LockstepWorld runner(&world, &server, config, &recorder);
  bridge::LockstepOutcome outcome;
  std::thread world_thread([&] { outcome = runner.run(kForever); });
  // The vehicle comes up only after the world re-sent step 0 twice without an answer.
  ASSERT_TRUE(recorder.waitForResends(2));
  {
    Vehicle vehicle(url, "firefly1");
    world_thread.join();
    EXPECT_EQ(vehicle.first_step_, 0) << "the late vehicle must get step 0 (a re-send)";
    EXPECT_TRUE(bridge::test::pumpUntil([] { std::this_thread::yield(); },
                                        [&] { return vehicle.finalState() >= 0; }));
    EXPECT_EQ(vehicle.finalState(), int{pfc_lcm::world_status_t::STOPPED_SHUTDOWN});
    EXPECT_EQ(vehicle.finalDetail(), "end_time reached");
  }
  EXPECT_EQ(recorder.last_missing_, std::vector<std::string>{"firefly1"});
  EXPECT_EQ(recorder.started_, 1);
  EXPECT_FALSE(outcome.failed());
  EXPECT_EQ(outcome.reason, "end_time reached");
  EXPECT_EQ(world.step(), 10u);
  EXPECT_EQ(recorder.stepped_.size(), 10u);
  EXPECT_EQ(recorder.stepped_.back(), 10u);
  EXPECT_EQ(server.counters(0).commands, 10u);  // answers to steps 0..9
  // Each start-up wait without the answer is counted by the server, none after the start.
  EXPECT_EQ(server.counters(0).lockstep_timeouts, static_cast<uint64_t>(recorder.waits()));
  const bridge::LockstepStatus status = runner.status();
  EXPECT_TRUE(status.stopped);
  EXPECT_EQ(status.step, 10u);
  EXPECT_EQ(status.link.at(0).commands, 10u);
  EXPECT_EQ(status.world.accepted_commands, 10u);
}

TEST(LockstepWorld, SilentVehicleStopsTheWorldNamingItAndTheStep) {
  const std::string url = bridge::test::privateLcmUrl();
  sim::MujocoWorld world(hoverWorldConfig());
  bridge::LcmWorldServer server(worldServerConfig(url, world));
  Vehicle vehicle(url, "firefly1", 5);  // answers steps 0-4, then nothing
  bridge::LockstepConfig config;
  config.startup_resend = 0.05;
  config.lockstep_timeout = 0.2;
  bridge::LockstepWorld runner(&world, &server, config);
  const bridge::LockstepOutcome outcome = runner.run(kForever);
  EXPECT_TRUE(outcome.failed());
  EXPECT_EQ(outcome.state, int{pfc_lcm::world_status_t::STOPPED_LOCKSTEP_TIMEOUT});
  EXPECT_NE(outcome.reason.find("step 5"), std::string::npos) << outcome.reason;
  EXPECT_NE(outcome.reason.find("firefly1"), std::string::npos) << outcome.reason;
  EXPECT_EQ(world.step(), 5u) << "the world must not step without the answer";
  EXPECT_EQ(server.counters(0).lockstep_timeouts, 1u);
  ASSERT_TRUE(bridge::test::pumpUntil([] { std::this_thread::yield(); },
                                      [&] { return vehicle.finalState() >= 0; }));
  EXPECT_EQ(vehicle.finalState(), int{pfc_lcm::world_status_t::STOPPED_LOCKSTEP_TIMEOUT});
  EXPECT_EQ(vehicle.finalDetail(), outcome.reason);
  const bridge::LockstepStatus status = runner.status();
  EXPECT_TRUE(status.stopped);
  EXPECT_EQ(status.outcome.reason, outcome.reason);
}

TEST(LockstepWorld, NoVehicleAtStartUpIsAStartupTimeout) {
  const std::string url = bridge::test::privateLcmUrl();
  sim::MujocoWorld world(hoverWorldConfig());
  bridge::LcmWorldServer server(worldServerConfig(url, world));
  bridge::LockstepConfig config;
  config.startup_resend = 0.05;
  config.startup_timeout = 0.3;
  Recorder recorder;
  bridge::LockstepWorld runner(&world, &server, config, &recorder);
  const bridge::LockstepOutcome outcome = runner.run(kForever);
  EXPECT_EQ(outcome.state, int{pfc_lcm::world_status_t::STOPPED_LOCKSTEP_TIMEOUT});
  EXPECT_NE(outcome.reason.find("no answer to step 0 from firefly1"), std::string::npos)
      << outcome.reason;
  EXPECT_NE(outcome.reason.find("startup_timeout"), std::string::npos) << outcome.reason;
  EXPECT_EQ(world.step(), 0u);
  EXPECT_EQ(recorder.started_, 0);
  EXPECT_TRUE(recorder.stepped_.empty());
}

TEST(LockstepWorld, KeepRunningFalseShutsDownQuietly) {
  const std::string url = bridge::test::privateLcmUrl();
  sim::MujocoWorld world(hoverWorldConfig());
  bridge::LcmWorldServer server(worldServerConfig(url, world));
  Vehicle vehicle(url, "firefly1");
  bridge::LockstepWorld runner(&world, &server, bridge::LockstepConfig());
  const bridge::LockstepOutcome outcome = runner.run([&] { return world.step() < 7; });
  EXPECT_FALSE(outcome.failed());
  EXPECT_EQ(outcome.reason, "shut down");
  EXPECT_EQ(world.step(), 7u);
}

TEST(LockstepWorld, RealTimePacingNeedsNoAnswerAndTheAutopilotFailsSafe) {
  const std::string url = bridge::test::privateLcmUrl();
  sim::MujocoWorld world(hoverWorldConfig());
  bridge::WorldServerConfig wc = worldServerConfig(url, world);
  wc.lockstep = false;
  bridge::LcmWorldServer server(wc);
  bridge::LockstepConfig config;
  config.lockstep = false;
  config.real_time_factor = 50.0;
  config.end_time = 0.2;
  Recorder recorder;
  bridge::LockstepWorld runner(&world, &server, config, &recorder);
  const bridge::LockstepOutcome outcome = runner.run(kForever);  // no vehicle at all
  EXPECT_FALSE(outcome.failed()) << outcome.reason;
  EXPECT_EQ(outcome.reason, "end_time reached");
  EXPECT_EQ(world.step(), 20u);
  EXPECT_EQ(recorder.started_, 0) << "no start-up handshake without lockstep";
  ASSERT_FALSE(recorder.modes_.empty()) << "a vehicle without commands must fail safe";
  EXPECT_EQ(recorder.modes_.front().first, 0);
  EXPECT_EQ(recorder.modes_.front().second, sim::AutopilotMode::kFailsafeHold);
  EXPECT_EQ(server.counters(0).lockstep_timeouts, 0u);
}

TEST(LockstepWorld, RefusesAServerForOtherVehicles) {
  sim::MujocoWorld world(hoverWorldConfig());
  bridge::WorldServerConfig wc = worldServerConfig(bridge::test::privateLcmUrl(), world);
  wc.vehicles = {"other"};
  bridge::LcmWorldServer server(wc);
  EXPECT_THROW(bridge::LockstepWorld(&world, &server, bridge::LockstepConfig()), ParameterError);
}

TEST(LockstepConfig, ChecksCombinationsAndRanges) {
  bridge::LockstepConfig c;
  EXPECT_NO_THROW(c.validate());
  c.lockstep = false;  // no lockstep needs pacing: the vehicles need time to answer
  EXPECT_THROW(c.validate(), ParameterError);
  c.real_time_factor = 1.0;
  EXPECT_NO_THROW(c.validate());
  c.end_time = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(c.validate(), ParameterError);
  c = bridge::LockstepConfig();
  c.lockstep_timeout = 0.0;
  EXPECT_THROW(c.validate(), ParameterError);
  c = bridge::LockstepConfig();
  c.startup_resend = -1.0;
  EXPECT_THROW(c.validate(), ParameterError);
  c = bridge::LockstepConfig();
  c.real_time_factor = std::numeric_limits<double>::infinity();
  EXPECT_THROW(c.validate(), ParameterError);
}

TEST(LockstepConfig, ReadsYamlAndNamesABadKey) {
  const bridge::LockstepConfig c = bridge::LockstepConfig::fromYaml(ParameterReader(YAML::Load(
      "{lockstep: false, lockstep_timeout: 0.5, startup_timeout: 3, startup_resend: 0.1, "
      "real_time_factor: 2, end_time: 4}")));
  EXPECT_FALSE(c.lockstep);
  EXPECT_DOUBLE_EQ(c.lockstep_timeout, 0.5);
  EXPECT_DOUBLE_EQ(c.startup_timeout, 3.0);
  EXPECT_DOUBLE_EQ(c.startup_resend, 0.1);
  EXPECT_DOUBLE_EQ(c.real_time_factor, 2.0);
  EXPECT_DOUBLE_EQ(c.end_time, 4.0);
  try {
    bridge::LockstepConfig::fromYaml(ParameterReader(YAML::Load("{end_time: -1}")));
    FAIL() << "a negative end_time must be refused";
  } catch (const ParameterError& e) {
    EXPECT_NE(std::string(e.what()).find("end_time"), std::string::npos) << e.what();
  }
  EXPECT_THROW(bridge::LockstepConfig::fromYaml(ParameterReader(YAML::Load("{lockstep: 3}"))),
               ParameterError);
}

TEST(StepWait, LockstepPacingAndRealTime) {
  bridge::LockstepConfig c;
  EXPECT_EQ(bridge::stepWait(c), bridge::StepWait::kLockstep);
  c.real_time_factor = 2.0;
  EXPECT_EQ(bridge::stepWait(c), bridge::StepWait::kLockstepPaced);
  c.lockstep = false;
  EXPECT_EQ(bridge::stepWait(c), bridge::StepWait::kRealTimePacing);
}

TEST(Pacer, OffDoesNothing) {
  bridge::Pacer pacer(0.01, 0.0);
  EXPECT_FALSE(pacer.paced());
  const Clock::time_point t0 = Clock::time_point() + std::chrono::seconds(100);
  pacer.start(t0);
  pacer.advance();
  EXPECT_EQ(pacer.deadline(), t0);
  EXPECT_FALSE(pacer.resyncIfBehind(t0 + std::chrono::seconds(10)));
  EXPECT_EQ(pacer.deadline(), t0);
}

TEST(Pacer, TicksAtPeriodOverFactorAndResyncsWhenFarBehind) {
  bridge::Pacer pacer(0.01, 2.0);  // 10 ms of sim time every 5 ms of wall time
  EXPECT_TRUE(pacer.paced());
  const Clock::time_point t0 = Clock::time_point() + std::chrono::seconds(100);
  pacer.start(t0);
  pacer.advance();
  EXPECT_EQ(pacer.deadline(), t0 + std::chrono::milliseconds(5));
  pacer.advance();
  EXPECT_EQ(pacer.deadline(), t0 + std::chrono::milliseconds(10));
  // Behind by less than 1 s: catch up (the next steps do not wait).
  EXPECT_FALSE(pacer.resyncIfBehind(t0 + std::chrono::milliseconds(900)));
  EXPECT_EQ(pacer.deadline(), t0 + std::chrono::milliseconds(10));
  // Behind by more: start again from now, no burst.
  const Clock::time_point late = t0 + std::chrono::milliseconds(1500);
  EXPECT_TRUE(pacer.resyncIfBehind(late));
  EXPECT_EQ(pacer.deadline(), late);
}

TEST(GroundTruthMessage, PacksEveryFieldInPlace) {
  sim::GroundTruth truth;
  truth.time = 1.25;
  truth.step = 125;
  sim::VehicleTruth v;
  v.name = "firefly1";
  v.state.position = Eigen::Vector3d(1, 2, 3);
  v.state.velocity = Eigen::Vector3d(4, 5, 6);
  v.state.angular_velocity = Eigen::Vector3d(7, 8, 9);
  v.state.orientation = Eigen::Quaterniond(0.5, 0.5, -0.5, 0.5);
  v.external_wrench.force = Eigen::Vector3d(-1, -2, -3);
  v.external_torque_body = Eigen::Vector3d(0.1, 0.2, 0.3);
  for (int r = 0; r < passive_force_control::model::kRotorCount; ++r) v.rotor_speeds[r] = 500 + r;
  truth.vehicles = {v, v};
  truth.vehicles[1].name = "firefly2";
  truth.payload.present = true;
  truth.payload.position = Eigen::Vector3d(0.1, 0.2, 0.3);
  truth.payload.orientation = Eigen::Quaterniond(0, 1, 0, 0);
  truth.wires = {{"a", 1.5, 2.0, 0, 0}, {"b", 2.5, 3.0, 0, 0}};

  pfc_lcm::ground_truth_t msg{};
  bridge::fillGroundTruthMessage(truth, &msg);
  EXPECT_EQ(msg.step, 125);
  EXPECT_EQ(msg.stamp, 1.25);
  ASSERT_EQ(msg.vehicles.size(), 2u);
  const pfc_lcm::vehicle_truth_t& lv = msg.vehicles[1];
  EXPECT_EQ(lv.name, "firefly2");
  EXPECT_EQ(lv.position[2], 3.0);
  EXPECT_EQ(lv.velocity[0], 4.0);
  EXPECT_EQ(lv.angular_velocity[1], 8.0);
  EXPECT_EQ(lv.external_force[2], -3.0);  // period mean, world
  EXPECT_EQ(lv.external_torque[0], 0.1);
  EXPECT_EQ(lv.orientation[0], 0.5);  // w first
  EXPECT_EQ(lv.orientation[2], -0.5);
  EXPECT_EQ(lv.rotor_speeds[5], 505.0);
  EXPECT_TRUE(msg.has_payload);
  EXPECT_EQ(msg.payload_position[1], 0.2);
  EXPECT_EQ(msg.payload_orientation[0], 0.0);
  EXPECT_EQ(msg.payload_orientation[1], 1.0);
  ASSERT_EQ(msg.wire_tensions.size(), 2u);
  EXPECT_EQ(msg.wire_tensions[1], 2.5);  // the period mean, not the instant

  // Reused for a world without payload and with fewer vehicles and wires: nothing stale left.
  truth.payload = sim::PayloadTruth();
  truth.vehicles.resize(1);
  truth.wires.clear();
  bridge::fillGroundTruthMessage(truth, &msg);
  EXPECT_FALSE(msg.has_payload);
  EXPECT_EQ(msg.payload_position[1], 0.0);
  EXPECT_EQ(msg.payload_orientation[0], 1.0);  // identity
  EXPECT_EQ(msg.payload_orientation[1], 0.0);
  EXPECT_EQ(msg.vehicles.size(), 1u);
  EXPECT_TRUE(msg.wire_tensions.empty());
}
