// world_restart through the real LCM link (docs/faults.md): a world stopped by the fault at
// step k writes its checkpoint; a new world (new MujocoWorld, new LcmWorldServer, new runner)
// restored from it continues for the same vehicle process, which never notices: the truth to
// step 2k equals an uninterrupted world's bit for bit, every state arrives once and in order,
// and no stream restarts. Bad input: the fault's duration, no checkpoint file, no lockstep, a
// missing or corrupt checkpoint at the restore.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include <unistd.h>

#include "hover_link_vehicle.h"
#include "hover_world_setup.h"
#include "lcm_test_util.h"
#include "passive_force_control/bridge/lockstep_world.h"
#include "passive_force_control/model/parameter_error.h"
#include "passive_force_control/sim/mujoco_world.h"
#include "passive_force_control/sim/world_checkpoint.h"

namespace bridge = passive_force_control::bridge;
namespace sim = passive_force_control::sim;
using passive_force_control::ParameterError;
using passive_force_control::bridge::test::HoverLinkVehicle;

namespace {

constexpr int kRestartStep = 100;  // k: 1 s

class TruthLog : public bridge::LockstepListener {
 public:
  void onStepped(const sim::MujocoWorld& world) override {
    bridge::test::appendVehicleTruth(world, &log);
    const auto& w = world.groundTruth().vehicles[0].state.angular_velocity;
    log.insert(log.end(), w.data(), w.data() + 3);
  }
  std::vector<double> log;  // 13 numbers per step
};

sim::FaultConfig worldRestart(double start, double duration) {
  sim::FaultConfig f;
  f.kind = sim::FaultKind::kWorldRestart;
  f.start = start;
  f.duration = duration;
  return f;
}

sim::WorldConfig config(const std::vector<sim::FaultConfig>& faults) {
  sim::WorldConfig c = bridge::test::hoverWorldConfig();
  c.seed = 7;
  c.faults = faults;
  return c;
}

std::string tempPath(const std::string& name) {
  return ::testing::TempDir() + "pfc_world_restart_" + std::to_string(::getpid()) + "_" + name;
}

bridge::LockstepConfig runConfig(const std::string& checkpoint_file) {
  bridge::LockstepConfig run;
  run.lockstep_timeout = 5.0;
  run.end_time = 2 * kRestartStep * 0.01;
  run.checkpoint_file = checkpoint_file;
  return run;
}

}  // namespace

TEST(WorldRestart, RestoredWorldContinuesTheLinkBitForBitWithoutTheVehicleNoticing) {
  // A: the uninterrupted world to step 2k.
  TruthLog truth_a;
  {
    sim::MujocoWorld world(config({}));
    const std::string url = bridge::test::privateLcmUrl();
    bridge::LcmWorldServer server(bridge::test::worldServerConfig(url, world));
    HoverLinkVehicle vehicle(url, world.vehicleNames()[0]);
    bridge::LockstepWorld runner(&world, &server, runConfig(""), &truth_a);
    const bridge::LockstepOutcome outcome = runner.run([] { return true; });
    ASSERT_FALSE(outcome.failed()) << outcome.reason;
    ASSERT_EQ(world.step(), static_cast<uint64_t>(2 * kRestartStep));
  }
  // B stops at k for the fault; C, restored from B's file, runs to 2k. One vehicle process.
  const std::string file = tempPath("link.checkpoint");
  const std::vector<sim::FaultConfig> faults = {worldRestart(kRestartStep * 0.01, 2.0)};
  const std::string url = bridge::test::privateLcmUrl();
  TruthLog truth_bc;
  std::unique_ptr<HoverLinkVehicle> vehicle;
  {
    sim::MujocoWorld world(config(faults));
    bridge::LcmWorldServer server(bridge::test::worldServerConfig(url, world));
    vehicle = std::make_unique<HoverLinkVehicle>(url, world.vehicleNames()[0]);
    bridge::LockstepWorld runner(&world, &server, runConfig(file), &truth_bc);
    const bridge::LockstepOutcome outcome = runner.run([] { return true; });
    EXPECT_TRUE(outcome.stoppedForRestart()) << outcome.reason;
    EXPECT_FALSE(outcome.failed());
    EXPECT_NE(outcome.reason.find("step 100"), std::string::npos) << outcome.reason;
    EXPECT_EQ(world.step(), static_cast<uint64_t>(kRestartStep));
    EXPECT_EQ(runner.status().world_restarts, 0u);
  }
  bridge::LockstepStatus status_c;
  {
    sim::MujocoWorld world(config(faults));
    bridge::LcmWorldServer server(bridge::test::worldServerConfig(url, world));
    bridge::LockstepWorld runner(&world, &server, runConfig(file), &truth_bc);
    runner.restoreFrom(file);
    EXPECT_EQ(world.step(), static_cast<uint64_t>(kRestartStep));
    const bridge::LockstepOutcome outcome = runner.run([] { return true; });
    EXPECT_FALSE(outcome.failed()) << outcome.reason;
    EXPECT_FALSE(outcome.stoppedForRestart()) << "the restored world stopped again";
    EXPECT_EQ(world.step(), static_cast<uint64_t>(2 * kRestartStep));
    status_c = runner.status();
  }
  const std::vector<int64_t> steps = vehicle->steps();
  const bridge::VehicleLinkCounters link = vehicle->counters();
  vehicle.reset();
  std::remove(file.c_str());

  ASSERT_EQ(truth_bc.log.size(), truth_a.log.size());
  EXPECT_EQ(
      std::memcmp(truth_bc.log.data(), truth_a.log.data(), truth_a.log.size() * sizeof(double)), 0)
      << "the restored world's truth differs from the uninterrupted world's";
  // Step 0 (the handshake, maybe re-sent), then 1..2k-1 exactly once each, in order (the end
  // step's state is sent but not awaited: it may arrive after the vehicle stopped listening).
  std::vector<int64_t> distinct;
  std::size_t received = 0;
  for (const int64_t k : steps) {
    if (k >= 2 * kRestartStep) continue;
    ++received;
    if (distinct.empty() || distinct.back() != k) distinct.push_back(k);
  }
  ASSERT_EQ(distinct.size(), static_cast<std::size_t>(2 * kRestartStep));
  for (std::size_t i = 0; i < distinct.size(); ++i) {
    EXPECT_EQ(distinct[i], static_cast<int64_t>(i));
  }
  EXPECT_EQ(received - link.states_resent, distinct.size()) << "a step other than 0 re-sent";
  // The streams continue: no resync, gap or reordering at the vehicle or at the world.
  EXPECT_EQ(link.state_resyncs, 0u);
  EXPECT_EQ(link.state_gaps, 0u);
  EXPECT_EQ(link.state_out_of_order, 0u);
  EXPECT_EQ(link.rotor_speeds_gaps, 0u);
  EXPECT_EQ(link.rotor_speeds_out_of_order, 0u);
  EXPECT_EQ(status_c.world_restarts, 1u);
  ASSERT_EQ(status_c.link.size(), 1u);
  EXPECT_EQ(status_c.link[0].out_of_order, 0u);
  EXPECT_EQ(status_c.link[0].sequence_gaps, 0u);
  EXPECT_EQ(status_c.link[0].lockstep_timeouts, 0u);
  EXPECT_EQ(status_c.link[0].late, 0u);
  // Every answer counted once across the restart: steps 0..2k-1.
  EXPECT_EQ(status_c.link[0].commands, static_cast<uint64_t>(2 * kRestartStep));
}

TEST(WorldRestart, DurationOutsideZeroToThirtySecondsIsRefused) {
  for (const double d : {0.0, -1.0, 30.5}) {
    try {
      worldRestart(1.0, d).validate();
      ADD_FAILURE() << "duration " << d << " accepted";
    } catch (const ParameterError& e) {
      EXPECT_EQ(e.key(), "duration") << e.what();
    }
  }
  EXPECT_NO_THROW(worldRestart(1.0, 30.0).validate());
  sim::FaultConfig at_zero = worldRestart(0.0, 2.0);
  EXPECT_THROW(at_zero.validate(), ParameterError);
  sim::FaultConfig with_magnitude = worldRestart(1.0, 2.0);
  with_magnitude.magnitude = 1.0;
  EXPECT_THROW(with_magnitude.validate(), ParameterError);
  sim::FaultKind kind;
  ASSERT_TRUE(sim::faultKindFromString("world_restart", &kind));
  EXPECT_EQ(kind, sim::FaultKind::kWorldRestart);
}

TEST(WorldRestart, NeedsACheckpointFileAndLockstep) {
  sim::MujocoWorld world(config({worldRestart(1.0, 2.0)}));
  bridge::LcmWorldServer server(
      bridge::test::worldServerConfig(bridge::test::privateLcmUrl(), world));
  try {
    bridge::LockstepWorld runner(&world, &server, runConfig(""));
    ADD_FAILURE() << "a world_restart without a checkpoint file accepted";
  } catch (const ParameterError& e) {
    EXPECT_EQ(e.key(), "checkpoint_file");
  }
  bridge::LockstepConfig paced = runConfig(tempPath("unused"));
  paced.lockstep = false;
  paced.real_time_factor = 1.0;
  try {
    bridge::LockstepWorld runner(&world, &server, paced);
    ADD_FAILURE() << "a world_restart without lockstep accepted";
  } catch (const ParameterError& e) {
    EXPECT_EQ(e.key(), "lockstep");
  }
}

TEST(WorldRestart, MissingOrCorruptCheckpointIsRefusedAndTheWorldIsUnchanged) {
  const std::vector<sim::FaultConfig> faults = {worldRestart(0.05, 1.0)};
  const std::string file = tempPath("bad.checkpoint");
  const std::string url = bridge::test::privateLcmUrl();
  std::vector<std::uint8_t> good;
  {
    sim::MujocoWorld world(config(faults));
    bridge::LcmWorldServer server(bridge::test::worldServerConfig(url, world));
    HoverLinkVehicle vehicle(url, world.vehicleNames()[0]);
    bridge::LockstepWorld runner(&world, &server, runConfig(file));
    ASSERT_TRUE(runner.run([] { return true; }).stoppedForRestart());
    good = sim::readCheckpointFile(file);
  }
  sim::MujocoWorld world(config(faults));
  bridge::LcmWorldServer server(bridge::test::worldServerConfig(url, world));
  bridge::LockstepWorld runner(&world, &server, runConfig(file));
  const std::vector<std::uint8_t> fresh = world.checkpoint();
  const auto refused = [&](const std::string& what, const std::string& expected) {
    try {
      runner.restoreFrom(file);
      ADD_FAILURE() << what << ": accepted";
    } catch (const sim::CheckpointError& e) {
      EXPECT_NE(std::string(e.what()).find(expected), std::string::npos)
          << what << ": " << e.what();
    }
    EXPECT_EQ(world.step(), 0u) << what;
    EXPECT_EQ(world.checkpoint(), fresh) << what << ": the world changed";
  };
  std::remove(file.c_str());
  refused("missing file", file);
  std::vector<std::uint8_t> flipped = good;
  flipped[flipped.size() / 2] ^= 0x10;
  sim::writeCheckpointFile(file, flipped);
  refused("one bit flipped", file);
  std::vector<std::uint8_t> cut(good.begin(), good.begin() + good.size() / 2);
  sim::writeCheckpointFile(file, cut);
  refused("truncated", file);
  // The world's own checkpoint is not the link's (no runner or server state in it).
  world.saveCheckpoint(file);
  refused("a MujocoWorld checkpoint", "lockstep");
  // A checkpoint of another scene (another seed) is refused by the world's fingerprint.
  {
    sim::WorldConfig other = config(faults);
    other.seed = 8;
    sim::MujocoWorld world8(other);
    bridge::LcmWorldServer server8(bridge::test::worldServerConfig(url, world8));
    bridge::LockstepWorld runner8(&world8, &server8, runConfig(file));
    sim::writeCheckpointFile(file, good);
    EXPECT_THROW(runner8.restoreFrom(file), sim::CheckpointError);
    EXPECT_EQ(world8.step(), 0u);
  }
  std::remove(file.c_str());
}
