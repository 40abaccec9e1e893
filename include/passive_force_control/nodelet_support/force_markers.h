#pragma once

// rviz markers of one vehicle: what it feels (estimated and true external force, yaw torque,
// covariance) and what it does (FSM state, admittance reference, MPC prediction). Built from the
// latest messages of the vehicle's topics; a missing, non-finite or wrong-frame message gives a
// DELETE of its marker instead of an ADD, so a stale or bad input never stays drawn.
#include <geometry_msgs/PoseStamped.h>
#include <geometry_msgs/WrenchStamped.h>
#include <nav_msgs/Odometry.h>
#include <nav_msgs/Path.h>
#include <visualization_msgs/MarkerArray.h>

#include <string>

#include "passive_force_control/AdmittanceStatus.h"
#include "passive_force_control/ForceEstimatorStatus.h"
#include "passive_force_control/WrenchCovarianceStamped.h"

namespace passive_force_control {
namespace nodelet_support {

/// One marker per kind, with this id and the namespace "<mav>/<kind name>": stable across calls,
/// so rviz replaces a marker in place and each kind can be switched off in the display.
enum class VehicleMarkerKind : int {
  kEstimatedForce = 0,  // arrow from the vehicle, scale * F (estimator's external_wrench)
  kTrueForce,           // arrow from the vehicle, scale * F (world truth, sim only)
  kYawTorque,           // arc around the vehicle, angle = torque_scale * tau_z, sign = direction
  kYawTorqueHead,       // arrow head at the arc's end
  kCovariance,          // ellipsoid of the force covariance at the estimated arrow's tip
  kText,                // "<mav> <state> |F| x.x N" above the vehicle
  kReference,           // sphere at the admittance reference
  kSpring,              // line desired -> reference (the virtual spring of eq. 25)
  kPrediction,          // the MPC's predicted positions, in the frame and stamp they were solved
  kCount
};
const char* toString(VehicleMarkerKind kind);

struct VehicleMarkerSettings {
  std::string mav;  // namespace prefix and text label
  std::string world_frame = "world";
  double force_scale = 0.1;       // m of arrow per N
  double torque_scale = 3.0;      // rad of arc per N m
  double torque_radius = 0.4;     // m, radius of the torque arc
  double max_arrow_length = 4.0;  // m: a wild estimate stays on screen
  bool show_covariance = false;
  double covariance_sigma = 2.0;  // ellipsoid semi-axes in standard deviations
  double text_height = 0.12;      // m
  double text_offset = 0.45;      // m above the vehicle
  double rate = 10.0;             // Hz wall, (0, 100]: how often the nodelet publishes
  /// Throws ParameterError naming the bad field (prefix + name).
  void validate(const std::string& prefix) const;
};

/// The latest message of each input (null: not received).
struct VehicleMarkerInputs {
  nav_msgs::Odometry::ConstPtr odometry;  // where the arrows start (the vehicle's own odometry)
  geometry_msgs::WrenchStamped::ConstPtr estimate;
  geometry_msgs::WrenchStamped::ConstPtr truth;
  WrenchCovarianceStamped::ConstPtr covariance;
  ForceEstimatorStatus::ConstPtr estimator_status;
  AdmittanceStatus::ConstPtr admittance_status;
  geometry_msgs::PoseStamped::ConstPtr reference;
  nav_msgs::Path::ConstPtr prediction;
};

/// Colours (r, g, b, a): estimated force translucent green (orange while the estimator is not
/// valid) around the thinner opaque true force in magenta, torque cyan; the text and reference by
/// FSM state.
struct MarkerColour {
  float r, g, b, a;
};
constexpr MarkerColour kEstimatedForceColour{0.1F, 0.85F, 0.1F, 0.55F};
constexpr MarkerColour kInvalidEstimateColour{1.0F, 0.55F, 0.0F, 0.55F};
constexpr MarkerColour kTrueForceColour{0.9F, 0.1F, 0.9F, 1.0F};
constexpr MarkerColour kTorqueColour{0.0F, 0.8F, 0.9F, 1.0F};
/// By AdmittanceStatus::state: idle grey, calibrating yellow, engaged green, collision red;
/// unknown (or no status) white.
MarkerColour stateColour(int state);

/// Fills `out` with exactly kCount markers (one ADD or DELETE per kind, in kind order), stamped
/// with their input's stamp (the prediction with its own frame and stamp).
void buildVehicleMarkers(const VehicleMarkerInputs& in, const VehicleMarkerSettings& settings,
                         visualization_msgs::MarkerArray* out);

}  // namespace nodelet_support
}  // namespace passive_force_control
