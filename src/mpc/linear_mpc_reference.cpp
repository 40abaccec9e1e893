#include "passive_force_control/mpc/linear_mpc_reference.h"

#include <algorithm>
#include <cmath>

#include "passive_force_control/model/quaternion_utils.h"

namespace passive_force_control::mpc {

const char* toString(ReferenceCheck check) {
  switch (check) {
    case ReferenceCheck::kAccepted:
      return "accepted";
    case ReferenceCheck::kNotFinite:
      return "not finite (NaN/Inf)";
    case ReferenceCheck::kOutsideFlightVolume:
      return "outside the flight volume";
    case ReferenceCheck::kEmptyTrajectory:
      return "empty trajectory";
    case ReferenceCheck::kTimesNotIncreasing:
      return "trajectory times not strictly increasing";
  }
  return "?";
}

ReferenceCheck checkReference(const MpcReferencePoint& p, const FlightVolume& volume) {
  if (!p.position.allFinite() || !p.velocity.allFinite() || !p.acceleration.allFinite() ||
      !std::isfinite(p.yaw)) {
    return ReferenceCheck::kNotFinite;
  }
  if (!volume.contains(p.position)) return ReferenceCheck::kOutsideFlightVolume;
  return ReferenceCheck::kAccepted;
}

bool referenceFromPose(const Eigen::Vector3d& position, const Eigen::Quaterniond& orientation,
                       double quaternion_tolerance, MpcReferencePoint* r) {
  Eigen::Quaterniond q;
  if (!position.allFinite() ||
      !model::normalizedUnitQuaternion(orientation, quaternion_tolerance, &q)) {
    return false;
  }
  r->position = position;
  r->yaw = model::yawFromQuaternion(q);
  return true;
}

MpcReferenceTrajectory::MpcReferenceTrajectory(const MpcReferencePoint& hold) {
  setHold(hold);
}

void MpcReferenceTrajectory::setHold(const MpcReferencePoint& hold) {
  MpcReferencePoint rest = hold;
  rest.velocity.setZero();
  rest.acceleration.setZero();
  clear();  // keeps the capacity
  append(0.0, rest);
}

void MpcReferenceTrajectory::clear() {
  times_.clear();
  points_.clear();
}

void MpcReferenceTrajectory::reserve(std::size_t n) {
  times_.reserve(n);
  points_.reserve(n);
}

void MpcReferenceTrajectory::append(double time, const MpcReferencePoint& point) {
  times_.push_back(time);
  points_.push_back(point);
}

MpcReferencePoint MpcReferenceTrajectory::sample(double time) const {
  if (points_.empty()) return MpcReferencePoint{};
  if (points_.size() == 1 || time <= times_.front()) {
    MpcReferencePoint p = points_.front();
    if (points_.size() == 1) {
      p.velocity.setZero();
      p.acceleration.setZero();
    }
    return p;
  }
  if (time >= times_.back()) {
    MpcReferencePoint p = points_.back();
    p.velocity.setZero();
    p.acceleration.setZero();
    return p;
  }
  const auto upper = std::upper_bound(times_.begin(), times_.end(), time);
  const std::size_t i = static_cast<std::size_t>(upper - times_.begin());
  const double t0 = times_[i - 1];
  const double s = (time - t0) / (times_[i] - t0);
  const MpcReferencePoint& a = points_[i - 1];
  const MpcReferencePoint& b = points_[i];
  MpcReferencePoint p;
  p.position = a.position + s * (b.position - a.position);
  p.velocity = a.velocity + s * (b.velocity - a.velocity);
  p.acceleration = a.acceleration + s * (b.acceleration - a.acceleration);
  p.yaw = model::wrapAngle(a.yaw + s * model::wrapAngle(b.yaw - a.yaw));
  return p;
}

ReferenceCheck MpcReferenceTrajectory::check(const FlightVolume& volume) const {
  if (points_.empty()) return ReferenceCheck::kEmptyTrajectory;
  for (std::size_t i = 0; i < points_.size(); ++i) {
    if (!std::isfinite(times_[i])) return ReferenceCheck::kNotFinite;
    const ReferenceCheck c = checkReference(points_[i], volume);
    if (c != ReferenceCheck::kAccepted) return c;
    if (i > 0 && !(times_[i] > times_[i - 1])) return ReferenceCheck::kTimesNotIncreasing;
  }
  return ReferenceCheck::kAccepted;
}

}  // namespace passive_force_control::mpc
