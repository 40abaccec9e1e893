#pragma once

// The MuJoCo world's ground truth on ROS: /clock, per-vehicle odometry, external wrench and
// simulated force sensor, payload pose, wire tensions, tf and rviz markers (absolute topic
// names, docs/INTERFACES.md).
#include <ros/ros.h>
#include <tf2_ros/transform_broadcaster.h>

#include <chrono>
#include <cstdint>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "passive_force_control/sim/mujoco_world.h"
#include "world_markers.h"

namespace passive_force_control {

/// The state at t = 0 (before the first step) as private parameters: ~initial_state/NAME/
/// position [x, y, z], ~initial_state/NAME/yaw, then ~initial_state/vehicles (the names, set
/// last: its presence means complete). A scenario plans its inputs from these before the world
/// steps, so its plan does not depend on when it first heard the ground truth.
void setInitialStateParameters(ros::NodeHandle& pnh, const sim::MujocoWorld& world);

class WorldTruthPublisher {
 public:
  /// Advertises every topic for the world's vehicles; `frame` stamps everything in the world.
  WorldTruthPublisher(ros::NodeHandle& nh, const sim::MujocoWorld& world, std::string frame,
                      double marker_rate);
  void publishClock(double time);
  /// Every advertised topic with its current subscriber count (world_restart: a restored
  /// world waits until its topics have the subscribers the stopped one had).
  std::vector<std::pair<std::string, int>> subscriberCounts() const;
  /// The current ground truth, tf, and (rate-limited, only with a subscriber) the markers.
  void publish(const sim::MujocoWorld& world);

 private:
  struct VehiclePublishers {
    ros::Publisher odometry, wrench, wrench_instant;  // wrench: period mean; instant: at t_k
    ros::Publisher contact;                           // per physics step in contact (1 kHz)
    ros::Publisher force_sensor;             // advertised only when the vehicle has the sensor
    std::uint64_t force_sensor_samples = 0;  // the reading's sample count last published
    std::string frame;
  };
  void publishWrench(const ros::Publisher& pub, const ros::Time& stamp,
                     const model::ExternalWrench& w) const;
  void publishTensions(const ros::Publisher& pub, const sim::GroundTruth& truth,
                       bool instant) const;
  void publishContacts(const ros::Publisher& pub, const sim::VehicleTruth& v) const;
  void publishForceSensor(VehiclePublishers* p, const sim::ForceSensorReading& reading) const;
  void publishMarkers(const sim::MujocoWorld& world, const ros::Time& stamp);

  std::string frame_;
  double marker_rate_;
  WorldMarkers markers_;
  ros::Publisher clock_pub_, payload_pub_, tensions_pub_, tensions_instant_pub_, marker_pub_;
  std::vector<VehiclePublishers> vehicle_pubs_;
  tf2_ros::TransformBroadcaster tf_;
  std::chrono::steady_clock::time_point last_marker_{};
};

}  // namespace passive_force_control
