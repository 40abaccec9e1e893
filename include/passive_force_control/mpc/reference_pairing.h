#pragma once

#include <array>
#include <optional>
#include <string>
#include <utility>

#include "passive_force_control/model/rigid_body_state.h"

namespace passive_force_control::mpc {

/// When the MPC may compute the command for an odometry sample (docs/bridge.md "Protocol").
struct ReferencePairingParameters {
  /// Every odometry k waits for the reference stamped k (the admittance answers each step).
  bool wait_for_reference = false;
  /// Nothing is answered before the first reference or trajectory (the scenario's input) came.
  bool wait_for_first_reference = false;
  double reference_timeout = 0.5;  // wall s a step waits for its reference, then falls back
  double startup_timeout = 20.0;   // wall s the first odometry waits for the first reference
  /// Throws ParameterError (key `~<name>`) for a timeout that is not finite and > 0.
  void validate() const;
  bool waits() const { return wait_for_reference || wait_for_first_reference; }
  /// One line for the start-up log: what a command waits for and how long.
  std::string describe() const;
};

/// Why a held odometry sample was released to the MPC.
enum class PairingRelease {
  kPaired,          // its reference (same stamp) arrived, or no wait applies
  kTimeout,         // the bounded wait ran out: computed with the last reference (counted)
  kStartupTimeout,  // no reference at all within startup_timeout (counted)
};
const char* toString(PairingRelease r);

struct PairedOdometry {
  model::RigidBodyState state;
  double stamp = 0.0;
  PairingRelease release = PairingRelease::kPaired;
};

struct PairingCounters {
  unsigned paired = 0;      // released with the reference of its own stamp (or no wait needed)
  unsigned timeouts = 0;    // released by the bounded wait (a broken chain)
  unsigned superseded = 0;  // a newer odometry arrived while one was held: the held one dropped
  unsigned unmatched_references = 0;  // references whose stamp matched no held odometry
  /// (diagnostic key, value), for diagnostics.
  std::array<std::pair<const char*, unsigned>, 4> named() const {
    return {{{"chain_paired", paired},
             {"chain_reference_timeouts", timeouts},
             {"chain_superseded_odometry", superseded},
             {"chain_unmatched_references", unmatched_references}}};
  }
};

/// Pairs odometry k with the reference stamped k, without ROS: the MPC computes the command for
/// step k only from step k's chain (estimator -> admittance -> MPC), whatever the load. One
/// sample is held at a time (a lockstep world sends k+1 only after the command for k); its
/// wall-clock wait is bounded so a broken chain gives a counted fallback, never silence.
/// Times: stamps on the odometry's clock, `wall` on the wall clock [s].
class ReferencePairing {
 public:
  explicit ReferencePairing(const ReferencePairingParameters& parameters);

  /// An odometry sample: returned at once if no wait applies (or its reference is already in),
  /// else held. A sample held before is dropped (counted) unless it has the same stamp (a world
  /// re-sending its start-up step), which the new copy replaces.
  std::optional<PairedOdometry> onOdometry(const model::RigidBodyState& state, double stamp,
                                           double wall);
  /// A reference stamped `stamp` (the caller has given it to the MPC first): releases the held
  /// sample of that stamp. `any_reference` also counts trajectories for the first-reference wait.
  std::optional<PairedOdometry> onReference(double stamp);
  /// A reference trajectory arrived (it satisfies wait_for_first_reference, pairs nothing).
  std::optional<PairedOdometry> onTrajectory();
  /// Releases the held sample once its wait has run out.
  std::optional<PairedOdometry> poll(double wall);

  bool holding() const { return held_.has_value(); }
  bool hadReference() const { return had_reference_; }
  const PairingCounters& counters() const { return counters_; }
  const ReferencePairingParameters& parameters() const { return parameters_; }

 private:
  bool mustWait(double stamp) const;
  std::optional<PairedOdometry> release(PairingRelease why);

  ReferencePairingParameters parameters_;
  PairingCounters counters_;
  bool had_reference_ = false;
  std::optional<double> last_reference_stamp_;
  std::optional<PairedOdometry> held_;
  double held_since_ = 0.0;  // wall
};

}  // namespace passive_force_control::mpc
