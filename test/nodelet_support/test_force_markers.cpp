// The per-vehicle rviz markers: arrow length = scale * |F|, distinct colours, stable ids and
// namespaces, bad input (NaN, wrong frame, missing) gives a DELETE and never an ADD.
#include <gtest/gtest.h>

#include <boost/make_shared.hpp>
#include <cmath>
#include <limits>
#include <set>
#include <string>

#include "passive_force_control/model/parameter_error.h"
#include "passive_force_control/nodelet_support/force_markers.h"

namespace passive_force_control::nodelet_support {
namespace {

using visualization_msgs::Marker;
using Kind = VehicleMarkerKind;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

nav_msgs::Odometry::ConstPtr odometryAt(double x, double y, double z,
                                        const std::string& frame = "world") {
  auto m = boost::make_shared<nav_msgs::Odometry>();
  m->header.frame_id = frame;
  m->header.stamp = ros::Time(10.0);
  m->pose.pose.position.x = x;
  m->pose.pose.position.y = y;
  m->pose.pose.position.z = z;
  m->pose.pose.orientation.w = 1.0;
  return m;
}

geometry_msgs::WrenchStamped::ConstPtr wrench(double fx, double fy, double fz, double tz = 0.0,
                                              const std::string& frame = "world") {
  auto m = boost::make_shared<geometry_msgs::WrenchStamped>();
  m->header.frame_id = frame;
  m->header.stamp = ros::Time(10.0);
  m->wrench.force.x = fx;
  m->wrench.force.y = fy;
  m->wrench.force.z = fz;
  m->wrench.torque.z = tz;
  return m;
}

VehicleMarkerSettings settings() {
  VehicleMarkerSettings s;
  s.mav = "firefly1";
  return s;
}

const Marker& markerOf(const visualization_msgs::MarkerArray& a, Kind k) {
  return a.markers.at(static_cast<std::size_t>(k));
}

double arrowLength(const Marker& m) {
  const auto& a = m.points.at(0);
  const auto& b = m.points.at(1);
  return std::sqrt((b.x - a.x) * (b.x - a.x) + (b.y - a.y) * (b.y - a.y) +
                   (b.z - a.z) * (b.z - a.z));
}

TEST(ForceMarkers, ArrowLengthIsScaleTimesForceFromTheVehicle) {
  VehicleMarkerInputs in;
  in.odometry = odometryAt(1.0, 2.0, 3.0);
  in.estimate = wrench(3.0, 0.0, -4.0);  // |F| = 5 N
  in.truth = wrench(0.0, 2.0, 0.0);
  VehicleMarkerSettings s = settings();
  s.force_scale = 0.1;
  visualization_msgs::MarkerArray out;
  buildVehicleMarkers(in, s, &out);
  const Marker& est = markerOf(out, Kind::kEstimatedForce);
  ASSERT_EQ(est.action, Marker::ADD);
  ASSERT_EQ(est.type, Marker::ARROW);
  EXPECT_NEAR(arrowLength(est), 0.5, 1e-12);
  EXPECT_DOUBLE_EQ(est.points[0].x, 1.0);
  EXPECT_DOUBLE_EQ(est.points[0].z, 3.0);
  EXPECT_NEAR(est.points[1].x, 1.3, 1e-12);
  EXPECT_NEAR(est.points[1].z, 2.6, 1e-12);
  EXPECT_EQ(est.header.frame_id, "world");
  EXPECT_EQ(est.header.stamp, ros::Time(10.0));
  const Marker& truth = markerOf(out, Kind::kTrueForce);
  ASSERT_EQ(truth.action, Marker::ADD);
  EXPECT_NEAR(arrowLength(truth), 0.2, 1e-12);

  s.force_scale = 0.5;
  buildVehicleMarkers(in, s, &out);
  EXPECT_NEAR(arrowLength(markerOf(out, Kind::kEstimatedForce)), 2.5, 1e-12);
}

TEST(ForceMarkers, OneNewtonIsClearlyVisibleAtTheDefaultScale) {
  VehicleMarkerInputs in;
  in.odometry = odometryAt(0, 0, 1);
  in.estimate = wrench(1.0, 0.0, 0.0);
  visualization_msgs::MarkerArray out;
  buildVehicleMarkers(in, settings(), &out);
  const Marker& est = markerOf(out, Kind::kEstimatedForce);
  EXPECT_GE(arrowLength(est), 0.1);     // 10 cm per N
  EXPECT_GE(est.scale.x, 0.02);         // shaft diameter
  EXPECT_GT(est.scale.y, est.scale.x);  // a head wider than the shaft
}

TEST(ForceMarkers, AHugeForceIsCappedAtTheMaximumLength) {
  VehicleMarkerInputs in;
  in.odometry = odometryAt(0, 0, 1);
  in.estimate = wrench(1e6, 0.0, 0.0);
  VehicleMarkerSettings s = settings();
  s.max_arrow_length = 2.0;
  visualization_msgs::MarkerArray out;
  buildVehicleMarkers(in, s, &out);
  const Marker& est = markerOf(out, Kind::kEstimatedForce);
  EXPECT_NEAR(arrowLength(est), 2.0, 1e-9);
  EXPECT_GT(est.points[1].x, 0.0);  // still pointing along the force
}

TEST(ForceMarkers, EstimatedTrueAndTorqueColoursDiffer) {
  VehicleMarkerInputs in;
  in.odometry = odometryAt(0, 0, 1);
  in.estimate = wrench(1, 0, 0, 0.2);
  in.truth = wrench(1, 0, 0);
  visualization_msgs::MarkerArray out;
  buildVehicleMarkers(in, settings(), &out);
  const auto rgb = [](const Marker& m) {
    return std::to_string(m.color.r) + "," + std::to_string(m.color.g) + "," +
           std::to_string(m.color.b);
  };
  const std::set<std::string> colours{rgb(markerOf(out, Kind::kEstimatedForce)),
                                      rgb(markerOf(out, Kind::kTrueForce)),
                                      rgb(markerOf(out, Kind::kYawTorque))};
  EXPECT_EQ(colours.size(), 3U);
  EXPECT_FLOAT_EQ(markerOf(out, Kind::kEstimatedForce).color.g, kEstimatedForceColour.g);
  EXPECT_FLOAT_EQ(markerOf(out, Kind::kTrueForce).color.r, kTrueForceColour.r);
  // The truth is thinner and opaque, so that it shows inside the translucent estimate.
  EXPECT_LT(markerOf(out, Kind::kTrueForce).scale.x, markerOf(out, Kind::kEstimatedForce).scale.x);
  EXPECT_FLOAT_EQ(markerOf(out, Kind::kTrueForce).color.a, 1.0F);
  EXPECT_LT(markerOf(out, Kind::kEstimatedForce).color.a, 1.0F);
  EXPECT_GT(markerOf(out, Kind::kEstimatedForce).color.a, 0.3F);

  // An estimate the estimator does not call valid is drawn in the warning colour.
  auto status = boost::make_shared<ForceEstimatorStatus>();
  status->valid = false;
  in.estimator_status = status;
  buildVehicleMarkers(in, settings(), &out);
  EXPECT_FLOAT_EQ(markerOf(out, Kind::kEstimatedForce).color.r, kInvalidEstimateColour.r);
  EXPECT_FLOAT_EQ(markerOf(out, Kind::kEstimatedForce).color.g, kInvalidEstimateColour.g);
}

TEST(ForceMarkers, IdsAndNamespacesAreStableAndUnique) {
  VehicleMarkerInputs in;
  visualization_msgs::MarkerArray empty, full;
  buildVehicleMarkers(in, settings(), &empty);
  in.odometry = odometryAt(0, 0, 1);
  in.estimate = wrench(1, 2, 3, 0.3);
  in.truth = wrench(1, 2, 2);
  buildVehicleMarkers(in, settings(), &full);
  ASSERT_EQ(empty.markers.size(), static_cast<std::size_t>(Kind::kCount));
  ASSERT_EQ(full.markers.size(), empty.markers.size());
  std::set<std::string> keys;
  for (std::size_t i = 0; i < full.markers.size(); ++i) {
    EXPECT_EQ(full.markers[i].id, empty.markers[i].id);
    EXPECT_EQ(full.markers[i].ns, empty.markers[i].ns);
    EXPECT_EQ(full.markers[i].id, static_cast<int>(i));
    EXPECT_EQ(full.markers[i].ns.rfind("firefly1/", 0), 0U) << full.markers[i].ns;
    keys.insert(full.markers[i].ns + "#" + std::to_string(full.markers[i].id));
  }
  EXPECT_EQ(keys.size(), full.markers.size());
  EXPECT_EQ(markerOf(full, Kind::kEstimatedForce).ns, "firefly1/estimated_force");
  // Another vehicle's markers never collide with these.
  VehicleMarkerSettings other = settings();
  other.mav = "firefly2";
  visualization_msgs::MarkerArray second;
  buildVehicleMarkers(in, other, &second);
  for (const Marker& m : second.markers)
    EXPECT_EQ(keys.count(m.ns + "#" + std::to_string(m.id)), 0U);
}

TEST(ForceMarkers, NothingReceivedDeletesEveryMarker) {
  visualization_msgs::MarkerArray out;
  buildVehicleMarkers(VehicleMarkerInputs{}, settings(), &out);
  for (const Marker& m : out.markers) EXPECT_EQ(m.action, Marker::DELETE) << m.ns;
}

TEST(ForceMarkers, NaNInputGivesNoMarker) {
  VehicleMarkerInputs in;
  in.odometry = odometryAt(0, 0, 1);
  in.estimate = wrench(kNaN, 0, 0);
  in.truth = wrench(0, std::numeric_limits<double>::infinity(), 0);
  visualization_msgs::MarkerArray out;
  buildVehicleMarkers(in, settings(), &out);
  EXPECT_EQ(markerOf(out, Kind::kEstimatedForce).action, Marker::DELETE);
  EXPECT_EQ(markerOf(out, Kind::kTrueForce).action, Marker::DELETE);
  EXPECT_EQ(markerOf(out, Kind::kYawTorque).action, Marker::DELETE);
  // The state text stays, without a magnitude.
  EXPECT_EQ(markerOf(out, Kind::kText).action, Marker::ADD);
  EXPECT_EQ(markerOf(out, Kind::kText).text.find("|F|"), std::string::npos);

  // A NaN torque hides the estimate too (the wrench is one sample).
  in.estimate = wrench(1, 0, 0, kNaN);
  buildVehicleMarkers(in, settings(), &out);
  EXPECT_EQ(markerOf(out, Kind::kEstimatedForce).action, Marker::DELETE);

  // A NaN position: nothing is anchored at the vehicle.
  in.odometry = odometryAt(kNaN, 0, 1);
  in.estimate = wrench(1, 0, 0);
  in.truth = wrench(1, 0, 0);
  buildVehicleMarkers(in, settings(), &out);
  for (Kind k : {Kind::kEstimatedForce, Kind::kTrueForce, Kind::kYawTorque, Kind::kText}) {
    EXPECT_EQ(markerOf(out, k).action, Marker::DELETE) << toString(k);
  }
}

TEST(ForceMarkers, WrongFrameGivesNoMarker) {
  VehicleMarkerInputs in;
  in.odometry = odometryAt(0, 0, 1);
  in.estimate = wrench(1, 0, 0, 0, "firefly1/base_link");  // body axes: drawing it would lie
  in.truth = wrench(1, 0, 0, 0, "");
  visualization_msgs::MarkerArray out;
  buildVehicleMarkers(in, settings(), &out);
  EXPECT_EQ(markerOf(out, Kind::kEstimatedForce).action, Marker::DELETE);
  EXPECT_EQ(markerOf(out, Kind::kTrueForce).action, Marker::DELETE);
  in.odometry = odometryAt(0, 0, 1, "odom");
  in.estimate = wrench(1, 0, 0);
  buildVehicleMarkers(in, settings(), &out);
  EXPECT_EQ(markerOf(out, Kind::kEstimatedForce).action, Marker::DELETE);
  EXPECT_EQ(markerOf(out, Kind::kText).action, Marker::DELETE);
}

TEST(ForceMarkers, YawTorqueArcAngleAndDirection) {
  VehicleMarkerInputs in;
  in.odometry = odometryAt(1, 1, 1);
  VehicleMarkerSettings s = settings();
  s.torque_scale = 2.0;  // rad per N m
  s.torque_radius = 0.5;
  for (double tau : {0.5, -0.5}) {
    in.estimate = wrench(0, 0, 0, tau);
    visualization_msgs::MarkerArray out;
    buildVehicleMarkers(in, s, &out);
    const Marker& arc = markerOf(out, Kind::kYawTorque);
    ASSERT_EQ(arc.action, Marker::ADD);
    ASSERT_EQ(arc.type, Marker::LINE_STRIP);
    const auto& first = arc.points.front();
    const auto& last = arc.points.back();
    EXPECT_NEAR(std::hypot(last.x - 1, last.y - 1), 0.5, 1e-12);
    EXPECT_NEAR(std::atan2(last.y - 1, last.x - 1), 2.0 * tau, 1e-9);  // 1 rad, CCW if > 0
    EXPECT_NEAR(first.x, 1.5, 1e-12);
    EXPECT_EQ(markerOf(out, Kind::kYawTorqueHead).action, Marker::ADD);
  }
  in.estimate = wrench(0, 0, 0, 0.0);  // no torque: no arc
  visualization_msgs::MarkerArray out;
  buildVehicleMarkers(in, s, &out);
  EXPECT_EQ(markerOf(out, Kind::kYawTorque).action, Marker::DELETE);
  EXPECT_EQ(markerOf(out, Kind::kEstimatedForce).action, Marker::ADD);
}

TEST(ForceMarkers, CovarianceEllipsoidOnlyOnDemandAndPositive) {
  VehicleMarkerInputs in;
  in.odometry = odometryAt(0, 0, 1);
  in.estimate = wrench(2, 0, 0);
  auto cov = boost::make_shared<WrenchCovarianceStamped>();
  cov->header.frame_id = "world";
  cov->covariance.fill(0.0);
  cov->covariance[0] = 4.0;    // sigma_x = 2 N
  cov->covariance[5] = 1.0;    // sigma_y = 1 N
  cov->covariance[10] = 0.25;  // sigma_z = 0.5 N
  cov->covariance[15] = 0.01;
  in.covariance = cov;
  VehicleMarkerSettings s = settings();
  visualization_msgs::MarkerArray out;
  buildVehicleMarkers(in, s, &out);
  EXPECT_EQ(markerOf(out, Kind::kCovariance).action, Marker::DELETE);  // off by default
  s.show_covariance = true;
  s.covariance_sigma = 1.0;
  buildVehicleMarkers(in, s, &out);
  const Marker& e = markerOf(out, Kind::kCovariance);
  ASSERT_EQ(e.action, Marker::ADD);
  EXPECT_EQ(e.type, Marker::SPHERE);
  EXPECT_NEAR(e.pose.position.x, 0.2, 1e-12);  // at the arrow's tip
  std::multiset<double> diameters{e.scale.x, e.scale.y, e.scale.z};
  const std::multiset<double> expected{0.1, 0.2, 0.4};  // 2 sigma * 0.1 m/N
  auto a = diameters.begin();
  for (double d : expected) EXPECT_NEAR(*a++, d, 1e-9);

  cov->covariance[0] = -1.0;  // not positive semi-definite
  buildVehicleMarkers(in, s, &out);
  EXPECT_EQ(markerOf(out, Kind::kCovariance).action, Marker::DELETE);
  cov->covariance[0] = kNaN;
  buildVehicleMarkers(in, s, &out);
  EXPECT_EQ(markerOf(out, Kind::kCovariance).action, Marker::DELETE);
}

TEST(ForceMarkers, TextShowsStateAndForceMagnitudeAboveTheVehicle) {
  VehicleMarkerInputs in;
  in.odometry = odometryAt(0, 0, 1);
  in.estimate = wrench(3, 4, 0);
  auto fsm = boost::make_shared<AdmittanceStatus>();
  fsm->header.frame_id = "world";
  fsm->state = AdmittanceStatus::ENGAGED;
  in.admittance_status = fsm;
  visualization_msgs::MarkerArray out;
  buildVehicleMarkers(in, settings(), &out);
  const Marker& t = markerOf(out, Kind::kText);
  ASSERT_EQ(t.action, Marker::ADD);
  EXPECT_EQ(t.type, Marker::TEXT_VIEW_FACING);
  EXPECT_NE(t.text.find("firefly1"), std::string::npos);
  EXPECT_NE(t.text.find("engaged"), std::string::npos);
  EXPECT_NE(t.text.find("|F| 5.0 N"), std::string::npos) << t.text;
  EXPECT_NE(t.text.find("(0.1 m/N)"), std::string::npos) << t.text;  // the arrows' scale
  EXPECT_GT(t.pose.position.z, 1.0);
  EXPECT_FLOAT_EQ(t.color.g, stateColour(AdmittanceStatus::ENGAGED).g);

  fsm->state = AdmittanceStatus::COLLISION;
  buildVehicleMarkers(in, settings(), &out);
  EXPECT_NE(markerOf(out, Kind::kText).text.find("COLLISION"), std::string::npos);
  EXPECT_FLOAT_EQ(markerOf(out, Kind::kText).color.r, 1.0F);
  fsm->state = AdmittanceStatus::ENGAGED;
  fsm->landing_progress = 0.4;
  buildVehicleMarkers(in, settings(), &out);
  EXPECT_NE(markerOf(out, Kind::kText).text.find("landing 40%"), std::string::npos);
  fsm->state = 77;  // unknown state from a foreign publisher
  fsm->landing_progress = 0.0;
  buildVehicleMarkers(in, settings(), &out);
  EXPECT_NE(markerOf(out, Kind::kText).text.find("state ?"), std::string::npos);
}

TEST(ForceMarkers, ReferenceAndSpringFromTheAdmittance) {
  VehicleMarkerInputs in;
  auto ref = boost::make_shared<geometry_msgs::PoseStamped>();
  ref->header.frame_id = "world";
  ref->pose.position.x = 1.0;
  ref->pose.position.z = 2.0;
  ref->pose.orientation.w = 1.0;
  in.reference = ref;
  auto fsm = boost::make_shared<AdmittanceStatus>();
  fsm->header.frame_id = "world";
  fsm->offset[0] = 0.25;  // e = reference - desired
  in.admittance_status = fsm;
  visualization_msgs::MarkerArray out;
  buildVehicleMarkers(in, settings(), &out);
  const Marker& r = markerOf(out, Kind::kReference);
  ASSERT_EQ(r.action, Marker::ADD);
  EXPECT_DOUBLE_EQ(r.pose.position.x, 1.0);
  const Marker& spring = markerOf(out, Kind::kSpring);
  ASSERT_EQ(spring.action, Marker::ADD);
  EXPECT_DOUBLE_EQ(spring.points.at(0).x, 0.75);
  EXPECT_DOUBLE_EQ(spring.points.at(1).x, 1.0);
  fsm->offset[1] = kNaN;
  buildVehicleMarkers(in, settings(), &out);
  EXPECT_EQ(markerOf(out, Kind::kSpring).action, Marker::DELETE);
  ref->pose.position.y = kNaN;
  buildVehicleMarkers(in, settings(), &out);
  EXPECT_EQ(markerOf(out, Kind::kReference).action, Marker::DELETE);
}

TEST(ForceMarkers, PredictionKeepsTheFrameAndStampItWasSolvedFor) {
  VehicleMarkerInputs in;
  auto path = boost::make_shared<nav_msgs::Path>();
  path->header.frame_id = "world";
  path->header.stamp = ros::Time(12.34);
  for (int k = 0; k < 5; ++k) {
    geometry_msgs::PoseStamped p;
    p.pose.position.x = 0.1 * k;
    p.pose.position.z = 1.0;
    path->poses.push_back(p);
  }
  in.prediction = path;
  visualization_msgs::MarkerArray out;
  buildVehicleMarkers(in, settings(), &out);
  const Marker& m = markerOf(out, Kind::kPrediction);
  ASSERT_EQ(m.action, Marker::ADD);
  EXPECT_EQ(m.type, Marker::LINE_STRIP);
  EXPECT_EQ(m.header.stamp, ros::Time(12.34));
  EXPECT_EQ(m.header.frame_id, "world");
  ASSERT_EQ(m.points.size(), 5U);
  for (int k = 0; k < 5; ++k) EXPECT_DOUBLE_EQ(m.points[k].x, 0.1 * k);

  path->poses[2].pose.position.y = kNaN;
  buildVehicleMarkers(in, settings(), &out);
  EXPECT_EQ(markerOf(out, Kind::kPrediction).action, Marker::DELETE);
  path->poses.resize(1);  // a single point is no path
  path->poses[0].pose.position.y = 0.0;
  buildVehicleMarkers(in, settings(), &out);
  EXPECT_EQ(markerOf(out, Kind::kPrediction).action, Marker::DELETE);
}

TEST(ForceMarkers, BadSettingsAreRefusedByName) {
  const auto refused = [](auto change, const std::string& key) {
    VehicleMarkerSettings s = settings();
    change(s);
    try {
      s.validate("~");
      ADD_FAILURE() << key << " accepted";
    } catch (const ParameterError& e) {
      EXPECT_EQ(e.key(), "~" + key);
    }
  };
  refused([](VehicleMarkerSettings& s) { s.force_scale = 0.0; }, "force_scale");
  refused([](VehicleMarkerSettings& s) { s.force_scale = kNaN; }, "force_scale");
  refused([](VehicleMarkerSettings& s) { s.torque_scale = -1.0; }, "torque_scale");
  refused([](VehicleMarkerSettings& s) { s.max_arrow_length = 0.0; }, "max_arrow_length");
  refused([](VehicleMarkerSettings& s) { s.covariance_sigma = kNaN; }, "covariance_sigma");
  refused([](VehicleMarkerSettings& s) { s.text_height = -0.1; }, "text_height");
  refused([](VehicleMarkerSettings& s) { s.world_frame.clear(); }, "world_frame");
  refused([](VehicleMarkerSettings& s) { s.rate = 0.0; }, "rate");
  refused([](VehicleMarkerSettings& s) { s.rate = 1000.0; }, "rate");
  refused([](VehicleMarkerSettings& s) { s.rate = kNaN; }, "rate");
  EXPECT_NO_THROW(settings().validate("~"));
}

}  // namespace
}  // namespace passive_force_control::nodelet_support
