#include <benchmark/benchmark.h>

#include "passive_force_control/model/firefly_dynamics.h"

using namespace passive_force_control::model;

static void BM_ModelStep(benchmark::State& state) {
  const FireflyParameters p;
  const FireflyDynamics dyn(p);
  RigidBodyState s;
  s.velocity = Eigen::Vector3d(0.5, -0.2, 0.1);
  s.angular_velocity = Eigen::Vector3d(0.1, 0.2, 0.3);
  RotorVector n = RotorVector::Constant(p.hoverRotorSpeed());
  n[0] += 10.0;
  ExternalWrench ext;
  ext.force = Eigen::Vector3d(1.0, 0.0, -0.5);
  for (auto _ : state) {
    s = dyn.step(s, n, ext, 0.01);
    benchmark::DoNotOptimize(s);
    s.position.setZero();
    s.velocity = Eigen::Vector3d(0.5, -0.2, 0.1);
  }
}
BENCHMARK(BM_ModelStep);

static void BM_RotorAllocationInverse(benchmark::State& state) {
  const RotorAllocation alloc{FireflyParameters{}};
  RotorWrench u(0.1, -0.1, 0.02, 15.0);
  for (auto _ : state) {
    benchmark::DoNotOptimize(alloc.rotorSpeeds(u));
  }
}
BENCHMARK(BM_RotorAllocationInverse);

BENCHMARK_MAIN();
