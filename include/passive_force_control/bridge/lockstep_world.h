#pragma once

#include <chrono>
#include <cstdint>
#include <deque>
#include <functional>
#include <mutex>
#include <string>
#include <vector>

#include <pfc_lcm/ground_truth_t.hpp>
#include <pfc_lcm/rotor_speeds_t.hpp>

#include "passive_force_control/bridge/lcm_world_server.h"
#include "passive_force_control/model/parameter_reader.h"
#include "passive_force_control/sim/mujoco_world.h"

namespace passive_force_control::bridge {

/// How the world runs its control steps (config/world.yaml, `world_nodelet:`).
struct LockstepConfig {
  bool lockstep = true;
  double lockstep_timeout = 2.0;  // s wall: a vehicle that does not answer step k -> stop
  double startup_timeout = 60.0;  // s wall: every vehicle must answer step 0 within this
  double startup_resend = 0.2;    // s wall: step 0 is re-sent to vehicles that came up late
  double real_time_factor = 0.0;  // pacing target; 0 = as fast as lockstep allows
  double end_time = 0.0;          // s sim time after which the world stops (0 = never)
  /// world_restart: the file the world writes its checkpoint to when it stops for the fault
  /// (the world nodelet's ~checkpoint_file, not in the YAML). Required by that fault.
  std::string checkpoint_file;

  /// Reads the keys above from `r`; throws ParameterError naming a bad key.
  static LockstepConfig fromYaml(const ParameterReader& r);
  /// Throws ParameterError for a combination that cannot run (no lockstep and no pacing).
  void validate() const;
};

/// What happens between two control steps.
enum class StepWait {
  kLockstep,        // wait for every vehicle's answer, then go on at once
  kLockstepPaced,   // wait for every answer, then sleep until the paced tick
  kRealTimePacing,  // take whatever answers arrive until the tick; no waiting for anyone
};
StepWait stepWait(const LockstepConfig& config);

/// Real-time pacing: the wall-time tick at which the next control step may begin.
class Pacer {
 public:
  using Clock = std::chrono::steady_clock;
  /// `real_time_factor` <= 0: pacing off (every call is a no-op, deadline() is meaningless).
  Pacer(double control_period, double real_time_factor);
  bool paced() const { return period_ > Clock::duration::zero(); }
  void start(Clock::time_point now) { next_tick_ = now; }
  /// The tick after the current one: control_period / real_time_factor of wall time later.
  void advance();
  /// More than 1 s behind: start again from `now` instead of catching up in a burst.
  /// Returns true if it did.
  bool resyncIfBehind(Clock::time_point now);
  Clock::time_point deadline() const { return next_tick_; }

 private:
  Clock::duration period_{};
  Clock::time_point next_tick_{};
};

/// Fills `msg` with the ground truth's LCM form (per-vehicle true state, period-mean external
/// force and body torque, rotor speeds; payload pose; period-mean wire tensions). In place:
/// the vectors keep their capacity. `seq` and the counts are set by LcmWorldServer.
void fillGroundTruthMessage(const sim::GroundTruth& truth, pfc_lcm::ground_truth_t* msg);

/// How a run ended (world_status_t state and a sentence).
struct LockstepOutcome {
  int8_t state = pfc_lcm::world_status_t::STOPPED_SHUTDOWN;
  std::string reason;
  double overall_real_time_factor = 0.0;  // sim time / wall time since the first step began
  /// A loud stop (timeout, error): anything but STOPPED_SHUTDOWN and STOPPED_FOR_RESTART.
  bool failed() const {
    return state != pfc_lcm::world_status_t::STOPPED_SHUTDOWN && !stoppedForRestart();
  }
  /// world_restart: the world wrote its checkpoint and stopped; a restored world continues.
  bool stoppedForRestart() const { return state == pfc_lcm::world_status_t::STOPPED_FOR_RESTART; }
};

/// What the world thread reports while it runs; every call comes from the thread in run().
/// The defaults do nothing, so a test overrides only what it looks at.
class LockstepListener {
 public:
  virtual ~LockstepListener() = default;
  /// World time for the vehicles' current step (start-up re-sends included): /clock.
  virtual void onTime(const sim::MujocoWorld& /*world*/) {}
  /// After each control period, before the next step opens: ground truth, tf, markers.
  virtual void onStepped(const sim::MujocoWorld& /*world*/) {}
  virtual void onWaitingForStart(const std::vector<std::string>& /*missing*/) {}
  /// After a stack_restart window: step `step` is re-sent to the restarting vehicles that
  /// have not answered it yet (`missing`), every startup_resend, until they do.
  virtual void onWaitingForRestart(const std::vector<std::string>& /*missing*/, uint64_t /*step*/) {
  }
  /// Every restarting vehicle answered (after `wall_seconds` of waiting).
  virtual void onRestarted(const std::vector<std::string>& /*vehicles*/, double /*wall_seconds*/) {}
  virtual void onStarted(double /*wall_seconds*/) {}
  /// The autopilot refused a command the link accepted (stamp older than its last one, ...).
  virtual void onCommandRejected(int /*vehicle*/, const ReceivedCommand& /*command*/) {}
  virtual void onAutopilotMode(int /*vehicle*/, sim::AutopilotMode /*mode*/) {}
  /// Once a second of wall time.
  virtual void onRealTimeFactor(double /*real_time_factor*/) {}
  /// The server counted a new link problem (`what` is the latest, `count` all so far).
  virtual void onLinkProblem(const std::string& /*what*/, uint64_t /*count*/) {}
  /// End of each loop iteration (after the answers to the new step arrived).
  virtual void onIteration() {}
};

/// Per vehicle: what the link faults did (docs/faults.md).
struct LinkFaultCounters {
  uint64_t states_withheld = 0;   // steps whose state was not sent (odometry_dropout, lcm_loss)
  uint64_t commands_lost = 0;     // answers received and discarded (lcm_loss)
  uint64_t commands_delayed = 0;  // answers applied later than their step (lcm_delay)
  uint64_t restarts = 0;          // start-up handshakes after a stack_restart window
  double restart_wait_s = 0.0;    // wall time the world waited for them (all of them)
};

/// Diagnostics numbers, copied at the end of each step (readable from any thread).
struct LockstepStatus {
  double time = 0.0;
  uint64_t step = 0;
  double real_time_factor = 0.0;
  bool stopped = false;
  LockstepOutcome outcome;
  sim::WorldCounters world;
  std::vector<sim::AutopilotMode> autopilot_modes;
  std::vector<WorldVehicleCounters> link;
  std::vector<LinkFaultCounters> link_faults;
  uint64_t unknown_vehicle_commands = 0;
  uint64_t world_restarts = 0;  // world_restart: restores this run went through (this one's too)
};

/// The MuJoCo world as the vehicles' hardware, run over the LCM link (the protocol is in
/// docs/bridge.md):
///   start-up: step 0 is opened and its states re-sent every startup_resend until every vehicle
///     answered it (or startup_timeout: stop);
///   each step k: apply the answers to k -> 10 physics steps -> ground truth -> open k+1, send
///     its states and rotor speeds -> end_time? -> wait for every answer to k+1 (lockstep,
///     lockstep_timeout: stop) or take what arrives until the paced tick (no lockstep);
///   stack_restart: a vehicle's states are withheld in the window (not awaited), the window is
///     stepped at most at real time (the restart of a process takes wall time: the harness's
///     kill lands in the window), and the first step after it is re-sent to that vehicle like
///     step 0 until the new stack answers it;
///   world_restart at step k (the first step at or after the fault's start): once every answer
///     to k is in and applied, the world writes a checkpoint (the MujocoWorld's, this runner's
///     and the server's sequence numbers) to config.checkpoint_file and stops with
///     STOPPED_FOR_RESTART; a new world restored from it (restoreFrom) goes on with k -> k+1,
///     no start-up handshake, the streams' sequence numbers continuing.
/// What answers a step is LcmWorldServer's business (today: a command whose `step` is k); the
/// runner only asks it whether every vehicle answered, so a stricter answer (e.g. one computed
/// through the whole vehicle chain from state k) changes the server and the bridge, not this.
/// No ROS: the MujocoWorld nodelet, the tests and the benchmark run this same code.
class LockstepWorld {
 public:
  /// `world` and `server` (built for world->vehicleNames()) must outlive this; `listener` may
  /// be null. Throws ParameterError for a bad config.
  LockstepWorld(sim::MujocoWorld* world, LcmWorldServer* server, const LockstepConfig& config,
                LockstepListener* listener = nullptr);

  /// Runs until end_time, a stop (timeout, world error) or `keep_running` turning false
  /// (checked once per step and per start-up re-send). Publishes world_status on LCM: RUNNING
  /// once a second, and the final state with the reason. Call once.
  LockstepOutcome run(const std::function<bool()>& keep_running);

  /// world_restart: continue from a checkpoint written by a world of the same config that
  /// stopped for the fault (before run()). Throws sim::CheckpointError naming the problem (a
  /// missing, truncated or corrupt file, another scene, another vehicle count); the world and
  /// the server are then unchanged.
  void restoreFrom(const std::string& path);
  /// The checkpoint this runner writes at a world_restart (also for tests): the framed
  /// bytes of world_checkpoint.h, holding the world's own checkpoint.
  std::vector<std::uint8_t> linkCheckpoint() const;
  void restoreLinkCheckpoint(const std::uint8_t* data, std::size_t size);

  /// Thread-safe copy of the latest numbers.
  LockstepStatus status() const;
  const LockstepConfig& config() const { return config_; }

 private:
  bool start(const std::function<bool()>& keep_running, LockstepOutcome* outcome);
  bool loop(const std::function<bool()>& keep_running, LockstepOutcome* outcome);
  bool restartHandshake(const std::function<bool()>& keep_running, LockstepOutcome* outcome);
  void paceRestartWindow();
  void applyCommands();
  void publishVehicles();
  void publishGroundTruth();
  void measureRealTimeFactor();
  void reportAutopilotModes();
  void reportLinkProblems();
  void publishStatus(int8_t state, const std::string& detail);
  void snapshot();
  bool endTimeReached() const;
  bool worldRestartBetween(double before, double after) const;
  LockstepOutcome stop(int8_t state, const std::string& why);

  sim::MujocoWorld* world_;
  LcmWorldServer* server_;
  LockstepConfig config_;
  LockstepListener* listener_;
  LockstepListener no_listener_;

  /// An answer held back by lcm_delay until the world reaches `apply_step`.
  struct DelayedCommand {
    uint64_t apply_step = 0;
    ReceivedCommand command;
  };

  pfc_lcm::rotor_speeds_t rotor_msg_{};
  std::vector<std::deque<DelayedCommand>> delayed_;  // per vehicle, apply_step non-decreasing
  std::vector<LinkFaultCounters> link_faults_;
  pfc_lcm::ground_truth_t truth_msg_{};
  std::vector<sim::AutopilotMode> autopilot_modes_;
  uint64_t problems_reported_ = 0;
  double real_time_factor_ = 0.0;
  Pacer::Clock::time_point rtf_window_start_wall_{};
  double rtf_window_start_sim_ = 0.0;
  Pacer::Clock::time_point run_start_wall_{};
  Pacer::Clock::time_point restart_tick_{};  // real-time pacing of a stack_restart window
  bool restart_pacing_ = false;
  double run_start_sim_ = 0.0;
  bool running_ = false;
  bool restored_ = false;  // restoreFrom: the first step's answers are already applied
  uint64_t world_restarts_ = 0;

  mutable std::mutex status_mutex_;
  LockstepStatus status_;
};

}  // namespace passive_force_control::bridge
