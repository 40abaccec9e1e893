#include "passive_force_control/model/rotor_allocation.h"

#include <Eigen/LU>
#include <cmath>

namespace passive_force_control::model {

RotorAllocation::RotorAllocation(const FireflyParameters& p) : max_speed_(p.max_rotor_speed) {
  for (int i = 0; i < kRotorCount; ++i) {
    const double x = std::cos(p.rotor_angles[i]);  // rotor position / l
    const double y = std::sin(p.rotor_angles[i]);
    geometry_(0, i) = y;                       // roll torque of thrust at (x, y)
    geometry_(1, i) = -x;                      // pitch torque
    geometry_(2, i) = -p.rotor_directions[i];  // drag reaction opposes the spin
    geometry_(3, i) = 1.0;
  }
  const Eigen::Vector4d k(p.arm_length * p.thrust_constant, p.arm_length * p.thrust_constant,
                          p.thrust_constant * p.moment_constant, p.thrust_constant);
  allocation_ = k.asDiagonal() * geometry_;  // eq. 2
  // Right pseudo-inverse of a full-row-rank 4x6 matrix.
  const Eigen::Matrix4d aat = allocation_ * allocation_.transpose();
  inverse_ = allocation_.transpose() * aat.inverse();
}

RotorWrench RotorAllocation::wrench(const RotorVector& n) const {
  return allocation_ * n.cwiseAbs2();  // eq. 1
}

RotorVector RotorAllocation::rotorSpeeds(const RotorWrench& u) const {
  const RotorVector n_squared = inverse_ * u;
  return n_squared.cwiseMax(0.0).cwiseSqrt().cwiseMin(max_speed_);
}

}  // namespace passive_force_control::model
