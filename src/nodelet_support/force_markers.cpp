#include "passive_force_control/nodelet_support/force_markers.h"

#include <tf2_eigen/tf2_eigen.h>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "passive_force_control/model/parameter_error.h"

namespace passive_force_control {
namespace nodelet_support {

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr int kArcSegments = 24;
constexpr double kMinScale = 1e-3;  // rviz warns about (and hides) zero-scale markers
// The estimate is a wide translucent arrow, the truth a thin opaque one inside it: both stay
// visible where they agree.
constexpr double kEstimatedShaft = 0.05;  // m
constexpr double kTrueShaft = 0.025;      // m

bool finite(const Eigen::Vector3d& v) {
  return v.allFinite();
}

Eigen::Vector3d toEigen(const geometry_msgs::Point& p) {
  return {p.x, p.y, p.z};
}
Eigen::Vector3d toEigen(const geometry_msgs::Vector3& v) {
  return {v.x, v.y, v.z};
}

void setColour(const MarkerColour& c, visualization_msgs::Marker* m) {
  m->color.r = c.r;
  m->color.g = c.g;
  m->color.b = c.b;
  m->color.a = c.a;
}

class Builder {
 public:
  Builder(const VehicleMarkerSettings& s, visualization_msgs::MarkerArray* out) : s_(s), out_(out) {
    out_->markers.clear();
    out_->markers.resize(static_cast<std::size_t>(VehicleMarkerKind::kCount));
    for (int k = 0; k < static_cast<int>(VehicleMarkerKind::kCount); ++k) {
      visualization_msgs::Marker& m = out_->markers[k];
      m.ns = s_.mav + "/" + toString(static_cast<VehicleMarkerKind>(k));
      m.id = k;
      m.header.frame_id = s_.world_frame;
      m.action = visualization_msgs::Marker::DELETE;
      m.pose.orientation.w = 1.0;
    }
  }

  // Turns marker `kind` into an ADD of `type`, stamped `stamp`.
  visualization_msgs::Marker& add(VehicleMarkerKind kind, int type, const ros::Time& stamp) {
    visualization_msgs::Marker& m = out_->markers[static_cast<int>(kind)];
    m.action = visualization_msgs::Marker::ADD;
    m.type = type;
    m.header.stamp = stamp;
    return m;
  }

  // An arrow from `origin` along scale * force, capped at max_arrow_length.
  void forceArrow(VehicleMarkerKind kind, const Eigen::Vector3d& origin,
                  const Eigen::Vector3d& force, const ros::Time& stamp, const MarkerColour& c,
                  double shaft) {
    Eigen::Vector3d arrow = s_.force_scale * force;
    const double length = arrow.norm();
    if (length > s_.max_arrow_length) arrow *= s_.max_arrow_length / length;
    visualization_msgs::Marker& m = add(kind, visualization_msgs::Marker::ARROW, stamp);
    m.points = {tf2::toMsg(origin), tf2::toMsg(Eigen::Vector3d(origin + arrow))};
    // Shaft and head diameter, head length: thick enough to be seen from 8 m away.
    m.scale.x = shaft;
    m.scale.y = 2.2 * shaft;
    m.scale.z = 0.08;
    setColour(c, &m);
  }

  // The yaw torque: an arc of angle torque_scale * tau in the horizontal plane around the
  // vehicle, counter-clockwise (seen from above) for a positive torque, with a head.
  void torqueArc(const Eigen::Vector3d& centre, double tau, const ros::Time& stamp) {
    const double angle = std::clamp(s_.torque_scale * tau, -1.9 * kPi, 1.9 * kPi);
    if (std::abs(angle) < 1e-3) return;  // nothing to draw: stays a DELETE
    visualization_msgs::Marker& arc =
        add(VehicleMarkerKind::kYawTorque, visualization_msgs::Marker::LINE_STRIP, stamp);
    arc.scale.x = 0.02;
    setColour(kTorqueColour, &arc);
    const auto at = [&](double a) {
      return Eigen::Vector3d(centre +
                             s_.torque_radius * Eigen::Vector3d(std::cos(a), std::sin(a), 0));
    };
    for (int i = 0; i <= kArcSegments; ++i)
      arc.points.push_back(tf2::toMsg(at(angle * i / kArcSegments)));
    // The head: a short arrow along the tangent at the arc's end.
    const Eigen::Vector3d end = at(angle);
    const Eigen::Vector3d tangent =
        (angle > 0 ? 1.0 : -1.0) * Eigen::Vector3d(-std::sin(angle), std::cos(angle), 0.0);
    visualization_msgs::Marker& head =
        add(VehicleMarkerKind::kYawTorqueHead, visualization_msgs::Marker::ARROW, stamp);
    head.points = {tf2::toMsg(Eigen::Vector3d(end - 0.02 * tangent)),
                   tf2::toMsg(Eigen::Vector3d(end + 0.08 * tangent))};
    head.scale.x = 0.02;
    head.scale.y = 0.06;
    head.scale.z = 0.08;
    setColour(kTorqueColour, &head);
  }

  // The force covariance (the first 3x3 block) as an ellipsoid of covariance_sigma standard
  // deviations, drawn at the arrow's scale around its tip. Not positive semi-definite: none.
  void covariance(const Eigen::Vector3d& tip, const Eigen::Matrix3d& P, const ros::Time& stamp) {
    if (!P.allFinite() || !P.isApprox(P.transpose(), 1e-6)) return;
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(P);
    if (eig.info() != Eigen::Success || eig.eigenvalues().minCoeff() < 0.0) return;
    Eigen::Matrix3d axes = eig.eigenvectors();
    if (axes.determinant() < 0) axes.col(2) *= -1.0;  // a rotation, not a reflection
    visualization_msgs::Marker& m =
        add(VehicleMarkerKind::kCovariance, visualization_msgs::Marker::SPHERE, stamp);
    m.pose.position = tf2::toMsg(tip);
    m.pose.orientation = tf2::toMsg(Eigen::Quaterniond(axes).normalized());
    const Eigen::Vector3d diameter =
        2.0 * s_.covariance_sigma * s_.force_scale * eig.eigenvalues().cwiseSqrt();
    m.scale.x = std::max(diameter.x(), kMinScale);
    m.scale.y = std::max(diameter.y(), kMinScale);
    m.scale.z = std::max(diameter.z(), kMinScale);
    setColour({0.1F, 0.85F, 0.1F, 0.3F}, &m);
  }

 private:
  const VehicleMarkerSettings& s_;
  visualization_msgs::MarkerArray* out_;
};

bool finiteWrench(const geometry_msgs::WrenchStamped& w) {
  return finite(toEigen(w.wrench.force)) && std::isfinite(w.wrench.torque.z);
}

std::string stateText(const AdmittanceStatus* status) {
  if (status == nullptr) return "no FSM";
  char buffer[64];
  if (status->state == AdmittanceStatus::CALIBRATING) {
    std::snprintf(buffer, sizeof(buffer), "calibrating %.0f%%",
                  100.0 * std::clamp(status->calibration_progress, 0.0, 1.0));
    return buffer;
  }
  if (status->landing_progress > 0.0 && std::isfinite(status->landing_progress)) {
    std::snprintf(buffer, sizeof(buffer), "landing %.0f%%",
                  100.0 * std::min(status->landing_progress, 1.0));
    return buffer;
  }
  switch (status->state) {
    case AdmittanceStatus::IDLE:
      return "idle";
    case AdmittanceStatus::ENGAGED:
      return status->stale_wrench ? "engaged (stale)" : "engaged";
    case AdmittanceStatus::COLLISION:
      return "COLLISION";
    default:
      return "state ?";
  }
}

}  // namespace

const char* toString(VehicleMarkerKind kind) {
  switch (kind) {
    case VehicleMarkerKind::kEstimatedForce:
      return "estimated_force";
    case VehicleMarkerKind::kTrueForce:
      return "true_force";
    case VehicleMarkerKind::kYawTorque:
      return "yaw_torque";
    case VehicleMarkerKind::kYawTorqueHead:
      return "yaw_torque_head";
    case VehicleMarkerKind::kCovariance:
      return "covariance";
    case VehicleMarkerKind::kText:
      return "state";
    case VehicleMarkerKind::kReference:
      return "reference";
    case VehicleMarkerKind::kSpring:
      return "spring";
    case VehicleMarkerKind::kPrediction:
      return "prediction";
    case VehicleMarkerKind::kCount:
      break;
  }
  return "unknown";
}

MarkerColour stateColour(int state) {
  switch (state) {
    case AdmittanceStatus::IDLE:
      return {0.6F, 0.6F, 0.6F, 1.0F};
    case AdmittanceStatus::CALIBRATING:
      return {0.95F, 0.85F, 0.0F, 1.0F};
    case AdmittanceStatus::ENGAGED:
      return {0.1F, 0.9F, 0.3F, 1.0F};
    case AdmittanceStatus::COLLISION:
      return {1.0F, 0.1F, 0.1F, 1.0F};
    default:
      return {1.0F, 1.0F, 1.0F, 1.0F};
  }
}

void VehicleMarkerSettings::validate(const std::string& prefix) const {
  const auto positive = [&prefix](double v, const char* key) {
    if (!(std::isfinite(v) && v > 0.0))
      throw ParameterError(prefix + key, "must be > 0 and finite");
  };
  positive(force_scale, "force_scale");
  positive(torque_scale, "torque_scale");
  positive(torque_radius, "torque_radius");
  positive(max_arrow_length, "max_arrow_length");
  positive(covariance_sigma, "covariance_sigma");
  positive(text_height, "text_height");
  if (!std::isfinite(text_offset)) throw ParameterError(prefix + "text_offset", "must be finite");
  if (!(rate > 0.0 && rate <= 100.0))
    throw ParameterError(prefix + "rate", "must be in (0, 100] Hz");
  if (world_frame.empty()) throw ParameterError(prefix + "world_frame", "must not be empty");
}

void buildVehicleMarkers(const VehicleMarkerInputs& in, const VehicleMarkerSettings& s,
                         visualization_msgs::MarkerArray* out) {
  Builder b(s, out);
  const auto inWorld = [&s](const std_msgs::Header& h) { return h.frame_id == s.world_frame; };
  // Everything but the prediction starts at the vehicle: no usable odometry, nothing of it.
  const nav_msgs::Odometry* odom = in.odometry.get();
  const bool located =
      odom != nullptr && inWorld(odom->header) && finite(toEigen(odom->pose.pose.position));
  const Eigen::Vector3d p = located ? toEigen(odom->pose.pose.position) : Eigen::Vector3d::Zero();

  const geometry_msgs::WrenchStamped* est = in.estimate.get();
  const bool has_estimate = located && est != nullptr && inWorld(est->header) && finiteWrench(*est);
  const bool estimate_valid = in.estimator_status == nullptr || in.estimator_status->valid;
  if (has_estimate) {
    const Eigen::Vector3d f = toEigen(est->wrench.force);
    b.forceArrow(VehicleMarkerKind::kEstimatedForce, p, f, est->header.stamp,
                 estimate_valid ? kEstimatedForceColour : kInvalidEstimateColour, kEstimatedShaft);
    b.torqueArc(p, est->wrench.torque.z, est->header.stamp);
    const WrenchCovarianceStamped* cov = in.covariance.get();
    if (s.show_covariance && cov != nullptr && inWorld(cov->header)) {
      const Eigen::Matrix4d P =
          Eigen::Map<const Eigen::Matrix<double, 4, 4, Eigen::RowMajor>>(cov->covariance.data());
      Eigen::Vector3d arrow = s.force_scale * f;
      if (arrow.norm() > s.max_arrow_length) arrow *= s.max_arrow_length / arrow.norm();
      b.covariance(p + arrow, P.topLeftCorner<3, 3>(), cov->header.stamp);
    }
  }
  const geometry_msgs::WrenchStamped* truth = in.truth.get();
  if (located && truth != nullptr && inWorld(truth->header) && finiteWrench(*truth)) {
    b.forceArrow(VehicleMarkerKind::kTrueForce, p, toEigen(truth->wrench.force),
                 truth->header.stamp, kTrueForceColour, kTrueShaft);
  }

  const AdmittanceStatus* fsm = in.admittance_status.get();
  if (located) {
    std::string text = s.mav + " " + stateText(fsm);
    if (has_estimate) {
      char buffer[48];
      std::snprintf(buffer, sizeof(buffer), "\n|F| %.1f N  (%.2g m/N)",
                    toEigen(est->wrench.force).norm(), s.force_scale);
      text += buffer;
    }
    visualization_msgs::Marker& m = b.add(
        VehicleMarkerKind::kText, visualization_msgs::Marker::TEXT_VIEW_FACING, odom->header.stamp);
    m.pose.position = tf2::toMsg(Eigen::Vector3d(p + Eigen::Vector3d(0, 0, s.text_offset)));
    m.scale.z = s.text_height;
    m.text = text;
    setColour(stateColour(fsm != nullptr ? fsm->state : -1), &m);
  }

  const geometry_msgs::PoseStamped* ref = in.reference.get();
  if (ref != nullptr && inWorld(ref->header) && finite(toEigen(ref->pose.position))) {
    const Eigen::Vector3d r = toEigen(ref->pose.position);
    const MarkerColour c = stateColour(fsm != nullptr ? fsm->state : -1);
    visualization_msgs::Marker& m =
        b.add(VehicleMarkerKind::kReference, visualization_msgs::Marker::SPHERE, ref->header.stamp);
    m.pose.position = tf2::toMsg(r);
    m.scale.x = m.scale.y = m.scale.z = 0.08;
    setColour(c, &m);
    // The virtual spring: desired = reference - offset (AdmittanceStatus, e = r - d).
    if (fsm != nullptr && inWorld(fsm->header)) {
      const Eigen::Vector3d desired =
          r - Eigen::Vector3d(fsm->offset[0], fsm->offset[1], fsm->offset[2]);
      if (finite(desired)) {
        visualization_msgs::Marker& spring = b.add(
            VehicleMarkerKind::kSpring, visualization_msgs::Marker::LINE_LIST, ref->header.stamp);
        spring.points = {tf2::toMsg(desired), tf2::toMsg(r)};
        spring.scale.x = 0.015;
        setColour({c.r, c.g, c.b, 0.5F}, &spring);
      }
    }
  }

  // The prediction in the frame and at the stamp the MPC solved it for (not re-stamped to now):
  // rviz then draws each solve where it was computed, not shifted by a later transform.
  const nav_msgs::Path* path = in.prediction.get();
  if (path != nullptr && !path->header.frame_id.empty() && path->poses.size() >= 2) {
    bool all_finite = true;
    for (const auto& pose : path->poses)
      all_finite = all_finite && finite(toEigen(pose.pose.position));
    if (all_finite) {
      visualization_msgs::Marker& m =
          b.add(VehicleMarkerKind::kPrediction, visualization_msgs::Marker::LINE_STRIP,
                path->header.stamp);
      m.header.frame_id = path->header.frame_id;
      m.scale.x = 0.02;
      setColour({0.2F, 0.6F, 1.0F, 0.9F}, &m);
      m.points.reserve(path->poses.size());
      for (const auto& pose : path->poses) m.points.push_back(pose.pose.position);
    }
  }
}

}  // namespace nodelet_support
}  // namespace passive_force_control
