#pragma once

#include <string>

namespace passive_force_control::sim {

/// Parameters of the generated `transport_n` scene: N Fireflies evenly spaced on a circle
/// above a flat disc payload, one wire from each vehicle's bottom to the disc's rim.
struct TransportSceneSpec {
  int vehicle_count = 3;
  double payload_radius = 0.8;         // m, disc radius (the wires attach on its rim)
  double payload_mass = 0.9;           // kg
  double payload_thickness = 0.04;     // m
  double wire_length = 1.0;            // m
  double vehicle_circle_radius = 0.8;  // m, horizontal distance of the vehicles from the centre
  double payload_height = 0.02;        // m, z of the disc's centre at t = 0 (resting on the floor)
  double vehicle_height = 1.0;         // m, z of the vehicles at t = 0
};

/// MJCF text of the scene; vehicles are `firefly1`..`fireflyN`, wires `wire1`..`wireN`, the
/// payload `payload`. `include_directory` is where firefly.xml and common.xml live, RELATIVE to
/// the directory the text will be written to (MuJoCo 2.2 resolves includes relative to the
/// main file and ignores absolute paths). Throws std::invalid_argument on impossible specs.
std::string transportSceneXml(const TransportSceneSpec& spec, const std::string& include_directory);

/// Writes the text to `path` (for mj_loadXML and the render tool), with the include path from
/// `path`'s directory to `models_directory` (e.g. sim/models).
void writeTransportScene(const TransportSceneSpec& spec, const std::string& models_directory,
                         const std::string& path);

}  // namespace passive_force_control::sim
