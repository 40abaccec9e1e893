#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include "passive_force_control/model/rigid_body_state.h"

namespace passive_force_control::sim {

// The checkpoint format stores numbers as this machine holds them; it is little-endian only.
static_assert(__BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__, "world checkpoints are little-endian");

/// A checkpoint that cannot be read or restored: missing file, truncated, wrong magic or
/// version, another scene, corrupt contents. The message names the problem.
class CheckpointError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Appends the state of the world's parts to a byte buffer: numbers as their bytes, Eigen
/// fixed-size types element by element, strings length-prefixed, and named section tags that
/// the reader checks, so that a misaligned read stops at the next tag with its name.
class CheckpointWriter {
 public:
  void section(const std::string& tag) { string(tag); }

  template <typename T>
  void pod(const T& value) {
    static_assert(std::is_arithmetic_v<T> && !std::is_same_v<T, bool>,
                  "numbers only (booleans: boolean())");
    bytes(&value, sizeof(T));
  }
  void boolean(bool value) { pod<std::uint8_t>(value ? 1 : 0); }
  template <typename E>
  void enumeration(E value) {
    pod<std::int32_t>(static_cast<std::int32_t>(value));
  }

  template <typename Scalar, int Rows, int Cols, int Options>
  void matrix(const Eigen::Matrix<Scalar, Rows, Cols, Options>& m) {
    static_assert(Rows != Eigen::Dynamic && Cols != Eigen::Dynamic, "fixed-size types only");
    for (int j = 0; j < Cols; ++j) {
      for (int i = 0; i < Rows; ++i) pod(m(i, j));
    }
  }
  void quaternion(const Eigen::Quaterniond& q) { matrix(q.coeffs()); }

  void doubles(const double* values, std::size_t count) {
    pod<std::uint64_t>(count);
    bytes(values, count * sizeof(double));
  }
  void string(const std::string& s) {
    pod<std::uint32_t>(static_cast<std::uint32_t>(s.size()));
    bytes(s.data(), s.size());
  }

  const std::vector<std::uint8_t>& data() const { return data_; }

 private:
  void bytes(const void* p, std::size_t n) {
    const auto* b = static_cast<const std::uint8_t*>(p);
    data_.insert(data_.end(), b, b + n);
  }
  std::vector<std::uint8_t> data_;
};

/// Reads what CheckpointWriter wrote, bounds-checked: it never reads past the end of its
/// span, and every problem (truncation, a wrong tag, an out-of-range value) throws a
/// CheckpointError naming the section and the byte offset.
class CheckpointReader {
 public:
  CheckpointReader(const std::uint8_t* data, std::size_t size) : data_(data), size_(size) {}

  /// Reads a tag and refuses anything but `tag`.
  void section(const std::string& tag);

  template <typename T>
  T pod() {
    static_assert(std::is_arithmetic_v<T> && !std::is_same_v<T, bool>,
                  "numbers only (booleans: boolean())");
    T value;
    take(&value, sizeof(T));
    return value;
  }
  template <typename T>
  void pod(T& out) {
    out = pod<T>();
  }
  /// A byte that must be 0 or 1.
  bool boolean();
  /// A std::int32_t in [0, count): the enumerators 0..count-1 of E.
  template <typename E>
  E enumeration(int count) {
    const auto v = pod<std::int32_t>();
    if (v < 0 || v >= count) fail("enumeration value " + std::to_string(v) + " out of range");
    return static_cast<E>(v);
  }
  /// A double that must be finite.
  double finite();

  template <typename Scalar, int Rows, int Cols, int Options>
  void matrix(Eigen::Matrix<Scalar, Rows, Cols, Options>& m) {
    static_assert(Rows != Eigen::Dynamic && Cols != Eigen::Dynamic, "fixed-size types only");
    for (int j = 0; j < Cols; ++j) {
      for (int i = 0; i < Rows; ++i) pod(m(i, j));
    }
  }
  /// A quaternion that must be finite and of unit norm (to 1e-9).
  void quaternion(Eigen::Quaterniond& q);

  /// Exactly `count` doubles (the count is stored too and must match).
  void doubles(double* values, std::size_t count);
  /// A string of at most `max_size` bytes.
  std::string string(std::size_t max_size);

  std::size_t offset() const { return offset_; }
  std::size_t remaining() const { return size_ - offset_; }
  /// Refuses trailing bytes.
  void expectEnd();
  /// Throws a CheckpointError about the current position.
  [[noreturn]] void fail(const std::string& what) const;

 private:
  void take(void* out, std::size_t n);

  const std::uint8_t* data_;
  std::size_t size_;
  std::size_t offset_ = 0;
  std::string section_ = "(start)";
};

/// A rigid-body state: position, velocity, orientation, body rate (restore: finite, unit
/// quaternion).
void saveState(CheckpointWriter& w, const model::RigidBodyState& s);
void restoreState(CheckpointReader& r, model::RigidBodyState& s);

}  // namespace passive_force_control::sim
