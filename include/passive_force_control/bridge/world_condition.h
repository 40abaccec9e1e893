#pragma once
// What a world_status packet's state means to a vehicle: how loud its bridge reports it.

#include <pfc_lcm/world_status_t.hpp>

namespace passive_force_control::bridge {

enum class WorldCondition {
  kRunning,
  /// STOPPED_FOR_RESTART: the world_restart fault (docs/faults.md): the world wrote its
  /// checkpoint and a restored world continues; expected, so a WARN, not an ERROR.
  kPlannedRestart,
  /// STOPPED_SHUTDOWN: the world ended in order (its node was stopped, e.g. at a scenario's
  /// end) and said so; no state follows, but nothing failed: a WARN.
  kShutDown,
  /// Every other state: a lockstep timeout, a world error, or a value this build does not know
  /// (the packet is untrusted): the world is lost, an ERROR.
  kStopped,
};

constexpr WorldCondition worldCondition(int state) {
  if (state == pfc_lcm::world_status_t::RUNNING) return WorldCondition::kRunning;
  if (state == pfc_lcm::world_status_t::STOPPED_FOR_RESTART) {
    return WorldCondition::kPlannedRestart;
  }
  if (state == pfc_lcm::world_status_t::STOPPED_SHUTDOWN) return WorldCondition::kShutDown;
  return WorldCondition::kStopped;
}

}  // namespace passive_force_control::bridge
