// World checkpoints (docs/faults.md, "world_restart"): a world A runs 2k control steps; a
// world B runs k, writes a checkpoint file; a freshly constructed world C (same config) restores
// it and runs k more with the same commands. C at 2k must be A at 2k bit for bit: MuJoCo's
// state, every estimate, rotor reading and truth output, the counters, and C's own checkpoint.
// Then the bad checkpoints: each is refused with an error that names the problem, and leaves
// the world it was offered to as it was.

#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>
#include <vector>

#include "passive_force_control/sim/world_checkpoint.h"
#include "sim_test_support.h"

namespace passive_force_control::sim {
namespace {

using testing::sceneConfig;
using testing::SimplePositionController;

using Reference = std::function<Eigen::Vector3d(int vehicle, double time)>;

// The commands as the other world tests feed them: the test position controller on the
// estimate of this step (none while an odometry dropout withholds it), stamped with it.
void fly(MujocoWorld& world, int steps, const Reference& reference, double carried_mass) {
  SimplePositionController controller(world.nominalParameters().totalMass() + carried_mass);
  for (int k = 0; k < steps; ++k) {
    for (int i = 0; i < world.vehicleCount(); ++i) {
      if (!world.stateEstimateAvailable(i)) continue;
      const StateEstimate& est = world.stateEstimate(i);
      world.setCommand(i,
                       controller.command(est, reference(i, world.time()), Eigen::Vector3d::Zero()),
                       est.stamp);
    }
    world.stepControlPeriod();
  }
}

// Every output of the world as a list of named numbers.
struct Snapshot {
  std::vector<double> values;
  std::vector<std::string> names;
  void add(const std::string& name, double v) {
    values.push_back(v);
    names.push_back(name);
  }
  template <typename Derived>
  void add(const std::string& name, const Eigen::MatrixBase<Derived>& m) {
    for (Eigen::Index i = 0; i < m.size(); ++i) add(name + "[" + std::to_string(i) + "]", m(i));
  }
  void add(const std::string& name, const Eigen::Quaterniond& q) { add(name, q.coeffs()); }
  void add(const std::string& name, const double* p, int n) {
    for (int i = 0; i < n; ++i) add(name + "[" + std::to_string(i) + "]", p[i]);
  }
};

Snapshot snapshot(const MujocoWorld& world) {
  Snapshot s;
  const mjModel* m = world.mujocoModel();
  const mjData* d = world.mujocoData();
  s.add("time", world.time());
  s.add("step", static_cast<double>(world.step()));
  s.add("qpos", d->qpos, m->nq);
  s.add("qvel", d->qvel, m->nv);
  s.add("qacc", d->qacc, m->nv);
  s.add("qacc_warmstart", d->qacc_warmstart, m->nv);
  s.add("qfrc_constraint", d->qfrc_constraint, m->nv);
  s.add("ncon", d->ncon);
  s.add("nefc", d->nefc);
  for (int i = 0; i < world.vehicleCount(); ++i) {
    const std::string v = world.vehicleNames()[i] + ".";
    const StateEstimate& e = world.stateEstimate(i);
    s.add(v + "estimate.stamp", e.stamp);
    s.add(v + "estimate.position", e.position);
    s.add(v + "estimate.velocity", e.velocity);
    s.add(v + "estimate.orientation", e.orientation);
    s.add(v + "estimate.angular_velocity", e.angular_velocity);
    s.add(v + "estimate_available", world.stateEstimateAvailable(i));
    const RotorSpeedMeasurement& n = world.measuredRotorSpeeds(i);
    s.add(v + "rotor_speeds.stamp", n.stamp);
    s.add(v + "rotor_speeds", n.speeds);
    s.add(v + "mode", static_cast<double>(world.autopilotMode(i)));
    const LinkFaults& l = world.linkFaults(i);
    s.add(v + "link", Eigen::Vector4d(l.state_lost, l.command_lost, l.command_delay,
                                      l.restart_handshake + 2 * l.stack_down));
    const VehicleTruth& t = world.groundTruth().vehicles[i];
    s.add(v + "truth.position", t.state.position);
    s.add(v + "truth.velocity", t.state.velocity);
    s.add(v + "truth.orientation", t.state.orientation);
    s.add(v + "truth.angular_velocity", t.state.angular_velocity);
    s.add(v + "truth.external_force", t.external_wrench.force);
    s.add(v + "truth.external_force_instant", t.external_wrench_instant.force);
    s.add(v + "truth.external_torque", t.external_torque_body);
    s.add(v + "truth.external_torque_instant", t.external_torque_body_instant);
    s.add(v + "truth.contact_samples", t.contact_sample_count);
    for (int c = 0; c < t.contact_sample_count; ++c) {
      s.add(v + "truth.contact_force", t.contact_samples[c].force);
    }
    s.add(v + "truth.rotor_speeds", t.rotor_speeds);
    s.add(v + "truth.rotor_speed_setpoints", t.rotor_speed_setpoints);
    s.add(v + "truth.force_sensor", t.force_sensor.force);
    s.add(v + "truth.force_sensor.samples", static_cast<double>(t.force_sensor.samples));
    s.add(v + "truth.autopilot_attitude", t.autopilot_attitude);
    s.add(v + "truth.thrust_scale", t.thrust_scale);
  }
  const GroundTruth& g = world.groundTruth();
  s.add("truth.time", g.time);
  s.add("truth.step", static_cast<double>(g.step));
  s.add("payload.position", g.payload.position);
  s.add("payload.velocity", g.payload.velocity);
  for (const WireTruth& w : g.wires) {
    s.add(w.name + ".tension", w.tension);
    s.add(w.name + ".tension_instant", w.tension_instant);
    s.add(w.name + ".length", w.length);
    s.add(w.name + ".max_length", w.max_length);
  }
  const WorldCounters& c = world.counters();
  s.add("counters",
        Eigen::Matrix<double, 7, 1>(
            static_cast<double>(c.physics_steps), static_cast<double>(c.control_steps),
            static_cast<double>(c.accepted_commands), static_cast<double>(c.clamped_commands),
            static_cast<double>(c.rejected_commands), static_cast<double>(c.failsafe_activations),
            static_cast<double>(c.mujoco_warnings)));
  return s;
}

// Bit for bit (memcmp, so that -0.0 != 0.0 and NaN == NaN count as they are stored); the
// first differing number is named.
void expectBitIdentical(const Snapshot& expected, const Snapshot& actual) {
  ASSERT_EQ(expected.names, actual.names);
  for (std::size_t i = 0; i < expected.values.size(); ++i) {
    if (std::memcmp(&expected.values[i], &actual.values[i], sizeof(double)) != 0) {
      ADD_FAILURE() << "first difference: " << expected.names[i] << " = " << expected.values[i]
                    << " uninterrupted, " << actual.values[i] << " restored";
      return;
    }
  }
}

std::string tempPath(const std::string& name) {
  return ::testing::TempDir() + "/pfc_checkpoint_" + name;
}

// A for 2k steps; B for k, saved; C fresh, restored, k more. Returns C's checkpoint size.
std::size_t expectRestoredRunContinuesBitForBit(const WorldConfig& config, int k,
                                                const Reference& reference,
                                                double carried_mass = 0.0,
                                                const std::string& name = "run") {
  MujocoWorld a(config);
  fly(a, 2 * k, reference, carried_mass);

  const std::string path = tempPath(name + ".ckpt");
  Snapshot at_k;
  {
    MujocoWorld b(config);
    fly(b, k, reference, carried_mass);
    b.saveCheckpoint(path);
    at_k = snapshot(b);
  }
  MujocoWorld c(config);
  c.restoreCheckpoint(path);
  {
    SCOPED_TRACE("right after the restore, against the world that wrote it");
    expectBitIdentical(at_k, snapshot(c));
  }
  fly(c, k, reference, carried_mass);
  {
    SCOPED_TRACE("after k more steps, against the uninterrupted world");
    expectBitIdentical(snapshot(a), snapshot(c));
  }
  // Everything a checkpoint holds (noise streams, delay lines, sensor filters, ...) agrees.
  const std::vector<std::uint8_t> ca = a.checkpoint();
  const std::vector<std::uint8_t> cc = c.checkpoint();
  EXPECT_TRUE(ca == cc) << "the checkpoints of the two worlds at step 2k differ";
  std::filesystem::remove(path);
  return cc.size();
}

Eigen::Vector3d transportReference(int vehicle, double time) {
  return Eigen::Vector3d((vehicle == 0 ? -0.6 : 0.6) + 0.3 * std::min(1.5, time), 0.0, 1.6);
}

Eigen::Vector3d hoverReference(int, double time) {
  return Eigen::Vector3d(0.2 * std::min(1.0, time), 0.0, 1.0);
}

FaultConfig fault(FaultKind kind, double start, double duration, double magnitude,
                  const std::string& target, const Eigen::Vector3d& direction = {1, 0, 0}) {
  FaultConfig f;
  f.kind = kind;
  f.start = start;
  f.duration = duration;
  f.magnitude = magnitude;
  f.target = target;
  f.direction = direction;
  return f;
}

TEST(Checkpoint, TransportContinuesBitForBit) {
  // The imperfect transport scene: VI estimates, IMU, mismatch, elastic wires, force sensors.
  const WorldConfig config = sceneConfig("transport.yaml");
  const std::size_t size =
      expectRestoredRunContinuesBitForBit(config, 150, transportReference, 0.185, "transport");
  EXPECT_GT(size, 1000u);
}

TEST(Checkpoint, TransportWithFaultsAcrossTheCheckpointAndViJumps) {
  // At k = 100 (t = 1 s): a gust and a wind gust actor on firefly2, a snag holding wire2's
  // payload end, a broken rigid wire1 (its limit switched off in the model), a weak rotor,
  // lost LCM packets, an odometry jump and a dropout, VI relocalisation jumps twice a second.
  WorldConfig config = sceneConfig("transport.yaml");
  config.estimator.jump_rate = 2.0;
  config.wire_overrides[0].stiffness = 0.0;  // rigid: MuJoCo's tendon limit
  config.wire_overrides[0].damping = 0.0;
  ActorConfig wind;
  wind.kind = ActorKind::kWind;
  wind.target = "firefly2";
  wind.profile.times = {0.0, 1.0};
  wind.profile.values = {Eigen::Vector3d::Zero(), Eigen::Vector3d(0.5, 0.0, 0.0)};
  wind.gust_noise = 0.3;
  config.actors.push_back(wind);
  config.faults = {
      fault(FaultKind::kGust, 0.8, 0.5, 2.0, "firefly2", {0, 1, 0}),
      fault(FaultKind::kWireSnag, 0.9, 0.3, 0.0, "wire2"),
      fault(FaultKind::kWireBreak, 0.95, 0.0, 0.0, "wire1"),
      fault(FaultKind::kRotorEfficiency, 0.5, 0.0, 0.8, "firefly1"),
      fault(FaultKind::kLcmLoss, 0.9, 0.3, 0.3, "firefly1"),
      fault(FaultKind::kOdometryJump, 0.95, 0.0, 0.05, "firefly1"),
      fault(FaultKind::kOdometryDropout, 0.98, 0.05, 0.0, "firefly2"),
  };
  config.faults[3].rotor = 2;
  expectRestoredRunContinuesBitForBit(config, 100, transportReference, 0.185, "transport_faults");

  // The faults are in force at the checkpoint (else the test would not test them).
  MujocoWorld world(config);
  fly(world, 100, transportReference, 0.185);
  EXPECT_GE(world.activeFaultCount(), 5);
  EXPECT_FALSE(world.stateEstimateAvailable(1));
  EXPECT_EQ(
      world.mujocoModel()->tendon_limited[mj_name2id(world.mujocoModel(), mjOBJ_TENDON, "wire1")],
      0);
}

TEST(Checkpoint, HoverContinuesBitForBit) {
  // The imperfect hover scene (mocap estimates, take-off from the floor), with gusty wind on
  // the actor and a wind fault across the checkpoint.
  WorldConfig config = sceneConfig("mpc_hover.yaml");
  for (ActorConfig& a : config.actors) a.gust_noise = 0.3;
  config.faults = {fault(FaultKind::kWind, 1.2, 1.0, 3.0, "firefly1", {0, 1, 0})};
  expectRestoredRunContinuesBitForBit(config, 150, hoverReference, 0.0, "hover");
}

TEST(Checkpoint, HandOnAWireContinuesBitForBit) {
  // A person's arm (slide joints pulled along a path) holding the wire.
  const WorldConfig config = sceneConfig("hover_wire.yaml");
  expectRestoredRunContinuesBitForBit(config, 100, hoverReference, 0.0, "hover_wire");
}

TEST(Checkpoint, AtStepZero) {
  // A fresh world's checkpoint restored into another fresh world: nothing changes.
  const WorldConfig config = sceneConfig("transport.yaml");
  MujocoWorld a(config);
  MujocoWorld c(config);
  const std::vector<std::uint8_t> bytes = a.checkpoint();
  c.restore(bytes.data(), bytes.size());
  expectBitIdentical(snapshot(a), snapshot(c));
  fly(a, 20, transportReference, 0.185);
  fly(c, 20, transportReference, 0.185);
  expectBitIdentical(snapshot(a), snapshot(c));
}

// --- bad input ------------------------------------------------------------------------------

// The error a restore is refused with ("" when it is accepted); a refused one must leave the
// world as it was.
std::string refusal(MujocoWorld& world, const std::vector<std::uint8_t>& bytes) {
  const std::vector<std::uint8_t> before = world.checkpoint();
  try {
    world.restore(bytes.data(), bytes.size());
  } catch (const CheckpointError& e) {
    EXPECT_TRUE(world.checkpoint() == before) << "a refused checkpoint changed the world";
    return e.what();
  }
  return "";
}

void writeFile(const std::string& path, const std::vector<std::uint8_t>& bytes) {
  std::ofstream(path, std::ios::binary)
      .write(reinterpret_cast<const char*>(bytes.data()),
             static_cast<std::streamsize>(bytes.size()));
}

class BadCheckpoint : public ::testing::Test {
 protected:
  void SetUp() override {
    writer_ = std::make_unique<MujocoWorld>(sceneConfig("transport.yaml"));
    fly(*writer_, 30, transportReference, 0.185);
    good_ = writer_->checkpoint();
    world_ = std::make_unique<MujocoWorld>(sceneConfig("transport.yaml"));
    fly(*world_, 5, transportReference, 0.185);
  }
  std::vector<std::uint8_t> payload() const {
    return std::vector<std::uint8_t>(good_.begin() + kCheckpointHeaderSize,
                                     good_.end() - kCheckpointChecksumSize);
  }
  std::unique_ptr<MujocoWorld> writer_;
  std::unique_ptr<MujocoWorld> world_;
  std::vector<std::uint8_t> good_;
};

#define EXPECT_REFUSED_WITH(bytes, text)                                    \
  do {                                                                      \
    const std::string error_ = refusal(*world_, bytes);                     \
    EXPECT_NE(error_.find(text), std::string::npos) << "error: " << error_; \
  } while (0)

TEST_F(BadCheckpoint, TheGoodOneIsAccepted) {
  EXPECT_EQ(refusal(*world_, good_), "");
  EXPECT_TRUE(world_->checkpoint() == good_);
}

TEST_F(BadCheckpoint, MissingFile) {
  const std::string path = tempPath("does_not_exist.ckpt");
  try {
    world_->restoreCheckpoint(path);
    ADD_FAILURE() << "a missing file must be refused";
  } catch (const CheckpointError& e) {
    EXPECT_NE(std::string(e.what()).find("does not exist"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
  }
  EXPECT_THROW(writer_->saveCheckpoint("/nonexistent_dir/x.ckpt"), CheckpointError);
}

TEST_F(BadCheckpoint, Truncated) {
  for (std::size_t keep :
       {std::size_t{0}, std::size_t{5}, std::size_t{20}, good_.size() / 2, good_.size() - 1}) {
    SCOPED_TRACE("kept " + std::to_string(keep) + " bytes");
    EXPECT_REFUSED_WITH(std::vector<std::uint8_t>(good_.begin(), good_.begin() + keep),
                        "truncated");
  }
  // Through a file, the error names it.
  const std::string path = tempPath("truncated.ckpt");
  writeFile(path, std::vector<std::uint8_t>(good_.begin(), good_.begin() + 100));
  try {
    world_->restoreCheckpoint(path);
    ADD_FAILURE() << "a truncated file must be refused";
  } catch (const CheckpointError& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("truncated"), std::string::npos) << e.what();
  }
  std::filesystem::remove(path);
}

TEST_F(BadCheckpoint, TruncatedPayloadWithAValidChecksum) {
  // A crafted file: framed correctly, but the payload ends inside a vehicle's section. The
  // restore gets far (counters, mjData, wires) before it fails, and must undo all of it.
  std::vector<std::uint8_t> p = payload();
  p.resize(p.size() * 2 / 3);
  EXPECT_REFUSED_WITH(frameCheckpoint(p), "truncated in section");
  p = payload();
  p.push_back(0);
  EXPECT_REFUSED_WITH(frameCheckpoint(p), "bytes left");
}

TEST_F(BadCheckpoint, WrongMagicVersionOrChecksum) {
  std::vector<std::uint8_t> bad = good_;
  bad[0] = 'X';
  EXPECT_REFUSED_WITH(bad, "wrong magic");
  bad = good_;
  bad[8] = 2;  // format version 2
  EXPECT_REFUSED_WITH(bad, "format version 2");
  bad = good_;
  bad[bad.size() / 2] ^= 0x10;
  EXPECT_REFUSED_WITH(bad, "checksum");
  bad = good_;
  bad.push_back(0);
  EXPECT_REFUSED_WITH(bad, "after the checksum");
}

TEST_F(BadCheckpoint, AnotherScene) {
  // Another vehicle count (the one-vehicle hover scene) ...
  MujocoWorld hover(sceneConfig("mpc_hover.yaml"));
  EXPECT_REFUSED_WITH(hover.checkpoint(), "another vehicle count");
  // ... the same vehicle names in another MuJoCo model (the ideal transport's rigid wires:
  // the same sizes, other numbers) ...
  MujocoWorld ideal(sceneConfig("ideal/transport.yaml"));
  EXPECT_REFUSED_WITH(ideal.checkpoint(), "another scene");
  // ... and another seed.
  WorldConfig other_seed = sceneConfig("transport.yaml");
  other_seed.seed = 2;
  MujocoWorld seeded(other_seed);
  EXPECT_REFUSED_WITH(seeded.checkpoint(), "seed");
  // A hover checkpoint offered to the other one-vehicle scene: sizes differ.
  MujocoWorld hand(sceneConfig("hover_wire.yaml"));
  const std::vector<std::uint8_t> h = hover.checkpoint();
  try {
    hand.restore(h.data(), h.size());
    ADD_FAILURE() << "another scene must be refused";
  } catch (const CheckpointError& e) {
    EXPECT_NE(std::string(e.what()).find("another scene"), std::string::npos) << e.what();
  }
}

TEST_F(BadCheckpoint, OutOfRangeValuesWithAValidChecksum) {
  // A crafted payload whose section tags are intact but whose values are not the world's: an
  // autopilot mode 7 and a non-unit quaternion are refused (each named), the world unchanged.
  const std::vector<std::uint8_t> p = payload();
  const std::string tag = "autopilot";
  const auto at = std::search(p.begin(), p.end(), tag.begin(), tag.end());
  ASSERT_NE(at, p.end());
  // After the tag: roll, pitch, yaw_rate, thrust, last stamp, failsafe start (6 doubles), mode.
  const std::size_t mode = static_cast<std::size_t>(at - p.begin()) + tag.size() + 6 * 8;
  std::vector<std::uint8_t> bad = p;
  bad[mode] = 7;
  EXPECT_REFUSED_WITH(frameCheckpoint(bad), "enumeration value 7");
  // A NaN thrust command.
  bad = p;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  std::memcpy(&bad[mode - 3 * 8], &nan, 8);
  EXPECT_REFUSED_WITH(frameCheckpoint(bad), "non-finite");
  // A tag that is not where it should be.
  bad = p;
  bad[static_cast<std::size_t>(at - p.begin())] = 'X';
  EXPECT_REFUSED_WITH(frameCheckpoint(bad), "expected section 'autopilot'");
}

}  // namespace
}  // namespace passive_force_control::sim
