// BM_ForceEstimatorStep: one rotor-speed sample plus one odometry message, i.e. one USQUE
// predict (33 sigma points through eq. 10) and one update (eq. 16-20, 23-24). Target <= 20 us.

#include <benchmark/benchmark.h>

#include <string>
#include <vector>

#include "passive_force_control/estimation/usque_force_estimator.h"
#include "passive_force_control/model/quaternion_utils.h"

using namespace passive_force_control;

namespace {

// A recorded-like hover with small oscillations and sensor noise, replayed in a loop.
struct Replay {
  std::vector<estimation::OdometryMeasurement> odometry;
  std::vector<model::RotorVector> rotor_speeds;
};

Replay makeReplay(const model::FireflyParameters& v, int count) {
  Replay r;
  const double hover = v.hoverRotorSpeed();
  unsigned state = 12345u;
  const auto noise = [&state]() {  // small deterministic LCG noise in [-1, 1]
    state = state * 1664525u + 1013904223u;
    return (static_cast<double>(state >> 8) / double(1u << 24)) * 2.0 - 1.0;
  };
  for (int k = 0; k < count; ++k) {
    const double t = 0.01 * k;
    estimation::OdometryMeasurement m;
    m.time = t;
    m.position = Eigen::Vector3d(0.01 * noise(), 0.01 * noise(), 1.5 + 0.01 * noise());
    m.velocity = Eigen::Vector3d(0.02 * noise(), 0.02 * noise(), 0.02 * noise());
    m.orientation = model::quaternionFromRollPitchYaw(0.01 * noise(), 0.01 * noise(), 0.5);
    m.angular_velocity = Eigen::Vector3d(0.01 * noise(), 0.01 * noise(), 0.01 * noise());
    r.odometry.push_back(m);
    model::RotorVector n;
    for (int i = 0; i < model::kRotorCount; ++i) n[i] = hover * (1.0 + 0.01 * noise());
    r.rotor_speeds.push_back(n);
  }
  return r;
}

void BM_ForceEstimatorStep(benchmark::State& state) {
  const std::string root(PFC_SOURCE_DIR);
  const model::FireflyParameters v =
      model::FireflyParameters::fromYamlFile(root + "/config/firefly.yaml");
  estimation::UsqueForceEstimator e(
      v, estimation::ForceEstimatorParameters::fromYamlFile(root + "/config/force_estimator.yaml"));
  const int count = 1000;
  const Replay r = makeReplay(v, count);
  int k = 0;
  double time_offset = 0.0;
  for (auto _ : state) {
    estimation::OdometryMeasurement m = r.odometry[k];
    m.time += time_offset;
    e.addRotorSpeeds(m.time, r.rotor_speeds[k]);
    benchmark::DoNotOptimize(e.addOdometry(m));
    benchmark::DoNotOptimize(e.wrench().force.data());
    if (++k == count) {
      k = 0;
      time_offset += 0.01 * count;  // stamps keep increasing
    }
  }
  if (e.counters().odometry_accepted != static_cast<std::uint64_t>(state.iterations())) {
    state.SkipWithError("estimator rejected part of the replay");
  }
}
BENCHMARK(BM_ForceEstimatorStep)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
