#include "passive_force_control/model/quaternion_utils.h"

#include <cmath>

namespace passive_force_control::model {

Eigen::Quaterniond quaternionFromRotationVector(const Eigen::Vector3d& r) {
  const double angle = r.norm();
  const double half = 0.5 * angle;
  // sin(x/2)/x by its series near zero: no division by a tiny angle.
  const double k = angle < 1e-8 ? 0.5 - angle * angle / 48.0 : std::sin(half) / angle;
  return Eigen::Quaterniond(std::cos(half), k * r.x(), k * r.y(), k * r.z());
}

Eigen::Vector3d rotationVectorFromQuaternion(const Eigen::Quaterniond& q_in) {
  Eigen::Quaterniond q = q_in.normalized();
  if (q.w() < 0.0) q.coeffs() = -q.coeffs();
  const double v = q.vec().norm();
  if (v < 1e-12) return 2.0 * q.vec();
  return (2.0 * std::atan2(v, q.w()) / v) * q.vec();
}

Eigen::Quaterniond integrateBodyRate(const Eigen::Quaterniond& q, const Eigen::Vector3d& omega,
                                     double dt) {
  return (q * quaternionFromRotationVector(omega * dt)).normalized();
}

Eigen::Vector3d mrpFromQuaternion(const Eigen::Quaterniond& q_in, double a) {
  Eigen::Quaterniond q = q_in;
  if (q.w() < 0.0) q.coeffs() = -q.coeffs();
  const double f = 2.0 * (a + 1.0);
  return (f / (a + q.w())) * q.vec();  // eq. 21
}

Eigen::Quaterniond quaternionFromMrp(const Eigen::Vector3d& p, double a) {
  const double f = 2.0 * (a + 1.0);
  const double p2 = p.squaredNorm();
  const double qs = (-a * p2 + f * std::sqrt(f * f + (1.0 - a * a) * p2)) / (f * f + p2);  // eq. 22
  const Eigen::Vector3d qv = ((a + qs) / f) * p;
  return Eigen::Quaterniond(qs, qv.x(), qv.y(), qv.z());
}

bool normalizedUnitQuaternion(const Eigen::Quaterniond& raw, double tolerance,
                              Eigen::Quaterniond* out) {
  if (!raw.coeffs().allFinite()) return false;
  const double n = raw.norm();
  if (std::abs(n - 1.0) > tolerance) return false;
  *out = Eigen::Quaterniond(raw.coeffs() / n);
  return true;
}

double wrapAngle(double angle) {
  angle = std::remainder(angle, 2.0 * M_PI);
  if (angle <= -M_PI) angle += 2.0 * M_PI;
  return angle;
}

double yawFromQuaternion(const Eigen::Quaterniond& q) {
  const Eigen::Vector3d x = q * Eigen::Vector3d::UnitX();
  return std::atan2(x.y(), x.x());
}

Eigen::Vector3d rollPitchYawFromQuaternion(const Eigen::Quaterniond& q_in) {
  const Eigen::Quaterniond q = q_in.normalized();
  const double w = q.w(), x = q.x(), y = q.y(), z = q.z();
  const double roll = std::atan2(2.0 * (w * x + y * z), 1.0 - 2.0 * (x * x + y * y));
  const double sp = std::clamp(2.0 * (w * y - z * x), -1.0, 1.0);
  const double pitch = std::asin(sp);
  const double yaw = std::atan2(2.0 * (w * z + x * y), 1.0 - 2.0 * (y * y + z * z));
  return Eigen::Vector3d(roll, pitch, yaw);
}

Eigen::Quaterniond quaternionFromRollPitchYaw(double roll, double pitch, double yaw) {
  return Eigen::Quaterniond(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
                            Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
                            Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()));
}

}  // namespace passive_force_control::model
