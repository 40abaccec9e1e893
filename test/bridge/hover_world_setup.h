#pragma once
// The world side of the bridge tests: the one-vehicle hover scene and the world server's
// configuration for a world, as every lockstep test and benchmark sets them up.

#include <string>

#include "passive_force_control/bridge/lcm_world_server.h"
#include "passive_force_control/bridge/message_checks.h"
#include "passive_force_control/sim/mujoco_world.h"

namespace passive_force_control::bridge::test {

/// test/bridge/world_hover.yaml, with MuJoCo's handlers installed.
inline sim::WorldConfig hoverWorldConfig() {
  sim::installMujocoHandlers();
  return sim::WorldConfig::fromYamlFile(std::string(PFC_SOURCE_DIR) +
                                        "/test/bridge/world_hover.yaml");
}

/// A world server on `url` for every vehicle of `world`, with the vehicles' command limits.
inline WorldServerConfig worldServerConfig(const std::string& url, const sim::MujocoWorld& world) {
  WorldServerConfig wc;
  wc.url = url;
  wc.vehicles = world.vehicleNames();
  wc.limits = CommandLimits::forVehicle(world.nominalParameters(), 0.6, 3.0);
  return wc;
}

}  // namespace passive_force_control::bridge::test
