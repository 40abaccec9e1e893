#include "passive_force_control/mpc/linear_mpc_parameters.h"

#include <cmath>
#include <sstream>

namespace passive_force_control::mpc {
namespace {

bool finitePositive(double v) {
  return std::isfinite(v) && v > 0.0;
}
bool finiteNonNegative(double v) {
  return std::isfinite(v) && v >= 0.0;
}

template <typename Derived>
bool allNonNegative(const Eigen::MatrixBase<Derived>& m) {
  return m.allFinite() && (m.array() >= 0.0).all();
}

Eigen::Vector2d vector2(const ParameterReader& r, const std::string& key,
                        const Eigen::Vector2d& fallback) {
  if (!r.has(key)) return fallback;
  const std::vector<double> v = r.numbers(key, 2);
  return {v[0], v[1]};
}

AttitudeResponse readResponse(const ParameterReader& r, const std::string& axis,
                              const AttitudeResponse& fallback) {
  AttitudeResponse a;
  a.time_constant = r.positive(axis + "_time_constant", fallback.time_constant);
  a.gain = r.positive(axis + "_gain", fallback.gain);
  return a;
}

}  // namespace

const char* toString(MpcSolverType type) {
  switch (type) {
    case MpcSolverType::kQpOases:
      return "qpoases";
    case MpcSolverType::kProxQp:
      return "proxqp";
  }
  return "?";
}

MpcSolverType parseSolverType(const std::string& text, const std::string& key) {
  if (text == "qpoases") return MpcSolverType::kQpOases;
  if (text == "proxqp") return MpcSolverType::kProxQp;
  throw ParameterError(key, "must be qpoases or proxqp, got '" + text + "'");
}

DisturbanceSource parseDisturbanceSource(const std::string& text, const std::string& key) {
  if (text == "none") return DisturbanceSource::kNone;
  if (text == "observer") return DisturbanceSource::kObserver;
  if (text == "external_wrench") return DisturbanceSource::kExternal;
  throw ParameterError(key, "must be none, observer or external_wrench, got '" + text + "'");
}

const char* toString(DisturbanceSource source) {
  switch (source) {
    case DisturbanceSource::kNone:
      return "none";
    case DisturbanceSource::kObserver:
      return "observer";
    case DisturbanceSource::kExternal:
      return "external_wrench";
  }
  return "?";
}

void LinearMpcParameters::validate() const {
  require(horizon_steps >= 2 && horizon_steps <= 100, "horizon_steps",
          "must be in [2, 100], got " + std::to_string(horizon_steps));
  require(finitePositive(prediction_dt) && prediction_dt <= 1.0, "prediction_dt",
          "must be in (0, 1] s");
  require(finitePositive(roll.time_constant), "attitude.roll_time_constant", "must be > 0");
  require(finitePositive(pitch.time_constant), "attitude.pitch_time_constant", "must be > 0");
  require(finitePositive(roll.gain) && roll.gain <= 2.0, "attitude.roll_gain", "must be in (0, 2]");
  require(finitePositive(pitch.gain) && pitch.gain <= 2.0, "attitude.pitch_gain",
          "must be in (0, 2]");
  require(allNonNegative(linear_drag), "linear_drag", "must be three finite values >= 0");
  require(allNonNegative(q_position), "q_position", "must be >= 0");
  require(allNonNegative(q_velocity), "q_velocity", "must be >= 0");
  require(allNonNegative(q_attitude), "q_attitude", "must be >= 0");
  require(r_input.allFinite() && (r_input.array() > 0.0).all(), "r_input",
          "must be > 0 (the QP must be strictly convex)");
  require(allNonNegative(r_input_rate), "r_input_rate", "must be >= 0");
  require(finitePositive(max_roll) && max_roll <= 45.0 * M_PI / 180.0, "max_roll_deg",
          "must be in (0, 45] deg");
  require(finitePositive(max_pitch) && max_pitch <= 45.0 * M_PI / 180.0, "max_pitch_deg",
          "must be in (0, 45] deg");
  require(finitePositive(mass), "mass", "must be > 0");
  require(finitePositive(gravity), "gravity", "must be > 0");
  require(finiteNonNegative(thrust_min), "thrust_min", "must be >= 0");
  require(std::isfinite(thrust_max) && thrust_max > hoverThrust() && thrust_max > thrust_min,
          "thrust_max", "must exceed the hover thrust and thrust_min");
  require(thrust_min < hoverThrust(), "thrust_min", "must be below the hover thrust");
  require(finitePositive(yaw_gain), "yaw_gain", "must be > 0");
  require(finitePositive(max_yaw_rate), "max_yaw_rate", "must be > 0");
  require(finitePositive(observer_time_constant), "disturbance.observer_time_constant",
          "must be > 0");
  require(finitePositive(max_disturbance_accel), "disturbance.max_acceleration", "must be > 0");
  require(finitePositive(external_wrench_timeout), "disturbance.external_wrench_timeout",
          "must be > 0");
  require(finitePositive(attitude_bias_time_constant), "disturbance.attitude_bias_time_constant",
          "must be > 0");
  require(finitePositive(max_attitude_bias) && max_attitude_bias < max_roll &&
              max_attitude_bias < max_pitch,
          "disturbance.max_attitude_bias", "must be > 0 and below the roll/pitch limits");
  require(max_solver_iterations >= 1, "max_solver_iterations", "must be >= 1");
}

LinearMpcParameters LinearMpcParameters::defaultsFor(const model::FireflyParameters& vehicle) {
  LinearMpcParameters p;
  p.mass = vehicle.totalMass();
  p.gravity = vehicle.gravity;
  // Eq. 4 linearized at hover: F = -k_drag * 6 * n_hover * v_xy; no vertical rotor drag.
  const double drag_xy = vehicle.drag_coefficient * model::kRotorCount * vehicle.hoverRotorSpeed() /
                         vehicle.totalMass();
  p.linear_drag = Eigen::Vector3d(drag_xy, drag_xy, 0.0);
  p.thrust_min = 0.1 * vehicle.maxThrust();
  p.thrust_max = 0.9 * vehicle.maxThrust();
  return p;
}

LinearMpcParameters LinearMpcParameters::fromYaml(const ParameterReader& root,
                                                  const model::FireflyParameters& vehicle) {
  const ParameterReader r = root.has("linear_mpc") ? root.child("linear_mpc") : root;
  LinearMpcParameters p = defaultsFor(vehicle);
  {
    p.horizon_steps = r.integer("horizon_steps", p.horizon_steps);
    p.prediction_dt = r.positive("prediction_dt", p.prediction_dt);
    if (r.has("attitude")) {
      const ParameterReader a = r.child("attitude");
      p.roll = readResponse(a, "roll", p.roll);
      p.pitch = readResponse(a, "pitch", p.pitch);
    }
    p.linear_drag = r.vector3("linear_drag", p.linear_drag);
    p.q_position = r.vector3("q_position", p.q_position);
    p.q_velocity = r.vector3("q_velocity", p.q_velocity);
    p.q_attitude = vector2(r, "q_attitude", p.q_attitude);
    p.r_input = r.vector3("r_input", p.r_input);
    p.r_input_rate = r.vector3("r_input_rate", p.r_input_rate);
    p.max_roll = r.positive("max_roll_deg", p.max_roll * 180.0 / M_PI) * M_PI / 180.0;
    p.max_pitch = r.positive("max_pitch_deg", p.max_pitch * 180.0 / M_PI) * M_PI / 180.0;
    const double max_thrust = vehicle.maxThrust();
    p.thrust_min = max_thrust * r.inRange("thrust_min_fraction", 0.0, 1.0, 0.1);
    p.thrust_max = max_thrust * r.inRange("thrust_max_fraction", 0.0, 1.0, 0.9);
    p.yaw_gain = r.positive("yaw_gain", p.yaw_gain);
    p.max_yaw_rate = r.positive("max_yaw_rate", p.max_yaw_rate);
    if (r.has("disturbance")) {
      const ParameterReader d = r.child("disturbance");
      p.disturbance_source =
          parseDisturbanceSource(d.text("source", "observer"), d.fullKey("source"));
      p.observer_time_constant = d.positive("observer_time_constant", p.observer_time_constant);
      p.max_disturbance_accel = d.positive("max_acceleration", p.max_disturbance_accel);
      p.external_wrench_timeout = d.positive("external_wrench_timeout", p.external_wrench_timeout);
      p.attitude_bias_time_constant =
          d.positive("attitude_bias_time_constant", p.attitude_bias_time_constant);
      p.max_attitude_bias = d.positive("max_attitude_bias", p.max_attitude_bias);
      p.admittance_known_force = d.boolean("admittance_known_force", p.admittance_known_force);
    }
    p.solver = parseSolverType(r.text("solver", "qpoases"), r.fullKey("solver"));
    p.warm_start = r.boolean("warm_start", p.warm_start);
    p.max_solver_iterations = r.integer("max_solver_iterations", p.max_solver_iterations);
  }
  try {
    p.validate();
  } catch (const ParameterError& e) {
    // validate() names keys relative to the mapping: prefix them with the YAML path.
    throw ParameterError(r.fullKey(e.key()), e.reason());
  }
  return p;
}

LinearMpcParameters LinearMpcParameters::fromYamlFile(const std::string& path,
                                                      const model::FireflyParameters& vehicle) {
  return fromYaml(ParameterReader::fromFile(path), vehicle);
}

}  // namespace passive_force_control::mpc
