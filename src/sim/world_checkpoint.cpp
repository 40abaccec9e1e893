#include "passive_force_control/sim/world_checkpoint.h"

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>

namespace passive_force_control::sim {
namespace {

constexpr std::size_t kMaxNameSize = 256;
constexpr std::size_t kMaxEntries = 4096;

template <typename T>
T readAt(const std::uint8_t* data, std::size_t offset) {
  T v;
  std::memcpy(&v, data + offset, sizeof(T));
  return v;
}

}  // namespace

void SceneFingerprint::write(CheckpointWriter& w) const {
  w.section("scene");
  w.pod<std::uint64_t>(vehicle_names.size());
  for (const std::string& name : vehicle_names) w.string(name);
  w.pod<std::uint64_t>(sizes.size());
  for (const auto& [name, value] : sizes) {
    w.string(name);
    w.pod<std::uint64_t>(value);
  }
}

void SceneFingerprint::check(CheckpointReader& r) const {
  r.section("scene");
  const auto vehicles = r.pod<std::uint64_t>();
  if (vehicles != vehicle_names.size()) {
    throw CheckpointError("checkpoint of another vehicle count: " + std::to_string(vehicles) +
                          " vehicles in the checkpoint, " + std::to_string(vehicle_names.size()) +
                          " in this world");
  }
  for (const std::string& name : vehicle_names) {
    const std::string stored = r.string(kMaxNameSize);
    if (stored != name) {
      throw CheckpointError("checkpoint of another scene: vehicle '" + stored +
                            "' in the checkpoint where this world has '" + name + "'");
    }
  }
  const auto entries = r.pod<std::uint64_t>();
  if (entries > kMaxEntries) r.fail("too many scene entries");
  if (entries != sizes.size()) {
    throw CheckpointError("checkpoint of another scene: " + std::to_string(entries) +
                          " scene entries in the checkpoint, " + std::to_string(sizes.size()) +
                          " in this world (another format?)");
  }
  for (const auto& [name, value] : sizes) {
    const std::string stored_name = r.string(kMaxNameSize);
    const auto stored = r.pod<std::uint64_t>();
    if (stored_name != name) {
      throw CheckpointError("checkpoint of another scene: entry '" + stored_name +
                            "' where this world has '" + name + "'");
    }
    if (stored != value) {
      throw CheckpointError("checkpoint of another scene: " + name + " is " +
                            std::to_string(stored) + " in the checkpoint, " +
                            std::to_string(value) + " in this world");
    }
  }
}

std::uint64_t fnv1a64(const void* data, std::size_t size, std::uint64_t hash) {
  const auto* b = static_cast<const std::uint8_t*>(data);
  for (std::size_t i = 0; i < size; ++i) {
    hash ^= b[i];
    hash *= 0x100000001b3ull;
  }
  return hash;
}

std::vector<std::uint8_t> frameCheckpoint(const std::vector<std::uint8_t>& payload) {
  // Sized once and filled in place (vector::insert of the payload here made GCC 12 warn a
  // false -Warray-bounds).
  const std::uint64_t size = payload.size();
  std::vector<std::uint8_t> out(kCheckpointHeaderSize + payload.size() + kCheckpointChecksumSize);
  const std::uint32_t version = kCheckpointVersion;
  const std::uint32_t reserved = 0;
  std::memcpy(out.data(), kCheckpointMagic, 8);
  std::memcpy(out.data() + 8, &version, 4);
  std::memcpy(out.data() + 12, &reserved, 4);
  std::memcpy(out.data() + 16, &size, 8);
  if (!payload.empty()) {
    std::memcpy(out.data() + kCheckpointHeaderSize, payload.data(), payload.size());
  }
  const std::size_t end = kCheckpointHeaderSize + payload.size();
  const std::uint64_t checksum = fnv1a64(out.data(), end);
  std::memcpy(out.data() + end, &checksum, kCheckpointChecksumSize);
  return out;
}

CheckpointReader openCheckpoint(const std::uint8_t* data, std::size_t size) {
  if (size == 0) throw CheckpointError("checkpoint truncated: the file is empty");
  const bool magic_prefix =
      std::memcmp(data, kCheckpointMagic, std::min<std::size_t>(size, 8)) == 0;
  if (!magic_prefix) {
    throw CheckpointError("not a world checkpoint (wrong magic; expected \"PFCWCKPT\")");
  }
  if (size < kCheckpointHeaderSize) {
    throw CheckpointError("checkpoint truncated: " + std::to_string(size) +
                          " bytes, shorter than its " + std::to_string(kCheckpointHeaderSize) +
                          "-byte header");
  }
  const auto version = readAt<std::uint32_t>(data, 8);
  if (version != kCheckpointVersion) {
    throw CheckpointError("checkpoint format version " + std::to_string(version) +
                          "; this build reads version " + std::to_string(kCheckpointVersion));
  }
  if (readAt<std::uint32_t>(data, 12) != 0) {
    throw CheckpointError("checkpoint corrupt: reserved header field is not 0");
  }
  const auto payload = readAt<std::uint64_t>(data, 16);
  const std::size_t available = size - kCheckpointHeaderSize;
  if (payload > kMaxCheckpointSize || payload + kCheckpointChecksumSize > available) {
    throw CheckpointError("checkpoint truncated: the header announces " + std::to_string(payload) +
                          " payload bytes and a checksum, the file has " +
                          std::to_string(available) + " bytes after the header");
  }
  if (payload + kCheckpointChecksumSize < available) {
    throw CheckpointError(
        "checkpoint corrupt: " + std::to_string(available - payload - kCheckpointChecksumSize) +
        " bytes after the checksum");
  }
  const std::size_t end = kCheckpointHeaderSize + payload;
  if (fnv1a64(data, end) != readAt<std::uint64_t>(data, end)) {
    throw CheckpointError("checkpoint corrupt: checksum mismatch");
  }
  return CheckpointReader(data + kCheckpointHeaderSize, payload);
}

void writeCheckpointFile(const std::string& path, const std::vector<std::uint8_t>& bytes) {
  const std::string tmp = path + ".partial";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) {
      throw CheckpointError("cannot write checkpoint '" + tmp + "': " + std::strerror(errno));
    }
    out.write(reinterpret_cast<const char*>(bytes.data()),
              static_cast<std::streamsize>(bytes.size()));
    out.close();
    if (!out) {
      std::remove(tmp.c_str());
      throw CheckpointError("cannot write checkpoint '" + tmp + "' (disk full?)");
    }
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    std::remove(tmp.c_str());
    throw CheckpointError("cannot move checkpoint to '" + path + "': " + ec.message());
  }
}

std::vector<std::uint8_t> readCheckpointFile(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) {
    throw CheckpointError("checkpoint file '" + path + "' does not exist");
  }
  const std::uintmax_t size = std::filesystem::file_size(path, ec);
  if (ec) throw CheckpointError("checkpoint file '" + path + "': " + ec.message());
  if (size > kMaxCheckpointSize + kCheckpointHeaderSize + kCheckpointChecksumSize) {
    throw CheckpointError("checkpoint file '" + path + "' is too large (" + std::to_string(size) +
                          " bytes)");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) throw CheckpointError("cannot read checkpoint file '" + path + "'");
  std::vector<std::uint8_t> bytes(static_cast<std::size_t>(size));
  in.read(reinterpret_cast<char*>(bytes.data()), static_cast<std::streamsize>(size));
  if (in.gcount() != static_cast<std::streamsize>(size)) {
    throw CheckpointError("cannot read checkpoint file '" + path + "' (short read)");
  }
  return bytes;
}

}  // namespace passive_force_control::sim
