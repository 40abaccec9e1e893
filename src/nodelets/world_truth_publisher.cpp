#include "world_truth_publisher.h"

#include <geometry_msgs/PoseStamped.h>
#include <geometry_msgs/TransformStamped.h>
#include <geometry_msgs/WrenchStamped.h>
#include <nav_msgs/Odometry.h>
#include <rosgraph_msgs/Clock.h>
#include <std_msgs/Float64MultiArray.h>
#include <tf2_eigen/tf2_eigen.h>

#include <algorithm>
#include <utility>

#include "passive_force_control/model/quaternion_utils.h"
#include "passive_force_control/nodelet_support/odometry_conversion.h"

namespace passive_force_control {

namespace {

ros::Time rosTime(double t) {
  return ros::Time(std::max(0.0, t));
}

geometry_msgs::TransformStamped transform(const ros::Time& stamp, const std::string& frame,
                                          const std::string& child, const Eigen::Vector3d& p,
                                          const Eigen::Quaterniond& q) {
  geometry_msgs::TransformStamped tf;
  tf.header.stamp = stamp;
  tf.header.frame_id = frame;
  tf.child_frame_id = child;
  tf2::toMsg(p, tf.transform.translation);
  tf.transform.rotation = tf2::toMsg(q);
  return tf;
}

}  // namespace

WorldTruthPublisher::WorldTruthPublisher(ros::NodeHandle& nh, const sim::MujocoWorld& world,
                                         std::string frame, double marker_rate)
    : frame_(std::move(frame)), marker_rate_(marker_rate), markers_(world, frame_) {
  clock_pub_ = nh.advertise<rosgraph_msgs::Clock>("/clock", 10);
  for (const std::string& name : world.vehicleNames()) {
    const std::string topic = "/ground_truth/" + name;
    VehiclePublishers p;
    p.odometry = nh.advertise<nav_msgs::Odometry>(topic + "/odometry", 100);
    p.wrench = nh.advertise<geometry_msgs::WrenchStamped>(topic + "/external_wrench", 100);
    p.wrench_instant =
        nh.advertise<geometry_msgs::WrenchStamped>(topic + "/external_wrench_instant", 100);
    // Up to 10 a control period (1 kHz while in contact): a queue of a few periods.
    p.contact = nh.advertise<geometry_msgs::WrenchStamped>(topic + "/contact_wrench", 100);
    p.frame = name + "/base_link";
    vehicle_pubs_.push_back(p);
  }
  // The force sensor only where the scene has one (ForceSensorReading::present is fixed at load).
  const sim::GroundTruth& truth = world.groundTruth();
  for (std::size_t i = 0; i < truth.vehicles.size() && i < vehicle_pubs_.size(); ++i) {
    if (truth.vehicles[i].force_sensor.present) {
      vehicle_pubs_[i].force_sensor = nh.advertise<geometry_msgs::WrenchStamped>(
          "/ground_truth/" + truth.vehicles[i].name + "/force_sensor", 100);
    }
  }
  payload_pub_ = nh.advertise<geometry_msgs::PoseStamped>("/ground_truth/payload/pose", 100);
  tensions_pub_ = nh.advertise<std_msgs::Float64MultiArray>("/ground_truth/wire_tensions", 100);
  tensions_instant_pub_ =
      nh.advertise<std_msgs::Float64MultiArray>("/ground_truth/wire_tensions_instant", 100);
  marker_pub_ = nh.advertise<visualization_msgs::MarkerArray>("/world_markers", 2);
}

void WorldTruthPublisher::publishClock(double time) {
  rosgraph_msgs::ClockPtr clock(new rosgraph_msgs::Clock);
  clock->clock = rosTime(time);
  clock_pub_.publish(rosgraph_msgs::ClockConstPtr(clock));
}

std::vector<std::pair<std::string, int>> WorldTruthPublisher::subscriberCounts() const {
  std::vector<std::pair<std::string, int>> counts;
  const auto add = [&counts](const ros::Publisher& pub) {
    if (pub) counts.emplace_back(pub.getTopic(), static_cast<int>(pub.getNumSubscribers()));
  };
  for (const ros::Publisher* pub :
       {&clock_pub_, &payload_pub_, &tensions_pub_, &tensions_instant_pub_}) {
    add(*pub);
  }
  for (const VehiclePublishers& p : vehicle_pubs_) {
    for (const ros::Publisher* pub :
         {&p.odometry, &p.wrench, &p.wrench_instant, &p.contact, &p.force_sensor}) {
      add(*pub);
    }
  }
  return counts;
}

void WorldTruthPublisher::publish(const sim::MujocoWorld& world) {
  const sim::GroundTruth& truth = world.groundTruth();
  const ros::Time stamp = rosTime(truth.time);
  std::vector<geometry_msgs::TransformStamped> transforms;
  for (std::size_t i = 0; i < truth.vehicles.size() && i < vehicle_pubs_.size(); ++i) {
    const sim::VehicleTruth& v = truth.vehicles[i];
    VehiclePublishers& p = vehicle_pubs_[i];
    nodelet_support::OdometryState s;
    s.position = v.state.position;
    s.orientation = v.state.orientation;
    s.velocity_body = v.state.orientation.conjugate() * v.state.velocity;  // nav_msgs convention
    s.angular_velocity_body = v.state.angular_velocity;
    nav_msgs::OdometryPtr odom(new nav_msgs::Odometry);
    nodelet_support::toOdometryMsg(s, stamp, frame_, p.frame, odom.get());
    p.odometry.publish(nav_msgs::OdometryConstPtr(odom));
    publishWrench(p.wrench, stamp, v.external_wrench);  // mean over the period
    publishWrench(p.wrench_instant, stamp, v.external_wrench_instant);
    publishForceSensor(&p, v.force_sensor);
    publishContacts(p.contact, v);
    transforms.push_back(transform(stamp, frame_, p.frame, v.state.position, v.state.orientation));
  }
  if (truth.payload.present) {
    geometry_msgs::PoseStampedPtr pose(new geometry_msgs::PoseStamped);
    pose->header.stamp = stamp;
    pose->header.frame_id = frame_;
    pose->pose.position = tf2::toMsg(truth.payload.position);
    pose->pose.orientation = tf2::toMsg(truth.payload.orientation);
    payload_pub_.publish(geometry_msgs::PoseStampedConstPtr(pose));
    transforms.push_back(
        transform(stamp, frame_, "payload", truth.payload.position, truth.payload.orientation));
  }
  publishTensions(tensions_pub_, truth, false);  // mean over the period
  publishTensions(tensions_instant_pub_, truth, true);
  tf_.sendTransform(transforms);
  publishMarkers(world, stamp);
}

void WorldTruthPublisher::publishWrench(const ros::Publisher& pub, const ros::Time& stamp,
                                        const model::ExternalWrench& w) const {
  geometry_msgs::WrenchStampedPtr wrench(new geometry_msgs::WrenchStamped);
  wrench->header.stamp = stamp;
  wrench->header.frame_id = frame_;
  tf2::toMsg(w.force, wrench->wrench.force);
  wrench->wrench.torque.z = w.yaw_torque;  // about z_B, as the estimator
  pub.publish(geometry_msgs::WrenchStampedConstPtr(wrench));
}

void WorldTruthPublisher::publishContacts(const ros::Publisher& pub,
                                          const sim::VehicleTruth& v) const {
  // One message per physics step with a non-zero contact force, stamped with that step's time
  // (1 ms resolution); nothing while out of contact. Only for a subscriber (the recorder).
  if (!pub || pub.getNumSubscribers() == 0) return;
  for (int k = 0; k < v.contact_sample_count; ++k) {
    const sim::ContactSample& c = v.contact_samples[k];
    if (c.force.isZero(0.0)) continue;
    geometry_msgs::WrenchStampedPtr msg(new geometry_msgs::WrenchStamped);
    msg->header.stamp = rosTime(c.time);
    msg->header.frame_id = frame_;
    tf2::toMsg(c.force, msg->wrench.force);
    pub.publish(geometry_msgs::WrenchStampedConstPtr(msg));
  }
}

void WorldTruthPublisher::publishForceSensor(VehiclePublishers* p,
                                             const sim::ForceSensorReading& reading) const {
  // Once per sample (the sensor's own rate), stamped with the sample's world time; the force is
  // the sensor's output in the body axes, hence the vehicle's frame.
  if (!reading.present || !p->force_sensor || reading.samples == p->force_sensor_samples) {
    return;
  }
  p->force_sensor_samples = reading.samples;
  geometry_msgs::WrenchStampedPtr msg(new geometry_msgs::WrenchStamped);
  msg->header.stamp = rosTime(reading.stamp);
  msg->header.frame_id = p->frame;
  tf2::toMsg(reading.force, msg->wrench.force);
  p->force_sensor.publish(geometry_msgs::WrenchStampedConstPtr(msg));
}

void WorldTruthPublisher::publishTensions(const ros::Publisher& pub, const sim::GroundTruth& truth,
                                          bool instant) const {
  std_msgs::Float64MultiArrayPtr tensions(new std_msgs::Float64MultiArray);
  tensions->layout.dim.resize(1);
  tensions->layout.dim[0].label = markers_.wireLabels();
  tensions->layout.dim[0].size = static_cast<uint32_t>(truth.wires.size());
  tensions->layout.dim[0].stride = static_cast<uint32_t>(truth.wires.size());
  for (const sim::WireTruth& w : truth.wires) {
    tensions->data.push_back(instant ? w.tension_instant : w.tension);
  }
  pub.publish(std_msgs::Float64MultiArrayConstPtr(tensions));
}

void WorldTruthPublisher::publishMarkers(const sim::MujocoWorld& world, const ros::Time& stamp) {
  if (marker_rate_ <= 0.0 || marker_pub_.getNumSubscribers() == 0) {
    return;
  }
  const auto now = std::chrono::steady_clock::now();
  if (now - last_marker_ < std::chrono::duration<double>(1.0 / marker_rate_)) {
    return;
  }
  last_marker_ = now;
  visualization_msgs::MarkerArrayPtr markers(new visualization_msgs::MarkerArray);
  markers_.build(world, stamp, markers.get());
  marker_pub_.publish(visualization_msgs::MarkerArrayConstPtr(markers));
}

void setInitialStateParameters(ros::NodeHandle& pnh, const sim::MujocoWorld& world) {
  pnh.deleteParam("initial_state");
  std::vector<std::string> names;
  for (const sim::VehicleTruth& v : world.groundTruth().vehicles) {
    const Eigen::Vector3d& p = v.state.position;
    pnh.setParam("initial_state/" + v.name + "/position", std::vector<double>{p.x(), p.y(), p.z()});
    pnh.setParam("initial_state/" + v.name + "/yaw", model::yawFromQuaternion(v.state.orientation));
    names.push_back(v.name);
  }
  pnh.setParam("initial_state/vehicles", names);
}

}  // namespace passive_force_control
