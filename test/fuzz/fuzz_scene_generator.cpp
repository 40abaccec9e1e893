// The generated transport scene: arbitrary spec numbers -> transportSceneXml (refuses
// impossible specs with std::invalid_argument) -> the MJCF file -> mj_loadXML -> mj_makeData
// -> a few physics steps. Every accepted spec must load.
#include <fuzzer/FuzzedDataProvider.h>
#include <mujoco/mujoco.h>
#include <unistd.h>

#include <array>
#include <filesystem>
#include <stdexcept>

#include "fuzz_util.h"
#include "passive_force_control/sim/mujoco_world.h"
#include "passive_force_control/sim/scene_generator.h"

namespace sim = passive_force_control::sim;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, std::size_t size) {
  static const std::string models = std::string(PFC_SOURCE_DIR) + "/sim/models";
  static const std::string path = (std::filesystem::temp_directory_path() /
                                   ("pfc_fuzz_scene_" + std::to_string(::getpid()) + ".xml"))
                                      .string();
  sim::installMujocoHandlers();
  FuzzedDataProvider in(data, size);
  sim::TransportSceneSpec spec;
  spec.vehicle_count = in.ConsumeIntegralInRange<int>(-2, 14);
  spec.payload_radius = in.ConsumeFloatingPoint<double>();
  spec.payload_mass = in.ConsumeFloatingPoint<double>();
  spec.payload_thickness = in.ConsumeFloatingPoint<double>();
  spec.wire_length = in.ConsumeFloatingPoint<double>();
  spec.vehicle_offset = in.ConsumeFloatingPoint<double>();
  spec.shape = in.ConsumeBool() ? sim::PayloadShape::kPlate : sim::PayloadShape::kDisc;
  spec.payload_length = in.ConsumeFloatingPoint<double>();
  spec.payload_width = in.ConsumeFloatingPoint<double>();
  spec.payload_height = in.ConsumeFloatingPoint<double>();
  spec.vehicle_height = in.ConsumeFloatingPoint<double>();
  try {
    sim::writeTransportScene(spec, models, path);
  } catch (const std::invalid_argument&) {
    return 0;
  }
  std::array<char, 1024> error{};
  mjModel* model = nullptr;
  try {
    model = mj_loadXML(path.c_str(), nullptr, error.data(), static_cast<int>(error.size()));
  } catch (const sim::MujocoError&) {
  }
  std::filesystem::remove(path);
  if (model == nullptr) {
    std::fprintf(stderr, "spec accepted but the scene does not load: %s\n", error.data());
    pfc_fuzz::fail("an accepted transport spec does not load");
  }
  mjData* d = mj_makeData(model);
  try {
    for (int i = 0; i < 5; ++i) mj_step(model, d);
  } catch (const sim::MujocoError&) {
  }
  mj_deleteData(d);
  mj_deleteModel(model);
  return 0;
}
