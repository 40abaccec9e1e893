#pragma once

// The LinearMpc nodelet's configuration from its ROS parameters: the vehicle file, the layered
// component YAML (~config_files / ~config_file, ~overrides), the private parameters that predate
// ~overrides, the whole-chain pairing (docs/bridge.md) and the admittance axes the MPC predicts
// (docs/control_design.md).
#include <ros/node_handle.h>

#include <string>

#include "passive_force_control/mpc/linear_mpc.h"
#include "passive_force_control/mpc/linear_mpc_parameters.h"
#include "passive_force_control/mpc/linear_mpc_supervisor.h"
#include "passive_force_control/mpc/reference_pairing.h"

namespace passive_force_control {

struct LinearMpcNodeletConfig {
  mpc::LinearMpcParameters params;
  mpc::LinearMpcSafetyParameters safety;
  mpc::ReferencePairingParameters pairing;
  mpc::AdmittanceCoupling admittance;  // its axis model (~admittance_config_files)
  std::string source = "defaults";     // the files read, for log lines
};

/// Throws ParameterError (with the ROS parameter's name for private ones) on a bad value.
LinearMpcNodeletConfig loadLinearMpcNodeletConfig(ros::NodeHandle& pnh);

}  // namespace passive_force_control
