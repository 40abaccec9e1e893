#pragma once

#include <lcm/lcm-cpp.hpp>
#include <memory>
#include <stdexcept>
#include <string>

namespace passive_force_control::bridge {

/// The LCM link could not be set up (bad URL, no multicast route, ...).
class LinkError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Creates an LCM instance for `url`; throws LinkError naming the URL when it does not work.
std::unique_ptr<lcm::LCM> makeLcm(const std::string& url);

enum class PollResult { kHandled, kTimeout, kError };

/// Waits up to `timeout_s` (poll() on the LCM file descriptor) and dispatches at most one
/// message. A bounded wait lets the receiving thread notice a stop request and stale streams.
PollResult handleWithTimeout(lcm::LCM& lcm, double timeout_s);

}  // namespace passive_force_control::bridge
