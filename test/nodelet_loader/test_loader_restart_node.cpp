// rostest node of nodelet_loader_restart.test: the manager is stopped (SIGINT, then SIGKILL, then
// SIGINT) and respawned by roslaunch; every nodelet must be loaded into the new manager process.
#include <gtest/gtest.h>
#include <nodelet/NodeletList.h>
#include <ros/network.h>
#include <ros/ros.h>
#include <signal.h>
#include <xmlrpcpp/XmlRpcClient.h>

#include <algorithm>
#include <chrono>
#include <string>
#include <thread>
#include <vector>

namespace {

constexpr double kTimeout = 20.0;  // s of wall time for a respawn: manager, respawn_delay, load

/// The pid of the process registered as `node`, or -1 (not registered or not answering).
int nodePid(const std::string& node) {
  XmlRpc::XmlRpcValue args, result, payload;
  args[0] = ros::this_node::getName();
  args[1] = node;
  if (!ros::master::execute("lookupNode", args, result, payload, false)) return -1;
  std::string host;
  uint32_t port = 0;
  if (!ros::network::splitURI(static_cast<std::string>(payload), host, port)) return -1;
  XmlRpc::XmlRpcClient client(host.c_str(), static_cast<int>(port), "/");
  XmlRpc::XmlRpcValue pid_args, pid_result;
  pid_args[0] = ros::this_node::getName();
  if (!client.execute("getPid", pid_args, pid_result) || pid_result.size() != 3) return -1;
  return static_cast<int>(pid_result[2]);
}

int managerPid(const std::string& manager) {
  return nodePid(manager);
}

bool holdsAll(const std::string& manager, const std::vector<std::string>& nodelets,
              std::vector<std::string>* listed) {
  nodelet::NodeletList list;
  if (!ros::service::exists(manager + "/list", false) ||
      !ros::service::call(manager + "/list", list)) {
    return false;
  }
  *listed = list.response.nodelets;
  for (const auto& n : nodelets) {
    if (std::find(listed->begin(), listed->end(), n) == listed->end()) return false;
  }
  return true;
}

/// Waits until a manager process other than `not_pid` lists every nodelet; its pid, or -1.
int waitForAll(const std::string& manager, const std::vector<std::string>& nodelets, int not_pid,
               std::vector<std::string>* listed) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(kTimeout);
  while (std::chrono::steady_clock::now() < deadline) {
    const int pid = managerPid(manager);
    if (pid > 0 && pid != not_pid && holdsAll(manager, nodelets, listed) &&
        managerPid(manager) == pid) {
      return pid;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
  }
  return -1;
}

std::string joined(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& x : v) s += (s.empty() ? "" : " ") + x;
  return s;
}

TEST(NodeletLoader, EveryNodeletFollowsARestartedManager) {
  ros::NodeHandle pnh("~");
  std::string manager;
  std::vector<std::string> nodelets;
  ASSERT_TRUE(pnh.getParam("manager", manager));
  ASSERT_TRUE(pnh.getParam("nodelets", nodelets));
  ASSERT_FALSE(nodelets.empty());
  std::vector<std::string> listed;
  int pid = waitForAll(manager, nodelets, -1, &listed);
  ASSERT_GT(pid, 0) << "the first manager never held " << joined(nodelets) << "; listed "
                    << joined(listed);
  // A loader killed (SIGKILL) leaves its nodelet loaded (no bond); the respawned one must
  // unload it and load it again: its new process then stays up, and the manager holds it.
  const std::string victim = nodelets.front();
  const int loader_pid = nodePid(victim);
  ASSERT_GT(loader_pid, 0) << victim;
  ASSERT_EQ(::kill(loader_pid, SIGKILL), 0);
  int new_loader = -1;
  for (int i = 0; i < 100 && (new_loader <= 0 || new_loader == loader_pid); ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
    new_loader = nodePid(victim);
  }
  ASSERT_GT(new_loader, 0) << "no new loader for " << victim;
  ASSERT_NE(new_loader, loader_pid);
  std::this_thread::sleep_for(std::chrono::seconds(3));
  EXPECT_EQ(nodePid(victim), new_loader) << "the respawned loader did not stay up (load failed?)";
  listed.clear();
  EXPECT_TRUE(holdsAll(manager, nodelets, &listed)) << joined(listed);
  EXPECT_EQ(managerPid(manager), pid) << "the manager must not have restarted";

  for (const int sig : {SIGINT, SIGKILL, SIGINT}) {
    ASSERT_EQ(::kill(pid, sig), 0);
    listed.clear();
    const int new_pid = waitForAll(manager, nodelets, pid, &listed);
    ASSERT_GT(new_pid, 0) << "after signal " << sig << " to pid " << pid << " no new " << manager
                          << " held " << joined(nodelets) << " within " << kTimeout
                          << " s; last listed: " << joined(listed);
    ROS_INFO("after signal %d: manager pid %d -> %d holds %s", sig, pid, new_pid,
             joined(nodelets).c_str());
    pid = new_pid;
  }
}

}  // namespace

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_loader_restart");
  ros::NodeHandle nh;
  return RUN_ALL_TESTS();
}
