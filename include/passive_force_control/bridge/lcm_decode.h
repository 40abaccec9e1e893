#pragma once

#include <pfc_lcm/attitude_thrust_t.hpp>
#include <pfc_lcm/rotor_speeds_t.hpp>
#include <pfc_lcm/vehicle_state_t.hpp>
#include <pfc_lcm/world_status_t.hpp>

namespace passive_force_control::bridge {

/// Why a received LCM packet was not turned into a message. Every packet is untrusted: the
/// lcm-gen decoders check the type fingerprint and the buffer end, but resize arrays and
/// strings to whatever length the packet claims (a negative or huge count throws or
/// allocates gigabytes). These functions check the claimed lengths against the packet size
/// first, and reject trailing bytes, so that a decoded message is exactly one whole packet.
enum class DecodeStatus {
  kOk,
  kWrongType,       // fingerprint of another type (or garbage)
  kTruncated,       // shorter than the message it claims to be
  kTrailingBytes,   // longer than the message it claims to be
  kBadArrayLength,  // a claimed array or string length that cannot be right
};

const char* toString(DecodeStatus status);

DecodeStatus decodeVehicleState(const void* data, int size, pfc_lcm::vehicle_state_t* out);
DecodeStatus decodeAttitudeThrust(const void* data, int size, pfc_lcm::attitude_thrust_t* out);
/// max_count bounds the claimed rotor count (a Firefly has 6; anything above max_count is
/// rejected before the decoder allocates).
DecodeStatus decodeRotorSpeeds(const void* data, int size, int max_count,
                               pfc_lcm::rotor_speeds_t* out);
DecodeStatus decodeWorldStatus(const void* data, int size, pfc_lcm::world_status_t* out);

}  // namespace passive_force_control::bridge
