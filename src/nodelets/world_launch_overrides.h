#pragma once

// The MuJoCo world's launch-time overrides of its scene (world.launch arguments, for sweeps):
// model mismatch, payload mass, wire length and one injected fault, each validated with the
// ROS parameter's name in the error.
#include <ros/node_handle.h>

#include "passive_force_control/sim/world_config.h"

namespace passive_force_control {

/// `~mismatch` (one fraction f: mass and inertia +f, thrust constant -f, the pessimistic signs:
/// heavier and weaker than the flight code believes), then `~mismatch_mass`, `~mismatch_inertia`,
/// `~mismatch_thrust_constant` (each truth = nominal * (1 + f), f in (-0.5, 0.5)),
/// `~payload_mass` (kg, the scene's payload body), `~wire_length` (m, every wire the scene
/// lists) and `~fault` with `~fault_start|duration|magnitude|target` (docs/faults.md). Throws
/// ParameterError naming the parameter; the config is validated again at the end.
void applyWorldLaunchOverrides(const ros::NodeHandle& pnh, sim::WorldConfig* config);

}  // namespace passive_force_control
