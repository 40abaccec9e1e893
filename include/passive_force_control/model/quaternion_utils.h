#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace passive_force_control::model {

// Convention, written once: Eigen (w, x, y, z), Hamilton product, q rotates body to world.
// The paper's [q_v, q_s] is (x, y, z) = q_v and w = q_s.

/// exp map: rotation vector (axis * angle) to unit quaternion.
Eigen::Quaterniond quaternionFromRotationVector(const Eigen::Vector3d& rotation_vector);
/// log map, angle in [0, pi].
Eigen::Vector3d rotationVectorFromQuaternion(const Eigen::Quaterniond& q);

/// q(t + dt) for a constant body rate: q * exp(omega dt / 2), renormalized.
Eigen::Quaterniond integrateBodyRate(const Eigen::Quaterniond& q, const Eigen::Vector3d& omega,
                                     double dt);

/// Generalized Rodrigues parameters, eq. 21 with f = 2(a + 1). q and -q are the same rotation:
/// the hemisphere with q_s >= 0 is used, so any rotation up to 180 deg maps to a finite vector.
Eigen::Vector3d mrpFromQuaternion(const Eigen::Quaterniond& q, double a);
/// Eq. 22, the inverse; returns q_s >= 0 for ||p|| within the valid range.
Eigen::Quaterniond quaternionFromMrp(const Eigen::Vector3d& p, double a);

/// Yaw of the body x axis in the world frame [rad], in (-pi, pi].
double yawFromQuaternion(const Eigen::Quaterniond& q);
/// Roll and pitch of a ZYX (yaw-pitch-roll) decomposition.
Eigen::Vector3d rollPitchYawFromQuaternion(const Eigen::Quaterniond& q);
Eigen::Quaterniond quaternionFromRollPitchYaw(double roll, double pitch, double yaw);

/// A usable orientation from untrusted input: false when a coefficient is NaN/Inf or
/// | |raw| - 1 | > tolerance (rejected, never silently "fixed"); otherwise `*out` is `raw`
/// normalized (rounding removed). `out` may alias `raw`.
bool normalizedUnitQuaternion(const Eigen::Quaterniond& raw, double tolerance,
                              Eigen::Quaterniond* out);

/// Wraps an angle to (-pi, pi].
double wrapAngle(double angle);

/// True when every coefficient is finite.
template <typename Derived>
bool allFinite(const Eigen::MatrixBase<Derived>& m) {
  return m.allFinite();
}

}  // namespace passive_force_control::model
