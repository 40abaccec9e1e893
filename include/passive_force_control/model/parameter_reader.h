#pragma once

#include <yaml-cpp/yaml.h>

#include <Eigen/Core>
#include <string>
#include <vector>

#include "passive_force_control/model/parameter_error.h"

namespace passive_force_control {

/// Reads validated values from a YAML mapping; every failure is a ParameterError naming the
/// full key (prefix + name). One place for this logic so that every config loader of the
/// project (vehicle, estimator, controllers, world) validates the same way.
class ParameterReader {
 public:
  ParameterReader(YAML::Node node, std::string prefix = "");

  /// Loads a file; a missing or unparsable file is a ParameterError naming the file.
  static ParameterReader fromFile(const std::string& path, const std::string& prefix = "");

  bool has(const std::string& key) const;
  ParameterReader child(const std::string& key) const;

  double number(const std::string& key) const;
  double number(const std::string& key, double fallback) const;
  double positive(const std::string& key) const;
  double positive(const std::string& key, double fallback) const;
  double nonNegative(const std::string& key) const;
  double nonNegative(const std::string& key, double fallback) const;
  double inRange(const std::string& key, double lo, double hi) const;
  double inRange(const std::string& key, double lo, double hi, double fallback) const;
  int integer(const std::string& key) const;
  int integer(const std::string& key, int fallback) const;
  bool boolean(const std::string& key, bool fallback) const;
  std::string text(const std::string& key) const;
  std::string text(const std::string& key, const std::string& fallback) const;
  std::vector<double> numbers(const std::string& key) const;
  /// A list of exactly `size` finite numbers.
  std::vector<double> numbers(const std::string& key, std::size_t size) const;
  Eigen::Vector3d vector3(const std::string& key) const;
  Eigen::Vector3d vector3(const std::string& key, const Eigen::Vector3d& fallback) const;

  std::string fullKey(const std::string& key) const;
  const YAML::Node& node() const { return node_; }

 private:
  YAML::Node get(const std::string& key) const;
  YAML::Node node_;
  std::string prefix_;
};

}  // namespace passive_force_control
