#pragma once

#include <cmath>
#include <string>

#include "passive_force_control/admittance/admittance_controller.h"
#include "passive_force_control/admittance/admittance_parameters.h"

namespace passive_force_control::admittance::test {

inline const std::string kSourceDir = PFC_SOURCE_DIR;

/// The desired hover pose the FSM tests fly to.
inline AdmittancePose hoverPose() {
  AdmittancePose d;
  d.position = Eigen::Vector3d(1.0, -2.0, 1.6);
  d.yaw = 0.3;
  return d;
}

/// A valid vehicle state at pose p, at rest.
inline AdmittanceVehicleState at(const AdmittancePose& p) {
  AdmittanceVehicleState v;
  v.valid = true;
  v.position = p.position;
  return v;
}

/// The FSM tests' controller at `control_rate` 1/dt: compliant translation (m 1.5, c 3, k 0,
/// thresholds 1.0 / 0.6 N), limits far away, a 2 s calibration, landing at 5 N for 0.5 s and
/// collisions at 20 N. Not validated: a test changes what it needs, then calls validate().
inline AdmittanceParameters fsmTestParameters(double dt, bool auto_engage) {
  AdmittanceParameters p;
  p.control_rate = 1.0 / dt;
  for (int i = 0; i < 3; ++i) {
    p.axes[i].virtual_mass = 1.5;
    p.axes[i].damping = 3.0;
    p.axes[i].stiffness = 0.0;
    p.axes[i].threshold_on = 1.0;
    p.axes[i].threshold_off = 0.6;
    p.axes[i].max_deviation = 10.0;
    p.axes[i].max_speed = 2.0;
  }
  p.calibration.duration = 2.0;
  p.calibration.auto_engage = auto_engage;
  p.landing.force_threshold = 5.0;
  p.landing.duration = 0.5;
  p.collision.force_threshold = 20.0;
  return p;
}

/// Parameters with safety limits far away, so the pure second-order law can be checked.
inline AdmittanceAxisParameters unlimitedAxis(double m, double c, double k) {
  AdmittanceAxisParameters a;
  a.virtual_mass = m;
  a.damping = c;
  a.stiffness = k;
  a.threshold_on = 0.0;
  a.threshold_off = 0.0;
  a.max_deviation = 1e9;
  a.max_speed = 1e9;
  return a;
}

/// Analytic response of m e'' + c e' + k e = F to a step F at t = 0 from rest:
/// returns (e(t), e'(t)). Written per regime, independently of the matrix exponential.
struct StepResponse {
  double e;
  double v;
};

inline StepResponse analyticStep(double m, double c, double k, double F, double t) {
  if (k == 0.0) {
    if (c == 0.0) return {F * t * t / (2.0 * m), F * t / m};  // double integrator
    const double tau = m / c;
    const double decay = std::exp(-t / tau);
    return {(F / c) * (t - tau * (1.0 - decay)), (F / c) * (1.0 - decay)};
  }
  const double wn = std::sqrt(k / m);
  const double zeta = c / (2.0 * std::sqrt(k * m));
  const double e_ss = F / k;
  if (zeta < 1.0 - 1e-12) {
    const double wd = wn * std::sqrt(1.0 - zeta * zeta);
    const double a = zeta * wn;
    const double ex = std::exp(-a * t);
    const double e = e_ss * (1.0 - ex * (std::cos(wd * t) + (a / wd) * std::sin(wd * t)));
    const double v = e_ss * ex * (wn * wn / wd) * std::sin(wd * t);
    return {e, v};
  }
  if (zeta <= 1.0 + 1e-12) {  // critical: repeated root -wn
    const double ex = std::exp(-wn * t);
    return {e_ss * (1.0 - ex * (1.0 + wn * t)), e_ss * wn * wn * t * ex};
  }
  const double s = std::sqrt(zeta * zeta - 1.0);
  const double r1 = -wn * (zeta - s);
  const double r2 = -wn * (zeta + s);
  const double e1 = std::exp(r1 * t);
  const double e2 = std::exp(r2 * t);
  return {e_ss * (1.0 + (r2 * e1 - r1 * e2) / (r1 - r2)), e_ss * (r1 * r2 * (e1 - e2)) / (r1 - r2)};
}

}  // namespace passive_force_control::admittance::test
