#pragma once
// What a world_status packet's state means to a vehicle: how loud its bridge reports it.

#include <pfc_lcm/world_status_t.hpp>

namespace passive_force_control::bridge {

enum class WorldCondition {
  kRunning,
  /// STOPPED_FOR_RESTART: the world_restart fault (docs/faults.md): the world wrote its
  /// checkpoint and a restored world continues; expected, so a WARN, not an ERROR.
  kPlannedRestart,
  /// Every other state: a lockstep timeout, a world error, a shutdown, or a value this build
  /// does not know (the packet is untrusted): the world is lost, an ERROR.
  kStopped,
};

constexpr WorldCondition worldCondition(int state) {
  if (state == pfc_lcm::world_status_t::RUNNING) return WorldCondition::kRunning;
  if (state == pfc_lcm::world_status_t::STOPPED_FOR_RESTART) {
    return WorldCondition::kPlannedRestart;
  }
  return WorldCondition::kStopped;
}

}  // namespace passive_force_control::bridge
