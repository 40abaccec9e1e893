// World checkpoints (MujocoWorld::restore, world_checkpoint.h): a valid checkpoint of the
// imperfect hover scene, edited as the input says, offered to a world of that scene.
//   input: flags (1 byte) | cut (2 bytes) | edits: offset (2 bytes), xor (1 byte), ...
//   flags & 1: re-frame the edited payload (a fresh checksum), so that the edits reach the
//   section parser instead of stopping at the checksum; cut != 0: the payload is cut to
//   cut % size bytes first.
// Properties: a restore either succeeds or throws CheckpointError; a refused one leaves the
// world exactly as it was (its own checkpoint unchanged). After a success the world is put
// back to the baseline (one step of a crafted state may fail as MuJoCo fails: MujocoError).
#include <cstring>
#include <vector>

#include "fuzz_util.h"
#include "passive_force_control/sim/mujoco_world.h"
#include "passive_force_control/sim/world_checkpoint.h"
#include "passive_force_control/sim/world_config.h"

namespace pfc = passive_force_control;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, std::size_t size) {
  static pfc::sim::MujocoWorld* world = [] {
    pfc::sim::installMujocoHandlers();
    auto* w = new pfc::sim::MujocoWorld(pfc::sim::WorldConfig::fromYamlFile(
        std::string(PFC_SOURCE_DIR) + "/config/scenes/mpc_hover.yaml"));
    for (int k = 0; k < 20; ++k) w->stepControlPeriod();
    return w;
  }();
  static const std::vector<uint8_t> baseline = world->checkpoint();

  std::vector<uint8_t> bytes = baseline;
  if (size >= 3) {
    const bool reframe = (data[0] & 1) != 0;
    uint16_t cut;
    std::memcpy(&cut, data + 1, 2);
    std::vector<uint8_t> payload(bytes.begin() + pfc::sim::kCheckpointHeaderSize,
                                 bytes.end() - pfc::sim::kCheckpointChecksumSize);
    std::vector<uint8_t>& target = reframe ? payload : bytes;
    if (cut != 0) target.resize(cut % target.size());
    for (std::size_t i = 3; i + 3 <= size && !target.empty(); i += 3) {
      uint16_t offset;
      std::memcpy(&offset, data + i, 2);
      target[offset % target.size()] ^= data[i + 2];
    }
    if (reframe) bytes = pfc::sim::frameCheckpoint(payload);
  }
  try {
    world->restore(bytes.data(), bytes.size());
  } catch (const pfc::sim::CheckpointError&) {
    pfc_fuzz::require(world->checkpoint() == baseline, "a refused checkpoint changed the world");
    return 0;
  }
  try {
    world->stepControlPeriod();
  } catch (const pfc::sim::MujocoError&) {
  }
  world->restore(baseline.data(), baseline.size());
  pfc_fuzz::require(world->checkpoint() == baseline, "the baseline does not restore");
  return 0;
}
