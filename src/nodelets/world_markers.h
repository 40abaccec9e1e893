#pragma once

// rviz markers of the MuJoCo world as the model has it: every visible geom (vehicle bodies,
// arms and rotors, the payload, the wall, the hand, ...) with its MJCF colour, and every wire
// as its tendon path coloured by tension with a tension label. Built from mjModel/mjData alone,
// so a new scene needs no rviz work. Not drawn: geoms in groups >= 3 (collision shapes, hidden
// by convention), fully transparent geoms, and horizontal planes (the floor: rviz has a grid).
#include <ros/time.h>
#include <visualization_msgs/MarkerArray.h>

#include <array>
#include <string>
#include <vector>

#include "passive_force_control/sim/mujoco_world.h"

namespace passive_force_control {

struct WorldMarkerSettings {
  double full_tension = 10.0;   // N at which a wire is drawn fully red
  double slack_tension = 1e-3;  // N below which a wire is slack (grey)
  double wire_width = 0.012;    // m
  bool tension_labels = true;
};

class WorldMarkers {
 public:
  /// Chooses the drawn geoms and the wires' tendons once.
  WorldMarkers(const sim::MujocoWorld& world, std::string frame, WorldMarkerSettings settings = {});
  /// The markers of the world's current state, stamped `stamp`, in the world frame. Ids are
  /// stable (per namespace = body name: the geom's index; "wires"/"wire_tension": the wire's).
  void build(const sim::MujocoWorld& world, const ros::Time& stamp,
             visualization_msgs::MarkerArray* markers) const;
  /// The wire names in order, comma-separated (the tension arrays' label).
  const std::string& wireLabels() const { return wire_labels_; }
  /// The geoms drawn (model indices), for tests and the start-up line.
  const std::vector<int>& drawnGeoms() const { return geoms_; }

  /// Colour (r, g, b) of a wire under `tension`: grey when slack, yellow to red up to
  /// full_tension.
  static std::array<float, 3> tensionColour(double tension, const WorldMarkerSettings& s);

 private:
  std::string frame_;
  WorldMarkerSettings settings_;
  std::vector<int> geoms_;
  std::vector<std::string> geom_ns_;  // the geom's body name
  std::vector<int> wire_tendons_;
  std::string wire_labels_;
};

}  // namespace passive_force_control
