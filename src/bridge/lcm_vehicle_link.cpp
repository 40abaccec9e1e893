#include "passive_force_control/bridge/lcm_vehicle_link.h"

#include <cmath>
#include <limits>

#include "passive_force_control/bridge/lcm_decode.h"
#include "passive_force_control/bridge/lcm_url_policy.h"
#include "passive_force_control/model/parameter_error.h"

namespace passive_force_control::bridge {

uint64_t VehicleLinkCounters::faults() const {
  return state_malformed + state_invalid + rotor_speeds_malformed + rotor_speeds_invalid +
         state_gaps + rotor_speeds_gaps + commands_rejected + commands_clamped;
}

std::array<NamedLinkCounter, 19> namedCounters(const VehicleLinkCounters& c) {
  return {{{"states", c.states},
           {"states_resent", c.states_resent},
           {"state_resyncs", c.state_resyncs},
           {"state_malformed", c.state_malformed},
           {"state_invalid", c.state_invalid},
           {"state_sequence_gaps", c.state_gaps},
           {"state_missed", c.state_missed},
           {"state_out_of_order", c.state_out_of_order},
           {"rotor_speeds", c.rotor_speeds},
           {"rotor_speeds_malformed", c.rotor_speeds_malformed},
           {"rotor_speeds_invalid", c.rotor_speeds_invalid},
           {"rotor_speeds_sequence_gaps", c.rotor_speeds_gaps},
           {"rotor_speeds_missed", c.rotor_speeds_missed},
           {"rotor_speeds_out_of_order", c.rotor_speeds_out_of_order},
           {"world_status_malformed", c.world_status_malformed},
           {"commands_sent", c.commands_sent},
           {"commands_clamped", c.commands_clamped},
           {"commands_rejected", c.commands_rejected},
           {"commands_without_state", c.commands_without_state}}};
}

struct LcmVehicleLink::AtomicCounters {
  std::atomic<uint64_t> states{0}, states_resent{0}, state_resyncs{0}, state_malformed{0},
      state_invalid{0}, state_out_of_order{0};
  std::atomic<uint64_t> rotor_speeds{0}, rotor_speeds_malformed{0}, rotor_speeds_invalid{0},
      rotor_speeds_out_of_order{0};
  std::atomic<uint64_t> world_status_malformed{0};
  std::atomic<uint64_t> commands_sent{0}, commands_clamped{0}, commands_rejected{0},
      commands_without_state{0};
  // Copies of the trackers' counts, for readers in other threads.
  std::atomic<uint64_t> state_gaps{0}, state_missed{0}, rotor_speeds_gaps{0},
      rotor_speeds_missed{0};
};

const char* toString(LinkProblem problem) {
  switch (problem) {
    case LinkProblem::kMalformedPacket:
      return "malformed packet";
    case LinkProblem::kInvalidValue:
      return "invalid value";
    case LinkProblem::kSequenceGap:
      return "sequence gap";
    case LinkProblem::kOutOfOrder:
      return "out of order";
    case LinkProblem::kCommandRejected:
      return "command rejected";
    case LinkProblem::kCommandClamped:
      return "command clamped";
    case LinkProblem::kCommandWithoutState:
      return "command without state";
  }
  return "unknown";
}

void VehicleLinkConfig::validate() const {
  if (!isValidVehicleName(vehicle)) {
    throw ParameterError("mav_name", "'" + vehicle + "' is not a vehicle name ([A-Za-z0-9_]+)");
  }
  if (url.empty()) {
    throw ParameterError("lcm_url", "must not be empty");
  }
  limits.validate();
  if (rotor_count <= 0 || rotor_count > 16) {
    throw ParameterError("rotor_count", "must be in 1..16");
  }
  if (!std::isfinite(max_rotor_speed_reading) || max_rotor_speed_reading <= 0.0) {
    throw ParameterError("max_rotor_speed_reading", "must be positive and finite");
  }
  if (max_step_jump < 1) {
    throw ParameterError("max_step_jump", "must be >= 1");
  }
  if (!std::isfinite(max_stamp_jump) || max_stamp_jump <= 0.0) {
    throw ParameterError("max_stamp_jump", "must be positive and finite");
  }
  if (!std::isfinite(quaternion_tolerance) || quaternion_tolerance <= 0.0 ||
      quaternion_tolerance >= 0.5) {
    throw ParameterError("quaternion_tolerance", "must be in (0, 0.5)");
  }
}

LcmVehicleLink::LcmVehicleLink(const VehicleLinkConfig& config, VehicleLinkListener* listener)
    : config_(config),
      listener_(listener),
      state_order_(config.max_step_jump, config.max_stamp_jump),
      rotor_order_(config.max_step_jump, config.max_stamp_jump),
      counters_(std::make_unique<AtomicCounters>()) {
  config_.validate();
  if (listener_ == nullptr) {
    throw ParameterError("listener", "must not be null");
  }
  enforceLcmUrlPolicy(config_.url, config_.allow_network);
  lcm_ = makeLcm(config_.url);
  command_channel_ = commandChannel(config_.vehicle);
  lcm_->subscribe(stateChannel(config_.vehicle), &LcmVehicleLink::onStatePacket, this);
  lcm_->subscribe(rotorSpeedsChannel(config_.vehicle), &LcmVehicleLink::onRotorSpeedsPacket, this);
  lcm_->subscribe(kWorldStatusChannel, &LcmVehicleLink::onWorldStatusPacket, this);
}

LcmVehicleLink::~LcmVehicleLink() = default;

PollResult LcmVehicleLink::handle(double timeout_s) {
  return handleWithTimeout(*lcm_, timeout_s);
}

void LcmVehicleLink::onStatePacket(const lcm::ReceiveBuffer* rbuf, const std::string& channel) {
  const DecodeStatus decoded = decodeVehicleState(rbuf->data, rbuf->data_size, &state_msg_);
  if (decoded != DecodeStatus::kOk) {
    ++counters_->state_malformed;
    listener_->onLinkProblem(LinkProblem::kMalformedPacket,
                             channel + ": " + toString(decoded) + " (" +
                                 std::to_string(rbuf->data_size) + " bytes), dropped");
    return;
  }
  const StateCheck check = checkVehicleState(config_.quaternion_tolerance, &state_msg_);
  if (check != StateCheck::kOk) {
    ++counters_->state_invalid;
    listener_->onLinkProblem(LinkProblem::kInvalidValue, channel + " step " +
                                                             std::to_string(state_msg_.step) +
                                                             ": " + toString(check) + ", dropped");
    return;
  }
  const SequenceResult seq = state_seq_.observe(state_msg_.seq);
  counters_->state_gaps = state_seq_.gaps();
  counters_->state_missed = state_seq_.missedTotal();
  const int64_t latest = latest_step_.load();
  const OrderVerdict order = state_order_.check(state_msg_.step, state_msg_.stamp);
  if (order == OrderVerdict::kResent) {
    // A re-send of the latest step: the world waits for an answer. Pass it on once more only
    // if this vehicle has not answered it yet (its stack may have missed the first one).
    ++counters_->states_resent;
    if (last_command_step_.load() >= latest) {
      listener_->onStateResent(state_msg_);
    } else {
      listener_->onState(state_msg_);
    }
    return;
  }
  if (order == OrderVerdict::kReject) {
    ++counters_->state_out_of_order;
    listener_->onLinkProblem(LinkProblem::kOutOfOrder,
                             channel + ": step " + std::to_string(state_msg_.step) + " stamp " +
                                 std::to_string(state_msg_.stamp) + " after step " +
                                 std::to_string(latest) + ": " + toString(order) + ", dropped");
    return;
  }
  if (order == OrderVerdict::kResync) {
    ++counters_->state_resyncs;
    listener_->onLinkProblem(
        LinkProblem::kOutOfOrder,
        channel + ": " + toString(order) + " at step " + std::to_string(state_msg_.step));
  }
  if (seq == SequenceResult::kGap) {
    listener_->onLinkProblem(LinkProblem::kSequenceGap,
                             channel + ": " + std::to_string(state_seq_.lastMissed()) +
                                 " message(s) lost before seq " + std::to_string(state_msg_.seq));
  }
  latest_stamp_ = state_msg_.stamp;
  latest_step_ = state_msg_.step;
  ++counters_->states;
  listener_->onState(state_msg_);
}

void LcmVehicleLink::onRotorSpeedsPacket(const lcm::ReceiveBuffer* rbuf,
                                         const std::string& channel) {
  const DecodeStatus decoded =
      decodeRotorSpeeds(rbuf->data, rbuf->data_size, config_.rotor_count, &rotor_msg_);
  if (decoded != DecodeStatus::kOk) {
    ++counters_->rotor_speeds_malformed;
    listener_->onLinkProblem(LinkProblem::kMalformedPacket,
                             channel + ": " + toString(decoded) + " (" +
                                 std::to_string(rbuf->data_size) + " bytes), dropped");
    return;
  }
  const RotorSpeedsCheck check =
      checkRotorSpeeds(rotor_msg_, config_.rotor_count, config_.max_rotor_speed_reading);
  if (check != RotorSpeedsCheck::kOk) {
    ++counters_->rotor_speeds_invalid;
    listener_->onLinkProblem(LinkProblem::kInvalidValue, channel + " step " +
                                                             std::to_string(rotor_msg_.step) +
                                                             ": " + toString(check) + ", dropped");
    return;
  }
  const SequenceResult seq = rotor_seq_.observe(rotor_msg_.seq);
  counters_->rotor_speeds_gaps = rotor_seq_.gaps();
  counters_->rotor_speeds_missed = rotor_seq_.missedTotal();
  const OrderVerdict order = rotor_order_.check(rotor_msg_.step, rotor_msg_.stamp);
  if (order == OrderVerdict::kResent || order == OrderVerdict::kReject) {
    ++counters_->rotor_speeds_out_of_order;
    listener_->onLinkProblem(LinkProblem::kOutOfOrder, channel + ": step " +
                                                           std::to_string(rotor_msg_.step) + ": " +
                                                           toString(order) + ", dropped");
    return;
  }
  if (seq == SequenceResult::kGap) {
    listener_->onLinkProblem(LinkProblem::kSequenceGap,
                             channel + ": " + std::to_string(rotor_seq_.lastMissed()) +
                                 " message(s) lost before seq " + std::to_string(rotor_msg_.seq));
  }
  ++counters_->rotor_speeds;
  listener_->onRotorSpeeds(rotor_msg_);
}

void LcmVehicleLink::onWorldStatusPacket(const lcm::ReceiveBuffer* rbuf,
                                         const std::string& channel) {
  const DecodeStatus decoded = decodeWorldStatus(rbuf->data, rbuf->data_size, &status_msg_);
  if (decoded != DecodeStatus::kOk) {
    ++counters_->world_status_malformed;
    listener_->onLinkProblem(LinkProblem::kMalformedPacket,
                             channel + ": " + toString(decoded) + ", dropped");
    return;
  }
  listener_->onWorldStatus(status_msg_);
}

CommandResult LcmVehicleLink::sendCommand(const AttitudeThrustValues& command, double stamp) {
  CommandResult result;
  result.step = latest_step_.load();
  if (result.step < 0) {
    ++counters_->commands_without_state;
    listener_->onLinkProblem(LinkProblem::kCommandWithoutState,
                             command_channel_ + ": no state received yet, command dropped");
    return result;
  }
  AttitudeThrustValues values = command;
  result.check = sanitizeCommand(config_.limits, &values);
  pfc_lcm::attitude_thrust_t msg{};
  msg.step = result.step;
  msg.seq = command_seq_++;
  msg.stamp = std::isfinite(stamp) ? stamp : latest_stamp_.load();
  if (result.check == CommandCheck::kRejectedNonFinite) {
    // The "no usable command" marker: answers the step, carries nothing the world could fly.
    constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
    msg.roll = msg.pitch = msg.yaw_rate = msg.thrust = kNaN;
    ++counters_->commands_rejected;
    listener_->onLinkProblem(LinkProblem::kCommandRejected,
                             command_channel_ + " step " + std::to_string(result.step) +
                                 ": non-finite command rejected (answered as 'no command')");
  } else {
    if (result.check == CommandCheck::kClamped) {
      ++counters_->commands_clamped;
      listener_->onLinkProblem(LinkProblem::kCommandClamped,
                               command_channel_ + " step " + std::to_string(result.step) +
                                   ": command beyond the limits, clamped");
    }
    msg.roll = values.roll;
    msg.pitch = values.pitch;
    msg.yaw_rate = values.yaw_rate;
    msg.thrust = values.thrust;
  }
  publish(msg);
  last_command_step_ = result.step;
  ++counters_->commands_sent;
  result.sent = true;
  return result;
}

void LcmVehicleLink::publish(const pfc_lcm::attitude_thrust_t& msg) {
  lcm_->publish(command_channel_, &msg);
}

VehicleLinkCounters LcmVehicleLink::counters() const {
  const AtomicCounters& c = *counters_;
  VehicleLinkCounters s;
  s.states = c.states;
  s.states_resent = c.states_resent;
  s.state_resyncs = c.state_resyncs;
  s.state_malformed = c.state_malformed;
  s.state_invalid = c.state_invalid;
  s.state_gaps = c.state_gaps;
  s.state_missed = c.state_missed;
  s.state_out_of_order = c.state_out_of_order;
  s.rotor_speeds = c.rotor_speeds;
  s.rotor_speeds_malformed = c.rotor_speeds_malformed;
  s.rotor_speeds_invalid = c.rotor_speeds_invalid;
  s.rotor_speeds_gaps = c.rotor_speeds_gaps;
  s.rotor_speeds_missed = c.rotor_speeds_missed;
  s.rotor_speeds_out_of_order = c.rotor_speeds_out_of_order;
  s.world_status_malformed = c.world_status_malformed;
  s.commands_sent = c.commands_sent;
  s.commands_clamped = c.commands_clamped;
  s.commands_rejected = c.commands_rejected;
  s.commands_without_state = c.commands_without_state;
  return s;
}

}  // namespace passive_force_control::bridge
