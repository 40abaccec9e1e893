#include "passive_force_control/mpc/reference_pairing.h"

#include <cstdio>

#include <cmath>

#include "passive_force_control/model/parameter_error.h"

namespace passive_force_control::mpc {

void ReferencePairingParameters::validate() const {
  const auto positive = [](double value, const char* key) {
    if (!std::isfinite(value) || value <= 0.0) {
      throw ParameterError(key, "must be finite and > 0 (wall seconds)");
    }
  };
  positive(reference_timeout, "~reference_timeout");
  positive(startup_timeout, "~reference_startup_timeout");
}

const char* toString(PairingRelease r) {
  switch (r) {
    case PairingRelease::kPaired:
      return "paired";
    case PairingRelease::kTimeout:
      return "no reference for its stamp within reference_timeout";
    case PairingRelease::kStartupTimeout:
      return "no reference at all within reference_startup_timeout";
  }
  return "?";
}

std::string ReferencePairingParameters::describe() const {
  if (!waits()) return "command for each odometry at once";
  char text[160];
  std::snprintf(text, sizeof(text),
                "command for odometry k waits for %s (at most %.2f s wall, %.1f s for the first)",
                wait_for_reference ? "the reference stamped k" : "the first reference",
                reference_timeout, startup_timeout);
  return text;
}

ReferencePairing::ReferencePairing(const ReferencePairingParameters& parameters)
    : parameters_(parameters) {
  parameters_.validate();
}

bool ReferencePairing::mustWait(double stamp) const {
  if (!had_reference_) return parameters_.waits();
  if (!parameters_.wait_for_reference) return false;
  // Stamps are compared exactly: the admittance copies the odometry's header stamp.
  return !(last_reference_stamp_ && *last_reference_stamp_ == stamp);
}

std::optional<PairedOdometry> ReferencePairing::onOdometry(const model::RigidBodyState& state,
                                                           double stamp, double wall) {
  if (held_ && held_->stamp != stamp) ++counters_.superseded;
  const bool same_step = held_ && held_->stamp == stamp;
  held_ = PairedOdometry{state, stamp, PairingRelease::kPaired};
  if (!same_step) held_since_ = wall;  // a re-sent step keeps its original wait
  if (mustWait(stamp)) return std::nullopt;
  return release(PairingRelease::kPaired);
}

std::optional<PairedOdometry> ReferencePairing::onReference(double stamp) {
  had_reference_ = true;
  last_reference_stamp_ = stamp;
  if (!held_) return std::nullopt;
  if (!parameters_.wait_for_reference || held_->stamp == stamp) {
    return release(PairingRelease::kPaired);
  }
  ++counters_.unmatched_references;
  return std::nullopt;
}

std::optional<PairedOdometry> ReferencePairing::onTrajectory() {
  const bool first = !had_reference_;
  had_reference_ = true;
  // A trajectory satisfies only the first-reference wait; every-step pairing needs the stamp.
  if (held_ && first && !parameters_.wait_for_reference) return release(PairingRelease::kPaired);
  return std::nullopt;
}

std::optional<PairedOdometry> ReferencePairing::poll(double wall) {
  if (!held_) return std::nullopt;
  const double limit = had_reference_ ? parameters_.reference_timeout : parameters_.startup_timeout;
  if (wall - held_since_ <= limit) return std::nullopt;
  return release(had_reference_ ? PairingRelease::kTimeout : PairingRelease::kStartupTimeout);
}

std::optional<PairedOdometry> ReferencePairing::release(PairingRelease why) {
  PairedOdometry out = *held_;
  held_.reset();
  out.release = why;
  if (why == PairingRelease::kPaired) {
    ++counters_.paired;
  } else {
    ++counters_.timeouts;
  }
  return out;
}

}  // namespace passive_force_control::mpc
