#include <gtest/gtest.h>

#include <functional>
#include <string>

#include "passive_force_control/model/firefly_parameters.h"

using namespace passive_force_control;
using namespace passive_force_control::model;

namespace {
const std::string kConfig = std::string(PFC_SOURCE_DIR) + "/config/firefly.yaml";

// Loads config/firefly.yaml, applies `edit` to its firefly mapping, expects an error naming `key`.
void expectKeyError(const std::string& key, const std::function<void(YAML::Node&)>& edit) {
  YAML::Node root = YAML::LoadFile(kConfig);
  YAML::Node f = root["firefly"];
  edit(f);
  try {
    FireflyParameters::fromYaml(ParameterReader(root));
    FAIL() << "expected an error for " << key;
  } catch (const ParameterError& e) {
    EXPECT_EQ(e.key(), "firefly." + key) << e.what();
    EXPECT_NE(std::string(e.what()).find(key), std::string::npos);
  }
}
}  // namespace

TEST(FireflyParameters, ShippedConfigMatchesDesign) {
  const FireflyParameters p = FireflyParameters::fromYamlFile(kConfig);
  EXPECT_DOUBLE_EQ(p.body_mass, 1.5);
  EXPECT_DOUBLE_EQ(p.totalMass(), 1.53);
  EXPECT_DOUBLE_EQ(p.inertia.z(), 0.0977);
  EXPECT_DOUBLE_EQ(p.thrust_constant, 8.54858e-6);
  EXPECT_NEAR(p.rotor_angles[5], 330.0 * M_PI / 180.0, 1e-15);
  EXPECT_NEAR(p.hoverRotorSpeed(), 541.0, 1.0);
}

TEST(FireflyParameters, EveryValidationErrorNamesItsKey) {
  expectKeyError("body_mass", [](YAML::Node& f) { f["body_mass"] = 0.0; });
  expectKeyError("body_mass", [](YAML::Node& f) { f["body_mass"] = -1.0; });
  expectKeyError("body_mass", [](YAML::Node& f) { f.remove("body_mass"); });
  expectKeyError("body_mass", [](YAML::Node& f) { f["body_mass"] = ".nan"; });
  expectKeyError("body_mass", [](YAML::Node& f) { f["body_mass"] = "heavy"; });
  expectKeyError("rotor_mass", [](YAML::Node& f) { f["rotor_mass"] = -0.1; });
  expectKeyError("inertia", [](YAML::Node& f) { f["inertia"][1] = 0.0; });
  expectKeyError("inertia", [](YAML::Node& f) { f["inertia"].push_back(1.0); });
  expectKeyError("inertia", [](YAML::Node& f) { f["inertia"][0] = -0.03; });
  expectKeyError("arm_length", [](YAML::Node& f) { f["arm_length"] = 0.0; });
  expectKeyError("rotor_count", [](YAML::Node& f) { f["rotor_count"] = 4; });
  expectKeyError("rotor_angles_deg", [](YAML::Node& f) { f["rotor_angles_deg"].push_back(10); });
  expectKeyError("rotor_directions", [](YAML::Node& f) { f["rotor_directions"][0] = 2; });
  expectKeyError("rotor_directions", [](YAML::Node& f) { f["rotor_directions"][1] = 1; });
  expectKeyError("thrust_constant", [](YAML::Node& f) { f["thrust_constant"] = 0.0; });
  expectKeyError("moment_constant", [](YAML::Node& f) { f["moment_constant"] = -0.016; });
  expectKeyError("motor_time_constant", [](YAML::Node& f) { f["motor_time_constant"] = 0.0; });
  expectKeyError("max_rotor_speed", [](YAML::Node& f) { f["max_rotor_speed"] = 300.0; });
  expectKeyError("rotor_inertia", [](YAML::Node& f) { f["rotor_inertia"] = -1e-6; });
  expectKeyError("drag_coefficient", [](YAML::Node& f) { f["drag_coefficient"] = -1e-4; });
  expectKeyError("gravity", [](YAML::Node& f) { f["gravity"] = 0.0; });
}

TEST(FireflyParameters, MissingOrBrokenFileIsAClearError) {
  EXPECT_THROW(FireflyParameters::fromYamlFile("/nonexistent/firefly.yaml"), ParameterError);
  EXPECT_THROW(ParameterReader(YAML::Load("firefly: [1, 2")), YAML::Exception);
}
