// rostest: the ForceEstimator nodelet, loaded by a real nodelet::Loader in this process, refuses
// an impossible configuration at load: diagnostics ERROR naming the key, nothing advertised.

#include <diagnostic_msgs/DiagnosticArray.h>
#include <gtest/gtest.h>
#include <nodelet/loader.h>
#include <ros/ros.h>

#include <mutex>
#include <string>

#include "../support/refusal_watch.h"

namespace {

void expectRefused(const std::string& config, const std::string& vehicle,
                   const std::string& expected_in_error) {
  ros::NodeHandle nh;
  const std::string name = ros::names::resolve("refusing_estimator");
  ros::param::del(name);
  if (!config.empty()) ros::param::set(name + "/config_file", config);
  if (!vehicle.empty()) ros::param::set(name + "/vehicle_config", vehicle);
  passive_force_control::test::RefusalWatch watch(nh, "force estimator");
  ros::AsyncSpinner spinner(1);
  spinner.start();
  nodelet::Loader manager(false);
  ASSERT_TRUE(manager.load(name, "passive_force_control/ForceEstimator", nodelet::M_string(),
                           nodelet::V_string()));
  const passive_force_control::test::RefusalWatch::Report report = watch.waitForReport(5.0);
  ASSERT_TRUE(report.seen);
  EXPECT_EQ(report.level, diagnostic_msgs::DiagnosticStatus::ERROR);
  EXPECT_EQ(report.message, "configuration refused");
  EXPECT_NE(report.error.find(expected_in_error), std::string::npos) << report.error;
  // Nothing was advertised: a refused estimator publishes no wrench.
  ros::master::V_TopicInfo topics;
  ASSERT_TRUE(ros::master::getTopics(topics));
  for (const auto& t : topics) {
    EXPECT_EQ(t.name.find("external_wrench"), std::string::npos) << t.name;
  }
  spinner.stop();
  manager.clear();
}

TEST(ForceEstimatorBadConfig, NegativeVarianceIsRefusedWithTheKeyNamed) {
  const std::string root(PFC_SOURCE_DIR);
  expectRefused(root + "/test/estimation/config/impossible_force_estimator.yaml",
                root + "/config/firefly.yaml", "force_estimator.process_noise_density.force");
}

TEST(ForceEstimatorBadConfig, MissingConfigFileParameterIsRefused) {
  const std::string root(PFC_SOURCE_DIR);
  expectRefused("", root + "/config/firefly.yaml", "~config_file");
}

TEST(ForceEstimatorBadConfig, UnreadableVehicleConfigIsRefused) {
  const std::string root(PFC_SOURCE_DIR);
  expectRefused(root + "/config/force_estimator.yaml", root + "/does/not/exist.yaml",
                "does/not/exist.yaml");
}

}  // namespace

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "force_estimator_bad_config");
  ros::NodeHandle nh;
  return RUN_ALL_TESTS();
}
