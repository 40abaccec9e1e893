#pragma once

#include <algorithm>
#include <cstdint>

#include <pfc_lcm/rotor_speeds_t.hpp>
#include <pfc_lcm/vehicle_state_t.hpp>

#include "passive_force_control/sim/ground_truth.h"

// Header-only: the world's measurements as LCM messages, written once for the world nodelet and
// the bridge tests/benchmarks (needs only the struct definitions, so no extra link dependency).
namespace passive_force_control::bridge {

/// The state estimate of control step `step`, sent at world time `sent_time`.
inline pfc_lcm::vehicle_state_t vehicleStateMessage(int64_t step, double sent_time,
                                                    const sim::StateEstimate& e) {
  pfc_lcm::vehicle_state_t s{};
  s.step = step;
  // A latency-delayed estimate before t = 0 does not exist on a ROS clock: clamp at 0.
  s.stamp = std::max(0.0, e.stamp);
  s.sent_time = sent_time;
  for (int a = 0; a < 3; ++a) {
    s.position[a] = e.position[a];
    s.velocity[a] = e.velocity[a];
    s.angular_velocity[a] = e.angular_velocity[a];
  }
  s.orientation[0] = e.orientation.w();
  s.orientation[1] = e.orientation.x();
  s.orientation[2] = e.orientation.y();
  s.orientation[3] = e.orientation.z();
  return s;
}

/// Fills `msg` in place (its speed vector keeps its capacity: no allocation per step).
inline void fillRotorSpeedsMessage(int64_t step, const sim::RotorSpeedMeasurement& n,
                                   pfc_lcm::rotor_speeds_t* msg) {
  msg->step = step;
  msg->stamp = std::max(0.0, n.stamp);
  msg->speeds.assign(n.speeds.data(), n.speeds.data() + n.speeds.size());
}

}  // namespace passive_force_control::bridge
