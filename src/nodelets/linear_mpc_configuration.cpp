#include "linear_mpc_configuration.h"

#include <sstream>
#include <string>
#include <vector>

#include "passive_force_control/model/firefly_parameters.h"
#include "passive_force_control/model/parameter_error.h"
#include "passive_force_control/nodelet_support/nodelet_support.h"

namespace passive_force_control {

namespace {

// A private parameter; a value of the wrong type is refused, not silently ignored.
template <typename T>
bool privateParam(ros::NodeHandle& pnh, const std::string& key, const char* kind, T* value) {
  if (!pnh.hasParam(key)) return false;
  if (!pnh.getParam(key, *value)) throw ParameterError("~" + key, std::string("must be ") + kind);
  return true;
}

// The private parameters that predate `~overrides` (validated again by the core).
void applyPrivateOverrides(ros::NodeHandle& pnh, mpc::LinearMpcParameters* params,
                           mpc::LinearMpcSafetyParameters* safety) {
  std::string text;
  if (privateParam(pnh, "disturbance_source", "a string", &text)) {
    params->disturbance_source = mpc::parseDisturbanceSource(text, "~disturbance_source");
  }
  if (privateParam(pnh, "solver", "a string", &text)) {
    params->solver = mpc::parseSolverType(text, "~solver");
  }
  privateParam(pnh, "odometry_timeout", "a number", &safety->odometry_timeout);
  privateParam(pnh, "failsafe_hover_time", "a number", &safety->failsafe_hover_time);
  try {
    params->validate();
    safety->validate();
  } catch (const ParameterError& e) {
    throw ParameterError("~" + e.key(), e.reason());
  }
}

}  // namespace

LinearMpcNodeletConfig loadLinearMpcNodeletConfig(ros::NodeHandle& pnh) {
  LinearMpcNodeletConfig c;
  const std::string vehicle_file = pnh.param<std::string>("vehicle_config", "");
  const model::FireflyParameters vehicle =
      vehicle_file.empty() ? model::FireflyParameters()
                           : model::FireflyParameters::fromYamlFile(vehicle_file);
  c.params = mpc::LinearMpcParameters::defaultsFor(vehicle);
  if (pnh.hasParam("config_files") || pnh.hasParam("config_file")) {
    const LayeredConfig config = nodelet_support::loadComponentConfig(pnh);
    c.source = config.describe();
    c.params = mpc::LinearMpcParameters::fromYaml(config.reader(), vehicle);
    c.safety = mpc::LinearMpcSafetyParameters::fromYaml(config.reader());
  }
  applyPrivateOverrides(pnh, &c.params, &c.safety);
  // The admittance controller's axes (the same files it loads): the MPC predicts its compliant
  // reference with them (docs/control_design.md).
  std::string admittance_files;
  if (privateParam(pnh, "admittance_config_files", "a space-separated list of files",
                   &admittance_files)) {
    std::stringstream list(admittance_files);
    std::vector<std::string> files;
    for (std::string f; list >> f;) files.push_back(f);
    c.admittance.readModel(LayeredConfig::fromFiles(files).reader());
  }
  pnh.param("wait_for_reference", c.pairing.wait_for_reference, false);
  pnh.param("wait_for_first_reference", c.pairing.wait_for_first_reference, false);
  pnh.param("reference_timeout", c.pairing.reference_timeout, c.pairing.reference_timeout);
  pnh.param("reference_startup_timeout", c.pairing.startup_timeout, c.pairing.startup_timeout);
  return c;
}

}  // namespace passive_force_control
