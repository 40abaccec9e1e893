#pragma once

#include <cmath>
#include <stdexcept>
#include <string>

namespace passive_force_control {

/// Thrown when a configuration value is missing or impossible. what() always names the key.
class ParameterError : public std::runtime_error {
 public:
  ParameterError(const std::string& key, const std::string& reason)
      : std::runtime_error("parameter '" + key + "': " + reason), key_(key), reason_(reason) {}
  const std::string& key() const { return key_; }
  const std::string& reason() const { return reason_; }

 private:
  std::string key_;
  std::string reason_;
};

/// The checks every configuration reader of the project makes (one wording for the operator).
/// Throws ParameterError(key, why) unless ok.
inline void require(bool ok, const std::string& key, const std::string& why) {
  if (!ok) throw ParameterError(key, why);
}
inline void requirePositive(double v, const std::string& key) {
  require(std::isfinite(v) && v > 0.0, key, "must be finite and > 0, got " + std::to_string(v));
}
inline void requireNonNegative(double v, const std::string& key) {
  require(std::isfinite(v) && v >= 0.0, key, "must be finite and >= 0, got " + std::to_string(v));
}

}  // namespace passive_force_control
