#include "passive_force_control/sim/checkpoint_io.h"

#include <cmath>

namespace passive_force_control::sim {

void CheckpointReader::section(const std::string& tag) {
  const std::size_t at = offset_;
  std::string found;
  try {
    found = string(64);
  } catch (const CheckpointError&) {
    offset_ = at;
    fail("expected section '" + tag + "'");
  }
  if (found != tag) {
    offset_ = at;
    fail("expected section '" + tag + "', found another");
  }
  section_ = tag;
}

bool CheckpointReader::boolean() {
  const auto b = pod<std::uint8_t>();
  if (b > 1) fail("boolean byte " + std::to_string(b) + " is neither 0 nor 1");
  return b == 1;
}

double CheckpointReader::finite() {
  const auto v = pod<double>();
  if (!std::isfinite(v)) fail("non-finite number");
  return v;
}

void CheckpointReader::quaternion(Eigen::Quaterniond& q) {
  Eigen::Vector4d c;
  matrix(c);
  if (!c.allFinite() || std::abs(c.norm() - 1.0) > 1e-9) fail("quaternion not of unit norm");
  q.coeffs() = c;
}

void CheckpointReader::doubles(double* values, std::size_t count) {
  const auto stored = pod<std::uint64_t>();
  if (stored != count) {
    fail(std::to_string(stored) + " numbers where this world has " + std::to_string(count));
  }
  take(values, count * sizeof(double));
}

std::string CheckpointReader::string(std::size_t max_size) {
  const auto n = pod<std::uint32_t>();
  if (n > max_size)
    fail("string of " + std::to_string(n) + " bytes (at most " + std::to_string(max_size) + ")");
  std::string s(n, '\0');
  take(s.data(), n);
  return s;
}

void CheckpointReader::expectEnd() {
  if (remaining() != 0) fail(std::to_string(remaining()) + " bytes left after the last section");
}

void CheckpointReader::fail(const std::string& what) const {
  throw CheckpointError("checkpoint corrupt in section '" + section_ + "' at byte " +
                        std::to_string(offset_) + ": " + what);
}

void CheckpointReader::take(void* out, std::size_t n) {
  if (n > remaining()) {
    throw CheckpointError("checkpoint truncated in section '" + section_ +
                          "': " + std::to_string(n) + " bytes needed at byte " +
                          std::to_string(offset_) + ", " + std::to_string(remaining()) + " left");
  }
  if (n > 0) std::memcpy(out, data_ + offset_, n);
  offset_ += n;
}

void saveState(CheckpointWriter& w, const model::RigidBodyState& s) {
  w.matrix(s.position);
  w.matrix(s.velocity);
  w.quaternion(s.orientation);
  w.matrix(s.angular_velocity);
}

void restoreState(CheckpointReader& r, model::RigidBodyState& s) {
  r.matrix(s.position);
  r.matrix(s.velocity);
  r.quaternion(s.orientation);
  r.matrix(s.angular_velocity);
  if (!s.position.allFinite() || !s.velocity.allFinite() || !s.angular_velocity.allFinite()) {
    r.fail("non-finite rigid-body state");
  }
}

}  // namespace passive_force_control::sim
