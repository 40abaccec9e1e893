// rostest node of test/world_restore_refusal.test: the MujocoWorld nodelet's ~restore_checkpoint
// (world_restart, docs/faults.md) with a file that is not there, truncated, garbled, the world's
// own checkpoint instead of the link's, and a value that is not a path. Each world refuses:
// ERROR diagnostic "configuration refused" naming the key and the problem, nothing advertised on
// ROS and nothing sent over LCM; the manager lives on. A good world, loaded last, does both.
#include <gtest/gtest.h>
#include <nodelet/NodeletList.h>
#include <nodelet/NodeletLoad.h>
#include <nodelet/NodeletUnload.h>
#include <ros/ros.h>
#include <unistd.h>
#include <lcm/lcm-cpp.hpp>

#include <atomic>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <functional>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "../support/refusal_watch.h"
#include "hover_world_setup.h"
#include "lcm_test_util.h"
#include "passive_force_control/sim/mujoco_world.h"
#include "passive_force_control/sim/world_checkpoint.h"

namespace sim = passive_force_control::sim;
using passive_force_control::test::RefusalWatch;

namespace {

const char* const kManager = "/restore_manager";
constexpr double kWait = 20.0;  // s wall; only bounds how long a failure takes

/// Counts the LCM packets on the worlds' URL, whatever their channel.
class LcmCounter {
 public:
  explicit LcmCounter(const std::string& url) : lcm_(url) {
    lcm_.subscribe(".*", &LcmCounter::onPacket, this);
    thread_ = std::thread([this] {
      while (running_) lcm_.handleTimeout(20);
    });
  }
  ~LcmCounter() {
    running_ = false;
    thread_.join();
  }
  bool good() { return lcm_.good(); }
  int packets() const { return packets_; }

 private:
  void onPacket(const lcm::ReceiveBuffer*, const std::string& channel) {
    // LCM's own multicast self-test, sent by every new receiving instance (the world's server
    // is made before the restore), is not the world's data.
    if (channel != "LCM_SELF_TEST") ++packets_;
  }
  lcm::LCM lcm_;
  std::atomic<bool> running_{true};
  std::atomic<int> packets_{0};
  std::thread thread_;
};

bool waitFor(const std::function<bool()>& done) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(kWait);
  while (std::chrono::steady_clock::now() < deadline) {
    if (done()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  return done();
}

bool clockAdvertised() {
  ros::master::V_TopicInfo topics;
  if (!ros::master::getTopics(topics)) return false;
  for (const auto& t : topics) {
    if (t.name == "/clock" || t.name.rfind("/ground_truth", 0) == 0) return true;
  }
  return false;
}

/// Loads a MujocoWorld `name` (lockstep, no shutdown on failure) with `restore` set by `set`.
bool loadWorld(const std::string& name, const std::string& url, const std::function<void()>& set) {
  ros::param::set(name + "/world_config",
                  std::string(PFC_SOURCE_DIR) + "/test/bridge/world_hover.yaml");
  ros::param::set(name + "/lcm_url", url);
  ros::param::set(name + "/shutdown_on_failure", false);
  set();
  nodelet::NodeletLoad load;
  load.request.name = name;
  load.request.type = "passive_force_control/MujocoWorld";
  return ros::service::call(std::string(kManager) + "/load_nodelet", load);
}

std::string tempPath(const std::string& name) {
  return ::testing::TempDir() + "pfc_restore_refusal_" + std::to_string(::getpid()) + "_" + name;
}

}  // namespace

TEST(WorldRestoreRefusal, BadCheckpointIsRefusedAndTheWorldDoesNotStart) {
  ros::NodeHandle nh;
  ASSERT_TRUE(ros::service::waitForService(std::string(kManager) + "/load_nodelet", 20000));
  // A real checkpoint of the scene (the world's own, not the link's: that too is refused).
  const std::vector<std::uint8_t> good = [] {
    sim::MujocoWorld world(passive_force_control::bridge::test::hoverWorldConfig());
    return world.checkpoint();
  }();
  ASSERT_GT(good.size(), 64u);
  const std::string truncated = tempPath("truncated"), garbled = tempPath("garbled");
  const std::string world_only = tempPath("world_only"), missing = tempPath("missing");
  sim::writeCheckpointFile(truncated, std::vector<std::uint8_t>(good.begin(), good.end() - 9));
  std::vector<std::uint8_t> flipped = good;
  flipped[flipped.size() / 2] ^= 0x40;
  sim::writeCheckpointFile(garbled, flipped);
  sim::writeCheckpointFile(world_only, good);
  std::remove(missing.c_str());

  const std::string url = passive_force_control::bridge::test::privateLcmUrl();
  LcmCounter lcm(url);
  ASSERT_TRUE(lcm.good());
  struct Case {
    std::string what;
    std::function<void(const std::string& name)> set;
    std::vector<std::string> reason;  // all in the refusal's `error`
  };
  const auto path = [](const std::string& file) {
    return [file](const std::string& name) { ros::param::set(name + "/restore_checkpoint", file); };
  };
  const std::vector<Case> cases = {
      {"missing", path(missing), {missing, "does not exist"}},
      {"truncated", path(truncated), {truncated, "truncated"}},
      {"garbled", path(garbled), {garbled, "checksum mismatch"}},
      {"the world's own checkpoint", path(world_only), {world_only, "lockstep"}},
      {"not a path",
       [](const std::string& name) { ros::param::set(name + "/restore_checkpoint", 3); },
       {"must be a file path"}},
  };
  for (std::size_t i = 0; i < cases.size(); ++i) {
    const Case& c = cases[i];
    const std::string name = "/bad_restore_" + std::to_string(i);
    RefusalWatch watch(nh, name.substr(1) + ":");
    ASSERT_TRUE(loadWorld(name, url, [&] { c.set(name); })) << c.what;
    const RefusalWatch::Report report = watch.waitForReport(kWait);
    ASSERT_TRUE(report.seen) << c.what << ": no diagnostics";
    EXPECT_EQ(report.level, diagnostic_msgs::DiagnosticStatus::ERROR) << c.what;
    EXPECT_EQ(report.message, "configuration refused") << c.what;
    EXPECT_NE(report.error.find(name + "/restore_checkpoint"), std::string::npos)
        << c.what << ": " << report.error;
    for (const std::string& needle : c.reason) {
      EXPECT_NE(report.error.find(needle), std::string::npos) << c.what << ": " << report.error;
    }
  }
  // Refused worlds published nothing: no /clock or ground truth advertised, no LCM packet.
  EXPECT_FALSE(clockAdvertised());
  std::this_thread::sleep_for(std::chrono::milliseconds(500));  // a packet would be here by now
  EXPECT_EQ(lcm.packets(), 0);
  // The manager lives on and still holds the refused nodelets (refused, not crashed).
  nodelet::NodeletList list;
  ASSERT_TRUE(ros::service::call(std::string(kManager) + "/list", list));
  EXPECT_EQ(list.response.nodelets.size(), cases.size());

  // The same world without ~restore_checkpoint starts: it advertises /clock and sends step 0.
  ASSERT_TRUE(loadWorld("/fresh_world", url, [] {}));
  EXPECT_TRUE(waitFor(clockAdvertised)) << "a fresh world advertises /clock";
  EXPECT_TRUE(waitFor([&] { return lcm.packets() > 0; })) << "a fresh world sends step 0";
  nodelet::NodeletUnload unload;
  unload.request.name = "/fresh_world";
  EXPECT_TRUE(ros::service::call(std::string(kManager) + "/unload_nodelet", unload));
  for (const std::string& f : {truncated, garbled, world_only}) std::remove(f.c_str());
}

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_world_restore_refusal");
  ros::NodeHandle nh;
  ros::AsyncSpinner spinner(1);
  spinner.start();
  const int result = RUN_ALL_TESTS();
  spinner.stop();
  return result;
}
