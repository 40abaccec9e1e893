// rostest node of test/world_bridge_bad_input.test: the test plays the world for the
// HardwareBridge "alpha" and the vehicle for a MujocoWorld, and feeds them bad input.
#include <diagnostic_msgs/DiagnosticArray.h>
#include <gtest/gtest.h>
#include <nav_msgs/Odometry.h>
#include <nodelet/NodeletList.h>
#include <nodelet/NodeletLoad.h>
#include <nodelet/NodeletUnload.h>
#include <ros/ros.h>
#include <rosgraph_msgs/Log.h>

#include <atomic>
#include <cmath>
#include <functional>
#include <limits>
#include <map>
#include <mutex>
#include <string>
#include <vector>

#include "../support/refusal_watch.h"
#include "passive_force_control/AttitudeThrust.h"
#include "passive_force_control/bridge/lcm_vehicle_link.h"
#include "passive_force_control/bridge/lcm_world_server.h"
#include "passive_force_control/model/firefly_parameters.h"

namespace pfc = passive_force_control;
namespace bridge = passive_force_control::bridge;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

/// Waits (wall time, bounded) until `done`; the bound only limits how long a failure takes.
bool waitFor(const std::function<bool()>& done, double limit_s = 10.0) {
  const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(limit_s);
  while (ros::ok() && ros::WallTime::now() < deadline) {
    if (done()) return true;
    ros::WallDuration(0.01).sleep();
  }
  return done();
}

/// The ROS side of the bridge under test: odometry, diagnostics and /rosout.
class RosSide {
 public:
  explicit RosSide(ros::NodeHandle& nh) {
    odom_sub_ = nh.subscribe("/alpha/odometry", 100, &RosSide::onOdometry, this);
    diag_sub_ = nh.subscribe("/diagnostics", 100, &RosSide::onDiagnostics, this);
    log_sub_ = nh.subscribe("/rosout", 1000, &RosSide::onLog, this);
    command_pub_ = nh.advertise<pfc::AttitudeThrust>("/alpha/command/attitude_thrust", 10);
  }
  void onOdometry(const nav_msgs::Odometry::ConstPtr& m) {
    std::lock_guard<std::mutex> lock(mutex);
    odometry.push_back(*m);
  }
  void onDiagnostics(const diagnostic_msgs::DiagnosticArray::ConstPtr& m) {
    std::lock_guard<std::mutex> lock(mutex);
    for (const auto& s : m->status) {
      if (s.name.find("LCM hardware link alpha") == std::string::npos) continue;
      bridge_level = s.level;
      bridge_message = s.message;
      for (const auto& kv : s.values) bridge_values[kv.key] = kv.value;
      ++bridge_reports;
    }
  }
  void onLog(const rosgraph_msgs::Log::ConstPtr& m) {
    std::lock_guard<std::mutex> lock(mutex);
    logs.push_back(m->msg);  // every level: the world reports its settings at INFO
    log_levels.push_back(m->level);
  }
  std::size_t odometryCount() {
    std::lock_guard<std::mutex> lock(mutex);
    return odometry.size();
  }
  long value(const std::string& key) {
    std::lock_guard<std::mutex> lock(mutex);
    auto it = bridge_values.find(key);
    return it == bridge_values.end() ? -1 : std::stol(it->second);
  }
  /// The level (rosgraph_msgs::Log) of every logged line that contains `needle`.
  std::vector<int> levelsOf(const std::string& needle) {
    std::lock_guard<std::mutex> lock(mutex);
    std::vector<int> levels;
    for (std::size_t i = 0; i < logs.size(); ++i) {
      if (logs[i].find(needle) != std::string::npos) levels.push_back(log_levels[i]);
    }
    return levels;
  }
  bool logged(const std::string& needle) {
    std::lock_guard<std::mutex> lock(mutex);
    for (const auto& l : logs) {
      if (l.find(needle) != std::string::npos) return true;
    }
    return false;
  }
  void sendCommand(double roll, double thrust, const ros::Time& stamp) {
    pfc::AttitudeThrustPtr c(new pfc::AttitudeThrust);
    c->header.stamp = stamp;
    c->roll = roll;
    c->thrust = thrust;
    command_pub_.publish(pfc::AttitudeThrustConstPtr(c));
  }

  std::mutex mutex;
  std::vector<nav_msgs::Odometry> odometry;
  int bridge_level = -1;
  std::string bridge_message;
  std::map<std::string, std::string> bridge_values;
  int bridge_reports = 0;
  std::vector<std::string> logs;
  std::vector<int> log_levels;  // of each line in logs
  ros::Subscriber odom_sub_, diag_sub_, log_sub_;
  ros::Publisher command_pub_;
};

pfc_lcm::vehicle_state_t state(int64_t step) {
  pfc_lcm::vehicle_state_t s{};
  s.step = step;
  s.stamp = 100.0 + 0.01 * step;
  s.sent_time = s.stamp;
  s.position[2] = 1.0;
  // yaw +90 deg: body x = world y.
  s.orientation[0] = std::sqrt(0.5);
  s.orientation[3] = std::sqrt(0.5);
  s.velocity[0] = 1.0;  // world x = body -y
  s.angular_velocity[2] = 0.2;
  return s;
}

class BridgeBadInput : public ::testing::Test {
 protected:
  void SetUp() override {
    ros::NodeHandle pnh("~");
    url_a_ = pnh.param<std::string>("url_a", "");
    ASSERT_FALSE(url_a_.empty());
    bridge::WorldServerConfig wc;
    wc.url = url_a_;
    wc.vehicles = {"alpha"};
    wc.limits = bridge::CommandLimits::forVehicle(pfc::model::FireflyParameters(), 0.6, 3.0);
    world_ = std::make_unique<bridge::LcmWorldServer>(wc);
    raw_ = std::make_unique<lcm::LCM>(url_a_);
    ASSERT_TRUE(raw_->good());
  }
  std::string url_a_;
  std::unique_ptr<bridge::LcmWorldServer> world_;
  std::unique_ptr<lcm::LCM> raw_;
};

}  // namespace

std::unique_ptr<RosSide> g_ros;

TEST_F(BridgeBadInput, BodyTwistBadPacketsCommandsAndStaleStream) {
  RosSide& ros_side = *g_ros;
  ASSERT_TRUE(waitFor([&] {
    return ros_side.odom_sub_.getNumPublishers() > 0 &&
           ros_side.command_pub_.getNumSubscribers() > 0;
  }));
  // 1. A good state -> odometry with the twist in the body frame.
  world_->openStep(0);
  world_->publishState(0, state(0));
  ASSERT_TRUE(waitFor([&] { return ros_side.odometryCount() == 1; }));
  {
    std::lock_guard<std::mutex> lock(ros_side.mutex);
    const nav_msgs::Odometry& o = ros_side.odometry[0];
    EXPECT_EQ(o.header.frame_id, "world");
    EXPECT_EQ(o.child_frame_id, "alpha/base_link");
    EXPECT_NEAR(o.header.stamp.toSec(), 100.0, 1e-9);
    EXPECT_NEAR(o.twist.twist.linear.x, 0.0, 1e-9);
    EXPECT_NEAR(o.twist.twist.linear.y, -1.0, 1e-9);
    EXPECT_NEAR(o.twist.twist.angular.z, 0.2, 1e-12);
    EXPECT_NEAR(o.pose.pose.orientation.z, std::sqrt(0.5), 1e-12);
  }

  // 2. Bad packets: truncated, garbage, NaN, non-unit quaternion -> no odometry, counted.
  auto good = state(1);
  good.seq = 1;
  std::vector<uint8_t> buf(good.getEncodedSize());
  good.encode(buf.data(), 0, static_cast<int>(buf.size()));
  raw_->publish("alpha/state", buf.data(), static_cast<unsigned>(buf.size() - 3));
  const uint8_t garbage[] = {0xde, 0xad, 0xbe, 0xef};
  raw_->publish("alpha/state", garbage, sizeof(garbage));
  auto nan_state = state(1);
  nan_state.seq = 1;
  nan_state.position[0] = kNaN;
  raw_->publish("alpha/state", &nan_state);
  auto bad_q = state(1);
  bad_q.seq = 2;
  bad_q.orientation[0] = 2.0;
  raw_->publish("alpha/state", &bad_q);
  ASSERT_TRUE(waitFor([&] {
    return ros_side.value("state_malformed") >= 2 && ros_side.value("state_invalid") >= 2;
  })) << "state_malformed "
      << ros_side.value("state_malformed") << " state_invalid " << ros_side.value("state_invalid");
  EXPECT_EQ(ros_side.odometryCount(), 1u);

  // 3. Commands: out of range -> clamped, NaN -> answered as "no command"; both on step 0.
  ros_side.sendCommand(2.0, 15.0, ros::Time(100.0));
  ASSERT_TRUE(waitFor([&] {
    world_->pollCommands(0.01);
    return world_->answered(0);
  }));
  const auto clamped = world_->takeCommand(0);
  ASSERT_TRUE(clamped);
  EXPECT_EQ(clamped->step, 0);
  EXPECT_DOUBLE_EQ(clamped->values.roll, 0.6);
  world_->openStep(1);
  world_->publishState(0, [] {
    auto s = state(1);
    return s;
  }());
  ASSERT_TRUE(waitFor([&] { return ros_side.odometryCount() == 2; }));
  ros_side.sendCommand(kNaN, 15.0, ros::Time(100.01));
  ASSERT_TRUE(waitFor([&] {
    world_->pollCommands(0.01);
    return world_->answered(0);
  }));
  EXPECT_FALSE(world_->takeCommand(0));
  EXPECT_EQ(world_->counters(0).rejected, 1u);
  ASSERT_TRUE(waitFor([&] {
    return ros_side.value("commands_clamped") == 1 && ros_side.value("commands_rejected") == 1;
  }));

  // 4. Stale stream: no state for > 50 ms of wall time -> diagnostics ERROR, counted.
  ASSERT_TRUE(waitFor([&] {
    std::lock_guard<std::mutex> lock(ros_side.mutex);
    return ros_side.bridge_message == "state stream stale";
  })) << "last diagnostics: "
      << ros_side.bridge_message;
  EXPECT_GE(ros_side.value("stale_events"), 1);
  EXPECT_TRUE(ros_side.logged("state stream stale"));
  // ... and it recovers when states come back at 100 Hz.
  int64_t step = 2;
  ASSERT_TRUE(waitFor([&] {
    world_->openStep(step);
    world_->publishState(0, state(step));
    ++step;
    std::lock_guard<std::mutex> lock(ros_side.mutex);
    return ros_side.bridge_reports > 0 && ros_side.bridge_message != "state stream stale";
  })) << "last diagnostics: "
      << ros_side.bridge_message;
  EXPECT_GT(ros_side.odometryCount(), 3u);
}

// world_restart's planned stop (STOPPED_FOR_RESTART) and the paused stream after it are WARNs
// (log and diagnostics); any other stop of the world stays an ERROR.
TEST_F(BridgeBadInput, PlannedRestartAndShutdownAreWarningsAnUnplannedStopAnError) {
  RosSide& ros_side = *g_ros;
  ASSERT_TRUE(waitFor([&] { return ros_side.odom_sub_.getNumPublishers() > 0; }));
  int64_t step = 1000;  // this server's stream is new to the bridge: it resyncs to it
  const auto stream_until = [&](const std::string& message) {
    return waitFor([&] {
      world_->openStep(step);
      world_->publishState(0, state(step));
      ++step;
      std::lock_guard<std::mutex> lock(ros_side.mutex);
      return ros_side.bridge_message == message;
    });
  };
  const auto status = [&](int8_t state, const std::string& detail) {
    pfc_lcm::world_status_t w{};
    w.step = step - 1;
    w.lockstep = true;
    w.state = state;
    w.detail = detail;
    world_->publishWorldStatus(w);
  };
  const auto diagnosed = [&](int level, const std::string& message) {
    return waitFor([&] {
      std::lock_guard<std::mutex> lock(ros_side.mutex);
      return ros_side.bridge_level == level && ros_side.bridge_message == message;
    });
  };
  using Diag = diagnostic_msgs::DiagnosticStatus;
  using Log = rosgraph_msgs::Log;
  status(pfc_lcm::world_status_t::RUNNING, "");
  ASSERT_TRUE(stream_until("streaming")) << ros_side.bridge_message;

  // An announced stop: no more states; the status, the stale stream after it (50 ms, then
  // past stale_wall_timeout and the next 1 Hz report) and their log lines are all WARNs.
  const auto expect_announced_stop = [&](int8_t state, const std::string& detail,
                                         const std::string& summary,
                                         const std::string& stale_line) {
    const long stale_before = ros_side.value("stale_events");
    status(state, detail);
    EXPECT_TRUE(diagnosed(Diag::WARN, summary))
        << ros_side.bridge_level << " " << ros_side.bridge_message;
    EXPECT_EQ(ros_side.value("world_state"), state);
    ASSERT_TRUE(waitFor([&] { return ros_side.value("stale_events") > stale_before; }));
    ros::WallDuration(1.2).sleep();
    EXPECT_TRUE(diagnosed(Diag::WARN, summary))
        << ros_side.bridge_level << " " << ros_side.bridge_message;
    EXPECT_TRUE(waitFor([&] { return !ros_side.levelsOf(detail).empty(); }));
    EXPECT_EQ(ros_side.levelsOf(detail), std::vector<int>{Log::WARN});
    EXPECT_TRUE(waitFor([&] { return !ros_side.levelsOf(stale_line).empty(); }));
    for (const int level : ros_side.levelsOf(stale_line)) EXPECT_EQ(level, Log::WARN);
  };

  // The planned stop (the world is down for the restart).
  expect_announced_stop(pfc_lcm::world_status_t::STOPPED_FOR_RESTART,
                        "world_restart at step 1234: checkpoint written to planned.checkpoint",
                        "the world stopped for a planned restart",
                        "state stream paused for the world's planned restart");

  // The restored world runs again.
  status(pfc_lcm::world_status_t::RUNNING, "");
  ASSERT_TRUE(stream_until("streaming")) << ros_side.bridge_message;

  // An unplanned stop: the world is lost, an ERROR (summary, value and log line).
  status(pfc_lcm::world_status_t::STOPPED_ERROR, "world error: unplanned in the test");
  EXPECT_TRUE(waitFor([&] {
    std::lock_guard<std::mutex> lock(ros_side.mutex);
    return ros_side.bridge_level == Diag::ERROR;
  })) << ros_side.bridge_level
      << " " << ros_side.bridge_message;
  EXPECT_EQ(ros_side.value("world_state"), 2);
  EXPECT_TRUE(waitFor([&] { return !ros_side.levelsOf("unplanned in the test").empty(); }));
  EXPECT_EQ(ros_side.levelsOf("unplanned in the test"), std::vector<int>{Log::ERROR});
  // An unknown state (untrusted packet) is a loss too.
  status(pfc_lcm::world_status_t::RUNNING, "");
  ASSERT_TRUE(stream_until("streaming")) << ros_side.bridge_message;
  status(42, "a state this build does not know");
  EXPECT_TRUE(stream_until("the world stopped")) << ros_side.bridge_message;  // not stale
  EXPECT_EQ(ros_side.bridge_level, Diag::ERROR);

  // An announced shutdown (a scenario's end).
  status(pfc_lcm::world_status_t::RUNNING, "");
  ASSERT_TRUE(stream_until("streaming")) << ros_side.bridge_message;
  expect_announced_stop(pfc_lcm::world_status_t::STOPPED_SHUTDOWN, "shut down in the test",
                        "the world shut down", "state stream ended: the world shut down");
}

/// The test is firefly1 of the MujocoWorld "silent_world": it answers steps 0-9 with hover,
/// steps 10-19 with NaN commands (answered as "no command": the autopilot must fail safe and
/// say so), then goes silent.
class SilentVehicle : public bridge::VehicleLinkListener {
 public:
  void onState(const pfc_lcm::vehicle_state_t& s) override { last_step = s.step; }
  void onRotorSpeeds(const pfc_lcm::rotor_speeds_t&) override {}
  void onWorldStatus(const pfc_lcm::world_status_t& s) override {
    if (s.state != pfc_lcm::world_status_t::RUNNING) {
      stopped_state = s.state;
      stopped_detail = s.detail;
      stopped_step = s.step;
    }
  }
  void onLinkProblem(bridge::LinkProblem, const std::string&) override {}
  int64_t last_step = -1;
  int stopped_state = -1;
  std::string stopped_detail;
  int64_t stopped_step = -1;
};

// ~publish_clock publishes sim time: on a master without /use_sim_time it is a misconfiguration.
TEST(BridgeClockBadInput, PublishClockWithoutSimTimeIsRefused) {
  ros::NodeHandle nh;
  passive_force_control::test::RefusalWatch watch(nh, "LCM hardware link clockless");
  const auto report = watch.waitForReport(30.0);
  ASSERT_TRUE(report.seen) << "no diagnostics from the clockless bridge";
  EXPECT_EQ(report.level, diagnostic_msgs::DiagnosticStatus::ERROR);
  EXPECT_NE(report.error.find("publish_clock"), std::string::npos) << report.error;
  EXPECT_NE(report.error.find("/use_sim_time"), std::string::npos) << report.error;
  // Refused: nothing advertised (the /clock here is the silent world's).
  ros::master::V_TopicInfo topics;
  ASSERT_TRUE(ros::master::getTopics(topics));
  for (const auto& t : topics) {
    EXPECT_NE(t.name, "/clockless/odometry");
  }
}

TEST(WorldBadInput, LockstepTimeoutStopsTheWorldLoudly) {
  ros::NodeHandle pnh("~");
  SilentVehicle listener;
  bridge::VehicleLinkConfig vc;
  vc.url = pnh.param<std::string>("url_b", "");
  vc.vehicle = "firefly1";
  vc.limits = bridge::CommandLimits::forVehicle(pfc::model::FireflyParameters(), 0.6, 3.0);
  bridge::LcmVehicleLink link(vc, &listener);
  const double hover = pfc::model::FireflyParameters().totalMass() * 9.81;
  int64_t answered = -1;
  const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(60.0);
  while (listener.stopped_state < 0 && ros::WallTime::now() < deadline) {
    link.handle(0.01);
    if (link.hasState() && link.latestStep() > answered && link.latestStep() < 20) {
      answered = link.latestStep();
      const double thrust = answered < 10 ? hover : kNaN;
      link.sendCommand({0.0, 0.0, 0.0, thrust}, link.latestStateStamp());
    }
  }
  EXPECT_EQ(answered, 19);
  const int timeout_state = pfc_lcm::world_status_t::STOPPED_LOCKSTEP_TIMEOUT;
  ASSERT_EQ(listener.stopped_state, timeout_state) << listener.stopped_detail;
  EXPECT_EQ(listener.stopped_step, 20);
  EXPECT_NE(listener.stopped_detail.find("firefly1"), std::string::npos) << listener.stopped_detail;
  EXPECT_TRUE(waitFor([] { return g_ros->logged("MujocoWorld STOPPED"); }));
  EXPECT_TRUE(waitFor([] { return g_ros->logged("firefly1 autopilot in failsafe_hold"); }))
      << "10 steps (100 ms) without a usable command: the failsafe must engage and be reported";
  EXPECT_EQ(link.counters().commands_rejected, 10u);
}

TEST(WorldBadInput, SceneThatDoesNotParseIsAClearError) {
  // Loaded now (not by the launch file) so that this node hears its log line on /rosout.
  ros::NodeHandle nh;
  ros::NodeHandle pnh("~");
  ros::param::set("/broken_world/world_config",
                  std::string(PFC_SOURCE_DIR) + "/test/bridge/world_bad_scene.yaml");
  ros::param::set("/broken_world/lcm_url", pnh.param<std::string>("url_b", ""));
  ros::param::set("/broken_world/shutdown_on_failure", false);
  ASSERT_TRUE(ros::service::waitForService("/broken_world_manager/load_nodelet", 20000));
  nodelet::NodeletLoad load;
  load.request.name = "/broken_world";
  load.request.type = "passive_force_control/MujocoWorld";
  EXPECT_TRUE(ros::service::call("/broken_world_manager/load_nodelet", load));
  EXPECT_TRUE(waitFor(
      [] { return g_ros->logged("MujocoWorld:") && g_ros->logged("the world does not start"); }));
  bool names_file = false;
  {
    std::lock_guard<std::mutex> lock(g_ros->mutex);
    for (const auto& l : g_ros->logs) {
      names_file |= l.find("the world does not start") != std::string::npos &&
                    l.find("bad_scene.xml") != std::string::npos;
    }
  }
  EXPECT_TRUE(names_file) << "the error names the scene file";
  // The manager that loaded it is still alive (no crash) and answers.
  ros::WallDuration(0.5).sleep();
  nodelet::NodeletList list;
  EXPECT_TRUE(ros::service::call("/broken_world_manager/list", list));
}

/// Loads a MujocoWorld named `name` into broken_world_manager with `world_config` and extra
/// private parameters (already set by the caller); true when the manager accepted the load.
bool loadWorld(const std::string& name, const std::string& world_config) {
  ros::NodeHandle pnh("~");
  ros::param::set(name + "/world_config", world_config);
  ros::param::set(name + "/lcm_url", pnh.param<std::string>("url_b", ""));
  ros::param::set(name + "/shutdown_on_failure", false);
  if (!ros::service::waitForService("/broken_world_manager/load_nodelet", 20000)) {
    return false;
  }
  nodelet::NodeletLoad load;
  load.request.name = name;
  load.request.type = "passive_force_control/MujocoWorld";
  return ros::service::call("/broken_world_manager/load_nodelet", load);
}

/// A logged line that contains every needle.
bool loggedAll(const std::vector<std::string>& needles) {
  std::lock_guard<std::mutex> lock(g_ros->mutex);
  for (const auto& l : g_ros->logs) {
    bool all = true;
    for (const std::string& n : needles) all &= l.find(n) != std::string::npos;
    if (all) return true;
  }
  return false;
}

TEST(WorldBadInput, MismatchFractionOutsideRangeIsRefusedNamingTheKey) {
  const std::string scene = std::string(PFC_SOURCE_DIR) + "/test/bridge/world_hover.yaml";
  // One bad value per launch-time override; each world refuses and names its key.
  const std::vector<std::pair<std::string, double>> bad = {
      {"mismatch_mass", 0.5}, {"mismatch_inertia", -0.7}, {"mismatch_thrust_constant", 2.0},
      {"mismatch", -0.5},     {"wire_length", -1.0},      {"payload_mass", 0.3}};
  for (std::size_t i = 0; i < bad.size(); ++i) {
    const std::string name = "/bad_override_world_" + std::to_string(i);
    ros::param::set(name + "/" + bad[i].first, bad[i].second);
    EXPECT_TRUE(loadWorld(name, scene)) << bad[i].first;
    const std::string key = name + "/" + bad[i].first;
    EXPECT_TRUE(waitFor([&] {
      return loggedAll({"the world does not start", key});
    })) << "no refusal naming "
        << key;
  }
  EXPECT_TRUE(loggedAll({"bad_override_world_0/mismatch_mass", "(-0.5, 0.5)"}));
  EXPECT_TRUE(loggedAll({"bad_override_world_5/payload_mass", "no payload"}));
  // A fraction inside the range is taken (the world starts and reports it).
  ros::param::set("/good_override_world/mismatch_mass", 0.1);
  ros::param::set("/good_override_world/mismatch", 0.2);
  ros::param::set("/good_override_world/estimator", std::string("vi"));
  EXPECT_TRUE(loadWorld("/good_override_world",
                        std::string(PFC_SOURCE_DIR) + "/config/scenes/mpc_hover.yaml"));
  // The switch to vi keeps the scene's realistic preset; mismatch then mismatch_mass apply.
  EXPECT_TRUE(waitFor([] {
    return loggedAll({"estimator vi (realistic)",
                      "mismatch mass +0.100 inertia +0.200 "
                      "thrust_constant -0.200"});
  })) << "the overrides and the preset kept on a type switch are reported at load";
  nodelet::NodeletUnload unload;
  unload.request.name = "/good_override_world";
  EXPECT_TRUE(ros::service::call("/broken_world_manager/unload_nodelet", unload));
}

TEST(WorldBadInput, BadFaultOverrideIsRefusedNamingTheKey) {
  const std::string scene = std::string(PFC_SOURCE_DIR) + "/test/bridge/world_hover.yaml";
  struct Case {
    std::vector<std::pair<std::string, std::string>> text;
    std::vector<std::pair<std::string, double>> numbers;
    std::string key;
  };
  const std::vector<Case> cases = {
      {{{"fault", "meteor"}}, {}, "fault"},
      {{{"fault", "gust"}}, {{"fault_start", -1.0}, {"fault_magnitude", 3.0}}, "fault_start"},
      {{{"fault", "gust"}}, {{"fault_duration", -1.0}}, "fault_duration"},
      {{{"fault", "gust"}}, {{"fault_magnitude", 80.0}}, "fault_magnitude"},
      {{{"fault", "rotor_efficiency"}}, {{"fault_magnitude", 1.5}}, "fault_magnitude"},
      {{}, {{"fault_start", 1.0}}, "fault_start"},
      {{{"fault", "gust"}, {"fault_target", "firefly9"}},
       {{"fault_magnitude", 3.0}},
       "faults[0].target"},
      {{{"fault", "lcm_loss"}}, {{"fault_magnitude", 1.5}}, "fault_magnitude"},
      {{{"fault", "lcm_loss"}}, {{"fault_magnitude", -0.1}}, "fault_magnitude"},
      {{{"fault", "lcm_delay"}}, {{"fault_magnitude", -0.2}}, "fault_magnitude"},
      {{{"fault", "wind"}}, {{"fault_magnitude", 20.0}}, "fault_magnitude"},
      {{{"fault", "wind"}}, {{"fault_magnitude", -2.0}}, "fault_magnitude"},
      {{{"fault", "wire_snag"}}, {{"fault_start", 1.0}}, "fault_duration"},
      {{{"fault", "stack_restart"}}, {{"fault_start", 1.0}}, "fault_duration"},
      {{{"fault", "stack_restart"}}, {{"fault_duration", 45.0}}, "fault_duration"},
  };
  for (std::size_t i = 0; i < cases.size(); ++i) {
    const std::string name = "/bad_fault_world_" + std::to_string(i);
    for (const auto& [k, v] : cases[i].text) ros::param::set(name + "/" + k, v);
    for (const auto& [k, v] : cases[i].numbers) ros::param::set(name + "/" + k, v);
    EXPECT_TRUE(loadWorld(name, scene)) << cases[i].key;
    const std::string key =
        cases[i].key.rfind("faults", 0) == 0 ? cases[i].key : name + "/" + cases[i].key;
    EXPECT_TRUE(waitFor([&] {
      return loggedAll({"the world does not start", key});
    })) << "no refusal naming "
        << key << " (case " << i << ")";
  }
}

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_world_bridge_bad_input");
  ros::NodeHandle nh;
  g_ros = std::make_unique<RosSide>(nh);
  ros::AsyncSpinner spinner(2);
  spinner.start();
  const int result = RUN_ALL_TESTS();
  spinner.stop();
  g_ros.reset();
  return result;
}
