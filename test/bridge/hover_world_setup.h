#pragma once
// The world side of the bridge tests: the one-vehicle hover scene and the world server's
// configuration for a world, as every lockstep test and benchmark sets them up.

#include <string>
#include <vector>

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

/// Appends the first vehicle's true position, velocity and orientation (x, y, z, w) to `log`:
/// 10 numbers a step, what the bit-for-bit comparisons of the lockstep tests compare.
inline void appendVehicleTruth(const sim::MujocoWorld& world, std::vector<double>* log) {
  const auto& x = world.groundTruth().vehicles[0].state;
  log->insert(log->end(), x.position.data(), x.position.data() + 3);
  log->insert(log->end(), x.velocity.data(), x.velocity.data() + 3);
  log->insert(log->end(), x.orientation.coeffs().data(), x.orientation.coeffs().data() + 4);
}

}  // namespace passive_force_control::bridge::test
