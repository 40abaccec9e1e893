#include "passive_force_control/sim/world_config.h"

#include "passive_force_control/sim/ground_truth.h"

#include <algorithm>
#include <cmath>
#include <filesystem>

namespace passive_force_control::sim {
namespace {

std::string resolvePath(const std::string& path, const std::string& base_directory) {
  const std::filesystem::path p(path);
  if (p.is_absolute() || base_directory.empty()) return p.lexically_normal().string();
  return (std::filesystem::path(base_directory) / p).lexically_normal().string();
}

/// A reader for element `index` of the list at `key`, with a key prefix like `actors[2]`.
ParameterReader listElement(const ParameterReader& reader, const std::string& key,
                            std::size_t index) {
  const YAML::Node element = reader.node()[key][index];
  const std::string name = reader.fullKey(key) + "[" + std::to_string(index) + "]";
  if (!element.IsMap()) throw ParameterError(name, "must be a mapping");
  return ParameterReader(element, name);
}

std::size_t listSize(const ParameterReader& reader, const std::string& key) {
  if (!reader.has(key)) return 0;
  const YAML::Node n = reader.node()[key];
  if (!n.IsSequence()) throw ParameterError(reader.fullKey(key), "must be a list");
  return n.size();
}

void require(bool ok, const std::string& key, const std::string& why) {
  if (!ok) throw ParameterError(key, why);
}

}  // namespace

EstimatorConfig EstimatorConfig::defaults(EstimatorType type) {
  EstimatorConfig c;
  c.type = type;
  if (type == EstimatorType::kVi) {
    // Visual-inertial odometry: cm-level noise, ~15 ms latency, slow drift (DESIGN.md).
    c.position_noise = 0.01;
    c.velocity_noise = 0.03;
    c.attitude_noise = 0.005;
    c.rate_noise = 0.01;
    c.latency = 0.015;
    c.position_drift = 0.002;
    c.yaw_drift = 0.001;
  }
  return c;
}

EstimatorConfig EstimatorConfig::fromYaml(const ParameterReader& r) {
  const std::string type = r.text("type", "mocap");
  EstimatorConfig c;
  if (type == "mocap") {
    c = defaults(EstimatorType::kMocap);
  } else if (type == "vi") {
    c = defaults(EstimatorType::kVi);
  } else {
    throw ParameterError(r.fullKey("type"), "must be 'mocap' or 'vi', got '" + type + "'");
  }
  c.position_noise = r.nonNegative("position_noise", c.position_noise);
  c.velocity_noise = r.nonNegative("velocity_noise", c.velocity_noise);
  c.attitude_noise = r.inRange("attitude_noise", 0.0, 0.5, c.attitude_noise);
  c.rate_noise = r.nonNegative("rate_noise", c.rate_noise);
  c.latency = r.inRange("latency", 0.0, 1.0, c.latency);
  c.position_drift = r.nonNegative("position_drift", c.position_drift);
  c.yaw_drift = r.nonNegative("yaw_drift", c.yaw_drift);
  return c;
}

AutopilotConfig AutopilotConfig::fromYaml(const ParameterReader& r) {
  AutopilotConfig c;
  c.attitude_frequency = r.positive("attitude_frequency", c.attitude_frequency);
  c.attitude_damping = r.positive("attitude_damping", c.attitude_damping);
  c.yaw_rate_gain = r.positive("yaw_rate_gain", c.yaw_rate_gain);
  c.max_tilt = r.positive("max_tilt", c.max_tilt);
  c.max_yaw_rate = r.positive("max_yaw_rate", c.max_yaw_rate);
  c.failsafe_timeout = r.positive("failsafe_timeout", c.failsafe_timeout);
  c.failsafe_hold_time = r.nonNegative("failsafe_hold_time", c.failsafe_hold_time);
  c.failsafe_descent_rate = r.positive("failsafe_descent_rate", c.failsafe_descent_rate);
  c.failsafe_vertical_gain = r.positive("failsafe_vertical_gain", c.failsafe_vertical_gain);
  try {
    c.validate();
  } catch (const ParameterError& e) {
    throw ParameterError(r.fullKey(e.key()), e.reason());
  }
  return c;
}

void AutopilotConfig::validate() const {
  const auto positive = [](double v) { return std::isfinite(v) && v > 0.0; };
  require(positive(attitude_frequency), "attitude_frequency", "must be > 0");
  // The loop runs at 1 kHz with 25 ms motors: beyond ~60 rad/s it cannot be stable.
  require(attitude_frequency <= 60.0, "attitude_frequency",
          "must be <= 60 rad/s (1 kHz loop, 25 ms motors)");
  require(positive(attitude_damping) && attitude_damping <= 3.0, "attitude_damping",
          "must be in (0, 3]");
  require(positive(yaw_rate_gain) && yaw_rate_gain <= 100.0, "yaw_rate_gain",
          "must be in (0, 100]");
  require(positive(max_tilt) && max_tilt < M_PI / 2.0, "max_tilt", "must be in (0, pi/2)");
  require(positive(max_yaw_rate), "max_yaw_rate", "must be > 0");
  require(positive(failsafe_timeout), "failsafe_timeout", "must be > 0");
  require(std::isfinite(failsafe_hold_time) && failsafe_hold_time >= 0.0, "failsafe_hold_time",
          "must be >= 0");
  require(positive(failsafe_descent_rate) && failsafe_descent_rate <= 3.0, "failsafe_descent_rate",
          "must be in (0, 3] m/s");
  require(positive(failsafe_vertical_gain), "failsafe_vertical_gain", "must be > 0");
}

Eigen::Vector3d Profile::valueAt(double t) const {
  if (times.empty()) return Eigen::Vector3d::Zero();
  if (period > 0.0 && t > times.front()) {
    t = times.front() + std::fmod(t - times.front(), period);
  }
  if (t <= times.front()) return values.front();
  if (t >= times.back()) return values.back();
  const auto upper = std::upper_bound(times.begin(), times.end(), t);
  const std::size_t i = static_cast<std::size_t>(upper - times.begin());
  const double s = (t - times[i - 1]) / (times[i] - times[i - 1]);
  return (1.0 - s) * values[i - 1] + s * values[i];
}

Profile Profile::fromYaml(const ParameterReader& r) {
  Profile p;
  p.times = r.numbers("times");
  const std::size_t n = listSize(r, "values");
  require(!p.times.empty(), r.fullKey("times"), "needs at least one keyframe");
  require(n == p.times.size(), r.fullKey("values"),
          "needs as many entries as times (" + std::to_string(p.times.size()) + "), got " +
              std::to_string(n));
  for (std::size_t i = 0; i + 1 < p.times.size(); ++i) {
    require(p.times[i + 1] > p.times[i], r.fullKey("times"), "must be strictly increasing");
  }
  const std::string values_key = r.fullKey("values");
  for (std::size_t i = 0; i < n; ++i) {
    const YAML::Node v = r.node()["values"][i];
    const std::string key = values_key + "[" + std::to_string(i) + "]";
    Eigen::Vector3d value;
    require(v.IsSequence() || v.IsScalar(), key, "must be a number or a list of 3 numbers");
    if (v.IsScalar()) {  // a scalar profile (wire length): x = value
      try {
        value = Eigen::Vector3d(v.as<double>(), 0.0, 0.0);
      } catch (const YAML::Exception&) {
        throw ParameterError(key, "must be a number");
      }
    } else {
      require(v.size() == 3, key, "must have 3 entries");
      for (int k = 0; k < 3; ++k) {
        try {
          value[k] = v[k].as<double>();
        } catch (const YAML::Exception&) {
          throw ParameterError(key, "must hold numbers");
        }
      }
    }
    require(value.allFinite(), key, "must be finite");
    p.values.push_back(value);
  }
  p.period = r.nonNegative("period", 0.0);
  require(p.period == 0.0 || p.period >= p.times.back() - p.times.front(), r.fullKey("period"),
          "must be 0 (no repeat) or at least the profile's duration");
  return p;
}

ActorConfig ActorConfig::fromYaml(const ParameterReader& r) {
  ActorConfig a;
  const std::string kind = r.text("kind");
  if (kind == "mocap_body" || kind == "hand" || kind == "wall") {
    a.kind = ActorKind::kMocapBody;
  } else if (kind == "wire_length") {
    a.kind = ActorKind::kWireLength;
  } else if (kind == "wind") {
    a.kind = ActorKind::kWind;
  } else {
    throw ParameterError(
        r.fullKey("kind"),
        "must be mocap_body (or hand, wall), wire_length or wind, got '" + kind + "'");
  }
  a.target = r.text("target");
  a.profile = Profile::fromYaml(r.child("profile"));
  a.gust_noise = r.nonNegative("gust_noise", 0.0);
  a.gust_time_constant = r.positive("gust_time_constant", a.gust_time_constant);
  if (a.kind == ActorKind::kWireLength) {
    for (const Eigen::Vector3d& v : a.profile.values) {
      require(v.x() > 0.0, r.fullKey("profile.values"), "wire lengths must be > 0");
    }
  }
  return a;
}

WorldConfig WorldConfig::fromYaml(const ParameterReader& root, const std::string& base_directory) {
  const ParameterReader r = root.has("world") ? root.child("world") : root;
  WorldConfig c;
  if (r.has("transport_n")) {
    // Generated N-vehicle transport scene; vehicles default to firefly1..N.
    const ParameterReader t = r.child("transport_n");
    TransportSceneSpec& spec = c.transport_scene;
    spec.vehicle_count = t.integer("vehicle_count");
    spec.payload_radius = t.positive("payload_radius", spec.payload_radius);
    spec.payload_mass = t.positive("payload_mass", spec.payload_mass);
    spec.payload_thickness = t.positive("payload_thickness", spec.payload_thickness);
    spec.wire_length = t.positive("wire_length", spec.wire_length);
    spec.vehicle_circle_radius = t.nonNegative("vehicle_circle_radius", spec.vehicle_circle_radius);
    spec.payload_height = t.number("payload_height", spec.payload_height);
    spec.vehicle_height = t.number("vehicle_height", spec.vehicle_height);
    try {
      transportSceneXml(spec, "");  // validates the spec
    } catch (const std::invalid_argument& e) {
      throw ParameterError(t.fullKey("vehicle_count"), e.what());
    }
    if (r.has("scene")) {
      throw ParameterError(r.fullKey("scene"), "give either scene or transport_n, not both");
    }
    c.generate_transport_scene = true;
    c.models_directory = resolvePath(r.text("models_directory"), base_directory);
    c.scene_file = "(generated transport_n)";
    if (!r.has("vehicles")) {
      for (int i = 1; i <= spec.vehicle_count; ++i) {
        VehicleConfig v;
        v.name = "firefly" + std::to_string(i);
        c.vehicles.push_back(v);
      }
    }
    if (!r.has("payload_body")) c.payload_body = "payload";
  } else {
    c.scene_file = resolvePath(r.text("scene"), base_directory);
  }
  c.firefly_parameters_file = resolvePath(r.text("firefly_parameters"), base_directory);
  const int seed = r.integer("seed", 1);
  require(seed >= 0, r.fullKey("seed"), "must be >= 0");
  c.seed = static_cast<std::uint64_t>(seed);
  c.payload_body = r.text("payload_body", c.payload_body);

  const std::size_t vehicles = listSize(r, "vehicles");
  require(vehicles > 0 || !c.vehicles.empty(), r.fullKey("vehicles"), "needs at least one vehicle");
  for (std::size_t i = 0; i < vehicles; ++i) {
    const YAML::Node n = r.node()["vehicles"][i];
    VehicleConfig v;
    if (n.IsScalar()) {  // just a name
      v.name = n.as<std::string>();
    } else {
      const ParameterReader e = listElement(r, "vehicles", i);
      v.name = e.text("name");
      v.airborne = e.boolean("airborne", true);
      if (e.has("initial_position")) {
        v.override_pose = true;
        v.initial_position = e.vector3("initial_position");
        v.initial_yaw = e.number("initial_yaw", 0.0);
      }
    }
    c.vehicles.push_back(v);
  }
  if (r.has("mismatch")) {
    const ParameterReader m = r.child("mismatch");
    c.mismatch.mass = m.inRange("mass", -0.5, 0.5, 0.0);
    c.mismatch.inertia = m.inRange("inertia", -0.5, 0.5, 0.0);
    c.mismatch.thrust_constant = m.inRange("thrust_constant", -0.5, 0.5, 0.0);
  }
  if (r.has("estimator")) c.estimator = EstimatorConfig::fromYaml(r.child("estimator"));
  if (r.has("autopilot")) c.autopilot = AutopilotConfig::fromYaml(r.child("autopilot"));
  c.rotor_speed_noise = r.nonNegative("rotor_speed_noise", c.rotor_speed_noise);
  for (std::size_t i = 0; i < listSize(r, "actors"); ++i) {
    c.actors.push_back(ActorConfig::fromYaml(listElement(r, "actors", i)));
  }
  for (std::size_t i = 0; i < listSize(r, "wires"); ++i) {
    const ParameterReader e = listElement(r, "wires", i);
    c.wire_overrides.push_back({e.text("name"), e.positive("length")});
  }
  for (std::size_t i = 0; i < listSize(r, "body_masses"); ++i) {
    const ParameterReader e = listElement(r, "body_masses", i);
    c.mass_overrides.push_back({e.text("name"), e.positive("mass")});
  }
  try {
    c.validate();
  } catch (const ParameterError& e) {
    throw ParameterError(r.fullKey(e.key()), e.reason());
  }
  return c;
}

WorldConfig WorldConfig::fromYamlFile(const std::string& path) {
  const std::string base = std::filesystem::path(path).parent_path().string();
  return fromYaml(ParameterReader::fromFile(path), base);
}

void WorldConfig::validate() const {
  require(!scene_file.empty(), "scene", "must name an MJCF file");
  require(!generate_transport_scene || !models_directory.empty(), "models_directory",
          "must name the directory of firefly.xml and common.xml");
  require(!firefly_parameters_file.empty(), "firefly_parameters", "must name a YAML file");
  require(!vehicles.empty(), "vehicles", "needs at least one vehicle");
  for (std::size_t i = 0; i < vehicles.size(); ++i) {
    const std::string key = "vehicles[" + std::to_string(i) + "]";
    require(!vehicles[i].name.empty(), key + ".name", "must not be empty");
    require(vehicles[i].initial_position.allFinite() && std::isfinite(vehicles[i].initial_yaw),
            key + ".initial_position", "must be finite");
    for (std::size_t j = 0; j < i; ++j) {
      require(vehicles[j].name != vehicles[i].name, key + ".name",
              "duplicate vehicle '" + vehicles[i].name + "'");
    }
  }
  const auto fraction = [](double f) { return std::isfinite(f) && f > -0.5 && f < 0.5; };
  require(fraction(mismatch.mass), "mismatch.mass", "must be in (-0.5, 0.5)");
  require(fraction(mismatch.inertia), "mismatch.inertia", "must be in (-0.5, 0.5)");
  require(fraction(mismatch.thrust_constant), "mismatch.thrust_constant", "must be in (-0.5, 0.5)");
  require(std::isfinite(rotor_speed_noise) && rotor_speed_noise >= 0.0, "rotor_speed_noise",
          "must be >= 0");
  const auto nonneg = [](double v) { return std::isfinite(v) && v >= 0.0; };
  require(nonneg(estimator.position_noise) && nonneg(estimator.velocity_noise) &&
              nonneg(estimator.attitude_noise) && nonneg(estimator.rate_noise) &&
              nonneg(estimator.position_drift) && nonneg(estimator.yaw_drift),
          "estimator", "noise and drift must be finite and >= 0");
  require(nonneg(estimator.latency) && estimator.latency <= 1.0, "estimator.latency",
          "must be in [0, 1] s");
  autopilot.validate();
  // Commands carry the stamp of the estimate they answer; with the estimate's latency plus one
  // control period beyond the failsafe timeout, every command would arrive stale.
  require(estimator.latency + 0.01 < autopilot.failsafe_timeout, "estimator.latency",
          "plus the 10 ms control period must stay below autopilot.failsafe_timeout");
  for (std::size_t i = 0; i < actors.size(); ++i) {
    require(!actors[i].target.empty(), "actors[" + std::to_string(i) + "].target",
            "must not be empty");
  }
}

Eigen::Vector3d physicalInertia(const Eigen::Vector3d& nominal) {
  Eigen::Vector3d j = nominal;
  // Triangle inequalities of a rigid body's principal moments; lower the offending one.
  if (j.z() > j.x() + j.y()) j.z() = j.x() + j.y();
  if (j.x() > j.y() + j.z()) j.x() = j.y() + j.z();
  if (j.y() > j.x() + j.z()) j.y() = j.x() + j.z();
  return j;
}

const char* toString(AutopilotMode mode) {
  switch (mode) {
    case AutopilotMode::kNormal:
      return "normal";
    case AutopilotMode::kFailsafeHold:
      return "failsafe_hold";
    case AutopilotMode::kFailsafeDescend:
      return "failsafe_descend";
  }
  return "unknown";
}

}  // namespace passive_force_control::sim
