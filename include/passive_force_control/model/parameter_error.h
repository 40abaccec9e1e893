#pragma once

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

}  // namespace passive_force_control
