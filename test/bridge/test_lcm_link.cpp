// The LCM hardware link over real LCM (multicast on a private port): world server and vehicle
// link in one process, plus a raw LCM instance that plays a faulty sender.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <map>
#include <vector>

#include "lcm_test_util.h"
#include "passive_force_control/bridge/lcm_vehicle_link.h"
#include "passive_force_control/bridge/lcm_world_server.h"

namespace pfc = passive_force_control::bridge;
using passive_force_control::bridge::test::privateLcmUrl;
using passive_force_control::bridge::test::pumpUntil;
using passive_force_control::model::FireflyParameters;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

class RecordingListener : public pfc::VehicleLinkListener {
 public:
  void onState(const pfc_lcm::vehicle_state_t& state) override { states.push_back(state); }
  void onRotorSpeeds(const pfc_lcm::rotor_speeds_t& speeds) override {
    rotor_speeds.push_back(speeds);
  }
  void onWorldStatus(const pfc_lcm::world_status_t& status) override {
    world_status.push_back(status);
  }
  void onLinkProblem(pfc::LinkProblem problem, const std::string& what) override {
    ++problems[problem];
    last_problem = what;
  }
  std::vector<pfc_lcm::vehicle_state_t> states;
  std::vector<pfc_lcm::rotor_speeds_t> rotor_speeds;
  std::vector<pfc_lcm::world_status_t> world_status;
  std::map<pfc::LinkProblem, int> problems;
  std::string last_problem;
};

pfc::CommandLimits limits() {
  return pfc::CommandLimits::forVehicle(FireflyParameters(), 0.5, 2.0);
}

pfc_lcm::vehicle_state_t state(int64_t step) {
  pfc_lcm::vehicle_state_t s{};
  s.step = step;
  s.stamp = 0.01 * step;
  s.sent_time = 0.01 * step;
  s.position[2] = 1.0;
  s.orientation[0] = 1.0;
  return s;
}

pfc_lcm::rotor_speeds_t speeds(int64_t step) {
  pfc_lcm::rotor_speeds_t r{};
  r.step = step;
  r.stamp = 0.01 * step;
  r.speeds.assign(6, 541.0);
  r.count = 6;
  return r;
}

class LcmLinkTest : public ::testing::Test {
 protected:
  void SetUp() override {
    url_ = privateLcmUrl();
    pfc::WorldServerConfig wc;
    wc.url = url_;
    wc.vehicles = {"alpha", "beta"};
    wc.limits = limits();
    world_ = std::make_unique<pfc::LcmWorldServer>(wc);
    vehicle_ = makeVehicle("alpha", &alpha_listener_);
    raw_ = std::make_unique<lcm::LCM>(url_);
    ASSERT_TRUE(raw_->good());
  }

  std::unique_ptr<pfc::LcmVehicleLink> makeVehicle(const std::string& name,
                                                   RecordingListener* listener) {
    pfc::VehicleLinkConfig vc;
    vc.url = url_;
    vc.vehicle = name;
    vc.limits = limits();
    return std::make_unique<pfc::LcmVehicleLink>(vc, listener);
  }

  void pumpVehicle() { vehicle_->handle(0.01); }
  void pumpWorld() { world_->pollCommands(0.01); }

  /// The world opens step k and sends alpha its state; waits until alpha has it.
  void deliverStep(int64_t k) {
    world_->openStep(k);
    world_->publishState(0, state(k));
    ASSERT_TRUE(pumpUntil([&] { pumpVehicle(); }, [&] { return vehicle_->latestStep() == k; }));
  }

  template <class T>
  void publishRaw(const std::string& channel, const T& msg) {
    raw_->publish(channel, &msg);
  }

  std::string url_;
  RecordingListener alpha_listener_;
  std::unique_ptr<pfc::LcmWorldServer> world_;
  std::unique_ptr<pfc::LcmVehicleLink> vehicle_;
  std::unique_ptr<lcm::LCM> raw_;
};

}  // namespace

TEST_F(LcmLinkTest, StateAndRotorSpeedsArriveIntact) {
  world_->openStep(0);
  auto s = state(0);
  s.position[0] = 1.25;
  s.velocity[2] = -0.5;
  world_->publishState(0, s);
  world_->publishRotorSpeeds(0, speeds(0));
  ASSERT_TRUE(pumpUntil(
      [&] { pumpVehicle(); },
      [&] { return !alpha_listener_.states.empty() && !alpha_listener_.rotor_speeds.empty(); }));
  EXPECT_DOUBLE_EQ(alpha_listener_.states[0].position[0], 1.25);
  EXPECT_DOUBLE_EQ(alpha_listener_.states[0].velocity[2], -0.5);
  EXPECT_EQ(alpha_listener_.rotor_speeds[0].speeds.size(), 6u);
  EXPECT_EQ(vehicle_->counters().states, 1u);
  EXPECT_TRUE(alpha_listener_.problems.empty()) << alpha_listener_.last_problem;
}

TEST_F(LcmLinkTest, BetaDoesNotHearAlphasChannels) {
  RecordingListener beta_listener;
  auto beta = makeVehicle("beta", &beta_listener);
  world_->openStep(0);
  world_->publishState(0, state(0));  // alpha's
  ASSERT_TRUE(pumpUntil([&] { pumpVehicle(); }, [&] { return vehicle_->hasState(); }));
  for (int i = 0; i < 20; ++i) {
    beta->handle(0.005);
  }
  EXPECT_TRUE(beta_listener.states.empty());
  EXPECT_FALSE(beta->hasState());
}

TEST_F(LcmLinkTest, LockstepCompletesWhenEveryVehicleAnswers) {
  RecordingListener beta_listener;
  auto beta = makeVehicle("beta", &beta_listener);
  world_->openStep(5);
  world_->publishState(0, state(5));
  world_->publishState(1, state(5));
  ASSERT_TRUE(pumpUntil(
      [&] {
        vehicle_->handle(0.01);
        beta->handle(0.01);
      },
      [&] { return vehicle_->hasState() && beta->hasState(); }));
  EXPECT_TRUE(vehicle_->sendCommand({0.1, 0.0, 0.0, 15.0}, 0.05).sent);
  EXPECT_TRUE(beta->sendCommand({0.0, -0.1, 0.2, 14.0}, 0.05).sent);
  const pfc::LockstepResult r = world_->waitForAllCommands(5.0);
  ASSERT_TRUE(r.complete);
  EXPECT_TRUE(r.missing.empty());
  const auto a = world_->takeCommand(0);
  const auto b = world_->takeCommand(1);
  ASSERT_TRUE(a && b);
  EXPECT_EQ(a->step, 5);
  EXPECT_DOUBLE_EQ(a->values.roll, 0.1);
  EXPECT_DOUBLE_EQ(b->values.yaw_rate, 0.2);
  EXPECT_DOUBLE_EQ(b->values.thrust, 14.0);
  EXPECT_FALSE(world_->takeCommand(0));  // taken once
}

TEST_F(LcmLinkTest, LockstepTimeoutNamesTheSilentVehicle) {
  deliverStep(0);
  vehicle_->sendCommand({0.0, 0.0, 0.0, 14.0}, 0.0);
  const pfc::LockstepResult r = world_->waitForAllCommands(0.3);
  EXPECT_FALSE(r.complete);
  ASSERT_EQ(r.missing.size(), 1u);
  EXPECT_EQ(r.missing[0], "beta");
  EXPECT_EQ(world_->counters(1).lockstep_timeouts, 1u);
  EXPECT_EQ(world_->counters(0).lockstep_timeouts, 0u);
  EXPECT_TRUE(world_->answered(0));
}

TEST_F(LcmLinkTest, MalformedAndTruncatedPacketsToTheVehicleAreCountedAndDropped) {
  auto good = state(1);
  std::vector<uint8_t> buf(good.getEncodedSize());
  good.encode(buf.data(), 0, static_cast<int>(buf.size()));
  raw_->publish("alpha/state", buf.data(), static_cast<unsigned>(buf.size() / 2));  // truncated
  const uint8_t garbage[] = {1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12};
  raw_->publish("alpha/state", garbage, sizeof(garbage));
  // Rotor speeds claiming a billion rotors.
  auto r = speeds(1);
  std::vector<uint8_t> rbuf(r.getEncodedSize());
  r.encode(rbuf.data(), 0, static_cast<int>(rbuf.size()));
  rbuf[32] = 0x3b;  // count = 0x3b9aca00 = 1e9
  rbuf[33] = 0x9a;
  rbuf[34] = 0xca;
  rbuf[35] = 0x00;
  raw_->publish("alpha/rotor_speeds", rbuf.data(), static_cast<unsigned>(rbuf.size()));
  // A command-typed packet on the state channel.
  pfc_lcm::attitude_thrust_t wrong_type{};
  publishRaw("alpha/state", wrong_type);
  ASSERT_TRUE(pumpUntil([&] { pumpVehicle(); },
                        [&] {
                          const auto c = vehicle_->counters();
                          return c.state_malformed == 3 && c.rotor_speeds_malformed == 1;
                        }))
      << "malformed state " << vehicle_->counters().state_malformed;
  EXPECT_TRUE(alpha_listener_.states.empty());
  EXPECT_TRUE(alpha_listener_.rotor_speeds.empty());
  EXPECT_EQ(alpha_listener_.problems[pfc::LinkProblem::kMalformedPacket], 4);
  // The link still works.
  deliverStep(1);
  EXPECT_EQ(alpha_listener_.states.size(), 1u);
}

TEST_F(LcmLinkTest, InvalidStateValuesAreDropped) {
  auto nan_state = state(1);
  nan_state.seq = 0;
  nan_state.velocity[1] = kNaN;
  publishRaw("alpha/state", nan_state);
  auto bad_q = state(2);
  bad_q.seq = 1;
  bad_q.orientation[0] = 0.3;
  publishRaw("alpha/state", bad_q);
  auto wrong_count = speeds(1);
  wrong_count.count = 4;
  wrong_count.speeds.resize(4);
  publishRaw("alpha/rotor_speeds", wrong_count);
  ASSERT_TRUE(pumpUntil([&] { pumpVehicle(); },
                        [&] {
                          const auto c = vehicle_->counters();
                          return c.state_invalid == 2 && c.rotor_speeds_invalid == 1;
                        }));
  EXPECT_TRUE(alpha_listener_.states.empty());
  EXPECT_FALSE(vehicle_->hasState());
}

TEST_F(LcmLinkTest, SequenceGapsAreDetectedAndOldStatesDropped) {
  for (int64_t seq : {0, 1, 5, 6, 3}) {
    auto s = state(seq);
    s.seq = seq;
    publishRaw("alpha/state", s);
  }
  ASSERT_TRUE(pumpUntil([&] { pumpVehicle(); },
                        [&] {
                          const auto c = vehicle_->counters();
                          return c.states + c.state_out_of_order == 5;
                        }));
  const auto c = vehicle_->counters();
  EXPECT_EQ(c.states, 4u);
  EXPECT_EQ(c.state_gaps, 1u);
  EXPECT_EQ(c.state_missed, 3u);
  EXPECT_EQ(c.state_out_of_order, 1u);
  EXPECT_EQ(vehicle_->latestStep(), 6);
  EXPECT_EQ(alpha_listener_.problems[pfc::LinkProblem::kSequenceGap], 1);
}

TEST_F(LcmLinkTest, BogusFutureStepDoesNotPoisonTheStateStream) {
  deliverStep(0);
  auto bogus = state(1000000);
  bogus.seq = 1000;
  publishRaw("alpha/state", bogus);
  auto far_stamp = state(1);
  far_stamp.stamp = 3.0e9;
  far_stamp.seq = 1001;
  publishRaw("alpha/state", far_stamp);
  ASSERT_TRUE(pumpUntil([&] { pumpVehicle(); },
                        [&] { return vehicle_->counters().state_out_of_order == 2; }));
  EXPECT_EQ(vehicle_->latestStep(), 0);
  deliverStep(1);  // the world's own stream goes on
  deliverStep(2);
  EXPECT_EQ(alpha_listener_.states.size(), 3u);
}

TEST_F(LcmLinkTest, CommandsAreStampedWithTheLatestStep) {
  deliverStep(3);
  deliverStep(4);
  const pfc::CommandResult r = vehicle_->sendCommand({0.0, 0.0, 0.0, 14.0}, 0.04);
  EXPECT_EQ(r.step, 4);
  ASSERT_TRUE(pumpUntil([&] { pumpWorld(); }, [&] { return world_->answered(0); }));
  EXPECT_EQ(world_->takeCommand(0)->step, 4);
}

TEST_F(LcmLinkTest, ResentStepIsForwardedUntilAnswered) {
  deliverStep(0);
  world_->publishState(0, state(0));  // re-send: not answered yet -> forwarded again
  ASSERT_TRUE(
      pumpUntil([&] { pumpVehicle(); }, [&] { return vehicle_->counters().states_resent == 1; }));
  EXPECT_EQ(alpha_listener_.states.size(), 2u);
  vehicle_->sendCommand({0.0, 0.0, 0.0, 14.0}, 0.0);
  world_->publishState(0, state(0));  // answered: not forwarded
  ASSERT_TRUE(
      pumpUntil([&] { pumpVehicle(); }, [&] { return vehicle_->counters().states_resent == 2; }));
  EXPECT_EQ(alpha_listener_.states.size(), 2u);
  EXPECT_EQ(vehicle_->counters().state_out_of_order, 0u);
  ASSERT_TRUE(pumpUntil([&] { pumpWorld(); }, [&] { return world_->answered(0); }));
  EXPECT_EQ(world_->counters(0).commands, 1u);
}

TEST_F(LcmLinkTest, CommandBeforeAnyStateIsNotSent) {
  const pfc::CommandResult r = vehicle_->sendCommand({0.0, 0.0, 0.0, 14.0}, 0.0);
  EXPECT_FALSE(r.sent);
  EXPECT_EQ(vehicle_->counters().commands_without_state, 1u);
  EXPECT_EQ(vehicle_->counters().commands_sent, 0u);
}

TEST_F(LcmLinkTest, NanCommandIsAnsweredAsNoCommand) {
  deliverStep(0);
  const pfc::CommandResult r = vehicle_->sendCommand({kNaN, 0.0, 0.0, 14.0}, 0.0);
  EXPECT_EQ(r.check, pfc::CommandCheck::kRejectedNonFinite);
  EXPECT_TRUE(r.sent);
  ASSERT_TRUE(pumpUntil([&] { pumpWorld(); }, [&] { return world_->answered(0); }));
  EXPECT_FALSE(world_->takeCommand(0));  // nothing to fly
  EXPECT_EQ(world_->counters(0).rejected, 1u);
  EXPECT_EQ(world_->counters(0).commands, 0u);
  EXPECT_EQ(vehicle_->counters().commands_rejected, 1u);
}

TEST_F(LcmLinkTest, OutOfRangeCommandsAreClampedOnBothSides) {
  deliverStep(0);
  const pfc::CommandResult r = vehicle_->sendCommand({2.0, 0.0, 0.0, 14.0}, 0.0);
  EXPECT_EQ(r.check, pfc::CommandCheck::kClamped);
  ASSERT_TRUE(pumpUntil([&] { pumpWorld(); }, [&] { return world_->answered(0); }));
  EXPECT_DOUBLE_EQ(world_->takeCommand(0)->values.roll, 0.5);
  // A faulty sender that skips the vehicle-side check: the world clamps too.
  world_->openStep(1);
  pfc_lcm::attitude_thrust_t raw{};
  raw.step = 1;
  raw.seq = 1000;
  raw.pitch = -3.0;
  raw.thrust = 1e9;
  publishRaw("alpha/command", raw);
  ASSERT_TRUE(pumpUntil([&] { pumpWorld(); }, [&] { return world_->answered(0); }));
  const auto c = world_->takeCommand(0);
  ASSERT_TRUE(c);
  EXPECT_DOUBLE_EQ(c->values.pitch, -0.5);
  EXPECT_DOUBLE_EQ(c->values.thrust, limits().max_thrust);
  EXPECT_EQ(world_->counters(0).clamped, 1u);
}

TEST_F(LcmLinkTest, UnknownVehicleMalformedLateFutureAndDuplicateCommands) {
  world_->openStep(10);
  auto cmd = [](int64_t step, int64_t seq) {
    pfc_lcm::attitude_thrust_t c{};
    c.step = step;
    c.seq = seq;
    c.thrust = 14.0;
    return c;
  };
  publishRaw("ghost/command", cmd(10, 0));
  const uint8_t garbage[] = {9, 9, 9};
  raw_->publish("alpha/command", garbage, sizeof(garbage));
  publishRaw("alpha/command", cmd(9, 0));   // late
  publishRaw("alpha/command", cmd(11, 1));  // future
  publishRaw("alpha/command", cmd(10, 2));  // the answer
  auto second = cmd(10, 3);
  second.thrust = 20.0;
  publishRaw("alpha/command", second);      // duplicate: the first one counts
  publishRaw("alpha/command", cmd(10, 3));  // repeated seq, and a duplicate answer
  ASSERT_TRUE(pumpUntil([&] { pumpWorld(); },
                        [&] {
                          const auto& c = world_->counters(0);
                          return world_->unknownVehicleCommands() == 1 && c.malformed == 1 &&
                                 c.late == 1 && c.future == 1 && c.duplicate == 2 &&
                                 c.out_of_order == 1;
                        }));
  EXPECT_EQ(world_->lastUnknownVehicle(), "ghost/command");
  EXPECT_TRUE(world_->answered(0));
  EXPECT_FALSE(world_->answered(1));
  EXPECT_DOUBLE_EQ(world_->takeCommand(0)->values.thrust, 14.0);
  EXPECT_EQ(world_->counters(0).commands, 1u);
}

TEST_F(LcmLinkTest, BogusFarAheadCommandSeqDoesNotSilenceTheVehicle) {
  deliverStep(0);
  pfc_lcm::attitude_thrust_t bogus{};
  bogus.step = 0;
  bogus.seq = std::numeric_limits<int64_t>::max() - 1;
  bogus.thrust = kNaN;  // and nothing flyable in it
  publishRaw("alpha/command", bogus);
  ASSERT_TRUE(pumpUntil([&] { pumpWorld(); }, [&] { return world_->answered(0); }));
  EXPECT_FALSE(world_->takeCommand(0));
  // The real vehicle's commands for the next steps still answer them.
  for (int64_t k = 1; k <= 3; ++k) {
    deliverStep(k);
    vehicle_->sendCommand({0.0, 0.0, 0.0, 14.0}, 0.01 * k);
    ASSERT_TRUE(pumpUntil([&] { pumpWorld(); }, [&] { return world_->answered(0); })) << k;
    const auto c = world_->takeCommand(0);
    ASSERT_TRUE(c) << k;
    EXPECT_EQ(c->step, k);
  }
}

TEST(LcmLinkConfig, ImpossibleConfigsAreRejected) {
  pfc::VehicleLinkConfig vc;
  vc.url = privateLcmUrl();
  vc.limits = limits();
  RecordingListener listener;
  vc.vehicle = "no/slash";
  EXPECT_THROW(pfc::LcmVehicleLink(vc, &listener), passive_force_control::ParameterError);
  vc.vehicle = "alpha";
  EXPECT_THROW(pfc::LcmVehicleLink(vc, nullptr), passive_force_control::ParameterError);
  vc.url = "nonsense://x";
  EXPECT_THROW(pfc::LcmVehicleLink(vc, &listener), pfc::LinkError);
  pfc::WorldServerConfig wc;
  wc.url = privateLcmUrl();
  wc.limits = limits();
  EXPECT_THROW(pfc::LcmWorldServer{wc}, passive_force_control::ParameterError);  // no vehicles
  wc.vehicles = {"a", "a"};
  EXPECT_THROW(pfc::LcmWorldServer{wc}, passive_force_control::ParameterError);
}

TEST(LcmLinkRealTime, NewestCommandWinsOlderStepsAreLate) {
  const std::string url = privateLcmUrl();
  pfc::WorldServerConfig wc;
  wc.url = url;
  wc.vehicles = {"alpha"};
  wc.limits = limits();
  wc.lockstep = false;
  pfc::LcmWorldServer world(wc);
  lcm::LCM raw(url);
  world.openStep(20);
  pfc_lcm::attitude_thrust_t c{};
  c.thrust = 10.0;
  c.step = 18;
  c.seq = 0;
  raw.publish("alpha/command", &c);
  c.step = 19;
  c.seq = 1;
  c.thrust = 11.0;
  raw.publish("alpha/command", &c);
  c.step = 17;  // older than one already used
  c.seq = 2;
  raw.publish("alpha/command", &c);
  ASSERT_TRUE(
      pumpUntil([&] { world.pollCommands(0.01); },
                [&] { return world.counters(0).commands == 2 && world.counters(0).late == 1; }));
  const auto taken = world.takeCommand(0);
  ASSERT_TRUE(taken);
  EXPECT_EQ(taken->step, 19);
  EXPECT_DOUBLE_EQ(taken->values.thrust, 11.0);
}
