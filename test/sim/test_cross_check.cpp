// Cross-check of two independent implementations: the body accelerations MuJoCo produces with
// the world's rotor forces (rotor by rotor, RotorForces) against the model library's eq. 3-5
// (model::FireflyDynamics::derivative, allocation matrix form), both with the SAME physical
// inertia (physicalInertia of config/firefly.yaml).

#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include <random>

#include "passive_force_control/model/firefly_dynamics.h"
#include "passive_force_control/sim/rotor_forces.h"
#include "sim_test_support.h"

namespace passive_force_control::sim {
namespace {

using testing::sourcePath;

class CrossCheck : public ::testing::Test {
 protected:
  void SetUp() override {
    installMujocoHandlers();
    params_ = model::FireflyParameters::fromYamlFile(sourcePath("config/firefly.yaml"));
    params_.inertia = physicalInertia(params_.inertia);
    char error[1000] = "";
    m_ = mj_loadXML(sourcePath("sim/models/wall.xml").c_str(), nullptr, error, sizeof(error));
    ASSERT_NE(m_, nullptr) << error;
    d_ = mj_makeData(m_);
    body_ = mj_name2id(m_, mjOBJ_BODY, "firefly1");
    ASSERT_GE(body_, 0);
    // As the world does: mass and inertia from firefly.yaml, centre of mass at the origin.
    m_->body_mass[body_] = params_.totalMass();
    for (int k = 0; k < 3; ++k) {
      m_->body_inertia[3 * body_ + k] = params_.inertia[k];
      m_->body_ipos[3 * body_ + k] = 0.0;
    }
    mj_setConst(m_, d_);
  }
  void TearDown() override {
    mj_deleteData(d_);
    mj_deleteModel(m_);
  }

  model::FireflyParameters params_;
  mjModel* m_ = nullptr;
  mjData* d_ = nullptr;
  int body_ = -1;
};

TEST_F(CrossCheck, MujocoAccelerationsMatchModelLibrary) {
  const model::FireflyDynamics dynamics(params_);
  const RotorForces forces(params_);
  std::mt19937 rng(42);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const int dof = m_->jnt_dofadr[m_->body_jntadr[body_]];
  const int qadr = m_->jnt_qposadr[m_->body_jntadr[body_]];
  for (int trial = 0; trial < 200; ++trial) {
    model::RigidBodyState s;
    s.position = Eigen::Vector3d(u(rng), u(rng), 3.0 + u(rng));  // far from wall and floor
    s.velocity = 3.0 * Eigen::Vector3d(u(rng), u(rng), u(rng));
    s.orientation =
        Eigen::Quaterniond(Eigen::Vector4d(u(rng), u(rng), u(rng), u(rng)).normalized());
    s.angular_velocity = 4.0 * Eigen::Vector3d(u(rng), u(rng), u(rng));
    model::RotorVector n;
    for (int i = 0; i < 6; ++i) n[i] = 300.0 + 500.0 * 0.5 * (u(rng) + 1.0);

    mj_resetData(m_, d_);
    for (int k = 0; k < 3; ++k) d_->qpos[qadr + k] = s.position[k];
    d_->qpos[qadr + 3] = s.orientation.w();
    d_->qpos[qadr + 4] = s.orientation.x();
    d_->qpos[qadr + 5] = s.orientation.y();
    d_->qpos[qadr + 6] = s.orientation.z();
    for (int k = 0; k < 3; ++k) {
      d_->qvel[dof + k] = s.velocity[k];              // world frame
      d_->qvel[dof + 3 + k] = s.angular_velocity[k];  // body frame
    }
    const Eigen::Matrix3d r = s.orientation.toRotationMatrix();
    const BodyWrench w = forces.wrench(r.transpose() * s.velocity, s.angular_velocity, n);
    const Eigen::Vector3d f = r * w.force;
    const Eigen::Vector3d t = r * w.torque;
    for (int k = 0; k < 3; ++k) {
      d_->xfrc_applied[6 * body_ + k] = f[k];
      d_->xfrc_applied[6 * body_ + 3 + k] = t[k];
    }
    mj_forward(m_, d_);
    ASSERT_EQ(d_->ncon, 0) << "trial " << trial << ": the vehicle must fly free";

    const Eigen::Vector3d lin_mj(d_->qacc[dof], d_->qacc[dof + 1], d_->qacc[dof + 2]);
    const Eigen::Vector3d ang_mj(d_->qacc[dof + 3], d_->qacc[dof + 4], d_->qacc[dof + 5]);
    const model::StateDerivative ref = dynamics.derivative(s, n, model::ExternalWrench{});
    EXPECT_LE((lin_mj - ref.linear_acceleration).norm(),
              0.01 * ref.linear_acceleration.norm() + 1e-9)
        << "trial " << trial << ": MuJoCo " << lin_mj.transpose() << " vs model "
        << ref.linear_acceleration.transpose();
    EXPECT_LE((ang_mj - ref.angular_acceleration).norm(),
              0.01 * ref.angular_acceleration.norm() + 1e-9)
        << "trial " << trial << ": MuJoCo " << ang_mj.transpose() << " vs model "
        << ref.angular_acceleration.transpose();
  }
}

// The small terms (gyroscopic torque ~1e-3 N m, rotor drag ~0.3 N) vanish in a 1 % bound on
// the total; with unbalanced spin directions and fast flight they must agree to round-off.
TEST_F(CrossCheck, SmallTermsAgreeToRoundOff) {
  const model::FireflyDynamics dynamics(params_);
  const RotorForces forces(params_);
  const int dof = m_->jnt_dofadr[m_->body_jntadr[body_]];
  const int qadr = m_->jnt_qposadr[m_->body_jntadr[body_]];
  model::RigidBodyState s;
  s.position = Eigen::Vector3d(0.0, 0.0, 3.0);
  s.velocity = Eigen::Vector3d(4.0, -3.0, 0.5);
  s.orientation = Eigen::Quaterniond(Eigen::AngleAxisd(0.4, Eigen::Vector3d(1, 2, 3).normalized()));
  s.angular_velocity = Eigen::Vector3d(2.0, -1.5, 0.2);
  model::RotorVector n;
  n << 800, 300, 800, 300, 800, 300;  // Omega_r = 1500 rad/s
  mj_resetData(m_, d_);
  for (int k = 0; k < 3; ++k) d_->qpos[qadr + k] = s.position[k];
  d_->qpos[qadr + 3] = s.orientation.w();
  d_->qpos[qadr + 4] = s.orientation.x();
  d_->qpos[qadr + 5] = s.orientation.y();
  d_->qpos[qadr + 6] = s.orientation.z();
  for (int k = 0; k < 3; ++k) {
    d_->qvel[dof + k] = s.velocity[k];
    d_->qvel[dof + 3 + k] = s.angular_velocity[k];
  }
  const Eigen::Matrix3d r = s.orientation.toRotationMatrix();
  const BodyWrench w = forces.wrench(r.transpose() * s.velocity, s.angular_velocity, n);
  for (int k = 0; k < 3; ++k) {
    d_->xfrc_applied[6 * body_ + k] = (r * w.force)[k];
    d_->xfrc_applied[6 * body_ + 3 + k] = (r * w.torque)[k];
  }
  mj_forward(m_, d_);
  const model::StateDerivative ref = dynamics.derivative(s, n, model::ExternalWrench{});
  const Eigen::Vector3d gyro_effect =
      params_.inertia.cwiseInverse().cwiseProduct(dynamics.gyroscopicTorque(s.angular_velocity, n));
  ASSERT_GT(gyro_effect.norm(), 0.05);  // the term under test is far above the tolerance
  for (int k = 0; k < 3; ++k) {
    EXPECT_NEAR(d_->qacc[dof + k], ref.linear_acceleration[k], 1e-7);
    EXPECT_NEAR(d_->qacc[dof + 3 + k], ref.angular_acceleration[k], 1e-7);
  }
}

TEST(PhysicalInertia, PublishedFireflyInertiaIsMadePhysical) {
  const Eigen::Vector3d j = physicalInertia(Eigen::Vector3d(0.0347563, 0.0458929, 0.0977));
  EXPECT_DOUBLE_EQ(j.x(), 0.0347563);
  EXPECT_DOUBLE_EQ(j.y(), 0.0458929);
  EXPECT_DOUBLE_EQ(j.z(), 0.0347563 + 0.0458929);
  const Eigen::Vector3d ok(0.1, 0.2, 0.25);
  EXPECT_EQ(physicalInertia(ok), ok);
}

TEST(RotorForces, HoverThrustBalancesWeightWithoutTorque) {
  const auto p = model::FireflyParameters::fromYamlFile(sourcePath("config/firefly.yaml"));
  const RotorForces forces(p);
  const BodyWrench w = forces.wrench(Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(),
                                     model::RotorVector::Constant(p.hoverRotorSpeed()));
  EXPECT_NEAR(w.force.z(), p.totalMass() * p.gravity, 1e-9);
  EXPECT_NEAR(w.torque.norm(), 0.0, 1e-12);
}

TEST(FirstOrderMotors, ReachesSetpointWithTimeConstantAndLimits) {
  FirstOrderMotors motors(0.025, 838.0, 0.001);
  model::RotorVector target = model::RotorVector::Constant(500.0);
  for (int i = 0; i < 25; ++i) motors.step(target);  // one time constant
  EXPECT_NEAR(motors.speeds()[0], 500.0 * (1.0 - std::exp(-1.0)), 1e-6);
  for (int i = 0; i < 2000; ++i) motors.step(model::RotorVector::Constant(5000.0));
  EXPECT_LE(motors.speeds().maxCoeff(), 838.0);
  for (int i = 0; i < 2000; ++i) motors.step(model::RotorVector::Constant(-5.0));
  EXPECT_GE(motors.speeds().minCoeff(), 0.0);
}

}  // namespace
}  // namespace passive_force_control::sim
