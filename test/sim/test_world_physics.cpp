// Ground truth of the world against physics we know: a hanging weight's wire tension, the
// external wrench on a vehicle held by a wire (recomputed from the wire's geometry), wind, the
// wall's contact against the material it was derived from (restitution and peak force of a
// measured impact), the 1 kHz contact samples, and the wall's reaction in flight.

#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include "sim_test_support.h"

namespace passive_force_control::sim {
namespace {

using testing::sceneConfig;
using testing::SimplePositionController;
using testing::testSceneConfig;

int wireIndex(const GroundTruth& truth, const std::string& name) {
  for (std::size_t i = 0; i < truth.wires.size(); ++i) {
    if (truth.wires[i].name == name) return static_cast<int>(i);
  }
  return -1;
}

Eigen::Vector3d sitePosition(const MujocoWorld& world, const char* name) {
  const int id = mj_name2id(world.mujocoModel(), mjOBJ_SITE, name);
  const double* x = world.mujocoData()->site_xpos + 3 * id;
  return Eigen::Vector3d(x[0], x[1], x[2]);
}

TEST(WorldPhysics, HangingWeightWireTensionEqualsWeight) {
  WorldConfig config = testSceneConfig("wire_probe.xml");
  config.mass_overrides.push_back({"weight", 0.52});  // not the MJCF's 0.37: overrides work
  MujocoWorld world(config);
  const int wire = wireIndex(world.groundTruth(), "crane_wire");
  ASSERT_GE(wire, 0);
  for (int k = 0; k < 300; ++k) {
    world.setCommand(0, AttitudeThrustCommand{0, 0, 0, 1.53 * 9.81}, world.time());
    world.stepControlPeriod();
  }
  const double weight = 0.52 * 9.81;
  const WireTruth& w = world.groundTruth().wires[wire];
  EXPECT_NEAR(w.tension, weight, 0.01 * weight);
  EXPECT_GE(w.length, w.max_length - 0.01);  // taut (stretched by its elasticity)
}

TEST(WorldPhysics, SlackWireCarriesNothing) {
  MujocoWorld world(sceneConfig("ideal/transport.yaml"));
  for (int k = 0; k < 20; ++k) {
    for (int i = 0; i < 2; ++i) {
      world.setCommand(i, AttitudeThrustCommand{0, 0, 0, 1.53 * 9.81}, world.time());
    }
    world.stepControlPeriod();
  }
  for (const WireTruth& w : world.groundTruth().wires) {
    EXPECT_LT(w.length, w.max_length);
    EXPECT_EQ(w.tension, 0.0);
  }
  for (const VehicleTruth& v : world.groundTruth().vehicles) {
    EXPECT_LT(v.external_wrench.force.norm(), 1e-9);
  }
}

// The wire is tied off-centre, so it also exerts a torque; the instant truth (free-joint
// generalized constraint force at t_k) must equal tension * wire direction, and the torque
// (body frame) must be the lever arm's, as long as the vehicle is tilted and turning. The
// period mean is the mean of such forces along a wire that turns only a little in 10 ms: its
// magnitude cannot exceed the mean tension and falls short of it only by that turning.
TEST(WorldPhysics, GroundTruthWrenchEqualsWireForce) {
  MujocoWorld world(testSceneConfig("wire_probe.xml"));
  const int wire = wireIndex(world.groundTruth(), "probe_wire");
  ASSERT_GE(wire, 0);
  int taut_steps = 0;
  double max_tilt = 0.0;
  double max_mean_gap = 0.0;
  for (int k = 0; k < 200; ++k) {
    // Pitch away from the hook (at +x) until the wire is taut and the vehicle hangs in it.
    world.setCommand(0, AttitudeThrustCommand{0.1, -0.2, 0.3, 1.53 * 9.81 * 1.05}, world.time());
    world.stepControlPeriod();
    const GroundTruth& t = world.groundTruth();
    const double tension = t.wires[wire].tension_instant;
    const Eigen::Vector3d site = sitePosition(world, "firefly1_side");
    const Eigen::Vector3d hook = sitePosition(world, "hook_eye");
    const Eigen::Vector3d force = tension * (hook - site).normalized();
    const VehicleTruth& v = t.vehicles[0];
    const Eigen::Vector3d torque_world = (site - v.state.position).cross(force);
    const Eigen::Vector3d torque_body = v.state.orientation.conjugate() * torque_world;
    EXPECT_NEAR((v.external_wrench_instant.force - force).norm(), 0.0, 1e-6) << "step " << k;
    EXPECT_NEAR((v.external_torque_body_instant - torque_body).norm(), 0.0, 1e-6) << "step " << k;
    EXPECT_NEAR(v.external_wrench_instant.yaw_torque, torque_body.z(), 1e-6);
    const double mean_tension = t.wires[wire].tension;
    EXPECT_LE(v.external_wrench.force.norm(), mean_tension + 1e-9) << "step " << k;
    EXPECT_EQ(v.external_wrench.yaw_torque, v.external_torque_body.z());
    max_mean_gap = std::max(max_mean_gap, mean_tension - v.external_wrench.force.norm());
    if (tension > 1.0) ++taut_steps;
    max_tilt =
        std::max(max_tilt, std::acos(std::min(1.0, v.state.orientation.toRotationMatrix()(2, 2))));
  }
  EXPECT_GT(taut_steps, 50);      // the comparison ran with real forces ...
  EXPECT_GT(max_tilt, 0.1);       // ... on a tilted vehicle (body frame != world frame)
  EXPECT_LT(max_mean_gap, 1e-3);  // measured 1.4e-5 N: the wire turns little in 10 ms
}

TEST(WorldPhysics, WindIsPartOfTheExternalWrench) {
  WorldConfig config = testSceneConfig("wire_probe.xml");
  ActorConfig wind;
  wind.kind = ActorKind::kWind;
  wind.target = "firefly1";
  wind.profile.times = {0.0};
  wind.profile.values = {Eigen::Vector3d(0.8, -0.3, 0.1)};
  config.actors.push_back(wind);
  MujocoWorld world(config);
  world.setCommand(0, AttitudeThrustCommand{0, 0, 0, 1.53 * 9.81}, 0.0);
  world.stepControlPeriod();
  const VehicleTruth& v = world.groundTruth().vehicles[0];
  EXPECT_NEAR((v.external_wrench.force - Eigen::Vector3d(0.8, -0.3, 0.1)).norm(), 0.0, 1e-9);
  // ... and it moves the vehicle: ~0.8 / 1.53 m/s^2 along x.
  for (int k = 0; k < 10; ++k) {
    world.setCommand(0, AttitudeThrustCommand{0, 0, 0, 1.53 * 9.81}, world.time());
    world.stepControlPeriod();
  }
  EXPECT_NEAR(world.groundTruth().vehicles[0].state.velocity.x(), 0.11 * 0.8 / 1.53, 0.01);
}

// The wall's contact (sim/models/wall.xml) as derived from the material: a Kelvin-Voigt
// spring-damper per kg, solref = (-K/m, -B/m), that releases when its force reaches 0.
// Dimensionless solution (docs/scenarios.md): restitution 0.44 at zeta = 0.311 and a peak of
// v * sqrt(K/m) * m * 0.816.
constexpr double kWallStiffnessPerKg = 484.4;  // 1/s^2, solref[0] = -K/m
constexpr double kWallPeakFactor = 0.8158;     // f(zeta = 0.311)

double predictedWallPeak(double speed, double mass) {
  return speed * std::sqrt(kWallStiffnessPerKg) * mass * kWallPeakFactor;
}

// Sum of the contact forces on `body` (world frame, MuJoCo's frame: force on geom2).
Eigen::Vector3d contactForceOn(const mjModel* m, const mjData* d, int body) {
  Eigen::Vector3d total = Eigen::Vector3d::Zero();
  for (int i = 0; i < d->ncon; ++i) {
    const mjContact& c = d->contact[i];
    const bool on1 = m->geom_bodyid[c.geom1] == body;
    const bool on2 = m->geom_bodyid[c.geom2] == body;
    if (c.efc_address < 0 || on1 == on2) continue;
    mjtNum f[6];
    mj_contactForce(m, d, i, f);
    Eigen::Vector3d w = Eigen::Vector3d::Zero();
    for (int r = 0; r < 3; ++r) {
      w += f[r] * Eigen::Vector3d(c.frame[3 * r], c.frame[3 * r + 1], c.frame[3 * r + 2]);
    }
    total += on2 ? w : Eigen::Vector3d(-w);
  }
  return total;
}

// The measured multirotor-wall impact the wall stands for (docs/scenarios.md): a free Firefly
// body (1.53 kg, no gravity, no rotors) thrown at the wall at 0.91 m/s leaves at 0.44 x that
// speed, and the peak normal force is the 25 N the contact was derived from.
TEST(WorldPhysics, WallContactMatchesTheMaterialItWasDerivedFrom) {
  char error[1000] = "";
  mjModel* m =
      mj_loadXML(testing::sourcePath("sim/models/wall.xml").c_str(), nullptr, error, sizeof(error));
  ASSERT_NE(m, nullptr) << error;
  m->opt.gravity[2] = 0.0;
  mjData* d = mj_makeData(m);
  const int body = mj_name2id(m, mjOBJ_BODY, "firefly1");
  ASSERT_GE(body, 0);
  const double mass = m->body_subtreemass[body];
  EXPECT_NEAR(mass, 1.53, 1e-9);  // the mass the wall was derived with
  const int dof = m->jnt_dofadr[m->body_jntadr[body]];
  const int qpos = m->jnt_qposadr[m->body_jntadr[body]];
  d->qpos[qpos + 1] = -1.94 + 0.33 + 0.02;  // 2 cm from the wall (guard radius 0.33 m)
  const double v_in = 0.91;
  d->qvel[dof + 1] = -v_in;
  double peak = 0.0;
  double onset = -1.0;
  double release = -1.0;
  for (int k = 0; k < 1000 && release < 0.0; ++k) {
    const double t = d->time;
    mj_step(m, d);
    const Eigen::Vector3d f = contactForceOn(m, d, body);
    if (f.norm() > 0.0 && onset < 0.0) onset = t;
    if (onset >= 0.0 && f.norm() == 0.0 && d->qvel[dof + 1] > 0.0) release = t;
    peak = std::max(peak, f.norm());
    if (onset >= 0.0) {
      EXPECT_GE(f.y(), 0.0) << "the wall only pushes (+y), t = " << t;
    }
  }
  ASSERT_GT(onset, 0.0) << "the body must reach the wall";
  ASSERT_GT(release, onset) << "... and leave it";
  const double v_out = d->qvel[dof + 1];
  RecordProperty("restitution", std::to_string(v_out / v_in));
  RecordProperty("peak_N", std::to_string(peak));
  RecordProperty("contact_s", std::to_string(release - onset));
  EXPECT_NEAR(v_out / v_in, 0.44, 0.1);
  EXPECT_NEAR(peak, 25.0, 0.2 * 25.0);
  EXPECT_NEAR(peak, predictedWallPeak(v_in, mass), 0.2 * predictedWallPeak(v_in, mass));
  // Contact time of the spring-damper: 2.64 / sqrt(K/m) = 0.120 s.
  EXPECT_NEAR(release - onset, 2.64 / std::sqrt(kWallStiffnessPerKg), 0.015);
  mj_deleteData(d);
  mj_deleteModel(m);
}

// Wall at y = -1.94: fly at `speed` into it (test-only velocity controller, mocap-like
// estimate) and record the peak reaction (period means) and the speed at the onset. Checks on
// the way that the world's 1 kHz contact samples are the period's physics steps, in order, and
// that their mean is the period's external wrench (the wall is the only external force here).
struct WallImpact {
  double peak = 0.0;                      // N, largest period-mean |F|
  double peak_1khz = 0.0;                 // N, largest per-step contact |F|
  double impact_speed = 0.0;              // m/s toward the wall at the first contact period
  double onset = -1.0;                    // s, first physics step with a contact force
  double first_period_with_force = -1.0;  // s, t_k of the first period with a mean |F| > 0
  double mass = 0.0;                      // kg, the simulated vehicle's
};

WallImpact flyIntoWall(std::uint64_t seed, double speed) {
  WorldConfig config = sceneConfig("wall.yaml");
  config.seed = seed;
  MujocoWorld world(config);
  SimplePositionController controller(world.nominalParameters().totalMass());
  WallImpact r;
  r.mass = world.trueParameters(0).totalMass();
  for (int k = 0; k < 400; ++k) {
    const StateEstimate& est = world.stateEstimate(0);
    const AttitudeThrustCommand c = controller.command(
        est, Eigen::Vector3d(0.0, est.position.y(), 1.0), Eigen::Vector3d(0.0, -speed, 0.0));
    world.setCommand(0, c, est.stamp);
    const double vy_before = world.groundTruth().vehicles[0].state.velocity.y();
    const double t_before = world.time();
    world.stepControlPeriod();
    const VehicleTruth& v = world.groundTruth().vehicles[0];
    EXPECT_EQ(v.contact_sample_count, kPhysicsStepsPerControlPeriod);
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    for (int j = 0; j < v.contact_sample_count; ++j) {
      const ContactSample& s = v.contact_samples[j];
      EXPECT_NEAR(s.time, t_before + 0.001 * j, 1e-9) << "step " << k;
      sum += s.force;
      if (s.force.norm() > 0.0 && r.onset < 0.0) r.onset = s.time;
      r.peak_1khz = std::max(r.peak_1khz, s.force.norm());
    }
    EXPECT_NEAR((sum / kPhysicsStepsPerControlPeriod - v.external_wrench.force).norm(), 0.0, 1e-6)
        << "step " << k;
    if (v.external_wrench.force.norm() > 0.0 && r.impact_speed == 0.0) {
      r.impact_speed = -vy_before;
      r.first_period_with_force = world.time();
    }
    r.peak = std::max(r.peak, v.external_wrench.force.norm());
  }
  EXPECT_NEAR(r.impact_speed, speed, 0.1 * speed) << "the vehicle must hit at the test speed";
  return r;
}

// The paper's 34.5 N at 1.2 m/s is an outcome: the derived contact predicts it from the speed
// and the mass; the test controller also pushes on into the wall (up to 4 m/s^2), hence 20 %.
TEST(WorldPhysics, WallPeakReactionAtImpactSpeed) {
  const WallImpact fast = flyIntoWall(1, 1.2);
  const double predicted = predictedWallPeak(fast.impact_speed, fast.mass);
  RecordProperty("peak_1khz_N", std::to_string(fast.peak_1khz));
  RecordProperty("peak_period_mean_N", std::to_string(fast.peak));
  RecordProperty("predicted_N", std::to_string(predicted));
  RecordProperty("impact_speed_mps", std::to_string(fast.impact_speed));
  EXPECT_NEAR(fast.peak_1khz, predicted, 0.2 * predicted);
  EXPECT_LE(fast.peak, fast.peak_1khz + 1e-9);  // a period mean never exceeds its steps
  // The 1 kHz onset lies in the first period whose mean shows the contact.
  EXPECT_GT(fast.onset, fast.first_period_with_force - 0.010 - 1e-9);
  EXPECT_LT(fast.onset, fast.first_period_with_force);
  // Physics, not a constant: a slower impact gives a proportionally smaller peak.
  const WallImpact slow = flyIntoWall(1, 0.6);
  EXPECT_LT(slow.peak_1khz, 0.7 * fast.peak_1khz);
}

// A weight drops 2 cm onto a wire under a hovering vehicle, bounces and then hangs. The wire
// pulls the weight and the vehicle equally, so the period-mean force on the vehicle is what
// changed the weight's momentum in that period: -m (g + dv/T), to rounding. The instant samples
// at t_k obey no such balance while the wire snaps. Once the weight hangs, the mean is its
// weight within 1 % (and equals the instant value).
TEST(WorldPhysics, PeriodMeanForceIsTheImpulseOfThePeriod) {
  MujocoWorld world(testSceneConfig("hanging_weight.xml"));
  const int wire = wireIndex(world.groundTruth(), "hang_wire");
  ASSERT_GE(wire, 0);
  const mjModel* m = world.mujocoModel();
  const int weight_dof = m->jnt_dofadr[mj_name2id(m, mjOBJ_JOINT, "weight_joint")];
  const double mass = 0.4;
  const double weight = mass * 9.81;
  const double period = world.controlPeriod();
  const double hover_thrust = (1.53 + mass) * 9.81;
  double vz = world.mujocoData()->qvel[weight_dof + 2];
  double max_impulse_error = 0.0;
  double max_instant_error = 0.0;
  int slack_periods = 0;
  for (int k = 0; k < 400; ++k) {
    world.setCommand(0, AttitudeThrustCommand{0, 0, 0, hover_thrust}, world.time());
    world.stepControlPeriod();
    const VehicleTruth& v = world.groundTruth().vehicles[0];
    const double vz_next = world.mujocoData()->qvel[weight_dof + 2];
    // Momentum of the weight (vertical): m dv = (T_up - m g) T, the vehicle feels -T_up.
    const double impulse_force = -mass * (9.81 + (vz_next - vz) / period);
    vz = vz_next;
    max_impulse_error =
        std::max(max_impulse_error, std::abs(v.external_wrench.force.z() - impulse_force));
    max_instant_error =
        std::max(max_instant_error, std::abs(v.external_wrench_instant.force.z() - impulse_force));
    if (world.groundTruth().wires[wire].tension_instant == 0.0 && k > 0) ++slack_periods;
    if (k >= 300) {  // hanging still
      EXPECT_NEAR(-v.external_wrench.force.z(), weight, 0.01 * weight) << "step " << k;
      EXPECT_NEAR(v.external_wrench.force.z(), v.external_wrench_instant.force.z(), 1e-9);
      EXPECT_NEAR(world.groundTruth().wires[wire].tension, weight, 0.01 * weight);
    }
  }
  EXPECT_LT(max_impulse_error, 1e-6 * weight);
  EXPECT_GT(max_instant_error, 0.2 * weight);  // the instants do alias the bounce ...
  EXPECT_GT(slack_periods, 0);                 // ... in which the wire went slack
}

}  // namespace
}  // namespace passive_force_control::sim
