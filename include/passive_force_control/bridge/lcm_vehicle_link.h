#pragma once

#include <array>
#include <atomic>
#include <cstdint>
#include <memory>
#include <string>

#include <pfc_lcm/attitude_thrust_t.hpp>
#include <pfc_lcm/rotor_speeds_t.hpp>
#include <pfc_lcm/vehicle_state_t.hpp>
#include <pfc_lcm/world_status_t.hpp>

#include "passive_force_control/bridge/lcm_channels.h"
#include "passive_force_control/bridge/lcm_poll.h"
#include "passive_force_control/bridge/message_checks.h"
#include "passive_force_control/bridge/sequence_tracker.h"
#include "passive_force_control/bridge/stream_order.h"

namespace passive_force_control::bridge {

struct VehicleLinkConfig {
  std::string url = kDefaultLcmUrl;
  bool allow_network = false;  // a URL reaching beyond the host (lcm_url_policy.h)
  std::string vehicle;         // channel prefix, isValidVehicleName()
  CommandLimits limits;
  int rotor_count = model::kRotorCount;
  double max_rotor_speed_reading = 1.2 * 838.0;  // rad/s, noise margin above the rotor limit
  double quaternion_tolerance = 1e-3;
  /// A stream may advance by at most this many steps and seconds per message (more: dropped,
  /// until 5 consecutive messages agree on the new origin; see StreamOrder). Above the longest
  /// gap a world fault may leave (9 s, sim::FaultConfig::validate): in lockstep the world waits
  /// for the answer to the first state after the gap, which must not be dropped.
  int64_t max_step_jump = 1000;
  double max_stamp_jump = 10.0;
  /// Throws ParameterError for impossible values.
  void validate() const;
};

/// What went wrong with one packet or command; the listener turns it into a log line.
enum class LinkProblem {
  kMalformedPacket,     // does not decode: truncated, wrong type, impossible lengths
  kInvalidValue,        // decodes but holds NaN/Inf, a non-unit quaternion, a wrong rotor count
  kSequenceGap,         // messages of a stream were lost (the newest is still used)
  kOutOfOrder,          // step/stamp backwards or jumping implausibly: dropped (or a resync)
  kCommandRejected,     // non-finite command: not forwarded
  kCommandClamped,      // out-of-range command: forwarded clamped
  kCommandWithoutState  // a command before any state: nothing to answer
};
const char* toString(LinkProblem problem);

/// Receives the link's accepted messages, in the thread that calls LcmVehicleLink::handle().
class VehicleLinkListener {
 public:
  virtual ~VehicleLinkListener() = default;
  virtual void onState(const pfc_lcm::vehicle_state_t& state) = 0;
  virtual void onRotorSpeeds(const pfc_lcm::rotor_speeds_t& speeds) = 0;
  /// The world re-sent the latest state (it waits for this vehicle's answer to start):
  /// already answered, so not passed to onState again, but the stream is alive.
  virtual void onStateResent(const pfc_lcm::vehicle_state_t& /*state*/) {}
  virtual void onWorldStatus(const pfc_lcm::world_status_t& /*status*/) {}
  virtual void onLinkProblem(LinkProblem problem, const std::string& what) = 0;
};

/// Snapshot of the link's counters (diagnostics).
struct VehicleLinkCounters {
  uint64_t states = 0;
  uint64_t states_resent = 0;  // re-sends of the latest step (world start-up), not faults
  uint64_t state_resyncs = 0;  // the stream restarted from a new origin
  uint64_t state_malformed = 0;
  uint64_t state_invalid = 0;
  uint64_t state_gaps = 0;
  uint64_t state_missed = 0;
  uint64_t state_out_of_order = 0;
  uint64_t rotor_speeds = 0;
  uint64_t rotor_speeds_malformed = 0;
  uint64_t rotor_speeds_invalid = 0;
  uint64_t rotor_speeds_gaps = 0;
  uint64_t rotor_speeds_missed = 0;
  uint64_t rotor_speeds_out_of_order = 0;
  uint64_t world_status_malformed = 0;
  uint64_t commands_sent = 0;
  uint64_t commands_clamped = 0;
  uint64_t commands_rejected = 0;
  uint64_t commands_without_state = 0;
  /// Faults among them (bad packets, gaps, refused or clamped commands).
  uint64_t faults() const;
};

/// A counter with its report name (the diagnostics key).
struct NamedLinkCounter {
  const char* name;
  uint64_t value;
};
/// Every counter of `c` with its report name, in report order.
std::array<NamedLinkCounter, 19> namedCounters(const VehicleLinkCounters& c);

struct CommandResult {
  CommandCheck check = CommandCheck::kOk;
  bool sent = false;  // something went out on <mav>/command
  int64_t step = -1;  // the step it answers
};

/// Vehicle side of the LCM hardware link: receives `<mav>/state`, `<mav>/rotor_speeds` and
/// `world_status`, checks every packet, and sends `<mav>/command` stamped with the step of the
/// latest accepted state (the lockstep answer). handle() runs in one receiving thread;
/// sendCommand() may be called from any other thread.
class LcmVehicleLink {
 public:
  /// Throws ParameterError for a bad config, LinkError when LCM cannot open the URL.
  LcmVehicleLink(const VehicleLinkConfig& config, VehicleLinkListener* listener);
  ~LcmVehicleLink();
  LcmVehicleLink(const LcmVehicleLink&) = delete;
  LcmVehicleLink& operator=(const LcmVehicleLink&) = delete;

  /// Waits up to timeout_s for one packet and dispatches it to the listener.
  PollResult handle(double timeout_s);

  /// Checks and sends a command for the latest state step. A non-finite command is not
  /// forwarded: the link answers the step with the explicit "no usable command" marker (all
  /// fields NaN) so that a lockstep world does not stall, and the world's autopilot keeps its
  /// own failsafe. Returns what was done.
  CommandResult sendCommand(const AttitudeThrustValues& command, double stamp);

  bool hasState() const { return latest_step_.load() >= 0; }
  int64_t latestStep() const { return latest_step_.load(); }
  double latestStateStamp() const { return latest_stamp_.load(); }
  VehicleLinkCounters counters() const;
  const VehicleLinkConfig& config() const { return config_; }

 private:
  void onStatePacket(const lcm::ReceiveBuffer* rbuf, const std::string& channel);
  void onRotorSpeedsPacket(const lcm::ReceiveBuffer* rbuf, const std::string& channel);
  void onWorldStatusPacket(const lcm::ReceiveBuffer* rbuf, const std::string& channel);
  void publish(const pfc_lcm::attitude_thrust_t& msg);

  VehicleLinkConfig config_;
  VehicleLinkListener* listener_;
  std::unique_ptr<lcm::LCM> lcm_;
  std::string command_channel_;

  // Receiving thread only.
  SequenceTracker state_seq_;
  SequenceTracker rotor_seq_;
  pfc_lcm::vehicle_state_t state_msg_;
  pfc_lcm::rotor_speeds_t rotor_msg_;
  pfc_lcm::world_status_t status_msg_;
  StreamOrder state_order_;
  StreamOrder rotor_order_;

  // Shared with the sending thread.
  std::atomic<int64_t> latest_step_{-1};
  std::atomic<double> latest_stamp_{0.0};
  std::atomic<int64_t> command_seq_{0};
  std::atomic<int64_t> last_command_step_{-1};

  struct AtomicCounters;
  std::unique_ptr<AtomicCounters> counters_;
};

}  // namespace passive_force_control::bridge
