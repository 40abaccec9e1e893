// The MPC and the admittance compliance together (docs/control_design.md): the three steady
// states of the design on the nonlinear test plant with a model error. A test-side admittance
// (virtual_mass e'' + damping e' + stiffness e = F per axis, paper eq. 25-26) moves the pose
// reference; the "estimator" reports the true force plus a constant bias that the admittance's
// calibration knows (its offset).
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <limits>

#include "mpc_test_plant.h"
#include "passive_force_control/model/firefly_parameters.h"
#include "passive_force_control/mpc/linear_mpc.h"

namespace passive_force_control::mpc {
namespace {

const Eigen::Vector3d kHover(0.0, 0.0, 1.6);
const Eigen::Vector3d kEstimatorBias(0.4, -0.3, 0.5);  // N, the calibrated offset

AdmittanceCoupling coupling(bool engaged, const std::array<bool, 3>& axes,
                            const Eigen::Vector3d& force_offset, double time) {
  AdmittanceCoupling c;
  c.engaged = engaged;
  c.axis_enabled = axes;
  c.force_offset = force_offset;
  c.time = time;
  return c;
}

struct Flight {
  // Admittance (x, y, z the same): virtual mass [kg], damping [N s/m], stiffness [N/m].
  double virtual_mass = 1.5, damping = 3.0, stiffness = 0.0;
  bool engaged = true;           // the admittance FSM state the MPC is told
  bool admittance_moves = true;  // false: the admittance is off, the reference stays put
  bool known_force = true;       // LinearMpcParameters::admittance_known_force
  double mass_scale = 1.05;      // model error: the true vehicle is 5 % heavier
  Eigen::Vector3d pull{2.0, 0.0, 0.0};
  double pull_start = 4.0;  // s
  double duration = 20.0;   // s

  // Outcomes.
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();
  Eigen::Vector3d reference = Eigen::Vector3d::Zero();
  Eigen::Vector3d known = Eigen::Vector3d::Zero();        // MPC's known part at the end
  Eigen::Vector3d disturbance = Eigen::Vector3d::Zero();  // MPC's total at the end
  double max_overshoot = 0.0;  // beyond the final reference offset, along the pull
  double max_jump = 0.0;       // largest change of the total disturbance in one step [m/s^2]

  void fly() {
    LinearMpcParameters p = LinearMpcParameters::defaultsFor(model::FireflyParameters());
    p.disturbance_source = DisturbanceSource::kObserver;
    p.admittance_known_force = known_force;
    LinearMpc mpc(p);
    test::MpcTestPlant plant;
    plant.params = p;
    plant.position = kHover;
    plant.mass_scale = mass_scale;
    Eigen::Vector3d e = Eigen::Vector3d::Zero(), e_rate = Eigen::Vector3d::Zero();
    const double dt = 0.01;
    Eigen::Vector3d previous_d = Eigen::Vector3d::Zero();
    const int steps = static_cast<int>(duration / dt);
    for (int k = 0; k < steps; ++k) {
      const double t = dt * k;
      plant.external_force = t >= pull_start ? pull : Eigen::Vector3d::Zero();
      const Eigen::Vector3d estimate = plant.external_force + kEstimatorBias;
      if (admittance_moves && engaged) {
        const Eigen::Vector3d f = estimate - kEstimatorBias;
        const Eigen::Vector3d accel = (f - damping * e_rate - stiffness * e) / virtual_mass;
        e_rate += dt * accel;
        e += dt * e_rate;
      }
      MpcReferencePoint r;
      r.position = kHover + e;
      EXPECT_TRUE(mpc.setReference(r));
      mpc.setMeasuredForce(estimate, t);
      AdmittanceCoupling state = coupling(engaged, {true, true, true}, kEstimatorBias, t);
      if (admittance_moves && engaged) {
        state.offset = e;
        state.offset_rate = e_rate;
        state.admitted_force = estimate - kEstimatorBias;
        state.virtual_mass.setConstant(virtual_mass);
        state.damping.setConstant(damping);
        state.stiffness.setConstant(stiffness);
      }
      EXPECT_TRUE(mpc.setAdmittanceState(state));
      const AttitudeThrustCommand c = mpc.computeCommand(plant.state(), t);
      if (k > 0) max_jump = std::max(max_jump, (mpc.disturbance() - previous_d).norm());
      previous_d = mpc.disturbance();
      plant.step(c.roll, c.pitch, c.yaw_rate, c.thrust, dt);
      if (t >= pull_start && stiffness > 0.0) {
        const Eigen::Vector3d final_offset = pull / stiffness;
        max_overshoot = std::max(max_overshoot,
                                 (plant.position - kHover - final_offset).dot(pull.normalized()));
      }
    }
    position = plant.position;
    velocity = plant.velocity;
    reference = kHover + e;
    known = mpc.knownDisturbance();
    disturbance = mpc.disturbance();
  }
};

TEST(MpcAdmittance, StiffnessZeroMovesWithThePull) {
  Flight f;  // k = 0: the reference moves at F / damping, the vehicle with it
  f.fly();
  const double speed = f.pull.x() / f.damping;
  EXPECT_NEAR(f.velocity.x(), speed, 0.05 * speed);
  EXPECT_GT(f.position.x(), 0.8 * speed * (f.duration - f.pull_start - 2.0));
  EXPECT_LT((f.position - f.reference).norm(), 0.1) << "the vehicle tracks the compliant reference";
  EXPECT_NEAR(f.position.z(), kHover.z(), 0.01);
  // The pull is the known part (F / m of the model); the observer holds only the model error:
  // the 5 % heavier vehicle accelerates less under it, F / (1.05 m) - F / m.
  const double m = LinearMpcParameters::defaultsFor(model::FireflyParameters()).mass;
  EXPECT_NEAR(f.known.x(), f.pull.x() / m, 1e-9);
  EXPECT_NEAR(f.disturbance.x() - f.known.x(), f.pull.x() / (f.mass_scale * m) - f.pull.x() / m,
              0.02);
}

TEST(MpcAdmittance, StiffnessSettlesAtForceOverStiffness) {
  for (const bool known : {true, false}) {
    Flight f;
    f.stiffness = 10.0;
    f.damping = 2.0 * std::sqrt(f.stiffness * f.virtual_mass);  // critically damped
    f.pull = Eigen::Vector3d(1.5, -1.0, -2.0);
    f.known_force = known;
    f.fly();
    const Eigen::Vector3d expected = kHover + f.pull / f.stiffness;
    EXPECT_LT((f.position - expected).norm(), 0.01) << "known force " << known;
    EXPECT_LT(f.velocity.norm(), 0.01);
  }
}

TEST(MpcAdmittance, KnownForceFollowsTheAdmittanceWithoutOvershoot) {
  // The observer alone meets the pull only after its time constant: the vehicle is pushed
  // beyond the admittance's F / k first. With the force known the vehicle tracks the
  // critically damped reference.
  double overshoot[2] = {0.0, 0.0};
  for (const bool known : {true, false}) {
    Flight f;
    f.stiffness = 10.0;
    f.damping = 2.0 * std::sqrt(f.stiffness * f.virtual_mass);
    f.known_force = known;
    f.fly();
    overshoot[known ? 1 : 0] = f.max_overshoot;
  }
  EXPECT_LT(overshoot[1], 0.02);
  EXPECT_GT(overshoot[0], 2.0 * overshoot[1]);
}

TEST(MpcAdmittance, AdmittanceOffHoldsPositionOffsetFree) {
  for (const bool engaged : {false, true}) {
    Flight f;  // off: not engaged (full observer); or engaged with a reference that stays put
    f.engaged = engaged;
    f.admittance_moves = false;
    f.pull = Eigen::Vector3d(2.0, 0.0, 0.0);
    f.fly();
    EXPECT_LT((f.position - kHover).norm(), 0.02) << "engaged " << engaged;
    EXPECT_EQ(f.known.isZero(), !engaged);
  }
}

TEST(MpcAdmittance, DisturbanceIsContinuousAcrossEngageAndDisengage) {
  LinearMpcParameters p = LinearMpcParameters::defaultsFor(model::FireflyParameters());
  LinearMpc mpc(p);
  test::MpcTestPlant plant;
  plant.params = p;
  plant.position = kHover;
  plant.external_force = Eigen::Vector3d(0.0, 3.0, 0.0);
  MpcReferencePoint r;
  r.position = kHover;
  ASSERT_TRUE(mpc.setReference(r));
  double max_jump = 0.0;
  Eigen::Vector3d previous = Eigen::Vector3d::Zero();
  for (int k = 0; k < 1500; ++k) {
    const double t = 0.01 * k;
    const bool engaged = t >= 5.0 && t < 10.0;
    mpc.setMeasuredForce(plant.external_force + kEstimatorBias, t);
    ASSERT_TRUE(mpc.setAdmittanceState(coupling(engaged, {true, true, false}, kEstimatorBias, t)));
    const AttitudeThrustCommand c = mpc.computeCommand(plant.state(), t);
    EXPECT_EQ(mpc.forceKnown(), engaged) << t;
    if (k > 100) max_jump = std::max(max_jump, (mpc.disturbance() - previous).norm());
    previous = mpc.disturbance();
    plant.step(c.roll, c.pitch, c.yaw_rate, c.thrust, 0.01);
  }
  // The known part is 3 N / 1.53 kg = 2 m/s^2: a switch without transfer would jump by that.
  EXPECT_LT(max_jump, 0.1);
  EXPECT_LT((plant.position - kHover).norm(), 0.02);
}

TEST(MpcAdmittance, StaleAdmittanceStateOrWrenchFallsBackToTheFullObserver) {
  LinearMpcParameters p = LinearMpcParameters::defaultsFor(model::FireflyParameters());
  LinearMpc mpc(p);
  const model::RigidBodyState s = test::MpcTestPlant{p, kHover}.state();
  mpc.setMeasuredForce(Eigen::Vector3d(1.0, 0.0, 0.0), 0.0);
  ASSERT_TRUE(
      mpc.setAdmittanceState(coupling(true, {true, true, true}, Eigen::Vector3d::Zero(), 0.0)));
  mpc.computeCommand(s, 0.0);
  EXPECT_TRUE(mpc.forceKnown());
  mpc.computeCommand(s, 0.1);
  EXPECT_TRUE(mpc.forceKnown());
  mpc.computeCommand(s, 0.1 + 1.5 * p.external_wrench_timeout);  // both stale
  EXPECT_FALSE(mpc.forceKnown());
  mpc.setMeasuredForce(Eigen::Vector3d(1.0, 0.0, 0.0), 0.4);  // fresh wrench, stale state
  mpc.computeCommand(s, 0.4);
  EXPECT_FALSE(mpc.forceKnown());
  ASSERT_TRUE(
      mpc.setAdmittanceState(coupling(true, {true, true, true}, Eigen::Vector3d::Zero(), 0.4)));
  mpc.computeCommand(s, 0.41);
  EXPECT_TRUE(mpc.forceKnown());
  // Switched off by configuration: never known.
  p.admittance_known_force = false;
  LinearMpc off(p);
  off.setMeasuredForce(Eigen::Vector3d(1.0, 0.0, 0.0), 0.0);
  ASSERT_TRUE(
      off.setAdmittanceState(coupling(true, {true, true, true}, Eigen::Vector3d::Zero(), 0.0)));
  off.computeCommand(s, 0.0);
  EXPECT_FALSE(off.forceKnown());
  EXPECT_TRUE(off.knownDisturbance().isZero());
}

TEST(MpcAdmittance, NonFiniteAdmittanceStateIsRefused) {
  LinearMpcParameters p = LinearMpcParameters::defaultsFor(model::FireflyParameters());
  LinearMpc mpc(p);
  const model::RigidBodyState s = test::MpcTestPlant{p, kHover}.state();
  mpc.setMeasuredForce(Eigen::Vector3d(1.0, 0.0, 0.0), 0.0);
  const double nan = std::nan("");
  EXPECT_FALSE(mpc.setAdmittanceState(
      coupling(true, {true, true, true}, Eigen::Vector3d(nan, 0.0, 0.0), 0.0)));
  EXPECT_FALSE(mpc.setAdmittanceState(coupling(true, {true, true, true}, Eigen::Vector3d::Zero(),
                                               std::numeric_limits<double>::infinity())));
  AdmittanceCoupling bad = coupling(true, {true, true, true}, Eigen::Vector3d::Zero(), 0.0);
  bad.offset_rate.y() = nan;
  EXPECT_FALSE(mpc.setAdmittanceState(bad));
  bad = coupling(true, {true, true, true}, Eigen::Vector3d::Zero(), 0.0);
  bad.damping.z() = -1.0;  // an admittance that would predict a growing reference
  EXPECT_FALSE(mpc.setAdmittanceState(bad));
  bad = coupling(true, {true, true, true}, Eigen::Vector3d::Zero(), 0.0);
  bad.admitted_force.x() = std::numeric_limits<double>::infinity();
  EXPECT_FALSE(mpc.setAdmittanceState(bad));
  mpc.computeCommand(s, 0.0);
  EXPECT_FALSE(mpc.forceKnown());
  EXPECT_TRUE(mpc.disturbance().allFinite());
}

}  // namespace
}  // namespace passive_force_control::mpc
