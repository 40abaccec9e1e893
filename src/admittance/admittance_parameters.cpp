#include "passive_force_control/admittance/admittance_parameters.h"

#include <cmath>
#include <cstdio>

namespace passive_force_control::admittance {

namespace {

const std::string kRoot = "admittance";

}  // namespace

void AdmittanceAxisParameters::validate(const std::string& prefix) const {
  requirePositive(virtual_mass, prefix + ".virtual_mass");
  requireNonNegative(damping, prefix + ".damping");
  requireNonNegative(stiffness, prefix + ".stiffness");
  requireNonNegative(threshold_on, prefix + ".threshold_on");
  requireNonNegative(threshold_off, prefix + ".threshold_off");
  require(threshold_off <= threshold_on, prefix + ".threshold_off",
          "must be <= threshold_on (hysteresis)");
  requirePositive(max_deviation, prefix + ".max_deviation");
  requirePositive(max_speed, prefix + ".max_speed");
}

AdmittanceParameters::AdmittanceParameters() {
  // Yaw defaults: a torque scale about 10x smaller than the force scale.
  AdmittanceAxisParameters& yaw = axes[kAxisYaw];
  yaw.virtual_mass = 0.1;
  yaw.damping = 0.2;
  yaw.threshold_on = 0.1;
  yaw.threshold_off = 0.07;
  yaw.max_deviation = M_PI;
  yaw.max_speed = 1.0;
}

void AdmittanceParameters::validate() const {
  requirePositive(control_rate, kRoot + ".control_rate");
  for (int i = 0; i < kAdmittanceAxisCount; ++i) {
    axes[i].validate(kRoot + ".axes." + kAdmittanceAxisNames[i]);
  }
  requirePositive(calibration.duration, kRoot + ".calibration.duration");
  requireNonNegative(calibration.hover_speed, kRoot + ".calibration.hover_speed");
  requireNonNegative(calibration.hover_position_tolerance,
                     kRoot + ".calibration.hover_position_tolerance");
  requireNonNegative(calibration.hover_time, kRoot + ".calibration.hover_time");
  requirePositive(landing.force_threshold, kRoot + ".landing.force_threshold");
  requirePositive(landing.duration, kRoot + ".landing.duration");
  requirePositive(collision.force_threshold, kRoot + ".collision.force_threshold");
  require(collision.safe_position.allFinite(), kRoot + ".collision.safe_position",
          "must be finite");
  requireNonNegative(collision.retreat_distance, kRoot + ".collision.retreat_distance");
  requirePositive(stale_timeout, kRoot + ".stale_timeout");
  requirePositive(odometry_timeout, kRoot + ".odometry_timeout");
  requirePositive(max_translational_speed, kRoot + ".max_translational_speed");
  requirePositive(max_reference_lead, kRoot + ".max_reference_lead");
  if (horizontal_gate) {
    require(axes[kAxisY].threshold_on == axes[kAxisX].threshold_on &&
                axes[kAxisY].threshold_off == axes[kAxisX].threshold_off,
            kRoot + ".axes.y.threshold_on",
            "with horizontal_gate the y thresholds must equal the x thresholds");
    require(axes[kAxisY].enabled == axes[kAxisX].enabled, kRoot + ".axes.y.enabled",
            "with horizontal_gate x and y are enabled together");
  }
  // Each timer must be at least one control step, or it could never be measured.
  const double dt = controlPeriod();
  require(calibration.duration >= dt, kRoot + ".calibration.duration",
          "must be at least one control period (" + std::to_string(dt) + " s)");
  require(landing.duration >= dt, kRoot + ".landing.duration",
          "must be at least one control period (" + std::to_string(dt) + " s)");
  require(stale_timeout >= dt, kRoot + ".stale_timeout",
          "must be at least one control period (" + std::to_string(dt) + " s)");
  // Landing is a sustained force below the collision level; otherwise every touchdown would be
  // a collision.
  require(!(landing.enabled && collision.enabled) ||
              landing.force_threshold < collision.force_threshold,
          kRoot + ".landing.force_threshold", "must be below collision.force_threshold");
}

std::string AdmittanceParameters::summary() const {
  const auto& a = axes;
  char line[256];
  std::snprintf(line, sizeof(line),
                "%.0f Hz, k = [%g %g %g %g], enabled axes [%d %d %d %d], auto_engage %d, stale "
                "after %.3f s",
                control_rate, a[0].stiffness, a[1].stiffness, a[2].stiffness, a[3].stiffness,
                a[0].enabled, a[1].enabled, a[2].enabled, a[3].enabled, calibration.auto_engage,
                stale_timeout);
  return line;
}

AdmittanceParameters AdmittanceParameters::fromYaml(const ParameterReader& root) {
  const ParameterReader r = root.child(kRoot);
  AdmittanceParameters p;
  p.control_rate = r.number("control_rate");
  const ParameterReader axes = r.child("axes");
  for (int i = 0; i < kAdmittanceAxisCount; ++i) {
    const ParameterReader a = axes.child(kAdmittanceAxisNames[i]);
    AdmittanceAxisParameters& ax = p.axes[i];
    ax.enabled = a.boolean("enabled", ax.enabled);
    ax.virtual_mass = a.number("virtual_mass");
    ax.damping = a.number("damping");
    ax.stiffness = a.number("stiffness");
    ax.threshold_on = a.number("threshold_on");
    ax.threshold_off = a.number("threshold_off");
    ax.max_deviation = a.number("max_deviation");
    ax.max_speed = a.number("max_speed");
  }
  const ParameterReader c = r.child("calibration");
  p.calibration.duration = c.number("duration");
  p.calibration.auto_engage = c.boolean("auto_engage", p.calibration.auto_engage);
  p.calibration.hover_speed = c.number("hover_speed", p.calibration.hover_speed);
  p.calibration.hover_position_tolerance =
      c.number("hover_position_tolerance", p.calibration.hover_position_tolerance);
  p.calibration.hover_time = c.number("hover_time", p.calibration.hover_time);

  const ParameterReader l = r.child("landing");
  p.landing.enabled = l.boolean("enabled", p.landing.enabled);
  p.landing.force_threshold = l.number("force_threshold");
  p.landing.duration = l.number("duration");

  const ParameterReader k = r.child("collision");
  p.collision.enabled = k.boolean("enabled", p.collision.enabled);
  p.collision.force_threshold = k.number("force_threshold");
  const std::string mode = k.text("safe_mode", "retreat");
  if (mode == "fixed") {
    p.collision.safe_mode = AdmittanceCollisionParameters::SafeMode::kFixed;
    p.collision.safe_position = k.vector3("safe_position");
  } else if (mode == "retreat") {
    p.collision.safe_mode = AdmittanceCollisionParameters::SafeMode::kRetreat;
    p.collision.safe_position = k.vector3("safe_position", p.collision.safe_position);
  } else {
    throw ParameterError(k.fullKey("safe_mode"),
                         "must be 'fixed' or 'retreat', got '" + mode + "'");
  }
  p.collision.retreat_distance = k.number("retreat_distance", p.collision.retreat_distance);

  p.stale_timeout = r.number("stale_timeout", p.stale_timeout);
  p.odometry_timeout = r.number("odometry_timeout", p.odometry_timeout);
  p.max_translational_speed = r.number("max_translational_speed", p.max_translational_speed);
  p.max_reference_lead = r.number("max_reference_lead", p.max_reference_lead);
  p.horizontal_gate = r.boolean("horizontal_gate", p.horizontal_gate);
  p.resume_calibration = r.boolean("resume_calibration", p.resume_calibration);
  p.validate();
  return p;
}

AdmittanceParameters AdmittanceParameters::fromYamlFile(const std::string& path) {
  return fromYaml(ParameterReader::fromFile(path));
}

}  // namespace passive_force_control::admittance
