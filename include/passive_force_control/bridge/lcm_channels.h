#pragma once

#include <optional>
#include <string>

namespace passive_force_control::bridge {

/// LCM channel names of the hardware link (docs/INTERFACES.md). One place so that the world,
/// the bridge and the tests cannot disagree on a spelling.
constexpr const char* kDefaultLcmUrl = "udpm://239.255.76.67:7667?ttl=0";
constexpr const char* kGroundTruthChannel = "ground_truth";
constexpr const char* kWorldStatusChannel = "world_status";
/// LCM regular expression (implicitly ^...$) matching every vehicle's command channel.
constexpr const char* kAnyCommandChannel = "[^/]+/command";

/// A vehicle name is a non-empty word of [A-Za-z0-9_] (it becomes a channel prefix, a ROS
/// namespace and a tf frame prefix).
bool isValidVehicleName(const std::string& name);

std::string stateChannel(const std::string& vehicle);
std::string rotorSpeedsChannel(const std::string& vehicle);
std::string commandChannel(const std::string& vehicle);

/// "<mav>/command" -> "<mav>"; nullopt for anything else.
std::optional<std::string> vehicleFromCommandChannel(const std::string& channel);

}  // namespace passive_force_control::bridge
