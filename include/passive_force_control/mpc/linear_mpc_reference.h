#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <vector>

namespace passive_force_control::mpc {

/// One reference sample in the world frame (ENU): what the vehicle should do at one instant.
struct MpcReferencePoint {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();
  Eigen::Vector3d acceleration = Eigen::Vector3d::Zero();
  double yaw = 0.0;
};

/// Axis-aligned box the references must stay in (world frame) [m].
struct FlightVolume {
  Eigen::Vector3d min{-20.0, -20.0, 0.0};
  Eigen::Vector3d max{20.0, 20.0, 10.0};
  bool contains(const Eigen::Vector3d& p) const {
    return (p.array() >= min.array()).all() && (p.array() <= max.array()).all();
  }
};

/// Why a reference was refused (kAccepted when it was not).
enum class ReferenceCheck {
  kAccepted,
  kNotFinite,
  kOutsideFlightVolume,
  kEmptyTrajectory,
  kTimesNotIncreasing,
};

const char* toString(ReferenceCheck check);

/// A time-stamped reference: samples at absolute times (s, same clock as the odometry),
/// strictly increasing. Before the first sample the first is held, after the last the last is
/// held at rest (zero velocity and acceleration).
class MpcReferenceTrajectory {
 public:
  MpcReferenceTrajectory() = default;
  /// A single pose, held forever.
  explicit MpcReferenceTrajectory(const MpcReferencePoint& hold);
  /// Becomes that single held pose, reusing the storage (no allocation once it has some).
  void setHold(const MpcReferencePoint& hold);

  void clear();
  void reserve(std::size_t n);
  void append(double time, const MpcReferencePoint& point);

  bool empty() const { return points_.empty(); }
  std::size_t size() const { return points_.size(); }
  const std::vector<double>& times() const { return times_; }
  const std::vector<MpcReferencePoint>& points() const { return points_; }

  /// Linear interpolation of position, velocity, acceleration and (shortest-arc) yaw.
  /// Allocation-free.
  MpcReferencePoint sample(double time) const;

  /// Checks every sample: finite, inside the volume, times strictly increasing.
  ReferenceCheck check(const FlightVolume& volume) const;

 private:
  std::vector<double> times_;
  std::vector<MpcReferencePoint> points_;
};

ReferenceCheck checkReference(const MpcReferencePoint& point, const FlightVolume& volume);

/// A pose as received (position, orientation body -> world): position and yaw into `r`; false
/// if either is not finite or | |q| - 1 | > quaternion_tolerance (the message is unusable).
bool referenceFromPose(const Eigen::Vector3d& position, const Eigen::Quaterniond& orientation,
                       double quaternion_tolerance, MpcReferencePoint* r);

}  // namespace passive_force_control::mpc
