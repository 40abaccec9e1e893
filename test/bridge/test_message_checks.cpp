#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <set>
#include <string>

#include "passive_force_control/bridge/lcm_channels.h"
#include "passive_force_control/bridge/lcm_vehicle_link.h"
#include "passive_force_control/bridge/message_checks.h"
#include "passive_force_control/bridge/world_condition.h"
#include "passive_force_control/model/parameter_error.h"

namespace pfc = passive_force_control::bridge;
using passive_force_control::ParameterError;
using passive_force_control::model::FireflyParameters;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

pfc::CommandLimits limits() {
  return pfc::CommandLimits::forVehicle(FireflyParameters(), 0.5, 1.5);
}

pfc_lcm::vehicle_state_t hoverState() {
  pfc_lcm::vehicle_state_t s{};
  s.stamp = 1.0;
  s.sent_time = 1.0;
  s.position[2] = 1.0;
  s.orientation[0] = 1.0;
  return s;
}

}  // namespace

TEST(CommandLimits, ThrustRangeComesFromTheVehicle) {
  const FireflyParameters p;
  const pfc::CommandLimits l = limits();
  EXPECT_DOUBLE_EQ(l.max_thrust, 6 * p.thrust_constant * p.max_rotor_speed * p.max_rotor_speed);
  EXPECT_DOUBLE_EQ(l.min_thrust, 0.0);
  EXPECT_NO_THROW(l.validate());
}

TEST(CommandLimits, ImpossibleLimitsNameTheirKey) {
  auto expectKey = [](pfc::CommandLimits l, const std::string& key) {
    try {
      l.validate("bridge/");
      ADD_FAILURE() << "no error for " << key;
    } catch (const ParameterError& e) {
      EXPECT_EQ(e.key(), "bridge/" + key);
    }
  };
  pfc::CommandLimits l = limits();
  l.max_tilt = 2.0;
  expectKey(l, "max_tilt");
  l = limits();
  l.max_tilt = kNaN;
  expectKey(l, "max_tilt");
  l = limits();
  l.max_yaw_rate = -1.0;
  expectKey(l, "max_yaw_rate");
  l = limits();
  l.min_thrust = -1.0;
  expectKey(l, "min_thrust");
  l = limits();
  l.max_thrust = 0.0;
  expectKey(l, "max_thrust");
}

TEST(SanitizeCommand, InRangePassesUntouched) {
  pfc::AttitudeThrustValues c{0.1, -0.2, 0.3, 15.0};
  EXPECT_EQ(pfc::sanitizeCommand(limits(), &c), pfc::CommandCheck::kOk);
  EXPECT_DOUBLE_EQ(c.roll, 0.1);
  EXPECT_DOUBLE_EQ(c.pitch, -0.2);
  EXPECT_DOUBLE_EQ(c.yaw_rate, 0.3);
  EXPECT_DOUBLE_EQ(c.thrust, 15.0);
}

TEST(SanitizeCommand, EachFieldIsClampedIntoTheLimits) {
  const pfc::CommandLimits l = limits();
  pfc::AttitudeThrustValues c{1.0, -1.0, -9.0, 1e6};
  EXPECT_EQ(pfc::sanitizeCommand(l, &c), pfc::CommandCheck::kClamped);
  EXPECT_DOUBLE_EQ(c.roll, 0.5);
  EXPECT_DOUBLE_EQ(c.pitch, -0.5);
  EXPECT_DOUBLE_EQ(c.yaw_rate, -1.5);
  EXPECT_DOUBLE_EQ(c.thrust, l.max_thrust);
  pfc::AttitudeThrustValues negative_thrust{0.0, 0.0, 0.0, -3.0};
  EXPECT_EQ(pfc::sanitizeCommand(l, &negative_thrust), pfc::CommandCheck::kClamped);
  EXPECT_DOUBLE_EQ(negative_thrust.thrust, 0.0);
}

TEST(SanitizeCommand, NonFiniteFieldsAreRejectedUntouched) {
  for (int field = 0; field < 4; ++field) {
    for (double bad : {kNaN, kInf, -kInf}) {
      pfc::AttitudeThrustValues c{1.0, -1.0, 9.0, 1e6};  // all out of range: nothing clamped
      double* fields[] = {&c.roll, &c.pitch, &c.yaw_rate, &c.thrust};
      *fields[field] = bad;
      const pfc::AttitudeThrustValues before = c;
      EXPECT_EQ(pfc::sanitizeCommand(limits(), &c), pfc::CommandCheck::kRejectedNonFinite)
          << "field " << field;
      const double* after[] = {&c.roll, &c.pitch, &c.yaw_rate, &c.thrust};
      const double* expected[] = {&before.roll, &before.pitch, &before.yaw_rate, &before.thrust};
      for (int i = 0; i < 4; ++i) {
        if (i != field) {
          EXPECT_EQ(*after[i], *expected[i]) << "field " << field << " touched " << i;
        }
      }
    }
  }
}

TEST(CheckVehicleState, ValidStatePasses) {
  auto s = hoverState();
  EXPECT_EQ(pfc::checkVehicleState(1e-3, &s), pfc::StateCheck::kOk);
}

TEST(CheckVehicleState, NonFiniteAnywhereIsRejected) {
  for (int field = 0; field < 15; ++field) {
    auto s = hoverState();
    double* values[] = {&s.stamp,
                        &s.sent_time,
                        &s.position[0],
                        &s.position[1],
                        &s.position[2],
                        &s.velocity[0],
                        &s.velocity[1],
                        &s.velocity[2],
                        &s.orientation[0],
                        &s.orientation[1],
                        &s.orientation[2],
                        &s.orientation[3],
                        &s.angular_velocity[0],
                        &s.angular_velocity[1],
                        &s.angular_velocity[2]};
    *values[field] = field % 2 == 0 ? kNaN : kInf;
    EXPECT_EQ(pfc::checkVehicleState(1e-3, &s), pfc::StateCheck::kNonFinite) << "field " << field;
  }
}

TEST(CheckVehicleState, StampOutsideTheRosTimeRangeIsRejected) {
  for (double stamp : {-0.015, 5e9, 1e300}) {
    auto s = hoverState();
    s.stamp = stamp;
    EXPECT_EQ(pfc::checkVehicleState(1e-3, &s), pfc::StateCheck::kBadStamp) << stamp;
  }
  auto s = hoverState();
  s.sent_time = 1e12;
  EXPECT_EQ(pfc::checkVehicleState(1e-3, &s), pfc::StateCheck::kBadStamp);
}

TEST(CheckVehicleState, NonUnitQuaternionIsRejectedRoundingIsRenormalized) {
  auto s = hoverState();
  s.orientation[0] = 0.0;
  EXPECT_EQ(pfc::checkVehicleState(1e-3, &s), pfc::StateCheck::kNonUnitQuaternion);
  s.orientation[0] = 1.5;
  EXPECT_EQ(pfc::checkVehicleState(1e-3, &s), pfc::StateCheck::kNonUnitQuaternion);
  EXPECT_DOUBLE_EQ(s.orientation[0], 1.5);  // rejected, not modified
  s.orientation[0] = 0.6;
  s.orientation[3] = 0.8 * (1.0 + 1e-5);
  ASSERT_EQ(pfc::checkVehicleState(1e-3, &s), pfc::StateCheck::kOk);
  const double norm =
      std::sqrt(s.orientation[0] * s.orientation[0] + s.orientation[3] * s.orientation[3]);
  EXPECT_NEAR(norm, 1.0, 1e-12);
}

TEST(CheckRotorSpeeds, CountRangeAndFiniteness) {
  pfc_lcm::rotor_speeds_t r{};
  r.stamp = 1.0;
  r.count = 6;
  r.speeds.assign(6, 541.0);
  EXPECT_EQ(pfc::checkRotorSpeeds(r, 6, 1000.0), pfc::RotorSpeedsCheck::kOk);
  auto wrong = r;
  wrong.count = 4;
  wrong.speeds.resize(4);
  EXPECT_EQ(pfc::checkRotorSpeeds(wrong, 6, 1000.0), pfc::RotorSpeedsCheck::kWrongCount);
  auto nan = r;
  nan.speeds[2] = kNaN;
  EXPECT_EQ(pfc::checkRotorSpeeds(nan, 6, 1000.0), pfc::RotorSpeedsCheck::kNonFinite);
  auto nan_stamp = r;
  nan_stamp.stamp = kNaN;
  EXPECT_EQ(pfc::checkRotorSpeeds(nan_stamp, 6, 1000.0), pfc::RotorSpeedsCheck::kNonFinite);
  auto negative_stamp = r;
  negative_stamp.stamp = -1.0;
  EXPECT_EQ(pfc::checkRotorSpeeds(negative_stamp, 6, 1000.0), pfc::RotorSpeedsCheck::kBadStamp);
  auto negative = r;
  negative.speeds[0] = -1.0;
  EXPECT_EQ(pfc::checkRotorSpeeds(negative, 6, 1000.0), pfc::RotorSpeedsCheck::kOutOfRange);
  auto fast = r;
  fast.speeds[5] = 1000.5;
  EXPECT_EQ(pfc::checkRotorSpeeds(fast, 6, 1000.0), pfc::RotorSpeedsCheck::kOutOfRange);
}

TEST(LcmChannels, NamesAndCommandChannelParsing) {
  EXPECT_EQ(pfc::stateChannel("firefly1"), "firefly1/state");
  EXPECT_EQ(pfc::rotorSpeedsChannel("firefly1"), "firefly1/rotor_speeds");
  EXPECT_EQ(pfc::commandChannel("firefly1"), "firefly1/command");
  EXPECT_EQ(pfc::vehicleFromCommandChannel("firefly1/command").value_or(""), "firefly1");
  EXPECT_FALSE(pfc::vehicleFromCommandChannel("/command"));
  EXPECT_FALSE(pfc::vehicleFromCommandChannel("firefly1/state"));
  EXPECT_FALSE(pfc::vehicleFromCommandChannel("a b/command"));
  EXPECT_TRUE(pfc::isValidVehicleName("firefly_2"));
  EXPECT_FALSE(pfc::isValidVehicleName(""));
  EXPECT_FALSE(pfc::isValidVehicleName("fire/fly"));
}

// The diagnostics' names of the link counters: every counter once, under a distinct name, and
// faults() sums exactly the fault counters.
TEST(VehicleLinkCounters, EveryCounterIsNamedOnceAndFaultsSumTheFaults) {
  passive_force_control::bridge::VehicleLinkCounters c;
  uint64_t* fields[] = {&c.states,
                        &c.states_resent,
                        &c.state_resyncs,
                        &c.state_malformed,
                        &c.state_invalid,
                        &c.state_gaps,
                        &c.state_missed,
                        &c.state_out_of_order,
                        &c.rotor_speeds,
                        &c.rotor_speeds_malformed,
                        &c.rotor_speeds_invalid,
                        &c.rotor_speeds_gaps,
                        &c.rotor_speeds_missed,
                        &c.rotor_speeds_out_of_order,
                        &c.world_status_malformed,
                        &c.commands_sent,
                        &c.commands_clamped,
                        &c.commands_rejected,
                        &c.commands_without_state};
  uint64_t value = 1;
  for (uint64_t* f : fields) *f = (value *= 3);  // distinct values
  const auto named = passive_force_control::bridge::namedCounters(c);
  ASSERT_EQ(named.size(), sizeof(fields) / sizeof(fields[0]));
  std::set<std::string> names;
  std::set<uint64_t> values;
  for (const auto& n : named) {
    names.insert(n.name);
    values.insert(n.value);
  }
  EXPECT_EQ(names.size(), named.size());
  EXPECT_EQ(values.size(), named.size());  // each field reported, none twice
  EXPECT_EQ(c.faults(), c.state_malformed + c.state_invalid + c.rotor_speeds_malformed +
                            c.rotor_speeds_invalid + c.state_gaps + c.rotor_speeds_gaps +
                            c.commands_rejected + c.commands_clamped);
}

// The bridge's log and diagnostic severity follow this: a planned restart and an announced
// shutdown are a WARN, every other stop (and any state value this build does not define: the
// packet is untrusted) an ERROR.
TEST(WorldCondition, OnlyTheRestartAndTheShutdownAreAnnouncedEveryOtherStopIsALoss) {
  using pfc::WorldCondition;
  using Status = pfc_lcm::world_status_t;
  EXPECT_EQ(pfc::worldCondition(Status::RUNNING), WorldCondition::kRunning);
  EXPECT_EQ(pfc::worldCondition(Status::STOPPED_FOR_RESTART), WorldCondition::kPlannedRestart);
  EXPECT_EQ(pfc::worldCondition(Status::STOPPED_SHUTDOWN), WorldCondition::kShutDown);
  for (const int stopped : {int{Status::STOPPED_LOCKSTEP_TIMEOUT}, int{Status::STOPPED_ERROR}}) {
    EXPECT_EQ(pfc::worldCondition(stopped), WorldCondition::kStopped) << stopped;
  }
  for (const int unknown : {-1, 5, 127, -128}) {
    EXPECT_EQ(pfc::worldCondition(unknown), WorldCondition::kStopped) << unknown;
  }
}
