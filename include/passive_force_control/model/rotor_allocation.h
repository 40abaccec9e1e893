#pragma once

#include <Eigen/Core>

#include "passive_force_control/model/firefly_parameters.h"

namespace passive_force_control::model {

/// Wrench of the rotors U = [U1 U2 U3 U4] = [roll torque, pitch torque, yaw torque, thrust].
using RotorWrench = Eigen::Vector4d;

/// Allocation of paper eq. 1-2, U = K A n^2, derived from the rotor geometry (not typed in:
/// the paper prints row 1's last entry as s, the geometry gives -s).
class RotorAllocation {
 public:
  explicit RotorAllocation(const FireflyParameters& params);

  /// A: row 0 = y_i / l, row 1 = -x_i / l, row 2 = -direction_i, row 3 = 1.
  const Eigen::Matrix<double, 4, kRotorCount>& geometry() const { return geometry_; }
  /// K A, maps squared rotor speeds to U.
  const Eigen::Matrix<double, 4, kRotorCount>& allocation() const { return allocation_; }

  RotorWrench wrench(const RotorVector& rotor_speeds) const;
  /// Minimum-norm squared speeds for U, then clamped to [0, n_max] (no negative n^2).
  RotorVector rotorSpeeds(const RotorWrench& wrench) const;

 private:
  Eigen::Matrix<double, 4, kRotorCount> geometry_;
  Eigen::Matrix<double, 4, kRotorCount> allocation_;
  Eigen::Matrix<double, kRotorCount, 4> inverse_;
  double max_speed_;
};

}  // namespace passive_force_control::model
