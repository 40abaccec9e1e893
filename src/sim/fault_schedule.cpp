#include "passive_force_control/sim/fault_schedule.h"

#include <array>
#include <cmath>
#include <utility>

#include "passive_force_control/model/firefly_parameters.h"

namespace passive_force_control::sim {
namespace {

constexpr std::array<std::pair<FaultKind, const char*>, 12> kNames{{
    {FaultKind::kGust, "gust"},
    {FaultKind::kRotorEfficiency, "rotor_efficiency"},
    {FaultKind::kRotorFailure, "rotor_failure"},
    {FaultKind::kOdometryDropout, "odometry_dropout"},
    {FaultKind::kOdometryJump, "odometry_jump"},
    {FaultKind::kWireBreak, "wire_break"},
    {FaultKind::kLcmLoss, "lcm_loss"},
    {FaultKind::kLcmDelay, "lcm_delay"},
    {FaultKind::kWind, "wind"},
    {FaultKind::kWireSnag, "wire_snag"},
    {FaultKind::kStackRestart, "stack_restart"},
    {FaultKind::kWorldRestart, "world_restart"},
}};

constexpr double kMaxGust = 50.0;  // N: several times the Firefly's weight
constexpr double kMaxJump = 10.0;  // m
// The longest window (s) in which the world may withhold every state of a vehicle
// (odometry_dropout; lcm_loss of all packets) and then resume: the vehicle link accepts a
// stream that jumps by up to 10 s (bridge::VehicleLinkConfig). Permanent ones are not limited.
constexpr double kMaxWithheldWindow = 9.0;

std::uint64_t mix(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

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
      require(magnitude == 0.0, "magnitude", "has no meaning for rotor_failure");
      break;
    case FaultKind::kOdometryDropout:
      require(magnitude == 0.0, "magnitude", "has no meaning for odometry_dropout");
      require(duration <= kMaxWithheldWindow, "duration",
              "must be 0 (permanent) or <= 9 s (the vehicle link accepts no longer gap)");
      break;
    case FaultKind::kLcmLoss:
      require(magnitude >= 0.0 && magnitude <= 1.0, "magnitude",
              "must be in [0, 1] (fraction of the packets lost each way)");
      require(magnitude < 1.0 || duration <= kMaxWithheldWindow, "duration",
              "must be 0 (permanent) or <= 9 s when every packet is lost (the vehicle link "
              "accepts no longer gap)");
      break;
    case FaultKind::kLcmDelay:
      require(magnitude >= 0.0 && magnitude <= kMaxLcmDelay, "magnitude",
              "must be in [0, 5] s (the commands' extra delay)");
      break;
    case FaultKind::kWireBreak:
      require(magnitude == 0.0, "magnitude", "has no meaning for wire_break");
      require(duration == 0.0, "duration", "must be 0: a broken wire stays broken");
      break;
    case FaultKind::kWind:
      require(magnitude >= 0.0 && magnitude <= kMaxWind, "magnitude",
              "must be in [0, 15] m/s (the wind speed)");
      break;
    case FaultKind::kWireSnag:
      require(magnitude == 0.0, "magnitude", "has no meaning for wire_snag");
      require(duration > 0.0 && duration <= kMaxSnag, "duration",
              "must be in (0, 60] s: a snag holds the payload for a while, then lets go");
      break;
    case FaultKind::kStackRestart:
      require(magnitude == 0.0, "magnitude", "has no meaning for stack_restart");
      require(duration > 0.0 && duration <= kMaxStackRestart, "duration",
              "must be in (0, 30] s: the window in which the stack is down (then the world "
              "waits for the restarted stack)");
      break;
    case FaultKind::kWorldRestart:
      require(magnitude == 0.0, "magnitude", "has no meaning for world_restart");
      require(duration > 0.0 && duration <= kMaxWorldRestart, "duration",
              "must be in (0, 30] s: the wall-clock outage of the world's process (then it is "
              "restored from its checkpoint)");
      require(start > 0.0, "start",
              "must be > 0 s for world_restart (the world stops after a step it ran)");
      require(target.empty(), "target", "has no meaning for world_restart (the whole world)");
      break;
  }
  if (kind == FaultKind::kGust || kind == FaultKind::kOdometryJump || kind == FaultKind::kWind) {
    require(direction.allFinite() && direction.norm() > 1e-9, "direction",
            "must be a finite, non-zero vector");
  }
  if (kind == FaultKind::kRotorEfficiency || kind == FaultKind::kRotorFailure) {
    require(rotor >= 0 && rotor < model::kRotorCount, "rotor", "must be a rotor index in [0, 5]");
  }
}

bool linkPacketLost(std::uint64_t seed, int vehicle, std::uint64_t step, LinkDirection direction,
                    double fraction) {
  if (!(fraction > 0.0)) return false;
  std::uint64_t h = mix(seed ^ 0x4c434d6c6f737321ULL);  // "LCMloss!": a stream of its own
  h = mix(h ^ static_cast<std::uint64_t>(vehicle));
  h = mix(h ^ step);
  h = mix(h ^ static_cast<std::uint64_t>(direction));
  const double u = static_cast<double>(h >> 11) * 0x1.0p-53;  // uniform in [0, 1)
  return u < fraction;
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
