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

}  // namespace passive_force_control::estimation
