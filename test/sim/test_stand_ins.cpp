// Estimator stand-ins (latency, noise level, drift), rotor-speed readings, model mismatch and
// the hand actor.

#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include "passive_force_control/sim/estimator_stand_in.h"
#include "sim_test_support.h"

namespace passive_force_control::sim {
namespace {

using testing::sceneConfig;

// A truth trajectory moving at 1 m/s along x, fed to the stand-in at 1 kHz.
struct StandInRun {
  double mean_position_error = 0.0;
  double rms_position_noise = 0.0;
  double last_stamp_lag = 0.0;
  double final_offset = 0.0;
};

StandInRun runStandIn(const EstimatorConfig& config, std::uint64_t seed, int control_steps) {
  EstimatorStandIn s(config, 0.001, NoiseSource(seed, 1));
  model::RigidBodyState truth;
  s.reset(truth, 0.0);
  StandInRun r;
  double sum = 0.0, sum_sq = 0.0;
  int n = 0;
  for (int k = 0; k < control_steps; ++k) {
    for (int i = 1; i <= 10; ++i) {
      const double t = k * 0.01 + i * 0.001;
      truth.position.x() = t;  // 1 m/s
      s.record(truth, t);
    }
    s.sample(0.01);
    const double now = (k + 1) * 0.01;
    const StateEstimate& e = s.estimate();
    r.last_stamp_lag = now - e.stamp;
    if (now > 0.1) {
      const double err = e.position.x() - e.stamp;  // against the truth at the stamp
      sum += err;
      sum_sq += err * err;
      ++n;
    }
    r.final_offset = e.position.y();
  }
  r.mean_position_error = sum / n;
  r.rms_position_noise = std::sqrt(sum_sq / n);
  return r;
}

TEST(StandIns, ViHasItsLatencyAndCentimetreNoise) {
  EstimatorConfig vi = EstimatorConfig::defaults(EstimatorType::kVi);
  vi.position_drift = 0.0;
  const StandInRun r = runStandIn(vi, 3, 2000);
  EXPECT_NEAR(r.last_stamp_lag, 0.015, 1e-9);  // the estimate describes the state 15 ms ago
  EXPECT_NEAR(r.rms_position_noise, vi.position_noise, 0.1 * vi.position_noise);
  EXPECT_LT(std::abs(r.mean_position_error), 0.002);  // unbiased (no drift configured)
}

TEST(StandIns, MocapIsImmediateAndMillimetreLevel) {
  const EstimatorConfig mocap = EstimatorConfig::defaults(EstimatorType::kMocap);
  const StandInRun r = runStandIn(mocap, 4, 2000);
  EXPECT_NEAR(r.last_stamp_lag, 0.0, 1e-9);
  EXPECT_NEAR(r.rms_position_noise, 0.001, 0.0002);
}

TEST(StandIns, ViDriftsLikeARandomWalk) {
  EstimatorConfig vi = EstimatorConfig::defaults(EstimatorType::kVi);
  vi.position_noise = 0.0;
  vi.position_drift = 0.01;  // m/sqrt(s)
  // Over 100 s the offset's spread is 0.01 * sqrt(100) = 0.1 m; check across seeds.
  double sum_sq = 0.0;
  const int seeds = 40;
  for (int seed = 0; seed < seeds; ++seed) {
    const double d = runStandIn(vi, 100 + seed, 10000).final_offset;
    sum_sq += d * d;
  }
  EXPECT_NEAR(std::sqrt(sum_sq / seeds), 0.1, 0.035);
}

TEST(StandIns, RotorReadingsAreNoisyAroundTheTruth) {
  WorldConfig config = sceneConfig("wall.yaml");
  config.rotor_speed_noise = 3.0;
  MujocoWorld world(config);
  const double weight = world.nominalParameters().totalMass() * 9.81;
  double sum_sq = 0.0;
  int n = 0;
  for (int k = 0; k < 300; ++k) {
    world.setCommand(0, {0, 0, 0, weight}, world.time());
    world.stepControlPeriod();
    const model::RotorVector e =
        world.measuredRotorSpeeds(0).speeds - world.groundTruth().vehicles[0].rotor_speeds;
    sum_sq += e.squaredNorm();
    n += 6;
    EXPECT_DOUBLE_EQ(world.measuredRotorSpeeds(0).stamp, world.time());
  }
  EXPECT_NEAR(std::sqrt(sum_sq / n), 3.0, 0.3);
}

TEST(ModelMismatch, TruthDiffersFromTheFlightModelByTheFractions) {
  WorldConfig config = sceneConfig("wall.yaml");
  config.mismatch = ModelMismatch{0.1, -0.2, 0.05};
  MujocoWorld world(config);
  const model::FireflyParameters& nominal = world.nominalParameters();
  const model::FireflyParameters& truth = world.trueParameters(0);
  EXPECT_NEAR(truth.totalMass(), 1.1 * nominal.totalMass(), 1e-12);
  EXPECT_NEAR(truth.thrust_constant, 1.05 * nominal.thrust_constant, 1e-15);
  EXPECT_NEAR(truth.inertia.z(), 0.8 * (nominal.inertia.x() + nominal.inertia.y()), 1e-12);
  const int body = mj_name2id(world.mujocoModel(), mjOBJ_BODY, "firefly1");
  EXPECT_NEAR(world.mujocoModel()->body_mass[body], truth.totalMass(), 1e-12);
  // Hover thrust of the nominal model no longer holds the heavier vehicle: it sinks.
  for (int k = 0; k < 100; ++k) {
    world.setCommand(0, {0, 0, 0, nominal.totalMass() * 9.81}, world.time());
    world.stepControlPeriod();
  }
  // k_n + 5 % but mass + 10 %: net -(1 - 1.05/1.1) g = -0.45 m/s^2 over ~1 s.
  EXPECT_LT(world.groundTruth().vehicles[0].state.velocity.z(), -0.3);
}

TEST(Actors, HandFollowsItsProfile) {
  MujocoWorld world(sceneConfig("hover_wire.yaml"));
  const WorldConfig& c = world.config();
  const int body = mj_name2id(world.mujocoModel(), mjOBJ_BODY, "hand");
  const int mocap = world.mujocoModel()->body_mocapid[body];
  for (int k = 0; k < 400; ++k) world.stepControlPeriod();
  const Eigen::Vector3d expected = c.actors[0].profile.valueAt(world.time());
  const double* p = world.mujocoData()->mocap_pos + 3 * mocap;
  EXPECT_NEAR((Eigen::Vector3d(p[0], p[1], p[2]) - expected).norm(), 0.0, 1e-12);
  EXPECT_LT(expected.z(), 0.3);  // 4 s into the profile the hand has moved down
}

TEST(Profile, InterpolatesHoldsAndRepeats) {
  Profile p;
  p.times = {1.0, 2.0};
  p.values = {Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(2, 4, 6)};
  EXPECT_EQ(p.valueAt(0.0), Eigen::Vector3d(0, 0, 0));
  EXPECT_EQ(p.valueAt(1.5), Eigen::Vector3d(1, 2, 3));
  EXPECT_EQ(p.valueAt(9.0), Eigen::Vector3d(2, 4, 6));
  p.period = 2.0;
  EXPECT_TRUE(p.valueAt(3.5).isApprox(Eigen::Vector3d(1, 2, 3)));
}

}  // namespace
}  // namespace passive_force_control::sim
