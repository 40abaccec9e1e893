#include "passive_force_control/model/firefly_parameters.h"

#include <cmath>

namespace passive_force_control::model {

FireflyParameters::FireflyParameters() {
  for (int i = 0; i < kRotorCount; ++i) {
    rotor_angles[i] = (30.0 + 60.0 * i) * M_PI / 180.0;
    rotor_directions[i] = (i % 2 == 0) ? 1.0 : -1.0;
  }
}

double FireflyParameters::hoverRotorSpeed() const {
  return std::sqrt(totalMass() * gravity / (kRotorCount * thrust_constant));
}

double FireflyParameters::maxThrust() const {
  return kRotorCount * thrust_constant * max_rotor_speed * max_rotor_speed;
}

void FireflyParameters::validate() const {
  const auto require = [](bool ok, const std::string& key, const std::string& why) {
    if (!ok) throw ParameterError(key, why);
  };
  require(std::isfinite(body_mass) && body_mass > 0.0, "body_mass", "must be > 0");
  require(std::isfinite(rotor_mass) && rotor_mass >= 0.0, "rotor_mass", "must be >= 0");
  require(inertia.allFinite() && (inertia.array() > 0.0).all(), "inertia",
          "all three diagonal entries must be > 0");
  // No triangle-inequality check: the published RotorS inertia (Ixx + Iyy < Izz) violates it,
  // and the flight code only needs positive moments. The MuJoCo world, which must be physical,
  // documents how it deviates.
  require(std::isfinite(arm_length) && arm_length > 0.0, "arm_length", "must be > 0");
  require(rotor_angles.allFinite(), "rotor_angles_deg", "must be finite");
  for (int i = 0; i < kRotorCount; ++i) {
    require(rotor_directions[i] == 1.0 || rotor_directions[i] == -1.0, "rotor_directions",
            "entries must be +1 or -1");
  }
  require(std::abs(rotor_directions.sum()) < 0.5, "rotor_directions",
          "must balance (as many clockwise as counter-clockwise rotors)");
  require(std::isfinite(thrust_constant) && thrust_constant > 0.0, "thrust_constant",
          "must be > 0");
  require(std::isfinite(moment_constant) && moment_constant > 0.0, "moment_constant",
          "must be > 0");
  require(std::isfinite(motor_time_constant) && motor_time_constant > 0.0, "motor_time_constant",
          "must be > 0");
  require(std::isfinite(max_rotor_speed) && max_rotor_speed > 0.0, "max_rotor_speed",
          "must be > 0");
  require(std::isfinite(rotor_inertia) && rotor_inertia >= 0.0, "rotor_inertia", "must be >= 0");
  require(std::isfinite(drag_coefficient) && drag_coefficient >= 0.0, "drag_coefficient",
          "must be >= 0");
  require(std::isfinite(gravity) && gravity > 0.0, "gravity", "must be > 0");
  require(maxThrust() > totalMass() * gravity, "max_rotor_speed",
          "the rotors cannot lift the vehicle (max thrust below weight)");
}

FireflyParameters FireflyParameters::fromYaml(const ParameterReader& root) {
  const ParameterReader r = root.has("firefly") ? root.child("firefly") : root;
  FireflyParameters p;
  p.body_mass = r.number("body_mass");
  p.rotor_mass = r.number("rotor_mass");
  p.inertia = r.vector3("inertia");
  p.arm_length = r.number("arm_length");
  const int rotors = r.integer("rotor_count");
  if (rotors != kRotorCount) {
    throw ParameterError(r.fullKey("rotor_count"),
                         "the Firefly model has exactly 6 rotors, got " + std::to_string(rotors));
  }
  const std::vector<double> angles = r.numbers("rotor_angles_deg", kRotorCount);
  const std::vector<double> dirs = r.numbers("rotor_directions", kRotorCount);
  for (int i = 0; i < kRotorCount; ++i) {
    p.rotor_angles[i] = angles[i] * M_PI / 180.0;
    p.rotor_directions[i] = dirs[i];
  }
  p.thrust_constant = r.number("thrust_constant");
  p.moment_constant = r.number("moment_constant");
  p.motor_time_constant = r.number("motor_time_constant");
  p.max_rotor_speed = r.number("max_rotor_speed");
  p.rotor_inertia = r.number("rotor_inertia");
  p.drag_coefficient = r.number("drag_coefficient");
  p.gravity = r.number("gravity", 9.81);
  try {
    p.validate();
  } catch (const ParameterError& e) {
    throw ParameterError(r.fullKey(e.key()), e.reason());
  }
  return p;
}

FireflyParameters FireflyParameters::fromYamlFile(const std::string& path) {
  return fromYaml(ParameterReader::fromFile(path));
}

}  // namespace passive_force_control::model
