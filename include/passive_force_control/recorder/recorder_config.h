#pragma once

// Configuration of the flight recorder (ROS-free so the nodelet and the tests validate the same
// way): which topics with which message types, the bag file, the queue sizes.
#include <yaml-cpp/yaml.h>
#include <cstdint>

#include <cstddef>
#include <string>
#include <vector>

#include "passive_force_control/model/parameter_reader.h"

namespace passive_force_control::recorder {

struct TopicSpec {
  std::string topic;  ///< as given (relative names resolve in the nodelet's namespace)
  std::string type;   ///< "package/Message"
  bool operator==(const TopicSpec& o) const { return topic == o.topic && type == o.type; }
};

enum class Compression { kNone, kLz4, kBz2 };

struct RecorderConfig {
  std::string bag_file;                ///< final path; written as <bag_file>.active until closed
  std::size_t queue_capacity = 65536;  ///< messages held between the callbacks and the writer
  int subscriber_queue_size = 1000;    ///< roscpp's per-subscription queue (messages)
  std::size_t writer_batch = 256;      ///< messages written per lock of the queue
  Compression compression = Compression::kNone;
  /// Bytes per rosbag chunk. A recorder that dies without closing leaves BAG.active, which a
  /// reindex recovers up to the last closed chunk: the open one (at most this much) is lost.
  std::uint32_t chunk_threshold = 65536;
  std::vector<TopicSpec> topics;
};

/// Reads `flight_recorder.*` (bag_file may be empty here: the nodelet's ~bag_file may set it).
/// Throws ParameterError naming the key.
RecorderConfig recorderConfigFrom(const ParameterReader& root);

/// A topic list as YAML: a sequence of {topic: NAME, type: PKG/MSG} mappings or of "NAME:PKG/MSG"
/// strings, or one string of whitespace-separated "NAME:PKG/MSG" (what a roslaunch arg carries).
/// `key` names the list in errors.
std::vector<TopicSpec> parseTopicList(const YAML::Node& list, const std::string& key);

/// Refuses an empty list, a malformed topic name or type, a topic listed twice, and a type not in
/// `known_types` (the message naming the supported types). Throws ParameterError naming `key`.
void validateTopics(const std::vector<TopicSpec>& topics,
                    const std::vector<std::string>& known_types, const std::string& key);

/// The bag path: non-empty, ends in ".bag". Throws ParameterError naming `key`.
void validateBagFile(const std::string& path, const std::string& key);

const char* toString(Compression c);

}  // namespace passive_force_control::recorder
