// Lockstep through the real LCM link is deterministic: the MuJoCo world (hover scene) and a
// vehicle that closes the loop on the received estimates (test-only hover controller, in its
// own thread) give bit-identical ground truth for the same seed, and a different one for
// another seed. Whatever the thread scheduling: the world steps only when the answer is in.
#include <gtest/gtest.h>
#include <unistd.h>

#include <atomic>
#include <cstring>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "hover_test_controller.h"
#include "lcm_test_util.h"
#include "passive_force_control/bridge/lcm_vehicle_link.h"
#include "passive_force_control/bridge/lcm_world_server.h"
#include "passive_force_control/bridge/world_lcm_messages.h"
#include "passive_force_control/sim/mujoco_world.h"

namespace bridge = passive_force_control::bridge;
namespace sim = passive_force_control::sim;
using passive_force_control::bridge::test::HoverTestController;
using passive_force_control::model::FireflyParameters;

namespace {

/// The vehicle: answers every state with the hover controller's command, in its own thread.
class FlyingVehicle : public bridge::VehicleLinkListener {
 public:
  FlyingVehicle(const std::string& url, const std::string& name)
      : controller_(FireflyParameters().totalMass(), FireflyParameters().gravity) {
    bridge::VehicleLinkConfig c;
    c.url = url;
    c.vehicle = name;
    c.limits = bridge::CommandLimits::forVehicle(FireflyParameters(), 0.6, 3.0);
    link_ = std::make_unique<bridge::LcmVehicleLink>(c, this);
    controller_.setTarget(Eigen::Vector3d(0.2, -0.1, 1.8));  // a small move: the loop matters
    thread_ = std::thread([this] {
      while (running_) link_->handle(0.01);
    });
  }
  ~FlyingVehicle() override {
    running_ = false;
    thread_.join();
  }
  void onState(const pfc_lcm::vehicle_state_t& s) override {
    const Eigen::Quaterniond q(s.orientation[0], s.orientation[1], s.orientation[2],
                               s.orientation[3]);
    const auto cmd =
        controller_.compute(Eigen::Vector3d(s.position[0], s.position[1], s.position[2]),
                            Eigen::Vector3d(s.velocity[0], s.velocity[1], s.velocity[2]), q);
    link_->sendCommand({cmd.roll, cmd.pitch, cmd.yaw_rate, cmd.thrust}, s.stamp);
  }
  void onRotorSpeeds(const pfc_lcm::rotor_speeds_t&) override {}
  void onLinkProblem(bridge::LinkProblem, const std::string&) override {}

 private:
  HoverTestController controller_;
  std::unique_ptr<bridge::LcmVehicleLink> link_;
  std::atomic<bool> running_{true};
  std::thread thread_;
};

/// Runs `steps` control steps in lockstep and returns every step's true vehicle state.
std::vector<double> fly(std::uint64_t seed, int steps) {
  sim::installMujocoHandlers();
  sim::WorldConfig config =
      sim::WorldConfig::fromYamlFile(std::string(PFC_SOURCE_DIR) + "/test/bridge/world_hover.yaml");
  config.seed = seed;
  sim::MujocoWorld world(config);
  const std::string url = bridge::test::privateLcmUrl();
  bridge::WorldServerConfig wc;
  wc.url = url;
  wc.vehicles = world.vehicleNames();
  wc.limits = bridge::CommandLimits::forVehicle(world.nominalParameters(), 0.6, 3.0);
  bridge::LcmWorldServer server(wc);
  FlyingVehicle vehicle(url, world.vehicleNames()[0]);
  std::vector<double> log;
  for (int step = 0; step < steps; ++step) {
    const int64_t k = static_cast<int64_t>(world.step());
    server.openStep(k);
    server.publishState(0, bridge::vehicleStateMessage(k, world.time(), world.stateEstimate(0)));
    const bridge::LockstepResult r = server.waitForAllCommands(5.0);
    EXPECT_TRUE(r.complete) << "step " << k;
    if (const auto c = server.takeCommand(0)) {
      world.setCommand(0, {c->values.roll, c->values.pitch, c->values.yaw_rate, c->values.thrust},
                       c->stamp);
    }
    world.stepControlPeriod();
    const auto& x = world.groundTruth().vehicles[0].state;
    log.insert(log.end(), x.position.data(), x.position.data() + 3);
    log.insert(log.end(), x.velocity.data(), x.velocity.data() + 3);
    log.insert(log.end(), x.orientation.coeffs().data(), x.orientation.coeffs().data() + 4);
  }
  EXPECT_EQ(server.counters(0).commands, static_cast<uint64_t>(steps));
  return log;
}

}  // namespace

TEST(WorldLockstep, SameSeedBitIdenticalOtherSeedDifferent) {
  constexpr int kSteps = 300;
  const std::vector<double> a = fly(3, kSteps);
  const std::vector<double> b = fly(3, kSteps);
  const std::vector<double> c = fly(4, kSteps);
  ASSERT_EQ(a.size(), b.size());
  EXPECT_EQ(std::memcmp(a.data(), b.data(), a.size() * sizeof(double)), 0)
      << "same seed, different truth";
  EXPECT_NE(std::memcmp(a.data(), c.data(), a.size() * sizeof(double)), 0)
      << "another seed, same truth: the noise does not reach the loop";
  // The loop did fly the vehicle towards the target (the commands were used).
  const std::size_t last = a.size() - 10;
  EXPECT_NEAR(a[last + 0], 0.2, 0.1);
  EXPECT_NEAR(a[last + 2], 1.8, 0.1);
}
