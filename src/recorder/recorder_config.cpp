#include "passive_force_control/recorder/recorder_config.h"

#include <algorithm>
#include <cctype>
#include <set>
#include <sstream>

#include "passive_force_control/model/parameter_error.h"

namespace passive_force_control::recorder {

namespace {

// ROS graph-name rules (roscpp's ros::names::validate, without its remapping): a letter, '/' or
// '~' first, then letters, digits, '_' and '/', no "//".
bool validTopicName(const std::string& name) {
  if (name.empty()) return false;
  const char c0 = name[0];
  if (!(std::isalpha(static_cast<unsigned char>(c0)) || c0 == '/' || c0 == '~')) return false;
  for (std::size_t i = 1; i < name.size(); ++i) {
    const unsigned char c = static_cast<unsigned char>(name[i]);
    if (!(std::isalnum(c) || c == '_' || c == '/')) return false;
    if (c == '/' && name[i - 1] == '/') return false;
  }
  return name.back() != '/' || name.size() == 1;
}

// "package/Message": exactly one '/', both parts non-empty identifiers.
bool validTypeName(const std::string& type) {
  const auto slash = type.find('/');
  if (slash == std::string::npos || slash == 0 || slash + 1 == type.size()) return false;
  if (type.find('/', slash + 1) != std::string::npos) return false;
  return std::all_of(type.begin(), type.end(), [](char ch) {
    const unsigned char c = static_cast<unsigned char>(ch);
    return std::isalnum(c) || c == '_' || c == '/';
  });
}

TopicSpec fromPair(const std::string& pair, const std::string& key) {
  const auto colon = pair.find(':');
  if (colon == std::string::npos || pair.find(':', colon + 1) != std::string::npos) {
    throw ParameterError(key, "entry '" + pair + "' is not TOPIC:PACKAGE/MESSAGE");
  }
  return {pair.substr(0, colon), pair.substr(colon + 1)};
}

std::vector<TopicSpec> fromString(const std::string& text, const std::string& key) {
  std::vector<TopicSpec> out;
  std::stringstream ss(text);
  for (std::string item; ss >> item;) out.push_back(fromPair(item, key));
  return out;
}

}  // namespace

std::vector<TopicSpec> parseTopicList(const YAML::Node& list, const std::string& key) {
  if (!list || list.IsNull()) throw ParameterError(key, "missing (a list of topics to record)");
  if (list.IsScalar()) return fromString(list.as<std::string>(), key);
  if (!list.IsSequence()) {
    throw ParameterError(key, "must be a list of {topic, type} or TOPIC:TYPE entries");
  }
  std::vector<TopicSpec> out;
  for (std::size_t i = 0; i < list.size(); ++i) {
    const YAML::Node item = list[i];
    const std::string item_key = key + "[" + std::to_string(i) + "]";
    if (item.IsScalar()) {
      out.push_back(fromPair(item.as<std::string>(), item_key));
    } else if (item.IsMap()) {
      for (const auto& kv : item) {
        const std::string k = kv.first.as<std::string>();
        if (k != "topic" && k != "type") {
          throw ParameterError(item_key + "." + k, "unknown key (an entry has topic and type)");
        }
        if (!kv.second.IsScalar()) throw ParameterError(item_key + "." + k, "must be text");
      }
      if (!item["topic"] || !item["type"]) {
        throw ParameterError(item_key, "needs both topic and type");
      }
      out.push_back({item["topic"].as<std::string>(), item["type"].as<std::string>()});
    } else {
      throw ParameterError(item_key, "must be {topic: NAME, type: PKG/MSG} or NAME:PKG/MSG");
    }
  }
  return out;
}

void validateTopics(const std::vector<TopicSpec>& topics,
                    const std::vector<std::string>& known_types, const std::string& key) {
  if (topics.empty()) throw ParameterError(key, "is empty: nothing to record");
  std::set<std::string> seen;
  for (std::size_t i = 0; i < topics.size(); ++i) {
    const TopicSpec& t = topics[i];
    const std::string item_key = key + "[" + std::to_string(i) + "]";
    if (!validTopicName(t.topic)) {
      throw ParameterError(item_key, "'" + t.topic + "' is not a valid ROS topic name");
    }
    if (!validTypeName(t.type)) {
      throw ParameterError(item_key, "'" + t.type + "' is not a PACKAGE/MESSAGE type name");
    }
    if (std::find(known_types.begin(), known_types.end(), t.type) == known_types.end()) {
      std::string supported;
      for (const auto& k : known_types) supported += (supported.empty() ? "" : ", ") + k;
      throw ParameterError(item_key, "type '" + t.type + "' of '" + t.topic +
                                         "' is not one the recorder knows (" + supported + ")");
    }
    if (!seen.insert(t.topic).second) {
      throw ParameterError(item_key, "topic '" + t.topic + "' is listed twice");
    }
  }
}

void validateBagFile(const std::string& path, const std::string& key) {
  if (path.empty()) throw ParameterError(key, "missing (the bag file to write)");
  if (path.size() < 5 || path.compare(path.size() - 4, 4, ".bag") != 0) {
    throw ParameterError(key, "'" + path + "' must end in .bag");
  }
}

RecorderConfig recorderConfigFrom(const ParameterReader& root) {
  const ParameterReader r = root.child("flight_recorder");
  RecorderConfig c;
  c.bag_file = r.text("bag_file", "");
  const int capacity = r.integer("queue_capacity", static_cast<int>(c.queue_capacity));
  if (capacity < 1 || capacity > 10000000) {
    throw ParameterError(r.fullKey("queue_capacity"), "must be in [1, 1e7] messages");
  }
  c.queue_capacity = static_cast<std::size_t>(capacity);
  c.subscriber_queue_size = r.integer("subscriber_queue_size", c.subscriber_queue_size);
  if (c.subscriber_queue_size < 1 || c.subscriber_queue_size > 1000000) {
    throw ParameterError(r.fullKey("subscriber_queue_size"), "must be in [1, 1e6] messages");
  }
  const int batch = r.integer("writer_batch", static_cast<int>(c.writer_batch));
  if (batch < 1 || batch > 100000) {
    throw ParameterError(r.fullKey("writer_batch"), "must be in [1, 1e5] messages");
  }
  c.writer_batch = static_cast<std::size_t>(batch);
  const int chunk = r.integer("chunk_threshold", static_cast<int>(c.chunk_threshold));
  if (chunk < 4096 || chunk > 100000000) {
    throw ParameterError(r.fullKey("chunk_threshold"), "must be in [4096, 1e8] bytes");
  }
  c.chunk_threshold = static_cast<std::uint32_t>(chunk);
  const std::string compression = r.text("compression", "none");
  if (compression == "none") {
    c.compression = Compression::kNone;
  } else if (compression == "lz4") {
    c.compression = Compression::kLz4;
  } else if (compression == "bz2") {
    c.compression = Compression::kBz2;
  } else {
    throw ParameterError(r.fullKey("compression"), "'" + compression + "': none, lz4 or bz2");
  }
  if (r.has("topics")) {
    const YAML::Node list = r.node()["topics"];
    // An empty list in the base file is allowed here: ~topics or an overlay must fill it.
    if (!(list.IsSequence() && list.size() == 0)) {
      c.topics = parseTopicList(list, r.fullKey("topics"));
    }
  }
  return c;
}

const char* toString(Compression c) {
  switch (c) {
    case Compression::kLz4:
      return "lz4";
    case Compression::kBz2:
      return "bz2";
    case Compression::kNone:
    default:
      return "none";
  }
}

}  // namespace passive_force_control::recorder
