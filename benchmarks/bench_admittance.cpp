#include <benchmark/benchmark.h>

#include <random>

#include "passive_force_control/admittance/admittance_controller.h"
#include "passive_force_control/admittance/admittance_runner.h"

using namespace passive_force_control::admittance;

// FSM + four admittance axes for one control step, engaged, with forces that keep the gates
// switching (the realistic worst case: every branch runs).
static void BM_AdmittanceStep(benchmark::State& state) {
  AdmittanceParameters p =
      AdmittanceParameters::fromYamlFile(std::string(PFC_SOURCE_DIR) + "/config/admittance.yaml");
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

// What the nodelet's core runs per control period: one odometry sample, one wrench sample (time
// base, desired selection, odometry freshness, one step of the law) and one watchdog tick.
static void BM_AdmittanceRunnerWrench(benchmark::State& state) {
  AdmittanceParameters p =
      AdmittanceParameters::fromYamlFile(std::string(PFC_SOURCE_DIR) + "/config/admittance.yaml");
  p.calibration.auto_engage = false;
  AdmittanceRunner r(p);
  AdmittancePose desired;
  desired.position = Eigen::Vector3d(0.0, 0.0, 1.6);
  r.setDesiredPose(desired);
  double t = 100.0;
  r.command(AdmittanceCommand::kEngage, t);
  while (r.controller().fsm().state() == AdmittanceState::kCalibrating) {
    t += p.controlPeriod();
    r.setOdometry(t, desired.position, Eigen::Vector3d::Zero());
    r.addWrench(t, Eigen::Vector4d::Zero(), t);
  }
  std::mt19937 rng(1);
  std::normal_distribution<double> noise(0.0, 1.0);
  constexpr int kSamples = 1024;
  std::vector<Eigen::Vector4d> wrenches(kSamples);
  for (auto& w : wrenches)
    w = Eigen::Vector4d(noise(rng), noise(rng), noise(rng), 0.1 * noise(rng));
  int i = 0;
  for (auto _ : state) {
    t += p.controlPeriod();
    benchmark::DoNotOptimize(r.setOdometry(t, desired.position, Eigen::Vector3d::Zero()));
    const AdmittanceWrenchOutcome out = r.addWrench(t, wrenches[i], t);
    benchmark::DoNotOptimize(out.reference.position.data());
    const AdmittanceTickOutcome tick = r.tick(t);
    benchmark::DoNotOptimize(tick.publish);
    i = (i + 1) & (kSamples - 1);
  }
}
BENCHMARK(BM_AdmittanceRunnerWrench);

BENCHMARK_MAIN();
