// BM_WorldStep: one control period (10 physics steps of 1 ms) of the transport scene with two
// Fireflies carrying the tube on taut wires. real_time_factor = simulated / wall-clock time.

#include <benchmark/benchmark.h>

#include <algorithm>

#include "passive_force_control/sim/mujoco_world.h"

using namespace passive_force_control::sim;

namespace {

// Level attitude, altitude by thrust: enough to hold the tube up on taut wires.
void holdAltitude(MujocoWorld& world, double altitude) {
  const double share = world.nominalParameters().totalMass() + 0.185;
  for (int i = 0; i < world.vehicleCount(); ++i) {
    const StateEstimate& e = world.stateEstimate(i);
    const double a =
        std::clamp(2.0 * (altitude - e.position.z()) - 2.5 * e.velocity.z(), -3.0, 3.0);
    world.setCommand(i, AttitudeThrustCommand{0.0, 0.0, 0.0, share * (9.81 + a)}, e.stamp);
  }
}

}  // namespace

static void BM_WorldStep(benchmark::State& state) {
  MujocoWorld world(
      WorldConfig::fromYamlFile(std::string(PFC_SOURCE_DIR) + "/config/scenes/transport.yaml"));
  for (int k = 0; k < 300; ++k) {  // lift the tube first: wires taut, payload in the air
    holdAltitude(world, 1.6);
    world.stepControlPeriod();
  }
  for (auto _ : state) {
    holdAltitude(world, 1.6);
    world.stepControlPeriod();
  }
  double tension = 0.0;
  for (const WireTruth& w : world.groundTruth().wires) tension += w.tension;
  state.counters["real_time_factor"] =
      benchmark::Counter(world.controlPeriod(), benchmark::Counter::kIsIterationInvariantRate);
  state.counters["payload_z_m"] = world.groundTruth().payload.position.z();
  state.counters["wire_tension_sum_N"] = tension;
}
BENCHMARK(BM_WorldStep)->Unit(benchmark::kMicrosecond)->UseRealTime();

BENCHMARK_MAIN();
