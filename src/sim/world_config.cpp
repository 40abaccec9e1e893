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

}  // namespace

EstimatorConfig EstimatorConfig::defaults(EstimatorType type) {
  EstimatorConfig c;
  c.type = type;
  if (type == EstimatorType::kVi) {
    // Visual-inertial odometry: cm-level noise, ~15 ms latency, slow drift (docs/sim.md).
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

EstimatorConfig EstimatorConfig::fromPreset(EstimatorType type, EstimatorPreset preset) {
  return preset == EstimatorPreset::kRealistic ? realistic(type) : defaults(type);
}

EstimatorConfig EstimatorConfig::realistic(EstimatorType type) {
  EstimatorConfig c = defaults(type);
  c.preset = EstimatorPreset::kRealistic;
  if (type == EstimatorType::kMocap) {
    // Motion capture: static error ~0.15 mm, latency 6-7 ms at 200 Hz (Merriaux et al. 2017).
    c.position_noise = 0.00015;
    c.velocity_noise = 0.003;  // differentiated 0.15 mm positions, smoothed (assumed)
    c.attitude_noise = 0.001;
    c.rate_noise = 0.005;
    c.latency = 0.007;
  } else {
    // VI: white parts as before plus correlated errors (docs/sim.md): a position error of 1 cm
    // whose derivative is a 0.02 m/s velocity error (tau 0.5 s), attitude error 0.005 rad over
    // 5 s, drift as before, 15 ms latency.
    c.velocity_noise = 0.01;
    c.attitude_noise = 0.002;
    c.velocity_error = 0.02;
    c.velocity_error_time_constant = 0.5;
    c.attitude_error = 0.005;
    c.attitude_error_time_constant = 5.0;
    c.jump_position = 0.05;  // the size of a relocalisation jump, when jump_rate > 0
    c.jump_yaw = 0.01;
  }
  return c;
}

EstimatorConfig EstimatorConfig::fromYaml(const ParameterReader& r) {
  const std::string type_name = r.text("type", "mocap");
  EstimatorType type = EstimatorType::kMocap;
  if (type_name == "vi") {
    type = EstimatorType::kVi;
  } else if (type_name != "mocap") {
    throw ParameterError(r.fullKey("type"), "must be 'mocap' or 'vi', got '" + type_name + "'");
  }
  const std::string preset = r.text("preset", "ideal");
  EstimatorConfig c;
  if (preset == "ideal") {
    c = defaults(type);
  } else if (preset == "realistic") {
    c = realistic(type);
  } else {
    throw ParameterError(r.fullKey("preset"),
                         "must be 'ideal' or 'realistic', got '" + preset + "'");
  }
  c.position_noise = r.nonNegative("position_noise", c.position_noise);
  c.velocity_noise = r.nonNegative("velocity_noise", c.velocity_noise);
  c.attitude_noise = r.inRange("attitude_noise", 0.0, 0.5, c.attitude_noise);
  c.rate_noise = r.nonNegative("rate_noise", c.rate_noise);
  c.latency = r.inRange("latency", 0.0, 1.0, c.latency);
  c.position_drift = r.nonNegative("position_drift", c.position_drift);
  c.yaw_drift = r.nonNegative("yaw_drift", c.yaw_drift);
  c.velocity_error = r.nonNegative("velocity_error", c.velocity_error);
  c.velocity_error_time_constant =
      r.positive("velocity_error_time_constant", c.velocity_error_time_constant);
  c.attitude_error = r.inRange("attitude_error", 0.0, 0.5, c.attitude_error);
  c.attitude_error_time_constant =
      r.positive("attitude_error_time_constant", c.attitude_error_time_constant);
  c.jump_rate = r.nonNegative("jump_rate", c.jump_rate);
  c.jump_position = r.nonNegative("jump_position", c.jump_position);
  c.jump_yaw = r.nonNegative("jump_yaw", c.jump_yaw);
  try {
    c.validate();
  } catch (const ParameterError& e) {
    throw ParameterError(r.fullKey(e.key()), e.reason());
  }
  return c;
}

void EstimatorConfig::validate() const {
  const auto nonneg = [](double v) { return std::isfinite(v) && v >= 0.0; };
  const auto positive = [](double v) { return std::isfinite(v) && v > 0.0; };
  require(nonneg(position_noise), "position_noise", "must be finite and >= 0");
  require(nonneg(velocity_noise), "velocity_noise", "must be finite and >= 0");
  require(nonneg(attitude_noise) && attitude_noise <= 0.5, "attitude_noise",
          "must be in [0, 0.5] rad");
  require(nonneg(rate_noise), "rate_noise", "must be finite and >= 0");
  require(nonneg(latency) && latency <= 1.0, "latency", "must be in [0, 1] s");
  require(nonneg(position_drift), "position_drift", "must be finite and >= 0");
  require(nonneg(yaw_drift), "yaw_drift", "must be finite and >= 0");
  require(nonneg(velocity_error), "velocity_error", "must be finite and >= 0");
  require(positive(velocity_error_time_constant), "velocity_error_time_constant", "must be > 0");
  require(nonneg(attitude_error) && attitude_error <= 0.5, "attitude_error",
          "must be in [0, 0.5] rad");
  require(positive(attitude_error_time_constant), "attitude_error_time_constant", "must be > 0");
  require(nonneg(jump_rate) && jump_rate <= 100.0, "jump_rate", "must be in [0, 100] 1/s");
  require(nonneg(jump_position), "jump_position", "must be finite and >= 0");
  require(nonneg(jump_yaw) && jump_yaw <= 1.0, "jump_yaw", "must be in [0, 1] rad");
}

ImuConfig ImuConfig::fromYaml(const ParameterReader& r) {
  ImuConfig c;
  c.enabled = r.boolean("enabled", true);
  c.gyro_noise_density = r.nonNegative("gyro_noise_density", c.gyro_noise_density);
  c.gyro_bias_random_walk = r.nonNegative("gyro_bias_random_walk", c.gyro_bias_random_walk);
  c.gyro_initial_bias = r.nonNegative("gyro_initial_bias", c.gyro_initial_bias);
  c.attitude_reference_noise =
      r.nonNegative("attitude_reference_noise", c.attitude_reference_noise);
  c.filter_time_constant = r.positive("filter_time_constant", c.filter_time_constant);
  try {
    c.validate();
  } catch (const ParameterError& e) {
    throw ParameterError(r.fullKey(e.key()), e.reason());
  }
  return c;
}

void ImuConfig::validate() const {
  const auto nonneg = [](double v) { return std::isfinite(v) && v >= 0.0; };
  require(nonneg(gyro_noise_density), "gyro_noise_density", "must be finite and >= 0");
  require(nonneg(gyro_bias_random_walk), "gyro_bias_random_walk", "must be finite and >= 0");
  require(nonneg(gyro_initial_bias) && gyro_initial_bias <= 0.5, "gyro_initial_bias",
          "must be in [0, 0.5] rad/s");
  require(nonneg(attitude_reference_noise) && attitude_reference_noise <= 0.5,
          "attitude_reference_noise", "must be in [0, 0.5] rad");
  // Below ~10 physics steps the filter is the reference: no point; above 100 s it never
  // corrects the gyro bias within a flight.
  require(std::isfinite(filter_time_constant) && filter_time_constant >= 0.01 &&
              filter_time_constant <= 100.0,
          "filter_time_constant", "must be in [0.01, 100] s");
}

ForceSensorConfig ForceSensorConfig::fromYaml(const ParameterReader& r) {
  ForceSensorConfig c;
  c.enabled = r.boolean("enabled", c.enabled);
  c.rate = r.positive("rate", c.rate);
  c.filter_cutoff = r.nonNegative("filter_cutoff", c.filter_cutoff);
  c.noise_xy = r.nonNegative("noise_xy", c.noise_xy);
  c.noise_z = r.nonNegative("noise_z", c.noise_z);
  c.resolution_xy = r.nonNegative("resolution_xy", c.resolution_xy);
  c.resolution_z = r.nonNegative("resolution_z", c.resolution_z);
  c.range_xy = r.positive("range_xy", c.range_xy);
  c.range_z_tension = r.positive("range_z_tension", c.range_z_tension);
  c.range_z_compression = r.positive("range_z_compression", c.range_z_compression);
  try {
    c.validate();
  } catch (const ParameterError& e) {
    throw ParameterError(r.fullKey(e.key()), e.reason());
  }
  return c;
}

void ForceSensorConfig::validate() const {
  const auto nonneg = [](double v) { return std::isfinite(v) && v >= 0.0; };
  const auto positive = [](double v) { return std::isfinite(v) && v > 0.0; };
  require(positive(rate) && rate <= 1000.0, "rate", "must be in (0, 1000] Hz (1 kHz physics)");
  require(nonneg(filter_cutoff) && filter_cutoff <= 500.0, "filter_cutoff",
          "must be 0 (none) or in (0, 500] Hz");
  require(nonneg(noise_xy), "noise_xy", "must be finite and >= 0");
  require(nonneg(noise_z), "noise_z", "must be finite and >= 0");
  require(nonneg(resolution_xy), "resolution_xy", "must be finite and >= 0");
  require(nonneg(resolution_z), "resolution_z", "must be finite and >= 0");
  require(positive(range_xy), "range_xy", "must be > 0");
  require(positive(range_z_tension), "range_z_tension", "must be > 0");
  require(positive(range_z_compression), "range_z_compression", "must be > 0");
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
  if (r.has("arm")) {
    require(a.kind == ActorKind::kMocapBody, r.fullKey("arm"), "only a hand actor has an arm");
    const ParameterReader arm = r.child("arm");
    a.arm = true;
    a.arm_mass = arm.nonNegative("mass", a.arm_mass);
    a.arm_stiffness = arm.positive("stiffness", a.arm_stiffness);
    a.arm_damping = arm.nonNegative("damping", a.arm_damping);
  }
  if (a.kind == ActorKind::kWireLength) {
    for (const Eigen::Vector3d& v : a.profile.values) {
      require(v.x() > 0.0, r.fullKey("profile.values"), "wire lengths must be > 0");
    }
  }
  return a;
}

/// `transport_n`: the generated N-vehicle transport scene; vehicles default to firefly1..N. The
/// lift check uses the vehicles' nominal mass and maximum thrust (firefly_parameters).
static void readTransportScene(const ParameterReader& r, const std::string& base_directory,
                               WorldConfig* c) {
  const ParameterReader t = r.child("transport_n");
  TransportSceneSpec& spec = c->transport_scene;
  spec.vehicle_count = t.integer("vehicle_count");
  const std::string shape = t.text("shape", "disc");
  if (!payloadShapeFromString(shape, &spec.shape)) {
    throw ParameterError(t.fullKey("shape"), "must be disc or plate, got '" + shape + "'");
  }
  spec.payload_radius = t.positive("payload_radius", spec.payload_radius);
  if (t.has("payload_size")) {
    const std::vector<double> size = t.numbers("payload_size", 2);
    spec.payload_length = size[0];
    spec.payload_width = size[1];
  }
  spec.payload_mass = t.positive("payload_mass", spec.payload_mass);
  spec.payload_thickness = t.positive("payload_thickness", spec.payload_thickness);
  spec.wire_length = t.positive("wire_length", spec.wire_length);
  spec.vehicle_offset = t.nonNegative("vehicle_offset", spec.vehicle_offset);
  spec.payload_height = t.number("payload_height", spec.payload_height);
  spec.vehicle_height = t.number("vehicle_height", spec.vehicle_height);
  spec.min_thrust_margin = t.inRange("min_thrust_margin", 0.0, 0.99, spec.min_thrust_margin);
  if (t.has("attachments")) {
    const YAML::Node list = t.node()["attachments"];
    if (!list.IsSequence()) {
      throw ParameterError(t.fullKey("attachments"), "must be a list of [x, y] points");
    }
    for (std::size_t i = 0; i < list.size(); ++i) {
      const YAML::Node p = list[i];
      double x = NAN, y = NAN;
      try {
        if (p.IsSequence() && p.size() == 2) {
          x = p[0].as<double>();
          y = p[1].as<double>();
        }
      } catch (const YAML::Exception&) {
      }
      if (!std::isfinite(x) || !std::isfinite(y)) {
        throw ParameterError(t.fullKey("attachments"),
                             "point " + std::to_string(i + 1) + " must be [x, y] in m");
      }
      spec.attachments.emplace_back(x, y);
    }
  }
  const model::FireflyParameters vehicle =
      model::FireflyParameters::fromYamlFile(c->firefly_parameters_file);
  spec.vehicle_mass = vehicle.totalMass();
  spec.vehicle_max_thrust = vehicle.maxThrust();
  spec.gravity = vehicle.gravity;
  try {
    transportSceneXml(spec, "");  // validates the spec
  } catch (const std::invalid_argument& e) {
    // Name the key the refusal is about.
    const std::string what = e.what();
    const char* key = what.find("attachment") != std::string::npos    ? "attachments"
                      : what.find("cannot lift") != std::string::npos ? "payload_mass"
                                                                      : "vehicle_count";
    throw ParameterError(t.fullKey(key), what);
  }
  if (r.has("scene")) {
    throw ParameterError(r.fullKey("scene"), "give either scene or transport_n, not both");
  }
  c->generate_transport_scene = true;
  c->models_directory = resolvePath(r.text("models_directory"), base_directory);
  c->scene_file = "(generated transport_n)";
  if (!r.has("vehicles")) {
    for (int i = 1; i <= spec.vehicle_count; ++i) {
      VehicleConfig v;
      v.name = "firefly" + std::to_string(i);
      c->vehicles.push_back(v);
    }
  }
  if (!r.has("payload_body")) c->payload_body = "payload";
}

WorldConfig WorldConfig::fromYaml(const ParameterReader& root, const std::string& base_directory) {
  const ParameterReader r = root.has("world") ? root.child("world") : root;
  WorldConfig c;
  c.firefly_parameters_file = resolvePath(r.text("firefly_parameters"), base_directory);
  if (r.has("transport_n")) {
    readTransportScene(r, base_directory, &c);
  } else {
    c.scene_file = resolvePath(r.text("scene"), base_directory);
  }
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
    c.mismatch.rotor_drag = m.inRange("rotor_drag", -0.5, 0.5, 0.0);
    c.mismatch.motor_time_constant = m.inRange("motor_time_constant", -0.5, 0.5, 0.0);
  }
  if (r.has("estimator")) c.estimator = EstimatorConfig::fromYaml(r.child("estimator"));
  if (r.has("autopilot")) c.autopilot = AutopilotConfig::fromYaml(r.child("autopilot"));
  if (r.has("imu")) c.imu = ImuConfig::fromYaml(r.child("imu"));
  if (r.has("force_sensor")) c.force_sensor = ForceSensorConfig::fromYaml(r.child("force_sensor"));
  c.rotor_speed_noise = r.nonNegative("rotor_speed_noise", c.rotor_speed_noise);
  c.rotor_speed_quantization =
      r.nonNegative("rotor_speed_quantization", c.rotor_speed_quantization);
  c.rotor_speed_rate = r.positive("rotor_speed_rate", c.rotor_speed_rate);
  c.battery_sag = r.nonNegative("battery_sag", c.battery_sag);
  for (std::size_t i = 0; i < listSize(r, "actors"); ++i) {
    c.actors.push_back(ActorConfig::fromYaml(listElement(r, "actors", i)));
  }
  for (std::size_t i = 0; i < listSize(r, "wires"); ++i) {
    const ParameterReader e = listElement(r, "wires", i);
    c.wire_overrides.push_back({e.text("name"), e.positive("length"),
                                e.nonNegative("stiffness", 0.0), e.nonNegative("damping", 0.0)});
  }
  for (std::size_t i = 0; i < listSize(r, "body_masses"); ++i) {
    const ParameterReader e = listElement(r, "body_masses", i);
    c.mass_overrides.push_back({e.text("name"), e.positive("mass")});
  }
  for (std::size_t i = 0; i < listSize(r, "faults"); ++i) {
    c.faults.push_back(FaultConfig::fromYaml(listElement(r, "faults", i)));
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
  require(fraction(mismatch.rotor_drag), "mismatch.rotor_drag", "must be in (-0.5, 0.5)");
  require(fraction(mismatch.motor_time_constant), "mismatch.motor_time_constant",
          "must be in (-0.5, 0.5)");
  require(std::isfinite(rotor_speed_noise) && rotor_speed_noise >= 0.0, "rotor_speed_noise",
          "must be >= 0");
  const auto nonneg = [](double v) { return std::isfinite(v) && v >= 0.0; };
  require(nonneg(rotor_speed_quantization) && rotor_speed_quantization <= 100.0,
          "rotor_speed_quantization", "must be in [0, 100] rad/s");
  require(std::isfinite(rotor_speed_rate) && rotor_speed_rate > 0.0 && rotor_speed_rate <= 1000.0,
          "rotor_speed_rate", "must be in (0, 1000] Hz (1 kHz physics)");
  require(std::isfinite(battery_sag) && battery_sag >= 0.0 && battery_sag < 0.5, "battery_sag",
          "must be in [0, 0.5) (thrust fraction lost per 600 s)");
  const auto prefixed = [](const char* prefix, auto validate) {
    try {
      validate();
    } catch (const ParameterError& e) {
      throw ParameterError(std::string(prefix) + e.key(), e.reason());
    }
  };
  prefixed("estimator.", [this] { estimator.validate(); });
  prefixed("imu.", [this] { imu.validate(); });
  prefixed("force_sensor.", [this] { force_sensor.validate(); });
  autopilot.validate();
  // Commands carry the stamp of the estimate they answer; with the estimate's latency plus one
  // control period beyond the failsafe timeout, every command would arrive stale.
  require(estimator.latency + 0.01 < autopilot.failsafe_timeout, "estimator.latency",
          "plus the 10 ms control period must stay below autopilot.failsafe_timeout");
  for (std::size_t i = 0; i < actors.size(); ++i) {
    const std::string key = "actors[" + std::to_string(i) + "]";
    const ActorConfig& a = actors[i];
    require(!a.target.empty(), key + ".target", "must not be empty");
    require(std::isfinite(a.gust_noise) && a.gust_noise >= 0.0, key + ".gust_noise",
            "must be >= 0");
    require(std::isfinite(a.gust_time_constant) && a.gust_time_constant > 0.0,
            key + ".gust_time_constant", "must be > 0");
    if (a.arm) {
      // Explicit spring on a body of >= 0.05 kg at 1 kHz: beyond 2e4 N/m it is not stable.
      require(std::isfinite(a.arm_stiffness) && a.arm_stiffness > 0.0 && a.arm_stiffness <= 2e4,
              key + ".arm.stiffness", "must be in (0, 2e4] N/m");
      require(std::isfinite(a.arm_damping) && a.arm_damping >= 0.0 && a.arm_damping <= 200.0,
              key + ".arm.damping", "must be in [0, 200] N s/m");
      require(std::isfinite(a.arm_mass) && (a.arm_mass == 0.0 || a.arm_mass >= 0.05) &&
                  a.arm_mass <= 20.0,
              key + ".arm.mass", "must be 0 (the MJCF's) or in [0.05, 20] kg");
    }
  }
  for (std::size_t i = 0; i < wire_overrides.size(); ++i) {
    const std::string key = "wires[" + std::to_string(i) + "]";
    const WireOverride& w = wire_overrides[i];
    require(std::isfinite(w.length) && w.length > 0.0, key + ".length", "must be > 0");
    // Explicit spring at 1 kHz on bodies of >= ~0.3 kg: beyond 2e4 N/m it is not stable.
    require(std::isfinite(w.stiffness) && w.stiffness >= 0.0 && w.stiffness <= 2e4,
            key + ".stiffness", "must be 0 (MuJoCo's limit) or in (0, 2e4] N/m");
    require(std::isfinite(w.damping) && w.damping >= 0.0 && w.damping <= 100.0, key + ".damping",
            "must be in [0, 100] N s/m");
    require(w.stiffness > 0.0 || w.damping == 0.0, key + ".damping",
            "needs stiffness > 0 (an elastic wire)");
  }
  for (std::size_t i = 0; i < faults.size(); ++i) {
    const std::string key = "faults[" + std::to_string(i) + "].";
    try {
      faults[i].validate();
    } catch (const ParameterError& e) {
      throw ParameterError(key + e.key(), e.reason());
    }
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
