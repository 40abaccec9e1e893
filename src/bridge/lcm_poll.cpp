#include "passive_force_control/bridge/lcm_poll.h"

#include <poll.h>

#include <algorithm>
#include <cerrno>
#include <cmath>

namespace passive_force_control::bridge {

std::unique_ptr<lcm::LCM> makeLcm(const std::string& url) {
  auto lcm = std::make_unique<lcm::LCM>(url);
  if (!lcm->good()) {
    throw LinkError("cannot open LCM at '" + url +
                    "' (multicast needs a route, e.g. ip route add 224.0.0.0/4 dev lo)");
  }
  return lcm;
}

PollResult handleWithTimeout(lcm::LCM& lcm, double timeout_s) {
  const int fd = lcm.getFileno();
  if (fd < 0) {
    return PollResult::kError;
  }
  pollfd pfd{};
  pfd.fd = fd;
  pfd.events = POLLIN;
  const double ms = std::isfinite(timeout_s) ? std::clamp(timeout_s * 1e3, 0.0, 60e3) : 0.0;
  const int ready = ::poll(&pfd, 1, static_cast<int>(std::ceil(ms)));
  if (ready < 0) {
    return errno == EINTR ? PollResult::kTimeout : PollResult::kError;
  }
  if (ready == 0) {
    return PollResult::kTimeout;
  }
  if ((pfd.revents & POLLIN) == 0) {
    return PollResult::kError;
  }
  return lcm.handle() == 0 ? PollResult::kHandled : PollResult::kError;
}

}  // namespace passive_force_control::bridge
