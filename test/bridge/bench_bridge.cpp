// Benchmarks of the LCM hardware link (make bench):
//  BM_DecodeVehicleState, BM_DecodeRotorSpeeds: checked decoding of one packet.
//  BM_LockstepRoundTrip/N: one lockstep step of the link alone: the world publishes state and
//    rotor speeds to N vehicles (each an LcmVehicleLink in its own thread, answering at once)
//    and waits for all N commands. Real multicast LCM on a private port.
//  BM_WorldLockstep: the transport scene (2 vehicles + payload) run by bridge::LockstepWorld (the
//    world nodelet's runner) through the link with hover answers; `real_time_factor` = sim time /
//    wall time (target >= 20).
#include <benchmark/benchmark.h>
#include <unistd.h>

#include <atomic>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "hover_world_setup.h"
#include "passive_force_control/bridge/lcm_decode.h"
#include "passive_force_control/bridge/lcm_vehicle_link.h"
#include "passive_force_control/bridge/lcm_world_server.h"
#include "passive_force_control/bridge/lockstep_world.h"
#include "passive_force_control/sim/mujoco_world.h"

namespace bridge = passive_force_control::bridge;
namespace sim = passive_force_control::sim;
using passive_force_control::model::FireflyParameters;

namespace {

std::string benchUrl(int offset) {
  const int port = 20000 + static_cast<int>((::getpid() * 13 + offset * 101) % 30000);
  return "udpm://239.255.76.67:" + std::to_string(port) + "?ttl=0";
}

/// A vehicle that answers every state at once with a hover command, in its own thread.
class HoverResponder : public bridge::VehicleLinkListener {
 public:
  HoverResponder(const std::string& url, const std::string& name) {
    bridge::VehicleLinkConfig c;
    c.url = url;
    c.vehicle = name;
    c.limits = bridge::CommandLimits::forVehicle(FireflyParameters(), 0.6, 3.0);
    hover_ = FireflyParameters().totalMass() * FireflyParameters().gravity;
    link_ = std::make_unique<bridge::LcmVehicleLink>(c, this);
    thread_ = std::thread([this] {
      while (running_) link_->handle(0.01);
    });
  }
  ~HoverResponder() override {
    running_ = false;
    thread_.join();
  }
  void onState(const pfc_lcm::vehicle_state_t& s) override {
    link_->sendCommand({0.0, 0.0, 0.0, hover_}, s.stamp);
  }
  void onRotorSpeeds(const pfc_lcm::rotor_speeds_t&) override {}
  void onLinkProblem(bridge::LinkProblem, const std::string&) override {}

 private:
  double hover_ = 0.0;
  std::unique_ptr<bridge::LcmVehicleLink> link_;
  std::atomic<bool> running_{true};
  std::thread thread_;
};

pfc_lcm::vehicle_state_t sampleState(int64_t k) {
  pfc_lcm::vehicle_state_t s{};
  s.step = k;
  s.stamp = 0.01 * k;
  s.sent_time = s.stamp;
  s.orientation[0] = 1.0;
  return s;
}

}  // namespace

static void BM_DecodeVehicleState(benchmark::State& state) {
  const pfc_lcm::vehicle_state_t s = sampleState(1);
  std::vector<uint8_t> buf(s.getEncodedSize());
  s.encode(buf.data(), 0, static_cast<int>(buf.size()));
  pfc_lcm::vehicle_state_t out{};
  for (auto _ : state) {
    benchmark::DoNotOptimize(
        bridge::decodeVehicleState(buf.data(), static_cast<int>(buf.size()), &out));
  }
}
BENCHMARK(BM_DecodeVehicleState);

static void BM_DecodeRotorSpeeds(benchmark::State& state) {
  pfc_lcm::rotor_speeds_t r{};
  r.count = 6;
  r.speeds.assign(6, 541.0);
  std::vector<uint8_t> buf(r.getEncodedSize());
  r.encode(buf.data(), 0, static_cast<int>(buf.size()));
  pfc_lcm::rotor_speeds_t out{};
  for (auto _ : state) {
    benchmark::DoNotOptimize(
        bridge::decodeRotorSpeeds(buf.data(), static_cast<int>(buf.size()), 6, &out));
  }
}
BENCHMARK(BM_DecodeRotorSpeeds);

static void BM_LockstepRoundTrip(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const std::string url = benchUrl(n);
  bridge::WorldServerConfig wc;
  wc.url = url;
  wc.limits = bridge::CommandLimits::forVehicle(FireflyParameters(), 0.6, 3.0);
  for (int i = 0; i < n; ++i) wc.vehicles.push_back("v" + std::to_string(i));
  bridge::LcmWorldServer world(wc);
  std::vector<std::unique_ptr<HoverResponder>> vehicles;
  for (const auto& name : wc.vehicles)
    vehicles.push_back(std::make_unique<HoverResponder>(url, name));
  pfc_lcm::rotor_speeds_t r{};
  r.speeds.assign(6, 541.0);
  int64_t k = 0;
  int64_t timeouts = 0;
  for (auto _ : state) {
    world.openStep(k);
    for (int i = 0; i < n; ++i) {
      world.publishState(i, sampleState(k));
      r.step = k;
      r.stamp = 0.01 * k;
      world.publishRotorSpeeds(i, r);
    }
    timeouts += world.waitForAllCommands(2.0).complete ? 0 : 1;
    for (int i = 0; i < n; ++i) world.takeCommand(i);
    ++k;
  }
  state.counters["timeouts"] = static_cast<double>(timeouts);
}
BENCHMARK(BM_LockstepRoundTrip)->Arg(1)->Arg(2)->Unit(benchmark::kMicrosecond)->UseRealTime();

static void BM_WorldLockstep(benchmark::State& state) {
  sim::installMujocoHandlers();
  const sim::WorldConfig config =
      sim::WorldConfig::fromYamlFile(std::string(PFC_SOURCE_DIR) + "/config/scenes/transport.yaml");
  sim::MujocoWorld world(config);
  const std::string url = benchUrl(7);
  const bridge::WorldServerConfig wc = bridge::test::worldServerConfig(url, world);
  bridge::LcmWorldServer server(wc);
  std::vector<std::unique_ptr<HoverResponder>> vehicles;
  for (const auto& name : wc.vehicles)
    vehicles.push_back(std::make_unique<HoverResponder>(url, name));
  // The world nodelet's runner; one benchmark iteration per control step (the first one also
  // holds the start-up handshake).
  bridge::LockstepWorld runner(&world, &server, bridge::LockstepConfig());
  const bridge::LockstepOutcome outcome = runner.run([&] { return state.KeepRunning(); });
  state.counters["timeouts"] = outcome.failed() ? 1.0 : 0.0;
  if (outcome.failed()) state.SkipWithError(outcome.reason.c_str());
  // Sim seconds per wall second.
  state.counters["real_time_factor"] = benchmark::Counter(
      static_cast<double>(state.iterations()) * 0.01, benchmark::Counter::kIsRate);
}
BENCHMARK(BM_WorldLockstep)->Unit(benchmark::kMicrosecond)->UseRealTime()->MinTime(3.0);

BENCHMARK_MAIN();
