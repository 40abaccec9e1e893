#include "linear_mpc_configuration.h"

#include "passive_force_control/model/firefly_parameters.h"
#include "passive_force_control/model/parameter_error.h"
#include "passive_force_control/nodelet_support/nodelet_support.h"

namespace passive_force_control {

namespace {

// The private parameters that predate `~overrides` (validated again by the core).
void applyPrivateOverrides(ros::NodeHandle& pnh, mpc::LinearMpcParameters* params,
                           mpc::LinearMpcSafetyParameters* safety) {
  std::string text;
  if (pnh.getParam("disturbance_source", text)) {
    params->disturbance_source = mpc::parseDisturbanceSource(text, "~disturbance_source");
  }
  if (pnh.getParam("solver", text)) params->solver = mpc::parseSolverType(text, "~solver");
  pnh.param("odometry_timeout", safety->odometry_timeout, safety->odometry_timeout);
  pnh.param("failsafe_hover_time", safety->failsafe_hover_time, safety->failsafe_hover_time);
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
  pnh.param("wait_for_reference", c.pairing.wait_for_reference, false);
  pnh.param("wait_for_first_reference", c.pairing.wait_for_first_reference, false);
  pnh.param("reference_timeout", c.pairing.reference_timeout, c.pairing.reference_timeout);
  pnh.param("reference_startup_timeout", c.pairing.startup_timeout, c.pairing.startup_timeout);
  return c;
}

}  // namespace passive_force_control
