#include "passive_force_control/sim/fault_schedule.h"

#include <array>
#include <cmath>
#include <utility>

#include "passive_force_control/model/firefly_parameters.h"

namespace passive_force_control::sim {
namespace {

constexpr std::array<std::pair<FaultKind, const char*>, 6> kNames{{
    {FaultKind::kGust, "gust"},
    {FaultKind::kRotorEfficiency, "rotor_efficiency"},
    {FaultKind::kRotorFailure, "rotor_failure"},
    {FaultKind::kOdometryDropout, "odometry_dropout"},
    {FaultKind::kOdometryJump, "odometry_jump"},
    {FaultKind::kWireBreak, "wire_break"},
}};

constexpr double kMaxGust = 50.0;  // N: several times the Firefly's weight
constexpr double kMaxJump = 10.0;  // m

}  // namespace

const char* toString(FaultKind kind) {
  for (const auto& [k, name] : kNames) {
    if (k == kind) return name;
  }
  return "unknown";
}

bool faultKindFromString(const std::string& name, FaultKind* kind) {
  for (const auto& [k, n] : kNames) {
    if (name == n) {
      *kind = k;
      return true;
    }
  }
  return false;
}

std::string faultKindNames() {
  std::string s;
  for (const auto& [k, name] : kNames) s += (s.empty() ? "" : ", ") + std::string(name);
  return s;
}

FaultConfig FaultConfig::fromYaml(const ParameterReader& r) {
  FaultConfig c;
  const std::string name = r.text("name");
  if (!faultKindFromString(name, &c.kind)) {
    throw ParameterError(r.fullKey("name"),
                         "unknown fault '" + name + "' (known: " + faultKindNames() + ")");
  }
  c.start = r.number("start", 0.0);
  c.duration = r.number("duration", 0.0);
  c.magnitude = r.number("magnitude", c.kind == FaultKind::kRotorEfficiency ? 1.0 : 0.0);
  c.target = r.text("target", "");
  c.direction = r.vector3("direction", c.direction);
  c.rotor = r.integer("rotor", 0);
  try {
    c.validate();
  } catch (const ParameterError& e) {
    throw ParameterError(r.fullKey(e.key()), e.reason());
  }
  return c;
}

void FaultConfig::validate() const {
  require(std::isfinite(start) && start >= 0.0, "start", "must be >= 0 s");
  require(std::isfinite(duration) && duration >= 0.0, "duration", "must be >= 0 s (0 = permanent)");
  require(std::isfinite(magnitude), "magnitude", "must be finite");
  switch (kind) {
    case FaultKind::kGust:
      require(magnitude >= 0.0 && magnitude <= kMaxGust, "magnitude", "must be in [0, 50] N");
      break;
    case FaultKind::kRotorEfficiency:
      require(magnitude >= 0.0 && magnitude <= 1.0, "magnitude",
              "must be in [0, 1] (fraction of the rotor's thrust)");
      break;
    case FaultKind::kOdometryJump:
      require(magnitude >= 0.0 && magnitude <= kMaxJump, "magnitude", "must be in [0, 10] m");
      break;
    case FaultKind::kRotorFailure:
    case FaultKind::kOdometryDropout:
      require(magnitude == 0.0, "magnitude", std::string("has no meaning for ") + toString(kind));
      break;
    case FaultKind::kWireBreak:
      require(magnitude == 0.0, "magnitude", "has no meaning for wire_break");
      require(duration == 0.0, "duration", "must be 0: a broken wire stays broken");
      break;
  }
  if (kind == FaultKind::kGust || kind == FaultKind::kOdometryJump) {
    require(direction.allFinite() && direction.norm() > 1e-9, "direction",
            "must be a finite, non-zero vector");
  }
  if (kind == FaultKind::kRotorEfficiency || kind == FaultKind::kRotorFailure) {
    require(rotor >= 0 && rotor < model::kRotorCount, "rotor", "must be a rotor index in [0, 5]");
  }
}

std::vector<std::size_t> FaultSchedule::activeAt(double t) const {
  std::vector<std::size_t> active;
  for (std::size_t i = 0; i < faults_.size(); ++i) {
    if (faults_[i].activeAt(t)) active.push_back(i);
  }
  return active;
}

int FaultSchedule::activeCount(double t) const {
  int n = 0;
  for (const FaultConfig& f : faults_) n += f.activeAt(t) ? 1 : 0;
  return n;
}

}  // namespace passive_force_control::sim
