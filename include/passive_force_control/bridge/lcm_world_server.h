#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <pfc_lcm/attitude_thrust_t.hpp>
#include <pfc_lcm/ground_truth_t.hpp>
#include <pfc_lcm/rotor_speeds_t.hpp>
#include <pfc_lcm/vehicle_state_t.hpp>
#include <pfc_lcm/world_status_t.hpp>

#include "passive_force_control/bridge/lcm_channels.h"
#include "passive_force_control/bridge/lcm_poll.h"
#include "passive_force_control/bridge/message_checks.h"
#include "passive_force_control/bridge/sequence_tracker.h"

namespace passive_force_control::bridge {

struct WorldServerConfig {
  std::string url = kDefaultLcmUrl;
  bool allow_network = false;         // a URL reaching beyond the host (lcm_url_policy.h)
  std::vector<std::string> vehicles;  // distinct, isValidVehicleName()
  CommandLimits limits;
  /// true: a step is answered only by a command for exactly that step (the world waits);
  /// false (real-time pacing): the newest command for any step up to the open one is used.
  bool lockstep = true;
  void validate() const;
};

/// A command as the world accepted it.
struct ReceivedCommand {
  int64_t step = -1;
  double stamp = 0.0;
  AttitudeThrustValues values;
};

/// Per-vehicle counters of the world side (diagnostics).
struct WorldVehicleCounters {
  uint64_t commands = 0;   // accepted (usable) commands
  uint64_t malformed = 0;  // packets that do not decode
  uint64_t rejected = 0;   // non-finite commands (the "no usable command" answer)
  uint64_t clamped = 0;    // out-of-range commands, clamped
  uint64_t late = 0;       // for a step the world already left
  uint64_t future = 0;     // for a step the world has not opened: bogus
  uint64_t duplicate = 0;  // a second answer to the same step (the first one counts)
  uint64_t sequence_gaps = 0;
  uint64_t sequence_missed = 0;
  uint64_t out_of_order = 0;  // repeated or older seq
  uint64_t lockstep_timeouts = 0;
};

/// What the server keeps between steps that a restored world must continue (world_restart):
/// the sequence numbers of every stream, the open step and what each vehicle answered.
struct WorldLinkState {
  struct Vehicle {
    int64_t state_seq = 0;
    int64_t rotor_seq = 0;
    int64_t last_accepted_step = -1;
    bool command_seq_started = false;
    int64_t command_seq_last = 0;
    uint64_t command_seq_gaps = 0;
    uint64_t command_seq_missed = 0;
    uint64_t command_seq_repeated = 0;
    uint64_t command_seq_restarts = 0;
    WorldVehicleCounters counters;
  };
  std::vector<Vehicle> vehicles;
  int64_t open_step = -1;
  int64_t truth_seq = 0;
  int64_t status_seq = 0;
  uint64_t unknown_vehicle = 0;
  uint64_t problem_count = 0;
};

struct LockstepResult {
  bool complete = false;
  std::vector<std::string> missing;  // vehicles that did not answer in time
};

/// World side of the LCM hardware link: publishes every vehicle's state and rotor speeds, the
/// ground truth and the world status, and collects the commands with the lockstep bookkeeping
/// (which vehicle answered step k, late, future and duplicate answers, sequence gaps, packets
/// from vehicles the world does not have). Single-threaded: the world thread calls everything.
class LcmWorldServer {
 public:
  /// Throws ParameterError for a bad config, LinkError when LCM cannot open the URL.
  explicit LcmWorldServer(const WorldServerConfig& config);
  ~LcmWorldServer();
  LcmWorldServer(const LcmWorldServer&) = delete;
  LcmWorldServer& operator=(const LcmWorldServer&) = delete;

  int vehicleCount() const { return static_cast<int>(vehicles_.size()); }
  const std::string& vehicleName(int i) const { return vehicles_.at(i).name; }
  /// Index of a vehicle name, or -1.
  int vehicleIndex(const std::string& name) const;

  /// Opens control step k: from now on a command for k answers it; older steps are late.
  void openStep(int64_t k);
  int64_t openStepIndex() const { return open_step_; }

  /// The open step's state was not sent to `vehicle` (a fault withheld it): its answer is not
  /// awaited (counts as answered, with no command). A command for the step is still taken.
  void skipAnswer(int vehicle);

  /// A new process answers for `vehicle` from now on (stack_restart): its command stream
  /// starts a new sequence (not counted as reordered).
  void expectNewSender(int vehicle) { vehicles_.at(vehicle).command_seq.expectNewSender(); }

  /// The state a restored world's server continues from (world_restart). Call between steps,
  /// after the open step's answers were taken.
  WorldLinkState linkState() const;
  /// Continues `state` (same vehicle count, else ParameterError): the next state, rotor-speed,
  /// truth and status messages carry the next sequence numbers, and the vehicles' command
  /// streams continue. Opens `state.open_step` with nothing answered.
  void resumeLinkState(const WorldLinkState& state);

  /// Publish functions fill in `seq` (per channel) themselves.
  void publishState(int vehicle, pfc_lcm::vehicle_state_t state);
  void publishRotorSpeeds(int vehicle, pfc_lcm::rotor_speeds_t speeds);
  void publishGroundTruth(pfc_lcm::ground_truth_t truth);
  void publishWorldStatus(pfc_lcm::world_status_t status);

  /// Lockstep: handles incoming packets until every vehicle answered the open step, or
  /// `timeout_s` passed (then the result names who is missing and the timeout is counted).
  LockstepResult waitForAllCommands(double timeout_s);
  /// Handles what is queued, waiting at most `timeout_s` for the first packet.
  void pollCommands(double timeout_s = 0.0);

  bool answered(int vehicle) const { return vehicles_.at(vehicle).answered; }
  bool allAnswered() const;
  /// The usable command that arrived for vehicle i since the last take (nullopt: none, or the
  /// vehicle answered with the "no usable command" marker).
  std::optional<ReceivedCommand> takeCommand(int vehicle);

  const WorldVehicleCounters& counters(int vehicle) const { return vehicles_.at(vehicle).counters; }
  /// Commands on "<name>/command" for a name the world does not have.
  uint64_t unknownVehicleCommands() const { return unknown_vehicle_; }
  const std::string& lastUnknownVehicle() const { return last_unknown_; }
  /// Human-readable line of the latest rejected or dropped command (for rate-limited logs).
  const std::string& lastProblem() const { return last_problem_; }
  uint64_t problemCount() const { return problem_count_; }

 private:
  struct Vehicle {
    std::string name;
    std::string state_channel;
    std::string rotor_channel;
    int64_t state_seq = 0;
    int64_t rotor_seq = 0;
    SequenceTracker command_seq;
    bool answered = false;
    bool skipped = false;  // the open step's state was withheld: no answer awaited
    int64_t last_accepted_step = -1;
    std::optional<ReceivedCommand> pending;
    WorldVehicleCounters counters;
  };

  void onCommandPacket(const lcm::ReceiveBuffer* rbuf, const std::string& channel);
  void problem(const std::string& what);

  WorldServerConfig config_;
  std::unique_ptr<lcm::LCM> lcm_;
  std::vector<Vehicle> vehicles_;
  int64_t open_step_ = -1;
  int64_t truth_seq_ = 0;
  int64_t status_seq_ = 0;
  uint64_t unknown_vehicle_ = 0;
  std::string last_unknown_;
  std::string last_problem_;
  uint64_t problem_count_ = 0;
  pfc_lcm::attitude_thrust_t command_msg_;
};

}  // namespace passive_force_control::bridge
