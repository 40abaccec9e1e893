// Lockstep through the real LCM link is deterministic: the MuJoCo world (hover scene), run by
// bridge::LockstepWorld (the runner of the world nodelet), and a vehicle that closes the loop on
// the received estimates (test-only hover controller, in its own thread) give bit-identical
// ground truth for the same seed, and a different one for another seed. Whatever the thread
// scheduling: the world steps only when the answer is in. The FNV-1a hashes of the truth log and
// of the packed LCM ground truth are printed, to compare runs of different builds.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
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

constexpr uint64_t kFnvOffset = 1469598103934665603ull;

uint64_t fnv1a(const void* data, std::size_t n, uint64_t h = kFnvOffset) {
  const auto* p = static_cast<const unsigned char*>(data);
  for (std::size_t i = 0; i < n; ++i) {
    h ^= p[i];
    h *= 1099511628211ull;
  }
  return h;
}

/// Logs every step's true vehicle state and hashes the LCM ground truth packed from it.
class TruthLog : public bridge::LockstepListener {
 public:
  void onStepped(const sim::MujocoWorld& world) override {
    bridge::test::appendVehicleTruth(world, &log);
    bridge::fillGroundTruthMessage(world.groundTruth(), &msg_);
    msg_.vehicle_count = static_cast<int32_t>(msg_.vehicles.size());
    msg_.wire_count = static_cast<int32_t>(msg_.wire_tensions.size());
    buffer_.resize(msg_.getEncodedSize());
    msg_.encode(buffer_.data(), 0, static_cast<int>(buffer_.size()));
    lcm_hash = fnv1a(buffer_.data(), buffer_.size(), lcm_hash);
  }
  std::vector<double> log;
  uint64_t lcm_hash = kFnvOffset;

 private:
  pfc_lcm::ground_truth_t msg_{};
  std::vector<uint8_t> buffer_;
};

/// Runs `steps` control steps in lockstep and returns every step's true vehicle state.
std::vector<double> fly(std::uint64_t seed, int steps, uint64_t* lcm_hash) {
  sim::WorldConfig config = bridge::test::hoverWorldConfig();
  config.seed = seed;
  sim::MujocoWorld world(config);
  const std::string url = bridge::test::privateLcmUrl();
  const bridge::WorldServerConfig wc = bridge::test::worldServerConfig(url, world);
  bridge::LcmWorldServer server(wc);
  HoverLinkVehicle vehicle(url, world.vehicleNames()[0]);
  bridge::LockstepConfig run;
  run.lockstep_timeout = 5.0;
  run.end_time = steps * world.controlPeriod();
  TruthLog truth;
  truth.lcm_hash = *lcm_hash;
  bridge::LockstepWorld runner(&world, &server, run, &truth);
  const bridge::LockstepOutcome outcome = runner.run([] { return true; });
  EXPECT_FALSE(outcome.failed()) << outcome.reason;
  EXPECT_EQ(world.step(), static_cast<uint64_t>(steps));
  EXPECT_EQ(server.counters(0).commands, static_cast<uint64_t>(steps));
  *lcm_hash = truth.lcm_hash;
  return truth.log;
}

}  // namespace

TEST(WorldLockstep, SameSeedBitIdenticalOtherSeedDifferent) {
  constexpr int kSteps = 300;
  uint64_t lcm_hash = kFnvOffset;
  const std::vector<double> a = fly(3, kSteps, &lcm_hash);
  const std::vector<double> b = fly(3, kSteps, &lcm_hash);
  std::printf("HASH truth log seed 3: %016llx  lcm ground_truth bytes: %016llx\n",
              static_cast<unsigned long long>(fnv1a(a.data(), a.size() * sizeof(double))),
              static_cast<unsigned long long>(lcm_hash));
  const std::vector<double> c = fly(4, kSteps, &lcm_hash);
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
