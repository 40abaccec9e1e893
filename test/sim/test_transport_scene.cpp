// The generated N-vehicle transport scene (sim::transportSceneXml): layout from the object's
// geometry and N, and the refusals (N out of range, an object too heavy to lift, attachments
// outside the object, overlapping vehicles), also through the YAML key `transport_n`.
#include <gtest/gtest.h>

#include <fstream>
#include <string>

#include <mujoco/mujoco.h>

#include "passive_force_control/model/parameter_error.h"
#include "passive_force_control/sim/mujoco_world.h"
#include "passive_force_control/sim/scene_generator.h"
#include "sim_test_support.h"

namespace passive_force_control::sim {
namespace {

TransportSceneSpec plate(int n, double mass = 1.5) {
  TransportSceneSpec s;
  s.vehicle_count = n;
  s.shape = PayloadShape::kPlate;
  s.payload_length = 2.0;
  s.payload_width = 2.0;
  s.payload_mass = mass;
  return s;
}

std::string refusal(const TransportSceneSpec& s) {
  try {
    transportSceneXml(s, ".");
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(TransportScene, FourVehiclesTakeThePlateCorners) {
  const TransportLayout l = transportLayout(plate(4));
  ASSERT_EQ(l.vehicles.size(), 4u);
  for (std::size_t i = 0; i < 4; ++i) {
    EXPECT_NEAR(std::abs(l.attachments[i].x()), 1.0, 1e-12) << i;
    EXPECT_NEAR(std::abs(l.attachments[i].y()), 1.0, 1e-12) << i;
    EXPECT_NEAR(l.vehicles[i].x(), l.attachments[i].x(), 1e-12);  // right above (offset 0)
    EXPECT_NEAR(l.vehicles[i].y(), l.attachments[i].y(), 1e-12);
    EXPECT_DOUBLE_EQ(l.vehicles[i].z(), 1.0);
  }
  EXPECT_NEAR(l.attachments[0].x(), 1.0, 1e-12);  // firefly1 at the +x+y corner
  EXPECT_NEAR(l.attachments[0].y(), 1.0, 1e-12);
}

TEST(TransportScene, EveryNInRangeHasItsAttachmentsOnTheEdgeAndLoads) {
  for (int n = kMinTransportVehicles; n <= kMaxTransportVehicles; ++n) {
    TransportSceneSpec s = plate(n);
    s.vehicle_offset = 0.2;
    const TransportLayout l = transportLayout(s);
    ASSERT_EQ(static_cast<int>(l.attachments.size()), n);
    for (int i = 0; i < n; ++i) {
      const Eigen::Vector3d& a = l.attachments[i];
      // On the square's edge: one coordinate at +-1, the other within.
      EXPECT_NEAR(std::max(std::abs(a.x()), std::abs(a.y())), 1.0, 1e-9) << n << " " << i;
      EXPECT_NEAR((l.vehicles[i] - a).head<2>().norm(), 0.2, 1e-9);
    }
    const std::string path = ::testing::TempDir() + "/transport_plate.xml";
    writeTransportScene(s, testing::sourcePath("sim/models"), path);
    char error[512] = "";
    mjModel* m = mj_loadXML(path.c_str(), nullptr, error, sizeof(error));
    ASSERT_NE(m, nullptr) << error;
    EXPECT_EQ(m->ntendon, n);
    const int payload = mj_name2id(m, mjOBJ_BODY, "payload");
    EXPECT_NEAR(m->body_mass[payload], 1.5, 1e-12);
    // Box inertia about z: m (l^2 + w^2) / 12.
    EXPECT_NEAR(m->body_inertia[3 * payload + 2], 1.5 * 8.0 / 12.0, 1e-9);
    mj_deleteModel(m);
  }
}

TEST(TransportScene, RefusesVehicleCountsOutsideTheRange) {
  for (int n : {0, 1, 2, 7, 12}) {
    const std::string what = refusal(plate(n));
    EXPECT_NE(what.find("vehicle_count must be in [3, 6]"), std::string::npos) << n << ": " << what;
  }
}

TEST(TransportScene, RefusesAnObjectTheVehiclesCannotLiftWithTheMarginInTheMessage) {
  TransportSceneSpec s = plate(4, 20.0);
  // Hover needs (4 * 1.53 + 20) * 9.81 = 256.2 N of 144 N: margin 1 - 256.2 / 144 = -77.9 %.
  EXPECT_NEAR(transportThrustMargin(s), 1.0 - (4 * 1.53 + 20.0) * 9.81 / 144.0, 1e-12);
  const std::string what = refusal(s);
  EXPECT_NE(what.find("4 vehicles cannot lift a 20.000 kg object"), std::string::npos) << what;
  EXPECT_NE(what.find("thrust margin -77.9 %"), std::string::npos) << what;
  EXPECT_NE(what.find("required 30.0 %"), std::string::npos) << what;
  // Just inside the margin (30 %): accepted; the same object for 3 vehicles is refused.
  s.payload_mass = 0.7 * 4 * 36.0 / 9.81 - 4 * 1.53 - 0.01;
  EXPECT_EQ(refusal(s), "");
  s.vehicle_count = 3;
  EXPECT_NE(refusal(s).find("3 vehicles cannot lift"), std::string::npos);
  // One Firefly alone could not carry the default plate with that margin either.
  TransportSceneSpec one = plate(3, 1.5);
  one.vehicle_count = 1;
  EXPECT_LT(1.0 - (1.53 + 1.5) * 9.81 / 36.0, one.min_thrust_margin);
}

TEST(TransportScene, RefusesAttachmentsOutsideTheObject) {
  TransportSceneSpec s = plate(3);
  s.attachments = {{1.0, 1.0}, {-1.0, 0.2}, {0.3, -1.05}};
  std::string what = refusal(s);
  EXPECT_NE(what.find("attachment 3 (0.300, -1.050) m lies outside the object"), std::string::npos)
      << what;
  s.attachments[2] = {0.3, -1.0};  // on the edge
  EXPECT_EQ(refusal(s), "");
  s.attachments.pop_back();
  EXPECT_NE(refusal(s).find("attachments: 2 points for 3 vehicles"), std::string::npos);
  TransportSceneSpec disc;
  disc.vehicle_count = 3;
  disc.attachments = {{0.8, 0.0}, {-0.4, 0.69}, {-0.4, -0.8}};  // the last beyond r = 0.8
  EXPECT_NE(refusal(disc).find("attachment 3"), std::string::npos);
  disc.attachments[2] = {std::nan(""), 0.0};
  EXPECT_NE(refusal(disc).find("attachment 3"), std::string::npos);
}

TEST(TransportScene, RefusesVehiclesThatWouldTouchAtTheStart) {
  TransportSceneSpec s = plate(4);
  s.attachments = {{1.0, 1.0}, {0.5, 1.0}, {-1.0, -1.0}, {1.0, -1.0}};
  EXPECT_NE(refusal(s).find("firefly1 and firefly2 start 0.500 m apart"), std::string::npos)
      << refusal(s);
}

TEST(TransportScene, YamlRefusalsNameTheirKey) {
  const std::string path = ::testing::TempDir() + "/transport_n_bad.yaml";
  auto refused_key = [&](const std::string& transport_n) {
    std::ofstream(path) << "world:\n  transport_n: " << transport_n
                        << "\n  models_directory: " << testing::sourcePath("sim/models")
                        << "\n  firefly_parameters: " << testing::sourcePath("config/firefly.yaml")
                        << "\n";
    try {
      WorldConfig::fromYamlFile(path);
    } catch (const ParameterError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(refused_key("{vehicle_count: 7, shape: plate}").find("world.transport_n.vehicle_count"),
            std::string::npos);
  const std::string heavy = refused_key("{vehicle_count: 3, shape: plate, payload_mass: 9.0}");
  EXPECT_NE(heavy.find("world.transport_n.payload_mass"), std::string::npos) << heavy;
  EXPECT_NE(heavy.find("thrust margin"), std::string::npos) << heavy;
  const std::string outside =
      refused_key("{vehicle_count: 3, shape: plate, attachments: [[1, 1], [-1, 0], [0, -1.5]]}");
  EXPECT_NE(outside.find("world.transport_n.attachments"), std::string::npos) << outside;
  EXPECT_NE(refused_key("{vehicle_count: 3, shape: plate, attachments: [[1, 1], [-1], [0, 0]]}")
                .find("point 2 must be [x, y]"),
            std::string::npos);
  EXPECT_NE(refused_key("{vehicle_count: 4, shape: triangle}").find("must be disc or plate"),
            std::string::npos);
  EXPECT_EQ(refused_key("{vehicle_count: 6, shape: plate, payload_mass: 1.5}"), "");
}

TEST(TransportScene, DefaultSceneIsTheFourVehiclePlate) {
  const WorldConfig c = testing::sceneConfig("transport_n.yaml");
  EXPECT_EQ(c.transport_scene.shape, PayloadShape::kPlate);
  EXPECT_EQ(c.vehicles.size(), 4u);
  EXPECT_DOUBLE_EQ(c.transport_scene.payload_mass, 1.5);
  // The lift check ran on the Firefly file's numbers: 6 k_n w_max^2.
  EXPECT_NEAR(c.transport_scene.vehicle_max_thrust, 6 * 8.54858e-6 * 838.0 * 838.0, 1e-9);
  MujocoWorld world(c);
  EXPECT_EQ(world.groundTruth().wires.size(), 4u);
}

}  // namespace
}  // namespace passive_force_control::sim
