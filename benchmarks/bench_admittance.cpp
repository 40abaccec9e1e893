#include <benchmark/benchmark.h>

#include <random>

#include "passive_force_control/control/admittance_controller.h"

using namespace passive_force_control::control;

// FSM + four admittance axes for one control step, engaged, with forces that keep the gates
// switching (the realistic worst case: every branch runs).
static void BM_AdmittanceStep(benchmark::State& state) {
  AdmittanceParameters p = AdmittanceParameters::fromYamlFile(std::string(PFC_SOURCE_DIR) +
                                                              "/config/admittance_slave.yaml");
  p.calibration.auto_engage = false;
  AdmittanceController c(p);
  AdmittancePose desired;
  desired.position = Eigen::Vector3d(0.0, 0.0, 1.6);
  AdmittanceVehicleState vehicle;
  vehicle.valid = true;
  vehicle.position = desired.position;
  c.engage();
  while (c.fsm().state() == AdmittanceState::kCalibrating) {
    c.step(Eigen::Vector4d::Zero(), desired, vehicle);
  }
  std::mt19937 rng(1);
  std::normal_distribution<double> noise(0.0, 1.0);
  constexpr int kSamples = 1024;
  std::vector<Eigen::Vector4d> wrenches(kSamples);
  for (auto& w : wrenches)
    w = Eigen::Vector4d(noise(rng), noise(rng), noise(rng), 0.1 * noise(rng));
  int i = 0;
  for (auto _ : state) {
    const AdmittanceOutput& out = c.step(wrenches[i], desired, vehicle);
    benchmark::DoNotOptimize(out.reference.position.data());
    i = (i + 1) & (kSamples - 1);
  }
}
BENCHMARK(BM_AdmittanceStep);

BENCHMARK_MAIN();
