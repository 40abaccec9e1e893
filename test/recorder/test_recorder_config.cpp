// Recorder configuration: the topic list forms, and every bad input refused with the key named.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <functional>
#include <string>
#include <vector>

#include "passive_force_control/model/layered_config.h"
#include "passive_force_control/model/parameter_error.h"
#include "passive_force_control/recorder/recorder_config.h"

using namespace passive_force_control;
using namespace passive_force_control::recorder;

namespace {

const std::vector<std::string> kKnown = {"nav_msgs/Odometry", "geometry_msgs/WrenchStamped"};

std::string errorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const ParameterError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(RecorderConfig, ThreeFormsOfTheTopicList) {
  const auto maps = parseTopicList(YAML::Load("[{topic: odometry, type: nav_msgs/Odometry}]"), "t");
  const auto pairs = parseTopicList(YAML::Load("['odometry:nav_msgs/Odometry']"), "t");
  const auto text = parseTopicList(
      YAML::Load("'odometry:nav_msgs/Odometry  /a/b:geometry_msgs/WrenchStamped'"), "t");
  const TopicSpec odometry{"odometry", "nav_msgs/Odometry"};
  EXPECT_EQ(maps, std::vector<TopicSpec>{odometry});
  EXPECT_EQ(pairs, std::vector<TopicSpec>{odometry});
  ASSERT_EQ(text.size(), 2u);
  EXPECT_EQ(text[0], odometry);
  EXPECT_EQ(text[1], (TopicSpec{"/a/b", "geometry_msgs/WrenchStamped"}));
  EXPECT_NO_THROW(validateTopics(text, kKnown, "t"));
}

TEST(RecorderConfig, UnknownTypeIsRefusedNamingTheSupportedOnes) {
  const auto topics = parseTopicList(YAML::Load("['imu:sensor_msgs/Imu']"), "topics");
  const std::string e = errorOf([&] { validateTopics(topics, kKnown, "topics"); });
  EXPECT_NE(e.find("topics[0]"), std::string::npos) << e;
  EXPECT_NE(e.find("sensor_msgs/Imu"), std::string::npos) << e;
  EXPECT_NE(e.find("nav_msgs/Odometry"), std::string::npos) << e;
}

TEST(RecorderConfig, EmptyListIsRefused) {
  EXPECT_NE(errorOf([] { validateTopics({}, kKnown, "topics"); }).find("empty"), std::string::npos);
  EXPECT_TRUE(parseTopicList(YAML::Load("''"), "topics").empty());
  EXPECT_NE(errorOf([] { parseTopicList(YAML::Node(), "topics"); }).find("missing"),
            std::string::npos);
}

TEST(RecorderConfig, MalformedEntriesAreRefused) {
  EXPECT_NE(errorOf([] { parseTopicList(YAML::Load("['odometry']"), "t"); }).find("t[0]"),
            std::string::npos);
  EXPECT_NE(errorOf([] { parseTopicList(YAML::Load("[{topic: a}]"), "t"); }).find("both"),
            std::string::npos);
  EXPECT_NE(errorOf([] {
              parseTopicList(YAML::Load("[{topic: a, type: nav_msgs/Odometry, rate: 3}]"), "t");
            }).find("t[0].rate"),
            std::string::npos);
  EXPECT_NE(errorOf([] { parseTopicList(YAML::Load("{a: b}"), "t"); }), "");
  EXPECT_NE(errorOf([] { parseTopicList(YAML::Load("[[a, b]]"), "t"); }), "");
  const auto check = [](const std::string& topic, const std::string& type) {
    return errorOf([&] { validateTopics({{topic, type}}, kKnown, "t"); });
  };
  EXPECT_NE(check("bad topic", "nav_msgs/Odometry"), "");
  EXPECT_NE(check("1odom", "nav_msgs/Odometry"), "");
  EXPECT_NE(check("a//b", "nav_msgs/Odometry"), "");
  EXPECT_NE(check("odom", "Odometry"), "");
  EXPECT_NE(check("odom", "nav_msgs/Odometry/x"), "");
  EXPECT_EQ(check("~odom", "nav_msgs/Odometry"), "");
  const std::string twice = errorOf([] {
    validateTopics({{"a", "nav_msgs/Odometry"}, {"a", "geometry_msgs/WrenchStamped"}}, kKnown, "t");
  });
  EXPECT_NE(twice.find("twice"), std::string::npos) << twice;
}

TEST(RecorderConfig, BagFileMustBeGiven) {
  EXPECT_NE(errorOf([] { validateBagFile("", "b"); }).find("missing"), std::string::npos);
  EXPECT_NE(errorOf([] { validateBagFile("/tmp/x.txt", "b"); }).find(".bag"), std::string::npos);
  EXPECT_EQ(errorOf([] { validateBagFile("/tmp/x.bag", "b"); }), "");
}

TEST(RecorderConfig, ShippedBaseAndPresetsLoad) {
  const std::string root(PFC_SOURCE_DIR);
  const auto base = recorderConfigFrom(
      LayeredConfig::fromFiles({root + "/config/flight_recorder.yaml"}).reader());
  EXPECT_TRUE(base.topics.empty());
  EXPECT_EQ(base.queue_capacity, 65536u);
  for (const char* preset : {"vehicle", "world"}) {
    const auto c = recorderConfigFrom(
        LayeredConfig::fromFiles({root + "/config/flight_recorder.yaml",
                                  root + "/config/flight_recorder_" + preset + ".yaml"})
            .reader());
    EXPECT_FALSE(c.topics.empty()) << preset;
  }
}

TEST(RecorderConfig, ImpossibleSizesAndCompressionAreRefused) {
  const auto load = [](const std::string& yaml) {
    return errorOf([&] { recorderConfigFrom(ParameterReader(YAML::Load(yaml))); });
  };
  EXPECT_NE(load("{flight_recorder: {queue_capacity: 0}}").find("queue_capacity"),
            std::string::npos);
  EXPECT_NE(load("{flight_recorder: {subscriber_queue_size: -1}}").find("subscriber_queue_size"),
            std::string::npos);
  EXPECT_NE(load("{flight_recorder: {writer_batch: 0}}").find("writer_batch"), std::string::npos);
  EXPECT_NE(load("{flight_recorder: {compression: zip}}").find("compression"), std::string::npos);
  EXPECT_NE(load("{flight_recorder: {chunk_threshold: 100}}").find("chunk_threshold"),
            std::string::npos);
  EXPECT_NE(load("{flight_recorder: {chunk_threshold: 200000000}}").find("chunk_threshold"),
            std::string::npos);
  EXPECT_EQ(load("{flight_recorder: {compression: lz4, queue_capacity: 10}}"), "");
}
