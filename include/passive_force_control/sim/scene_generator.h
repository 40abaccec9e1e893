#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

namespace passive_force_control::sim {

/// Vehicle counts the generated transport scene accepts (1 master + 2..5 slaves).
constexpr int kMinTransportVehicles = 3;
constexpr int kMaxTransportVehicles = 6;

/// The carried object's shape: a flat disc (wires on its rim) or a flat rectangular plate or
/// frame (wires at its corners and along its edge).
enum class PayloadShape { kDisc, kPlate };

/// Parameters of the generated `transport_n` scene: N Fireflies, each above (or `vehicle_offset`
/// outward of) its wire's attachment point on a flat payload lying on the floor.
struct TransportSceneSpec {
  int vehicle_count = 4;
  PayloadShape shape = PayloadShape::kDisc;
  double payload_radius = 0.8;      // m, disc radius
  double payload_length = 2.0;      // m, plate extent along x
  double payload_width = 2.0;       // m, plate extent along y
  double payload_mass = 0.9;        // kg
  double payload_thickness = 0.04;  // m
  double wire_length = 1.0;         // m
  /// Attachment points (x, y) in the payload frame, one per vehicle, on or inside the object's
  /// outline. Empty: the default, the outline point at azimuth a_i = a_0 + 2 pi i / N for vehicle
  /// i (disc: a_0 = 0, on the rim; plate: a_0 = 45 deg, so 4 vehicles take the corners).
  std::vector<Eigen::Vector2d> attachments;
  double vehicle_offset = 0.0;   // m, horizontal start of a vehicle outward of its attachment
  double payload_height = 0.02;  // m, z of the payload's centre at t = 0 (on the floor)
  double vehicle_height = 1.0;   // m, z of the vehicles at t = 0
  // What the lift check assumes of one vehicle (the world fills them from firefly_parameters).
  double vehicle_mass = 1.53;        // kg
  double vehicle_max_thrust = 36.0;  // N, all rotors at full speed
  double gravity = 9.81;             // m/s^2
  /// Fraction of the vehicles' total maximum thrust that must stay free in a shared hover
  /// (control authority to climb, turn and reject gusts).
  double min_thrust_margin = 0.3;
};

/// 1 - (N m_v + m_p) g / (N T_max): the fraction of the vehicles' thrust left in a shared hover.
double transportThrustMargin(const TransportSceneSpec& spec);

/// Attachment points (payload frame, z on the top face) and vehicle start positions (world) of
/// the spec, vehicle i's at index i. Throws std::invalid_argument like transportSceneXml.
struct TransportLayout {
  std::vector<Eigen::Vector3d> attachments;
  std::vector<Eigen::Vector3d> vehicles;
};
TransportLayout transportLayout(const TransportSceneSpec& spec);

/// MJCF text of the scene; vehicles are `firefly1`..`fireflyN`, wires `wire1`..`wireN`, the
/// payload `payload`. `include_directory` is where firefly.xml and common.xml live, RELATIVE to
/// the directory the text will be written to (MuJoCo 2.2 resolves includes relative to the
/// main file and ignores absolute paths). Throws std::invalid_argument on impossible specs: N
/// outside [kMinTransportVehicles, kMaxTransportVehicles], an object the vehicles cannot lift
/// with min_thrust_margin to spare (the message gives the margin), an attachment outside the
/// object, vehicles whose prop guards would overlap at the start.
std::string transportSceneXml(const TransportSceneSpec& spec, const std::string& include_directory);

/// Writes the text to `path` (for mj_loadXML and the render tool), with the include path from
/// `path`'s directory to `models_directory` (e.g. sim/models).
void writeTransportScene(const TransportSceneSpec& spec, const std::string& models_directory,
                         const std::string& path);

/// "disc" / "plate" <-> PayloadShape; false for an unknown name.
bool payloadShapeFromString(const std::string& name, PayloadShape* shape);

}  // namespace passive_force_control::sim
