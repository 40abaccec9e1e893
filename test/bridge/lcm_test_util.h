#pragma once

#include <unistd.h>

#include <atomic>
#include <chrono>
#include <functional>
#include <string>

namespace passive_force_control::bridge::test {

/// A multicast URL on a port of its own for each call, so that tests (and concurrent runs of
/// the same test binary by other build directories) do not hear each other.
inline std::string privateLcmUrl() {
  static std::atomic<int> counter{0};
  const int port = 20000 + static_cast<int>((::getpid() * 37 + counter++ * 7919) % 30000);
  return "udpm://239.255.76.67:" + std::to_string(port) + "?ttl=0";
}

/// Calls `pump` until `done` holds or `limit_s` of wall time passed; returns `done()`. This only
/// bounds how long a test waits for a delivery, it asserts nothing about timing.
inline bool pumpUntil(const std::function<void()>& pump, const std::function<bool()>& done,
                      double limit_s = 3.0) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(limit_s);
  while (!done()) {
    if (std::chrono::steady_clock::now() > deadline) {
      return false;
    }
    pump();
  }
  return true;
}

}  // namespace passive_force_control::bridge::test
