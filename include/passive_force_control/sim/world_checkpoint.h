#pragma once

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "passive_force_control/sim/checkpoint_io.h"

namespace passive_force_control::sim {

/// The file format of a MujocoWorld checkpoint (docs/faults.md, "world_restart"):
///
///   magic "PFCWCKPT" (8 bytes) | format version (u32) | 0 (u32) | payload size (u64)
///   payload: CheckpointWriter sections, the first "scene" (a SceneFingerprint)
///   FNV-1a 64 checksum of everything before it (u64)
///
/// Numbers little-endian as the machine holds them. A checkpoint is read back by the same
/// build on the same kind of machine (it restarts a world, it is no archive format).
inline constexpr char kCheckpointMagic[8] = {'P', 'F', 'C', 'W', 'C', 'K', 'P', 'T'};
inline constexpr std::uint32_t kCheckpointVersion = 1;
inline constexpr std::size_t kCheckpointHeaderSize = 8 + 4 + 4 + 8;
inline constexpr std::size_t kCheckpointChecksumSize = 8;
/// A larger file is refused before it is read (a world's checkpoint is a few kB).
inline constexpr std::uint64_t kMaxCheckpointSize = 64ull << 20;

/// What identifies the world a checkpoint was taken of: the vehicles, the MuJoCo model's
/// sizes and a hash of its numbers, the world's own part counts and the seed. A checkpoint
/// is restored only into a world with the same fingerprint.
struct SceneFingerprint {
  std::vector<std::string> vehicle_names;
  std::vector<std::pair<std::string, std::uint64_t>> sizes;  // name, value (order matters)

  void write(CheckpointWriter& w) const;
  /// Reads the checkpoint's fingerprint and refuses it unless it equals this one; the
  /// CheckpointError names what differs ("another scene: nq ...", "another vehicle count").
  void check(CheckpointReader& r) const;
};

/// FNV-1a 64 of a byte range, continuing from `hash`.
std::uint64_t fnv1a64(const void* data, std::size_t size,
                      std::uint64_t hash = 0xcbf29ce484222325ull);

/// Wraps a payload into the checkpoint format (header, checksum).
std::vector<std::uint8_t> frameCheckpoint(const std::vector<std::uint8_t>& payload);
/// Checks a checkpoint's header (size, magic, version, payload size) and checksum; returns
/// a reader over its payload (valid while `data` is). Throws CheckpointError.
CheckpointReader openCheckpoint(const std::uint8_t* data, std::size_t size);

/// Writes the bytes to `path` (through a temporary file in the same directory and a rename,
/// so that a reader never sees half a checkpoint). Throws CheckpointError naming the path.
void writeCheckpointFile(const std::string& path, const std::vector<std::uint8_t>& bytes);
/// Reads a whole checkpoint file. Throws CheckpointError (missing, unreadable, too large).
std::vector<std::uint8_t> readCheckpointFile(const std::string& path);

}  // namespace passive_force_control::sim
