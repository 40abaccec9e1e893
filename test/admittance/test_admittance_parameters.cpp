#include <gtest/gtest.h>

#include <functional>
#include <limits>
#include <string>

#include "admittance_test_utils.h"
#include "passive_force_control/admittance/admittance_parameters.h"
#include "passive_force_control/model/layered_config.h"

using namespace passive_force_control;
using namespace passive_force_control::admittance;

namespace {
const std::string kSlave = test::kSourceDir + "/config/admittance.yaml";  // base = slave's axes

// The shipped base + role overlay (config/admittance/ROLE.yaml), as vehicle.launch loads them.
AdmittanceParameters role(const std::string& name) {
  return AdmittanceParameters::fromYaml(
      LayeredConfig::fromFiles({kSlave, test::kSourceDir + "/config/admittance/" + name + ".yaml"})
          .reader());
}

// Loads the slave config, applies `edit` to its admittance mapping, expects an error on `key`.
void expectKeyError(const std::string& key, const std::function<void(YAML::Node&)>& edit) {
  YAML::Node root = YAML::LoadFile(kSlave);
  YAML::Node a = root["admittance"];
  edit(a);
  try {
    AdmittanceParameters::fromYaml(ParameterReader(root));
    ADD_FAILURE() << "expected an error for " << key;
  } catch (const ParameterError& e) {
    EXPECT_EQ(e.key(), "admittance." + key) << e.what();
    EXPECT_NE(std::string(e.what()).find(key), std::string::npos) << e.what();
  }
}

const double kNaN = std::numeric_limits<double>::quiet_NaN();
}  // namespace

TEST(AdmittanceParameters, ShippedConfigsLoad) {
  const AdmittanceParameters slave = role("slave");
  EXPECT_EQ(slave.axes[kAxisX].stiffness, 0.0);
  EXPECT_EQ(slave.axes[kAxisY].stiffness, 0.0);
  EXPECT_EQ(slave.axes[kAxisZ].stiffness, 10.0);  // paper VI-E
  EXPECT_TRUE(slave.axes[kAxisX].enabled);
  EXPECT_EQ(slave.control_rate, 100.0);

  const AdmittanceParameters leash = role("leash");
  for (const auto& a : leash.axes) {
    EXPECT_EQ(a.stiffness, 0.0);  // paper VI-D: full compliance on every axis
    EXPECT_TRUE(a.enabled);
  }

  const AdmittanceParameters master = role("master");
  for (const auto& a : master.axes) EXPECT_FALSE(a.enabled);  // flies as if alone
  EXPECT_TRUE(master.collision.enabled);
  EXPECT_TRUE(master.landing.enabled);
}

TEST(AdmittanceParameters, EveryBadAxisValueIsRefusedWithItsKey) {
  for (const char* axis : {"x", "y", "z", "yaw"}) {
    const std::string k = std::string("axes.") + axis + ".";
    auto set = [axis](const char* name, double v) {
      return [axis, name, v](YAML::Node& a) { a["axes"][axis][name] = v; };
    };
    expectKeyError(k + "virtual_mass", set("virtual_mass", 0.0));
    expectKeyError(k + "virtual_mass", set("virtual_mass", -1.0));
    expectKeyError(k + "virtual_mass", set("virtual_mass", kNaN));
    expectKeyError(k + "damping", set("damping", -0.1));
    expectKeyError(k + "damping", set("damping", kNaN));
    expectKeyError(k + "stiffness", set("stiffness", -1.0));
    expectKeyError(k + "stiffness", set("stiffness", std::numeric_limits<double>::infinity()));
    expectKeyError(k + "threshold_on", set("threshold_on", -0.5));
    expectKeyError(k + "threshold_off", set("threshold_off", -0.5));
    expectKeyError(k + "threshold_off", set("threshold_off", 100.0));  // above threshold_on
    expectKeyError(k + "max_deviation", set("max_deviation", 0.0));
    expectKeyError(k + "max_speed", set("max_speed", -2.0));
    expectKeyError(k + "virtual_mass",
                   [axis](YAML::Node& a) { a["axes"][axis].remove("virtual_mass"); });
    expectKeyError(k + "damping", [axis](YAML::Node& a) { a["axes"][axis]["damping"] = "soft"; });
  }
  expectKeyError("axes.yaw", [](YAML::Node& a) { a["axes"].remove("yaw"); });
}

TEST(AdmittanceParameters, EveryBadTimeOrThresholdIsRefusedWithItsKey) {
  expectKeyError("control_rate", [](YAML::Node& a) { a["control_rate"] = 0.0; });
  expectKeyError("control_rate", [](YAML::Node& a) { a["control_rate"] = kNaN; });
  expectKeyError("stale_timeout", [](YAML::Node& a) { a["stale_timeout"] = -0.1; });
  expectKeyError("stale_timeout", [](YAML::Node& a) { a["stale_timeout"] = 0.001; });  // < 1 step
  expectKeyError("calibration.duration",
                 [](YAML::Node& a) { a["calibration"]["duration"] = -2.0; });
  expectKeyError("calibration.duration", [](YAML::Node& a) { a["calibration"]["duration"] = 0.0; });
  expectKeyError("calibration.hover_speed",
                 [](YAML::Node& a) { a["calibration"]["hover_speed"] = -1.0; });
  expectKeyError("calibration.hover_time",
                 [](YAML::Node& a) { a["calibration"]["hover_time"] = -1.0; });
  expectKeyError("calibration.hover_position_tolerance",
                 [](YAML::Node& a) { a["calibration"]["hover_position_tolerance"] = kNaN; });
  expectKeyError("landing.force_threshold",
                 [](YAML::Node& a) { a["landing"]["force_threshold"] = -5.0; });
  expectKeyError("landing.force_threshold",
                 [](YAML::Node& a) { a["landing"]["force_threshold"] = 30.0; });  // > collision
  expectKeyError("landing.duration", [](YAML::Node& a) { a["landing"]["duration"] = -0.5; });
  expectKeyError("landing.duration", [](YAML::Node& a) { a["landing"]["duration"] = kNaN; });
  expectKeyError("collision.force_threshold",
                 [](YAML::Node& a) { a["collision"]["force_threshold"] = 0.0; });
  expectKeyError("collision.retreat_distance",
                 [](YAML::Node& a) { a["collision"]["retreat_distance"] = -1.0; });
  expectKeyError("collision.safe_mode",
                 [](YAML::Node& a) { a["collision"]["safe_mode"] = "teleport"; });
  expectKeyError("collision.safe_position", [](YAML::Node& a) {
    a["collision"]["safe_mode"] = "fixed";
    a["collision"].remove("safe_position");
  });
  expectKeyError("collision.safe_position", [](YAML::Node& a) {
    a["collision"]["safe_position"] = std::vector<double>{1.0, 2.0};
  });
  expectKeyError("calibration", [](YAML::Node& a) { a.remove("calibration"); });
  expectKeyError("max_translational_speed",
                 [](YAML::Node& a) { a["max_translational_speed"] = 0.0; });
  expectKeyError("max_translational_speed",
                 [](YAML::Node& a) { a["max_translational_speed"] = kNaN; });
  expectKeyError("max_reference_lead", [](YAML::Node& a) { a["max_reference_lead"] = -0.3; });
  expectKeyError("axes.y.threshold_on", [](YAML::Node& a) {
    a["horizontal_gate"] = true;
    a["axes"]["y"]["threshold_on"] = 2.0;
  });
}

TEST(AdmittanceParameters, MissingRootAndFileAreNamed) {
  try {
    AdmittanceParameters::fromYaml(ParameterReader(YAML::Load("other: 1")));
    ADD_FAILURE();
  } catch (const ParameterError& e) {
    EXPECT_EQ(e.key(), "admittance");
  }
  try {
    AdmittanceParameters::fromYamlFile("/nonexistent/admittance.yaml");
    ADD_FAILURE();
  } catch (const ParameterError& e) {
    EXPECT_EQ(e.key(), "/nonexistent/admittance.yaml");
  }
}

TEST(AdmittanceParameters, ValidateCatchesProgrammaticValues) {
  AdmittanceParameters p;
  p.validate();  // defaults are valid
  p.axes[kAxisYaw].virtual_mass = 0.0;
  try {
    p.validate();
    ADD_FAILURE();
  } catch (const ParameterError& e) {
    EXPECT_EQ(e.key(), "admittance.axes.yaw.virtual_mass");
  }
}

TEST(AdmittanceParameters, OdometryTimeoutIsValidatedAndDefaultsToHalfASecond) {
  expectKeyError("odometry_timeout", [](YAML::Node& a) { a["odometry_timeout"] = 0.0; });
  expectKeyError("odometry_timeout", [](YAML::Node& a) { a["odometry_timeout"] = -0.5; });
  expectKeyError("odometry_timeout", [](YAML::Node& a) { a["odometry_timeout"] = kNaN; });
  expectKeyError("odometry_timeout", [](YAML::Node& a) { a["odometry_timeout"] = "fresh"; });
  YAML::Node root = YAML::LoadFile(kSlave);
  root["admittance"]["odometry_timeout"] = 1.5;
  EXPECT_EQ(AdmittanceParameters::fromYaml(ParameterReader(root)).odometry_timeout, 1.5);
  root["admittance"].remove("odometry_timeout");
  EXPECT_EQ(AdmittanceParameters::fromYaml(ParameterReader(root)).odometry_timeout, 0.5);
}

TEST(AdmittanceParameters, ResumeCalibrationIsABooleanOnByDefault) {
  EXPECT_TRUE(role("slave").resume_calibration);  // in the base, so every role has it
  EXPECT_TRUE(role("master").resume_calibration);
  YAML::Node root = YAML::LoadFile(kSlave);
  ASSERT_TRUE(root["admittance"]["resume_calibration"].IsDefined()) << "the base holds the key";
  root["admittance"]["resume_calibration"] = false;
  EXPECT_FALSE(AdmittanceParameters::fromYaml(ParameterReader(root)).resume_calibration);
  root["admittance"].remove("resume_calibration");
  EXPECT_TRUE(AdmittanceParameters::fromYaml(ParameterReader(root)).resume_calibration);
  expectKeyError("resume_calibration", [](YAML::Node& a) { a["resume_calibration"] = "maybe"; });
  expectKeyError("resume_calibration", [](YAML::Node& a) { a["resume_calibration"] = 2.5; });
}
