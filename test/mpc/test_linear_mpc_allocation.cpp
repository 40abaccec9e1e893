// No heap allocation per control step: malloc/new are counted (glibc's malloc wrapped in this
// test binary only) around computeCommand() after the first steps have warmed up.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <new>

#include "../support/allocation_counter.h"
#include "mpc_test_plant.h"
#include "passive_force_control/mpc/linear_mpc.h"

using passive_force_control::allocation_test::g_allocations;
using passive_force_control::allocation_test::g_counting;
using passive_force_control::allocation_test::UncountedSolver;

namespace passive_force_control::mpc {
namespace {

long allocationsOverALoop(MpcSolverType solver) {
  LinearMpcParameters p = LinearMpcParameters::defaultsFor(model::FireflyParameters());
  p.solver = solver;
  LinearMpc mpc(p, std::make_unique<UncountedSolver>(
                       makeQpSolver(solver, p.warm_start, p.max_solver_iterations)));
  test::MpcTestPlant plant;
  plant.params = p;
  plant.position = Eigen::Vector3d(0, 0, 1.6);
  MpcReferencePoint r;
  r.position = Eigen::Vector3d(4.0, -3.0, 2.0);  // bounds active: the active set changes
  EXPECT_TRUE(mpc.setReference(r));
  long counted = 0;
  for (int k = 0; k < 300; ++k) {
    const model::RigidBodyState s = plant.state();
    if (k >= 5) g_counting = true;
    const AttitudeThrustCommand c = mpc.computeCommand(s, 0.01 * k);
    g_counting = false;
    EXPECT_TRUE(mpc.lastSolve().solved);
    plant.step(c.roll, c.pitch, c.yaw_rate, c.thrust, 0.01);
  }
  counted = g_allocations.exchange(0);
  return counted;
}

TEST(LinearMpcAllocation, ControlStepOutsideTheSolverDoesNotAllocate) {
  EXPECT_EQ(allocationsOverALoop(MpcSolverType::kQpOases), 0);
  EXPECT_EQ(allocationsOverALoop(MpcSolverType::kProxQp), 0);
}

long solverAllocations(MpcSolverType type) {
  const int n = 60;
  Eigen::MatrixXd h = Eigen::MatrixXd::Identity(n, n) * 2.0;
  h.diagonal(1).setConstant(-0.5);
  h.diagonal(-1).setConstant(-0.5);
  const Eigen::VectorXd lower = Eigen::VectorXd::Constant(n, -1.0);
  const Eigen::VectorXd upper = Eigen::VectorXd::Constant(n, 1.0);
  auto solver = makeQpSolver(type, true, 200);
  solver->setup(h, lower, upper);
  Eigen::VectorXd g(n), x(n);
  long counted = 0;
  for (int k = 0; k < 100; ++k) {
    for (int i = 0; i < n; ++i) g[i] = 3.0 * std::sin(0.05 * k + 0.3 * i);
    if (k >= 5) g_counting = true;
    const QpSolveResult r = solver->solve(g, x);
    g_counting = false;
    EXPECT_TRUE(r.success);
  }
  counted = g_allocations.exchange(0);
  return counted;
}

TEST(LinearMpcAllocation, SolverHotStartAllocations) {
  // Recorded, not asserted: the libraries' own behaviour.
  const long qpoases = solverAllocations(MpcSolverType::kQpOases);
  const long proxqp = solverAllocations(MpcSolverType::kProxQp);
  std::printf("allocations per solve: qpOASES %.1f, ProxQP %.1f\n", qpoases / 95.0, proxqp / 95.0);
  RecordProperty("qpoases_allocations_per_solve", std::to_string(qpoases / 95.0));
  RecordProperty("proxqp_allocations_per_solve", std::to_string(proxqp / 95.0));
}

// Where the two allocations below go: a pair the compiler can see unused may be elided now
// that the counting operators live in another translation unit.
void* volatile g_sink = nullptr;

TEST(LinearMpcAllocation, CountingWorks) {
  g_counting = true;
  void* p = std::malloc(64);
  g_sink = p;
  int* q = new int[16];
  g_sink = q;
  g_counting = false;
  std::free(p);
  delete[] q;
  EXPECT_GE(g_allocations.exchange(0), 2);
}

}  // namespace
}  // namespace passive_force_control::mpc
