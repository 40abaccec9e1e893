#include "passive_force_control/estimation/estimator_status.h"

namespace passive_force_control::estimation {

const char* toString(EstimateValidity validity) {
  switch (validity) {
    case EstimateValidity::kUninitialized:
      return "uninitialized";
    case EstimateValidity::kValid:
      return "valid";
    case EstimateValidity::kConverging:
      return "converging";
    case EstimateValidity::kStaleRotorSpeeds:
      return "rotor speeds stale";
  }
  return "unknown";
}

std::array<NamedCounter, 18> namedCounters(const EstimatorCounters& c) {
  return {{{"odometry accepted", c.odometry_accepted},
           {"odometry rejected: NaN/Inf", c.odometry_non_finite},
           {"odometry rejected: quaternion not unit", c.odometry_quaternion_rejected},
           {"odometry normalized quaternion", c.odometry_quaternion_normalized},
           {"odometry rejected: stamp", c.odometry_stamp_rejected},
           {"odometry rejected: frame", c.odometry_wrong_frame},
           {"odometry before rotor speeds", c.odometry_without_rotor_speeds},
           {"rotor_speeds accepted", c.rotor_accepted},
           {"rotor_speeds rejected: NaN/Inf", c.rotor_non_finite},
           {"rotor_speeds rejected: size", c.rotor_wrong_size},
           {"rotor_speeds rejected: range", c.rotor_out_of_range},
           {"rotor_speeds rejected: stamp", c.rotor_stamp_rejected},
           {"clock resets", c.clock_resets},
           {"gap resets", c.gap_resets},
           {"stale rotor speed steps", c.stale_rotor_steps},
           {"cholesky failures", c.cholesky_failures},
           {"innovation failures", c.innovation_failures},
           {"impacts", c.impacts}}};
}

}  // namespace passive_force_control::estimation
