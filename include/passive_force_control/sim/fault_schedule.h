#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "passive_force_control/model/parameter_reader.h"

namespace passive_force_control::sim {

/// A fault the world injects (docs/faults.md).
enum class FaultKind {
  kGust,             // a force of `magnitude` N along `direction` on the target vehicle
  kRotorEfficiency,  // rotor `rotor` of the target makes `magnitude` (0..1) of its thrust
  kRotorFailure,     // rotor `rotor` of the target stops (its set point is held at 0)
  kOdometryDropout,  // the target's state estimate is not sent
  kOdometryJump,     // the target's estimate jumps by `magnitude` m along `direction`
  kWireBreak,        // the wire (tendon) `target` fails: no tension from then on
  kLcmLoss,          // each state / command of the target is lost with probability `magnitude`
  kLcmDelay,         // the target's commands are applied `magnitude` s late
  kWind,             // air moving at `magnitude` m/s along `direction`: drag on the target
  kWireSnag,         // the payload end of wire `target` is held where it was for `duration` s
  kStackRestart,     // the target's stack restarts: states withheld for `duration` s, then the
                     // world waits for the new stack's first answer (a start-up handshake)
  kWorldRestart,     // the world's process stops at `start` with a checkpoint and is restored
                     // from it after `duration` s of wall time (bridge::LockstepWorld)
};

const char* toString(FaultKind kind);
/// false for an unknown name.
bool faultKindFromString(const std::string& name, FaultKind* kind);
/// The valid names, comma-separated, for error messages.
std::string faultKindNames();

struct FaultConfig {
  FaultKind kind = FaultKind::kGust;
  double start = 0.0;     // s, world time
  double duration = 0.0;  // s; 0 = permanent
  /// N (gust), fraction (rotor_efficiency, lcm_loss), m (odometry_jump), s (lcm_delay),
  /// m/s (wind)
  double magnitude = 0.0;
  /// Vehicle name ("" = the first vehicle), or for wire_break and wire_snag the wire's tendon
  /// ("" = the first wire).
  std::string target;
  Eigen::Vector3d direction = Eigen::Vector3d::UnitX();  // world frame, normalised on use
  int rotor = 0;                                         // 0..5, rotor faults

  bool activeAt(double t) const { return t >= start && (duration <= 0.0 || t < start + duration); }

  /// Keys: name, start, duration, magnitude, target, direction, rotor. Keys named in errors.
  static FaultConfig fromYaml(const ParameterReader& reader);
  /// ParameterError naming the key (without prefix).
  void validate() const;
};

/// The longest lcm_delay (s).
constexpr double kMaxLcmDelay = 5.0;
/// The strongest wind (m/s).
constexpr double kMaxWind = 15.0;
/// The longest wire_snag (s).
constexpr double kMaxSnag = 60.0;
/// The longest stack_restart window (s): the world's autopilot holds 2 s, then descends at
/// 0.3 m/s; a longer window only measures the descent.
constexpr double kMaxStackRestart = 30.0;
/// The longest world_restart outage (s wall): the vehicles' stacks wait for the world that long.
constexpr double kMaxWorldRestart = 30.0;
/// Whether a fault acts on a wire (its target names a tendon) rather than on a vehicle.
inline bool targetsWire(FaultKind kind) {
  return kind == FaultKind::kWireBreak || kind == FaultKind::kWireSnag;
}

/// Which way a packet travels on the LCM link.
enum class LinkDirection { kState = 0, kCommand = 1 };

/// Whether the packet of `vehicle` at control step `step` going `direction` is lost under an
/// lcm_loss of `fraction`: a counter-based draw (splitmix64 of seed, vehicle, step, direction),
/// so the decision depends on nothing but its arguments (no RNG state, no call order).
bool linkPacketLost(std::uint64_t seed, int vehicle, std::uint64_t step, LinkDirection direction,
                    double fraction);

/// The link faults for one vehicle's packets of one control step.
struct LinkFaults {
  bool state_lost = false;     // the state (and rotor speeds) of this step is not sent
  bool command_lost = false;   // the answer to this step is received and discarded
  double command_delay = 0.0;  // s: the answer to this step is applied this much later
  /// The first step after a stack_restart window: the world re-sends this step's state until
  /// the restarted stack answers it (startup_resend, startup_timeout), as at step 0.
  bool restart_handshake = false;
  /// Inside a stack_restart window: the stack is down (its states are withheld).
  bool stack_down = false;
};

/// Which faults are active at a time: a pure function of the list and t, so that the
/// schedule is deterministic and the same in every run with the same config.
class FaultSchedule {
 public:
  FaultSchedule() = default;
  explicit FaultSchedule(std::vector<FaultConfig> faults) : faults_(std::move(faults)) {}

  const std::vector<FaultConfig>& faults() const { return faults_; }
  bool active(std::size_t index, double t) const { return faults_[index].activeAt(t); }
  /// Indices of the faults active at t.
  std::vector<std::size_t> activeAt(double t) const;
  /// Number of faults active at t.
  int activeCount(double t) const;

 private:
  std::vector<FaultConfig> faults_;
};

}  // namespace passive_force_control::sim
