// The world's rviz markers follow the MJCF: every visible geom of each scene (vehicles with
// hull, arms and rotors, payload, wall, hand) in its MuJoCo pose and colour; wires coloured by
// tension with a label; the floor and the collision shapes are not drawn.
#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include <map>
#include <string>

#include "../../src/nodelets/world_markers.h"
#include "passive_force_control/sim/mujoco_world.h"

namespace passive_force_control {
namespace {

using visualization_msgs::Marker;

sim::WorldConfig scene(const std::string& name) {
  return sim::WorldConfig::fromYamlFile(std::string(PFC_SOURCE_DIR) + "/config/scenes/" + name);
}

std::map<std::string, int> countByNamespace(const visualization_msgs::MarkerArray& a) {
  std::map<std::string, int> n;
  for (const Marker& m : a.markers) ++n[m.ns];
  return n;
}

const Marker* find(const visualization_msgs::MarkerArray& a, const std::string& ns, int type) {
  for (const Marker& m : a.markers) {
    if (m.ns == ns && m.type == type) return &m;
  }
  return nullptr;
}

TEST(WorldMarkers, WallSceneDrawsTheVehicleAndTheWallNotTheFloor) {
  sim::MujocoWorld world(scene("wall.yaml"));
  WorldMarkers markers(world, "world");
  visualization_msgs::MarkerArray out;
  markers.build(world, ros::Time(1.0), &out);
  const auto n = countByNamespace(out);
  // Hull, 3 arms, 6 rotors; the prop-guard collision cylinder (group 3) is not drawn.
  EXPECT_EQ(n.at("firefly1"), 10);
  EXPECT_EQ(n.at("world"), 1);  // the wall; the floor plane is horizontal: the rviz grid
  const Marker* wall = find(out, "world", Marker::CUBE);
  ASSERT_NE(wall, nullptr);
  EXPECT_NEAR(wall->pose.position.y, -1.94, 1e-9);
  EXPECT_NEAR(wall->scale.x, 6.0, 1e-9);  // size="3 1.5 0.1": half-sizes
  EXPECT_NEAR(wall->scale.y, 3.0, 1e-9);
  EXPECT_FLOAT_EQ(wall->color.r, 0.75F);  // material "wall"
  EXPECT_FLOAT_EQ(wall->color.a, 0.6F);
  const Marker* hull = find(out, "firefly1", Marker::CUBE);
  ASSERT_NE(hull, nullptr);
  const Eigen::Vector3d p = world.groundTruth().vehicles.at(0).state.position;
  EXPECT_NEAR(hull->pose.position.x, p.x(), 1e-9);
  EXPECT_NEAR(hull->pose.position.z, p.z(), 1e-9);
  int rotors = 0;
  for (const Marker& m : out.markers) {
    EXPECT_EQ(m.header.frame_id, "world");
    EXPECT_EQ(m.header.stamp, ros::Time(1.0));
    EXPECT_GT(m.scale.x, 0.0);
    if (m.ns == "firefly1" && m.type == Marker::CYLINDER) {
      ++rotors;
      EXPECT_NEAR(m.scale.x, 0.2, 1e-9);  // 0.1 m radius
    }
  }
  EXPECT_EQ(rotors, 6);
}

TEST(WorldMarkers, IdsAreStableWhileTheWorldMoves) {
  sim::MujocoWorld world(scene("leash.yaml"));
  WorldMarkers markers(world, "world");
  visualization_msgs::MarkerArray before, after;
  markers.build(world, ros::Time(0.0), &before);
  for (int i = 0; i < 50; ++i) world.stepControlPeriod();
  markers.build(world, ros::Time(0.5), &after);
  ASSERT_EQ(before.markers.size(), after.markers.size());
  for (std::size_t i = 0; i < before.markers.size(); ++i) {
    EXPECT_EQ(before.markers[i].ns, after.markers[i].ns);
    EXPECT_EQ(before.markers[i].id, after.markers[i].id);
  }
}

TEST(WorldMarkers, LeashSceneDrawsTheHandAndTheWireWithItsTension) {
  sim::MujocoWorld world(scene("leash.yaml"));
  WorldMarkers markers(world, "world");
  visualization_msgs::MarkerArray out;
  markers.build(world, ros::Time(0.0), &out);
  const Marker* hand = find(out, "hand", Marker::SPHERE);
  ASSERT_NE(hand, nullptr);
  EXPECT_NEAR(hand->scale.x, 0.08, 1e-9);
  const Marker* wire = find(out, "wires", Marker::LINE_STRIP);
  ASSERT_NE(wire, nullptr);
  EXPECT_GE(wire->points.size(), 2U);
  const Marker* label = find(out, "wire_tension", Marker::TEXT_VIEW_FACING);
  ASSERT_NE(label, nullptr);
  EXPECT_EQ(label->text.rfind("leash ", 0), 0U) << label->text;
  EXPECT_NE(label->text.find(" N"), std::string::npos);
}

TEST(WorldMarkers, TransportSceneDrawsThePayloadAndBothVehicles) {
  sim::MujocoWorld world(scene("transport.yaml"));
  WorldMarkers markers(world, "world");
  visualization_msgs::MarkerArray out;
  markers.build(world, ros::Time(0.0), &out);
  const auto n = countByNamespace(out);
  EXPECT_EQ(n.at("firefly1"), 10);
  EXPECT_EQ(n.at("firefly2"), 10);
  EXPECT_EQ(n.at("payload"), 1);
  EXPECT_EQ(n.at("wires"), 2);
  const Marker* tube = find(out, "payload", Marker::CYLINDER);
  ASSERT_NE(tube, nullptr);
  EXPECT_NEAR(tube->scale.z, 1.2, 1e-9);  // the 1.2 m tube
}

TEST(WorldMarkers, TensionColourGoesFromGreyToRed) {
  const WorldMarkerSettings s;  // full red at 10 N
  const auto slack = WorldMarkers::tensionColour(0.0, s);
  const auto light = WorldMarkers::tensionColour(1.0, s);
  const auto full = WorldMarkers::tensionColour(10.0, s);
  const auto over = WorldMarkers::tensionColour(100.0, s);
  const auto nan = WorldMarkers::tensionColour(std::nan(""), s);
  EXPECT_FLOAT_EQ(slack[0], slack[1]);  // grey
  EXPECT_FLOAT_EQ(light[0], 1.0F);
  EXPECT_GT(light[1], full[1]);  // redder with tension
  EXPECT_FLOAT_EQ(full[1], 0.0F);
  EXPECT_EQ(over, full);
  EXPECT_EQ(nan, slack);
}

}  // namespace
}  // namespace passive_force_control
