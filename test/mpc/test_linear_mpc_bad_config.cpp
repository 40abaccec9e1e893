// rostest: the LinearMpc nodelet, loaded by a real nodelet::Loader in this process, refuses a
// bad layered configuration at load: diagnostics ERROR "configuration refused" naming the key
// or file, and it advertises no command.
#include <diagnostic_msgs/DiagnosticArray.h>
#include <gtest/gtest.h>
#include <nodelet/loader.h>
#include <ros/ros.h>

#include <functional>
#include <mutex>
#include <string>

#include "../support/refusal_watch.h"

namespace {

const std::string kRoot(PFC_SOURCE_DIR);
const std::string kBase = kRoot + "/config/linear_mpc.yaml";

// Sets the private parameters with `setup` (under `name`), loads the nodelet, expects refusal.
void expectRefused(const std::string& case_name,
                   const std::function<void(const std::string&)>& setup,
                   const std::string& expected_in_error) {
  ros::NodeHandle nh;
  const std::string name = ros::names::resolve("mpc_" + case_name);
  ros::param::set(name + "/mav_name", "mpc_" + case_name);
  ros::param::set(name + "/vehicle_config", kRoot + "/config/firefly.yaml");
  setup(name);
  passive_force_control::test::RefusalWatch watch(nh, "linear mpc mpc_" + case_name);
  ros::AsyncSpinner spinner(1);
  spinner.start();
  nodelet::Loader manager(false);
  ASSERT_TRUE(manager.load(name, "passive_force_control/LinearMpc", nodelet::M_string(),
                           nodelet::V_string()));
  const passive_force_control::test::RefusalWatch::Report report = watch.waitForReport(10.0);
  ASSERT_TRUE(report.seen) << case_name;
  EXPECT_EQ(report.level, diagnostic_msgs::DiagnosticStatus::ERROR) << case_name;
  EXPECT_EQ(report.message, "configuration refused") << case_name;
  EXPECT_NE(report.error.find(expected_in_error), std::string::npos)
      << case_name << ": " << report.error;
  ros::master::V_TopicInfo topics;
  ASSERT_TRUE(ros::master::getTopics(topics));
  for (const auto& t : topics) {
    EXPECT_EQ(t.name.find("mpc_" + case_name + "/command"), std::string::npos) << t.name;
  }
  spinner.stop();
  manager.clear();
}

TEST(LinearMpcBadConfig, MissingOverlayFileIsRefusedNamingTheFile) {
  expectRefused(
      "missing_overlay",
      [](const std::string& n) {
        ros::param::set(n + "/config_files", kBase + " " + kRoot + "/config/no/such_overlay.yaml");
      },
      "no/such_overlay.yaml");
}

TEST(LinearMpcBadConfig, OverlayKeyNotInTheBaseIsRefusedNamingTheKey) {
  expectRefused(
      "typo_overlay",
      [](const std::string& n) {
        ros::param::set(n + "/config_files",
                        kBase + " " + kRoot + "/test/mpc/config/typo_overlay.yaml");
      },
      "horizon_stepz");
}

TEST(LinearMpcBadConfig, OverrideOfTheWrongTypeIsRefusedNamingTheKey) {
  expectRefused(
      "override_type",
      [](const std::string& n) {
        ros::param::set(n + "/config_files", kBase);
        XmlRpc::XmlRpcValue overrides, mpc;
        mpc["horizon_steps"] = std::string("many");
        overrides["linear_mpc"] = mpc;
        ros::param::set(n + "/overrides", overrides);
      },
      "linear_mpc.horizon_steps");
}

TEST(LinearMpcBadConfig, PrivateParameterOfTheWrongTypeIsRefusedNamingIt) {
  expectRefused(
      "private_type",
      [](const std::string& n) {
        ros::param::set(n + "/config_files", kBase);
        ros::param::set(n + "/odometry_timeout", std::string("fast"));
      },
      "odometry_timeout");
  expectRefused(
      "source_type",
      [](const std::string& n) {
        ros::param::set(n + "/config_files", kBase);
        ros::param::set(n + "/disturbance_source", 3);
      },
      "disturbance_source");
}

TEST(LinearMpcBadConfig, BadAdmittanceOverlayIsRefusedNamingTheKey) {
  expectRefused(
      "admittance_typo",
      [](const std::string& n) {
        ros::param::set(n + "/config_files", kBase);
        ros::param::set(n + "/admittance_config_files",
                        kRoot + "/config/admittance.yaml " + kRoot +
                            "/test/mpc/config/admittance_typo_overlay.yaml");
      },
      "virtual_mas");
}

}  // namespace

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "linear_mpc_bad_config");
  ros::NodeHandle nh;
  return RUN_ALL_TESTS();
}
