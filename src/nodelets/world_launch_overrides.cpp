#include "world_launch_overrides.h"

#include <cmath>
#include <string>

#include "passive_force_control/model/parameter_error.h"

namespace passive_force_control {

namespace {

/// An optional double ROS parameter (a launch argument): false when unset, a ParameterError
/// naming the key when it is not a finite number.
bool optionalNumber(const ros::NodeHandle& pnh, const std::string& key, double* value) {
  if (!pnh.hasParam(key)) {
    return false;
  }
  if (!pnh.getParam(key, *value) || !std::isfinite(*value)) {
    throw ParameterError(pnh.resolveName(key), "must be a finite number");
  }
  return true;
}

/// A mismatch fraction from a launch argument: truth = nominal * (1 + f), f in (-0.5, 0.5).
bool optionalFraction(const ros::NodeHandle& pnh, const std::string& key, double* fraction) {
  double f = 0.0;
  if (!optionalNumber(pnh, key, &f)) {
    return false;
  }
  if (!(f > -0.5 && f < 0.5)) {
    throw ParameterError(pnh.resolveName(key),
                         "must be a fraction in (-0.5, 0.5), got " + std::to_string(f));
  }
  *fraction = f;
  return true;
}

/// An optional quantity > 0 that only a scene with the thing it sets accepts (`available`).
bool optionalPositive(const ros::NodeHandle& pnh, const std::string& key, const char* unit,
                      bool available, const char* unavailable, double* value) {
  if (!optionalNumber(pnh, key, value)) {
    return false;
  }
  if (!available) {
    throw ParameterError(pnh.resolveName(key), unavailable);
  }
  if (!(*value > 0.0)) {
    throw ParameterError(pnh.resolveName(key), std::string("must be > 0 ") + unit);
  }
  return true;
}

/// `~fault` (a fault name) with `~fault_start`, `~fault_duration`, `~fault_magnitude`,
/// `~fault_target`: one more entry of the scene's `faults:` list (docs/faults.md). The other
/// keys without `~fault` are refused (a typo would otherwise inject nothing silently).
void applyFaultOverride(const ros::NodeHandle& pnh, sim::WorldConfig* config) {
  std::string name;
  if (!pnh.getParam("fault", name) || name.empty()) {
    for (const char* key : {"fault_start", "fault_duration", "fault_magnitude", "fault_target"}) {
      if (pnh.hasParam(key)) {
        throw ParameterError(pnh.resolveName(key), "is set but ~fault names no fault");
      }
    }
    return;
  }
  sim::FaultConfig f;
  if (!sim::faultKindFromString(name, &f.kind)) {
    throw ParameterError(pnh.resolveName("fault"),
                         "unknown fault '" + name + "' (known: " + sim::faultKindNames() + ")");
  }
  if (f.kind == sim::FaultKind::kRotorEfficiency) {
    f.magnitude = 1.0;
  }
  optionalNumber(pnh, "fault_start", &f.start);
  optionalNumber(pnh, "fault_duration", &f.duration);
  optionalNumber(pnh, "fault_magnitude", &f.magnitude);
  pnh.getParam("fault_target", f.target);
  try {
    f.validate();
  } catch (const ParameterError& e) {
    throw ParameterError(pnh.resolveName("fault_" + e.key()), e.reason());
  }
  config->faults.push_back(f);
}

}  // namespace

// Order: the one-fraction mismatch first, so the single ones can refine it.

void applyWorldLaunchOverrides(const ros::NodeHandle& pnh, sim::WorldConfig* config) {
  double f = 0.0;
  if (optionalFraction(pnh, "mismatch", &f)) {
    config->mismatch.mass = f;
    config->mismatch.inertia = f;
    config->mismatch.thrust_constant = -f;
  }
  optionalFraction(pnh, "mismatch_mass", &config->mismatch.mass);
  optionalFraction(pnh, "mismatch_inertia", &config->mismatch.inertia);
  optionalFraction(pnh, "mismatch_thrust_constant", &config->mismatch.thrust_constant);
  double payload_mass = 0.0;
  if (optionalPositive(pnh, "payload_mass", "kg", !config->payload_body.empty(),
                       "the scene has no payload", &payload_mass)) {
    bool found = false;
    for (sim::BodyMassOverride& o : config->mass_overrides) {
      if (o.name == config->payload_body) {
        o.mass = payload_mass;
        found = true;
      }
    }
    if (!found) {
      config->mass_overrides.push_back({config->payload_body, payload_mass});
    }
  }
  double wire_length = 0.0;
  if (optionalPositive(pnh, "wire_length", "m", !config->wire_overrides.empty(),
                       "the scene lists no wires", &wire_length)) {
    for (sim::WireOverride& w : config->wire_overrides) {
      w.length = wire_length;
    }
  }
  applyFaultOverride(pnh, config);
  config->validate();
}

}  // namespace passive_force_control
