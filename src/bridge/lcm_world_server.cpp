#include "passive_force_control/bridge/lcm_world_server.h"

#include <chrono>
#include <cmath>
#include <set>

#include "passive_force_control/bridge/lcm_decode.h"
#include "passive_force_control/bridge/lcm_url_policy.h"
#include "passive_force_control/model/parameter_error.h"

namespace passive_force_control::bridge {

void WorldServerConfig::validate() const {
  if (url.empty()) {
    throw ParameterError("lcm_url", "must not be empty");
  }
  if (vehicles.empty()) {
    throw ParameterError("vehicles", "the world needs at least one vehicle");
  }
  std::set<std::string> seen;
  for (const std::string& name : vehicles) {
    if (!isValidVehicleName(name)) {
      throw ParameterError("vehicles", "'" + name + "' is not a vehicle name ([A-Za-z0-9_]+)");
    }
    if (!seen.insert(name).second) {
      throw ParameterError("vehicles", "'" + name + "' appears twice");
    }
  }
  limits.validate();
}

LcmWorldServer::LcmWorldServer(const WorldServerConfig& config) : config_(config) {
  config_.validate();
  enforceLcmUrlPolicy(config_.url, config_.allow_network);
  lcm_ = makeLcm(config_.url);
  for (const std::string& name : config_.vehicles) {
    Vehicle v;
    v.name = name;
    v.state_channel = stateChannel(name);
    v.rotor_channel = rotorSpeedsChannel(name);
    vehicles_.push_back(std::move(v));
  }
  // One subscription for every "<name>/command": commands from unknown names are counted.
  lcm_->subscribe(kAnyCommandChannel, &LcmWorldServer::onCommandPacket, this);
}

LcmWorldServer::~LcmWorldServer() = default;

int LcmWorldServer::vehicleIndex(const std::string& name) const {
  for (std::size_t i = 0; i < vehicles_.size(); ++i) {
    if (vehicles_[i].name == name) {
      return static_cast<int>(i);
    }
  }
  return -1;
}

void LcmWorldServer::openStep(int64_t k) {
  open_step_ = k;
  for (Vehicle& v : vehicles_) {
    v.answered = false;
    v.skipped = false;
  }
}

WorldLinkState LcmWorldServer::linkState() const {
  WorldLinkState s;
  s.open_step = open_step_;
  s.truth_seq = truth_seq_;
  s.status_seq = status_seq_;
  s.unknown_vehicle = unknown_vehicle_;
  s.problem_count = problem_count_;
  for (const Vehicle& v : vehicles_) {
    WorldLinkState::Vehicle o;
    o.state_seq = v.state_seq;
    o.rotor_seq = v.rotor_seq;
    o.last_accepted_step = v.last_accepted_step;
    o.command_seq_started = v.command_seq.started();
    o.command_seq_last = v.command_seq.last();
    o.command_seq_gaps = v.command_seq.gaps();
    o.command_seq_missed = v.command_seq.missedTotal();
    o.command_seq_repeated = v.command_seq.repeated();
    o.command_seq_restarts = v.command_seq.restarts();
    o.counters = v.counters;
    s.vehicles.push_back(o);
  }
  return s;
}

void LcmWorldServer::resumeLinkState(const WorldLinkState& s) {
  if (s.vehicles.size() != vehicles_.size()) {
    throw ParameterError("vehicles", "the saved link has " + std::to_string(s.vehicles.size()) +
                                         " vehicle(s), this world " +
                                         std::to_string(vehicles_.size()));
  }
  openStep(s.open_step);
  truth_seq_ = s.truth_seq;
  status_seq_ = s.status_seq;
  unknown_vehicle_ = s.unknown_vehicle;
  problem_count_ = s.problem_count;
  for (std::size_t i = 0; i < vehicles_.size(); ++i) {
    Vehicle& v = vehicles_[i];
    const WorldLinkState::Vehicle& o = s.vehicles[i];
    v.state_seq = o.state_seq;
    v.rotor_seq = o.rotor_seq;
    v.last_accepted_step = o.last_accepted_step;
    v.command_seq.resume(o.command_seq_started, o.command_seq_last, o.command_seq_gaps,
                         o.command_seq_missed, o.command_seq_repeated, o.command_seq_restarts);
    v.counters = o.counters;
    v.pending.reset();
  }
}

void LcmWorldServer::skipAnswer(int vehicle) {
  Vehicle& v = vehicles_.at(vehicle);
  v.skipped = true;
}

void LcmWorldServer::publishState(int vehicle, pfc_lcm::vehicle_state_t state) {
  Vehicle& v = vehicles_.at(vehicle);
  state.seq = v.state_seq++;
  lcm_->publish(v.state_channel, &state);
}

void LcmWorldServer::publishRotorSpeeds(int vehicle, pfc_lcm::rotor_speeds_t speeds) {
  Vehicle& v = vehicles_.at(vehicle);
  speeds.seq = v.rotor_seq++;
  speeds.count = static_cast<int32_t>(speeds.speeds.size());
  lcm_->publish(v.rotor_channel, &speeds);
}

void LcmWorldServer::publishGroundTruth(pfc_lcm::ground_truth_t truth) {
  truth.seq = truth_seq_++;
  truth.vehicle_count = static_cast<int32_t>(truth.vehicles.size());
  truth.wire_count = static_cast<int32_t>(truth.wire_tensions.size());
  lcm_->publish(kGroundTruthChannel, &truth);
}

void LcmWorldServer::publishWorldStatus(pfc_lcm::world_status_t status) {
  status.seq = status_seq_++;
  lcm_->publish(kWorldStatusChannel, &status);
}

bool LcmWorldServer::allAnswered() const {
  for (const Vehicle& v : vehicles_) {
    if (!v.answered && !v.skipped) {
      return false;
    }
  }
  return true;
}

LockstepResult LcmWorldServer::waitForAllCommands(double timeout_s) {
  using Clock = std::chrono::steady_clock;
  const auto deadline = Clock::now() + std::chrono::duration<double>(timeout_s);
  LockstepResult result;
  while (!allAnswered()) {
    const double left = std::chrono::duration<double>(deadline - Clock::now()).count();
    if (left <= 0.0) {
      break;
    }
    handleWithTimeout(*lcm_, left);
  }
  // Take whatever is already queued too, so the next step does not start with old packets.
  pollCommands(0.0);
  result.complete = allAnswered();
  for (Vehicle& v : vehicles_) {
    if (!v.answered && !v.skipped) {
      result.missing.push_back(v.name);
      ++v.counters.lockstep_timeouts;
    }
  }
  return result;
}

void LcmWorldServer::pollCommands(double timeout_s) {
  if (handleWithTimeout(*lcm_, timeout_s) != PollResult::kHandled) {
    return;
  }
  while (handleWithTimeout(*lcm_, 0.0) == PollResult::kHandled) {
  }
}

std::optional<ReceivedCommand> LcmWorldServer::takeCommand(int vehicle) {
  Vehicle& v = vehicles_.at(vehicle);
  std::optional<ReceivedCommand> command = v.pending;
  v.pending.reset();
  return command;
}

void LcmWorldServer::problem(const std::string& what) {
  last_problem_ = what;
  ++problem_count_;
}

void LcmWorldServer::onCommandPacket(const lcm::ReceiveBuffer* rbuf, const std::string& channel) {
  const std::optional<std::string> name = vehicleFromCommandChannel(channel);
  const int index = name ? vehicleIndex(*name) : -1;
  if (index < 0) {
    ++unknown_vehicle_;
    last_unknown_ = channel;
    problem(channel + ": no vehicle of that name in this world, ignored");
    return;
  }
  Vehicle& v = vehicles_[index];
  const DecodeStatus decoded = decodeAttitudeThrust(rbuf->data, rbuf->data_size, &command_msg_);
  if (decoded != DecodeStatus::kOk) {
    ++v.counters.malformed;
    problem(channel + ": " + toString(decoded) + " (" + std::to_string(rbuf->data_size) +
            " bytes), dropped");
    return;
  }
  const pfc_lcm::attitude_thrust_t& msg = command_msg_;
  const SequenceResult seq = v.command_seq.observe(msg.seq);
  v.counters.sequence_gaps = v.command_seq.gaps();
  v.counters.sequence_missed = v.command_seq.missedTotal();
  if (seq == SequenceResult::kRepeated) {
    // Counted, but the step decides: a bogus far-ahead seq must not silence the vehicle.
    ++v.counters.out_of_order;
    problem(channel + ": seq " + std::to_string(msg.seq) + " repeated or reordered");
  }
  const std::string step_text =
      " step " + std::to_string(msg.step) + " (open step " + std::to_string(open_step_) + ")";
  if (msg.step > open_step_) {
    ++v.counters.future;
    problem(channel + step_text + ": command for a step not opened yet, dropped");
    return;
  }
  const bool late = config_.lockstep ? msg.step < open_step_ : msg.step <= v.last_accepted_step;
  if (late) {
    ++v.counters.late;
    problem(channel + step_text + ": late command, dropped");
    return;
  }
  if (config_.lockstep && v.answered) {
    ++v.counters.duplicate;
    problem(channel + step_text + ": second answer to the step, the first one counts");
    return;
  }
  v.answered = true;
  v.last_accepted_step = msg.step;
  AttitudeThrustValues values{msg.roll, msg.pitch, msg.yaw_rate, msg.thrust};
  const CommandCheck check = sanitizeCommand(config_.limits, &values);
  if (check == CommandCheck::kRejectedNonFinite || !std::isfinite(msg.stamp)) {
    // Answered, but nothing to fly: the autopilot keeps its failsafe behaviour.
    ++v.counters.rejected;
    v.pending.reset();
    problem(channel + step_text + ": non-finite command, rejected");
    return;
  }
  if (check == CommandCheck::kClamped) {
    ++v.counters.clamped;
    problem(channel + step_text + ": command beyond the limits, clamped");
  }
  ++v.counters.commands;
  v.pending = ReceivedCommand{msg.step, msg.stamp, values};
}

}  // namespace passive_force_control::bridge
