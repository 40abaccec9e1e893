#include "passive_force_control/recorder/bag_recorder.h"

#include <diagnostic_msgs/DiagnosticArray.h>
#include <geometry_msgs/PoseStamped.h>
#include <geometry_msgs/TwistStamped.h>
#include <geometry_msgs/WrenchStamped.h>
#include <nav_msgs/Odometry.h>
#include <nav_msgs/Path.h>
#include <rosbag/exceptions.h>
#include <rosgraph_msgs/Clock.h>
#include <sensor_msgs/Imu.h>
#include <sensor_msgs/TimeReference.h>
#include <std_msgs/Float64MultiArray.h>
#include <trajectory_msgs/MultiDOFJointTrajectory.h>
#include <visualization_msgs/Marker.h>
#include <visualization_msgs/MarkerArray.h>

#include <algorithm>
#include <boost/function.hpp>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <map>
#include <type_traits>

#include "passive_force_control/AdmittanceCoupling.h"
#include "passive_force_control/AdmittanceStatus.h"
#include "passive_force_control/AttitudeThrust.h"
#include "passive_force_control/ForceEstimatorStatus.h"
#include "passive_force_control/RotorSpeeds.h"
#include "passive_force_control/WrenchCovarianceStamped.h"
#include "passive_force_control/model/parameter_error.h"

namespace passive_force_control::recorder {

namespace {

// The stamp a message is filed under: its header stamp; rosgraph_msgs/Clock its clock; other
// headerless types have none (ros::Time() = "use the receive time").
template <class M>
ros::Time stampOf(const M& m) {
  if constexpr (ros::message_traits::HasHeader<M>::value) {
    return m.header.stamp;
  } else {
    return ros::Time();
  }
}
template <>
ros::Time stampOf<rosgraph_msgs::Clock>(const rosgraph_msgs::Clock& m) {
  return m.clock;
}
template <class M>
constexpr bool hasStamp() {
  return ros::message_traits::HasHeader<M>::value || std::is_same_v<M, rosgraph_msgs::Clock>;
}

template <class M>
void writeTyped(rosbag::Bag& bag, const std::string& topic, const ros::Time& stamp,
                const boost::shared_ptr<const void>& message) {
  bag.write(topic, stamp, boost::static_pointer_cast<const M>(message));
}

using SubscribeFn = ros::Subscriber (*)(ros::NodeHandle&, const std::string&, std::uint32_t,
                                        BagRecorder*, std::uint32_t);

// A ConstPtr callback: in the same process roscpp hands over the published object itself.
template <class M>
ros::Subscriber subscribeTyped(ros::NodeHandle& nh, const std::string& topic, std::uint32_t queue,
                               BagRecorder* recorder, std::uint32_t index) {
  boost::function<void(const boost::shared_ptr<const M>&)> callback =
      [recorder, index](const boost::shared_ptr<const M>& m) {
        Record r;
        r.topic = index;
        r.write = &writeTyped<M>;
        ros::Time stamp = stampOf(*m);
        const bool receive_stamp = !hasStamp<M>();
        if (receive_stamp) stamp = ros::Time::now();
        const bool clamped = stamp < ros::TIME_MIN;  // rosbag refuses t = 0
        r.stamp = clamped ? ros::TIME_MIN : stamp;
        r.message = m;
        recorder->push(std::move(r), clamped, receive_stamp);
      };
  return nh.subscribe<M>(topic, queue, callback, ros::VoidConstPtr(),
                         ros::TransportHints().tcpNoDelay());
}

template <class M>
std::pair<std::string, SubscribeFn> entry() {
  return {ros::message_traits::DataType<M>::value(), &subscribeTyped<M>};
}

// The registry: every message type the stack publishes (docs/INTERFACES.md), plus a few common
// ones a lab adds onboard. A type outside it is refused at load, naming these.
const std::map<std::string, SubscribeFn>& registry() {
  static const std::map<std::string, SubscribeFn> types = {
      entry<nav_msgs::Odometry>(),
      entry<nav_msgs::Path>(),
      entry<geometry_msgs::PoseStamped>(),
      entry<geometry_msgs::TwistStamped>(),
      entry<geometry_msgs::WrenchStamped>(),
      entry<sensor_msgs::Imu>(),
      entry<sensor_msgs::TimeReference>(),
      entry<std_msgs::Float64MultiArray>(),
      entry<trajectory_msgs::MultiDOFJointTrajectory>(),
      entry<visualization_msgs::Marker>(),
      entry<visualization_msgs::MarkerArray>(),
      entry<diagnostic_msgs::DiagnosticArray>(),
      entry<rosgraph_msgs::Clock>(),
      entry<AdmittanceCoupling>(),
      entry<AdmittanceStatus>(),
      entry<AttitudeThrust>(),
      entry<ForceEstimatorStatus>(),
      entry<RotorSpeeds>(),
      entry<WrenchCovarianceStamped>(),
  };
  return types;
}

}  // namespace

std::vector<std::string> BagRecorder::knownTypes() {
  std::vector<std::string> out;
  for (const auto& kv : registry()) out.push_back(kv.first);
  return out;
}

BagRecorder::BagRecorder(const RecorderConfig& config)
    : config_(config),
      active_file_(config.bag_file + ".active"),
      queue_(std::max<std::size_t>(config.queue_capacity, 1)) {
  validateBagFile(config_.bag_file, "flight_recorder.bag_file");
  validateTopics(config_.topics, knownTypes(), "flight_recorder.topics");
  namespace fs = std::filesystem;
  const fs::path parent = fs::path(config_.bag_file).parent_path();
  std::error_code ec;
  if (!parent.empty() && !fs::is_directory(parent, ec)) {
    fs::create_directories(parent, ec);
    if (ec) {
      throw RecorderError("cannot create the folder of " + config_.bag_file + ": " + ec.message());
    }
  }
  fs::remove(config_.bag_file, ec);  // a reader waiting for the bag must not find an old one
  try {
    bag_.open(active_file_, rosbag::bagmode::Write);
  } catch (const rosbag::BagException& e) {
    throw RecorderError("cannot write " + active_file_ + ": " + e.what());
  }
  bag_.setChunkThreshold(config_.chunk_threshold);
  switch (config_.compression) {
    case Compression::kLz4:
      bag_.setCompression(rosbag::compression::LZ4);
      break;
    case Compression::kBz2:
      bag_.setCompression(rosbag::compression::BZ2);
      break;
    case Compression::kNone:
      bag_.setCompression(rosbag::compression::Uncompressed);
      break;
  }
  written_per_topic_ = std::make_unique<std::atomic<std::uint64_t>[]>(config_.topics.size());
  for (std::size_t i = 0; i < config_.topics.size(); ++i) written_per_topic_[i] = 0;
}

BagRecorder::~BagRecorder() {
  try {
    close();
  } catch (const std::exception& e) {
    ROS_ERROR("flight recorder: %s", e.what());
  }
}

void BagRecorder::start(ros::NodeHandle& nh) {
  const auto& types = registry();
  resolved_.clear();
  for (std::size_t i = 0; i < config_.topics.size(); ++i) {
    resolved_.push_back(nh.resolveName(config_.topics[i].topic));
  }
  writer_ = std::thread([this] { writerLoop(); });
  for (std::size_t i = 0; i < config_.topics.size(); ++i) {
    const SubscribeFn subscribe = types.at(config_.topics[i].type);
    subscribers_.push_back(subscribe(nh, resolved_[i],
                                     static_cast<std::uint32_t>(config_.subscriber_queue_size),
                                     this, static_cast<std::uint32_t>(i)));
  }
}

void BagRecorder::push(Record&& record, bool clamped, bool receive_stamp) {
  const std::uint32_t topic = record.topic;
  if (!queue_.push(std::move(record))) {
    if (queue_.closed()) return;  // a callback racing close(): after the end of the recording
    if (on_overflow_) on_overflow_(resolved_[topic], queue_.overflows());
    return;
  }
  if (clamped) ++clamped_;
  if (receive_stamp) ++receive_stamps_;
}

void BagRecorder::writerLoop() {
  std::vector<Record> batch;
  batch.reserve(config_.writer_batch);
  while (queue_.popBatch(batch, config_.writer_batch)) {
    for (const Record& r : batch) {
      try {
        r.write(bag_, resolved_[r.topic], r.stamp, r.message);
        ++written_per_topic_[r.topic];
        ++written_;
      } catch (const std::exception& e) {
        if (write_errors_++ == 0) {
          std::lock_guard<std::mutex> lock(error_mutex_);
          first_write_error_ = resolved_[r.topic] + ": " + e.what();
        }
      }
    }
    batch.clear();  // drops the references: the messages are freed here, off the callbacks
  }
}

void BagRecorder::close() {
  std::lock_guard<std::mutex> lock(close_mutex_);
  if (closed_) return;
  closed_ = true;
  // Order matters: no callback may run after its subscriber is shut down (roscpp waits for a
  // running one), then the queue refuses pushes, the writer drains it, the bag is indexed.
  for (auto& s : subscribers_) s.shutdown();
  subscribers_.clear();
  queue_.close();
  if (writer_.joinable()) writer_.join();
  try {
    bag_.close();
  } catch (const rosbag::BagException& e) {
    throw RecorderError("cannot close " + active_file_ + ": " + e.what());
  }
  std::error_code ec;
  std::filesystem::rename(active_file_, config_.bag_file, ec);
  if (ec) {
    throw RecorderError("cannot rename " + active_file_ + " to " + config_.bag_file + ": " +
                        ec.message());
  }
}

RecorderStats BagRecorder::stats() const {
  RecorderStats s;
  s.received = queue_.pushed();
  s.written = written_;
  s.overflows = queue_.overflows();
  s.write_errors = write_errors_;
  s.clamped_stamps = clamped_;
  s.receive_stamps = receive_stamps_;
  s.queued = queue_.size();
  s.high_water = queue_.highWater();
  for (std::size_t i = 0; i < config_.topics.size(); ++i) {
    s.written_per_topic.push_back(written_per_topic_[i]);
  }
  return s;
}

std::string BagRecorder::firstWriteError() const {
  std::lock_guard<std::mutex> lock(error_mutex_);
  return first_write_error_;
}

}  // namespace passive_force_control::recorder
