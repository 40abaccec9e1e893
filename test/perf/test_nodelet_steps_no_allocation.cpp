// Proves that the chain nodelets' per-message work allocates nothing once warm: the
// ForceEstimator's odometry and rotor-speed steps, the AdmittanceController's wrench step and
// the LinearMpc's odometry and reference steps (message conversion + core step + output message
// filling, the functions the nodelets call), chained estimator -> admittance -> MPC as in the
// manager, with the output messages reused. What the nodelets add per message is their
// publishers' messages: a fresh boost::make_shared per published message (zero-copy: a
// subscriber may still hold the previous one), and a copied frame_id longer than the string's
// small buffer (docs/performance.md). The global operator new of this binary counts.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <memory>
#include <new>
#include <string>
#include <utility>
#include <vector>

#include "../support/allocation_counter.h"
#include "admittance_step.h"
#include "force_estimator_step.h"
#include "linear_mpc_step.h"
#include "passive_force_control/admittance/admittance_parameters.h"
#include "passive_force_control/model/layered_config.h"
#include "passive_force_control/model/quaternion_utils.h"
#include "passive_force_control/mpc/linear_mpc_parameters.h"
#include "passive_force_control/mpc/linear_mpc_qp_solver.h"

using passive_force_control::allocation_test::g_allocations;
using passive_force_control::allocation_test::g_counting;
using passive_force_control::allocation_test::UncountedSolver;

namespace passive_force_control {
namespace {

const std::string kConfig = std::string(PFC_SOURCE_DIR) + "/config/";
constexpr double kDt = 0.01;  // 100 Hz odometry and rotor speeds

// The vehicle's chain as onboard.launch configures it (slave role, vi estimator, no lockstep),
// built from the same files, without roscpp.
struct Chain {
  model::FireflyParameters vehicle =
      model::FireflyParameters::fromYamlFile(kConfig + "firefly.yaml");
  LayeredConfig estimator_config =
      LayeredConfig::fromFiles({kConfig + "force_estimator.yaml", kConfig + "estimator/vi.yaml"});
  estimation::UsqueForceEstimator estimator{
      vehicle, estimation::ForceEstimatorParameters::fromYaml(estimator_config.reader())};
  estimation::EstimatorMonitor monitor{100.0, 0.0};
  estimation::HoverOffsetCalibration calibration{
      estimation::HoverOffsetCalibrationParameters::fromYaml(estimator_config.reader())};
  ForceEstimatorStep estimator_step{&estimator, &monitor, &calibration, true, "world"};

  admittance::AdmittanceRunner runner{admittance::AdmittanceParameters::fromYaml(
      LayeredConfig::fromFiles({kConfig + "admittance.yaml", kConfig + "admittance/slave.yaml"})
          .reader())};
  AdmittanceStep admittance_step{&runner, "world", false};

  LayeredConfig mpc_config = LayeredConfig::fromFiles({kConfig + "linear_mpc.yaml"});
  mpc::LinearMpcParameters mpc_params =
      mpc::LinearMpcParameters::fromYaml(mpc_config.reader(), vehicle);
  mpc::LinearMpcSupervisor supervisor{
      mpc_params, mpc::LinearMpcSafetyParameters::fromYaml(mpc_config.reader()),
      std::make_unique<UncountedSolver>(mpc::makeQpSolver(mpc_params.solver, mpc_params.warm_start,
                                                          mpc_params.max_solver_iterations))};
  mpc::ReferencePairing pairing{mpc::ReferencePairingParameters{}};
  LinearMpcStep mpc_step{&supervisor, &pairing, "world", "firefly2/base_link"};

  // Input and output messages, reused (the nodelets get fresh ones from roscpp / make_shared).
  nav_msgs::Odometry odometry;
  RotorSpeeds rotor_speeds;
  geometry_msgs::WrenchStamped wrench;
  geometry_msgs::PoseStamped reference;
  AttitudeThrust command;
  int wrenches = 0, references = 0, commands = 0;

  Chain() {
    odometry.header.frame_id = "world";
    odometry.child_frame_id = "firefly2/base_link";
    rotor_speeds.angular_velocities.assign(model::kRotorCount, vehicle.hoverRotorSpeed());
    admittance::AdmittancePose desired;
    desired.position = Eigen::Vector3d(0.0, 0.0, 1.5);
    runner.setDesiredPose(desired);
  }

  // Period k of a slow hover oscillation: rotor speeds, odometry, then the chain's callbacks in
  // the order the manager runs them (MPC on odometry, then the wrench and the reference).
  void step(int k) {
    const double t = 1.0 + kDt * k;
    const ros::Time stamp(t);
    rotor_speeds.header.stamp = stamp;
    for (int i = 0; i < model::kRotorCount; ++i) {
      rotor_speeds.angular_velocities[i] =
          vehicle.hoverRotorSpeed() * (1.0 + 0.002 * std::sin(0.3 * k + i));
    }
    ASSERT_EQ(estimator_step.onRotorSpeeds(rotor_speeds), estimation::InputVerdict::kAccepted);
    odometry.header.stamp = stamp;
    odometry.pose.pose.position.x = 0.02 * std::sin(0.5 * t);
    odometry.pose.pose.position.y = 0.02 * std::cos(0.5 * t);
    odometry.pose.pose.position.z = 1.5 + 0.01 * std::sin(t);
    const Eigen::Quaterniond q = model::quaternionFromRollPitchYaw(0.01 * std::sin(t), 0.0, 0.2);
    odometry.pose.pose.orientation.w = q.w();
    odometry.pose.pose.orientation.x = q.x();
    odometry.pose.pose.orientation.y = q.y();
    odometry.pose.pose.orientation.z = q.z();
    odometry.twist.twist.linear.x = 0.01 * std::cos(0.5 * t);

    const EstimatorOdometryOutcome e = estimator_step.onOdometry(odometry, &wrench);
    EXPECT_EQ(e.rejected, nullptr);
    runner.setOdometry(t,
                       Eigen::Vector3d(odometry.pose.pose.position.x, odometry.pose.pose.position.y,
                                       odometry.pose.pose.position.z),
                       Eigen::Vector3d::Zero());
    const MpcOdometryStep m = mpc_step.onOdometry(odometry, t, t, &command);
    EXPECT_EQ(m.problem, nodelet_support::OdometryProblem::kNone);
    commands += m.command.computed;
    if (!e.wrench) return;
    ++wrenches;
    const AdmittanceWrenchStep a = admittance_step.onWrench(wrench, t, &reference);
    EXPECT_FALSE(a.wrong_frame);
    if (!a.reference) return;
    ++references;
    const MpcReferenceStep r = mpc_step.onReference(reference, t, t, &command);
    EXPECT_TRUE(r.refused.empty()) << r.refused;
    commands += r.command.computed;
  }
};

TEST(NodeletStepsNoAllocation, CounterSeesAllocations) {
  g_allocations = 0;
  g_counting = true;
  auto* s = new std::string(64, 'x');  // the instrument works: a heap string is counted
  g_counting = false;
  delete s;
  EXPECT_GE(g_allocations.load(), 1);
}

TEST(NodeletStepsNoAllocation, ChainStepsAllocateNothingOnceWarm) {
  Chain chain;
  constexpr int kWarmup = 300;  // 3 s: estimator valid, MPC past its initial hold, strings sized
  constexpr int kSteps = 2000;  // 20 s of the 100 Hz chain
  for (int k = 0; k < kWarmup; ++k) chain.step(k);
  chain.wrenches = chain.references = chain.commands = 0;
  g_allocations = 0;
  g_counting = true;
  for (int k = kWarmup; k < kWarmup + kSteps; ++k) chain.step(k);
  g_counting = false;
  EXPECT_EQ(g_allocations.load(), 0) << "allocations in " << kSteps << " chain periods";
  // The counted periods ran the whole chain: one wrench, reference and command each period.
  EXPECT_EQ(chain.wrenches, kSteps);
  EXPECT_EQ(chain.references, kSteps);
  EXPECT_EQ(chain.commands, kSteps);
  EXPECT_EQ(chain.command.header.frame_id, "firefly2/base_link");
  EXPECT_TRUE(std::isfinite(chain.command.thrust));
  EXPECT_GT(chain.command.thrust, 0.0);
}

}  // namespace
}  // namespace passive_force_control
