#include "passive_force_control/bridge/lcm_channels.h"

#include <algorithm>
#include <cctype>

namespace passive_force_control::bridge {

namespace {
constexpr const char* kCommandSuffix = "/command";
}

bool isValidVehicleName(const std::string& name) {
  return !name.empty() && std::all_of(name.begin(), name.end(), [](unsigned char c) {
    return std::isalnum(c) != 0 || c == '_';
  });
}

std::string stateChannel(const std::string& vehicle) {
  return vehicle + "/state";
}
std::string rotorSpeedsChannel(const std::string& vehicle) {
  return vehicle + "/rotor_speeds";
}
std::string commandChannel(const std::string& vehicle) {
  return vehicle + kCommandSuffix;
}

std::optional<std::string> vehicleFromCommandChannel(const std::string& channel) {
  const std::string suffix = kCommandSuffix;
  if (channel.size() <= suffix.size() ||
      channel.compare(channel.size() - suffix.size(), suffix.size(), suffix) != 0) {
    return std::nullopt;
  }
  std::string vehicle = channel.substr(0, channel.size() - suffix.size());
  if (!isValidVehicleName(vehicle)) {
    return std::nullopt;
  }
  return vehicle;
}

}  // namespace passive_force_control::bridge
