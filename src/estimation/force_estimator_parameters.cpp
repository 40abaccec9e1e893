#include "passive_force_control/estimation/force_estimator_parameters.h"

#include <cmath>

#include "passive_force_control/estimation/usque_force_estimator.h"

namespace passive_force_control::estimation {

namespace {

void validateBlock(const StateBlockValues& b, const std::string& prefix, bool strictly_positive) {
  const auto check = [&](double v, const char* name) {
    const std::string key = prefix + "." + name;
    if (strictly_positive) {
      require(v > 0.0, key, "must be > 0, got " + std::to_string(v));
    } else {
      require(v >= 0.0, key, "must be >= 0, got " + std::to_string(v));
    }
  };
  check(b.position, "position");
  check(b.velocity, "velocity");
  check(b.attitude, "attitude");
  check(b.angular_velocity, "angular_velocity");
  check(b.force, "force");
  check(b.torque, "torque");
}

StateBlockValues readBlock(const ParameterReader& r, const StateBlockValues& fallback,
                           bool with_wrench) {
  // number(): finite or a ParameterError; the sign is checked by validate() with the key.
  StateBlockValues b;
  b.position = r.number("position", fallback.position);
  b.velocity = r.number("velocity", fallback.velocity);
  b.attitude = r.number("attitude", fallback.attitude);
  b.angular_velocity = r.number("angular_velocity", fallback.angular_velocity);
  if (with_wrench) {
    b.force = r.number("force", fallback.force);
    b.torque = r.number("torque", fallback.torque);
  }
  return b;
}

}  // namespace

ForceEstimatorParameters::ForceEstimatorParameters() {
  // Same values as config/force_estimator.yaml, derived in docs/estimation.md from the sensor
  // noise: v and omega carry the thrust and torque noise of 1 % rotor-speed noise; the force
  // and torque random walks trade bandwidth (<= 0.3 s to 90 %) against noise.
  process_noise_density = {1e-6, 1e-4, 1e-5, 1e-3, 0.5, 0.005};
  measurement_std = {0.01, 0.02, 0.0087, 0.01, 0.0, 0.0};
  initial_std = {0.05, 0.2, 0.05, 0.05, 5.0, 0.5};
}

void ForceEstimatorParameters::validate() const {
  const std::string p = "force_estimator.";
  require(alpha > 0.0 && alpha <= 1.0, p + "unscented.alpha",
          "must be in (0, 1], got " + std::to_string(alpha));
  require(beta >= 0.0, p + "unscented.beta", "must be >= 0, got " + std::to_string(beta));
  constexpr double n = UsqueForceEstimator::kErrorDim;
  require(n + kappa > 0.0, p + "unscented.kappa",
          "n + kappa must be > 0 (n = 16), got kappa = " + std::to_string(kappa));
  require(mrp_a >= 0.0 && mrp_a <= 1.0, p + "mrp_a",
          "must be in [0, 1], got " + std::to_string(mrp_a));
  require(max_gap > 0.0, p + "max_gap", "must be > 0, got " + std::to_string(max_gap));
  require(clock_reset_threshold > max_gap, p + "clock_reset_threshold",
          "must be > max_gap, got " + std::to_string(clock_reset_threshold));
  if (force_model == ForceModel::kExponentialDecay) {
    // Eq. 13 with the real dt (<= max_gap) must keep 1 - dt / tau_bar in (0, 1).
    require(decay_time_constant > max_gap, p + "decay_time_constant",
            "must be > max_gap (" + std::to_string(max_gap) + " s), got " +
                std::to_string(decay_time_constant));
  }
  validateBlock(process_noise_density, p + "process_noise_density", false);
  require(process_noise_density.force > 0.0, p + "process_noise_density.force",
          "must be > 0 (a zero density freezes the force estimate)");
  require(process_noise_density.torque > 0.0, p + "process_noise_density.torque",
          "must be > 0 (a zero density freezes the torque estimate)");
  StateBlockValues measured = measurement_std;
  measured.force = measured.torque = 1.0;  // not measured (H of eq. 16)
  validateBlock(measured, p + "measurement_std", true);
  validateBlock(initial_std, p + "initial_std", true);
  require(rotor_speed_timeout > 0.0, p + "rotor_speed_timeout",
          "must be > 0, got " + std::to_string(rotor_speed_timeout));
  require(quaternion_norm_tolerance > 0.0 && quaternion_norm_tolerance < 0.5,
          p + "quaternion_norm_tolerance",
          "must be in (0, 0.5), got " + std::to_string(quaternion_norm_tolerance));
  require(max_rotor_speed_factor >= 1.0, p + "max_rotor_speed_factor",
          "must be >= 1, got " + std::to_string(max_rotor_speed_factor));
  require(valid_force_std > 0.0, p + "valid_force_std", "must be > 0");
  require(valid_torque_std > 0.0, p + "valid_torque_std", "must be > 0");
  require(stale_force_std > valid_force_std, p + "stale_force_std",
          "must be > valid_force_std (an inflated estimate must read as invalid)");
  require(stale_torque_std > valid_torque_std, p + "stale_torque_std",
          "must be > valid_torque_std");
  // Below ~10 the gate opens on ordinary noise (chi-square, 2 dof: P(> 10) = 0.7 %).
  require(impact_gate == 0.0 || (impact_gate >= 10.0 && std::isfinite(impact_gate)),
          p + "impact.gate",
          "must be 0 (off) or a finite value >= 10, got " + std::to_string(impact_gate));
  require(impact_force_std > 0.0 && std::isfinite(impact_force_std), p + "impact.force_std",
          "must be finite and > 0, got " + std::to_string(impact_force_std));
}

ForceEstimatorParameters ForceEstimatorParameters::fromYaml(const ParameterReader& root) {
  const ParameterReader r = root.has("force_estimator") ? root.child("force_estimator") : root;
  ForceEstimatorParameters p;
  if (r.has("unscented")) {
    const ParameterReader u = r.child("unscented");
    p.alpha = u.number("alpha", p.alpha);
    p.beta = u.number("beta", p.beta);
    p.kappa = u.number("kappa", p.kappa);
  }
  p.mrp_a = r.number("mrp_a", p.mrp_a);
  const std::string model = r.text("force_model", "random_walk");
  if (model == "random_walk") {
    p.force_model = ForceModel::kRandomWalk;
  } else if (model == "exponential_decay") {
    p.force_model = ForceModel::kExponentialDecay;
  } else {
    throw ParameterError(r.fullKey("force_model"),
                         "must be random_walk or exponential_decay, got '" + model + "'");
  }
  p.decay_time_constant = r.number("decay_time_constant", p.decay_time_constant);
  if (r.has("process_noise_density")) {
    p.process_noise_density =
        readBlock(r.child("process_noise_density"), p.process_noise_density, true);
  }
  if (r.has("measurement_std")) {
    p.measurement_std = readBlock(r.child("measurement_std"), p.measurement_std, false);
  }
  if (r.has("initial_std")) p.initial_std = readBlock(r.child("initial_std"), p.initial_std, true);
  p.max_gap = r.number("max_gap", p.max_gap);
  p.clock_reset_threshold = r.number("clock_reset_threshold", p.clock_reset_threshold);
  p.rotor_speed_timeout = r.number("rotor_speed_timeout", p.rotor_speed_timeout);
  p.quaternion_norm_tolerance = r.number("quaternion_norm_tolerance", p.quaternion_norm_tolerance);
  p.max_rotor_speed_factor = r.number("max_rotor_speed_factor", p.max_rotor_speed_factor);
  p.valid_force_std = r.number("valid_force_std", p.valid_force_std);
  p.valid_torque_std = r.number("valid_torque_std", p.valid_torque_std);
  p.stale_force_std = r.number("stale_force_std", p.stale_force_std);
  p.stale_torque_std = r.number("stale_torque_std", p.stale_torque_std);
  if (r.has("impact")) {
    const ParameterReader i = r.child("impact");
    p.impact_gate = i.number("gate", p.impact_gate);
    p.impact_force_std = i.number("force_std", p.impact_force_std);
  }
  p.validate();
  return p;
}

ForceEstimatorParameters ForceEstimatorParameters::fromYamlFile(const std::string& path) {
  return fromYaml(ParameterReader::fromFile(path));
}

}  // namespace passive_force_control::estimation
