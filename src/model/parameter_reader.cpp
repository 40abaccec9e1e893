#include "passive_force_control/model/parameter_reader.h"

#include <cmath>
#include <sstream>

namespace passive_force_control {

ParameterReader::ParameterReader(YAML::Node node, std::string prefix)
    : node_(std::move(node)), prefix_(std::move(prefix)) {}

ParameterReader ParameterReader::fromFile(const std::string& path, const std::string& prefix) {
  try {
    return ParameterReader(YAML::LoadFile(path), prefix);
  } catch (const YAML::BadFile&) {
    throw ParameterError(path, "cannot open file");
  } catch (const YAML::Exception& e) {
    throw ParameterError(path, std::string("does not parse: ") + e.what());
  }
}

std::string ParameterReader::fullKey(const std::string& key) const {
  return prefix_.empty() ? key : prefix_ + "." + key;
}

bool ParameterReader::has(const std::string& key) const {
  return node_.IsMap() && node_[key].IsDefined() && !node_[key].IsNull();
}

YAML::Node ParameterReader::get(const std::string& key) const {
  if (!has(key)) throw ParameterError(fullKey(key), "missing");
  return node_[key];
}

ParameterReader ParameterReader::child(const std::string& key) const {
  const YAML::Node n = get(key);
  if (!n.IsMap()) throw ParameterError(fullKey(key), "must be a mapping");
  return ParameterReader(n, fullKey(key));
}

double ParameterReader::number(const std::string& key) const {
  const YAML::Node n = get(key);
  double value = 0.0;
  try {
    value = n.as<double>();
  } catch (const YAML::Exception&) {
    throw ParameterError(fullKey(key), "must be a number");
  }
  if (!std::isfinite(value)) throw ParameterError(fullKey(key), "must be finite");
  return value;
}

double ParameterReader::number(const std::string& key, double fallback) const {
  return has(key) ? number(key) : fallback;
}

double ParameterReader::positive(const std::string& key) const {
  const double v = number(key);
  if (!(v > 0.0)) throw ParameterError(fullKey(key), "must be > 0, got " + std::to_string(v));
  return v;
}

double ParameterReader::positive(const std::string& key, double fallback) const {
  return has(key) ? positive(key) : fallback;
}

double ParameterReader::nonNegative(const std::string& key) const {
  const double v = number(key);
  if (!(v >= 0.0)) throw ParameterError(fullKey(key), "must be >= 0, got " + std::to_string(v));
  return v;
}

double ParameterReader::nonNegative(const std::string& key, double fallback) const {
  return has(key) ? nonNegative(key) : fallback;
}

double ParameterReader::inRange(const std::string& key, double lo, double hi) const {
  const double v = number(key);
  if (v < lo || v > hi) {
    std::ostringstream s;
    s << "must be in [" << lo << ", " << hi << "], got " << v;
    throw ParameterError(fullKey(key), s.str());
  }
  return v;
}

double ParameterReader::inRange(const std::string& key, double lo, double hi,
                                double fallback) const {
  return has(key) ? inRange(key, lo, hi) : fallback;
}

int ParameterReader::integer(const std::string& key) const {
  try {
    return get(key).as<int>();
  } catch (const YAML::Exception&) {
    throw ParameterError(fullKey(key), "must be an integer");
  }
}

int ParameterReader::integer(const std::string& key, int fallback) const {
  return has(key) ? integer(key) : fallback;
}

bool ParameterReader::boolean(const std::string& key, bool fallback) const {
  if (!has(key)) return fallback;
  try {
    return get(key).as<bool>();
  } catch (const YAML::Exception&) {
    throw ParameterError(fullKey(key), "must be true or false");
  }
}

std::string ParameterReader::text(const std::string& key) const {
  try {
    return get(key).as<std::string>();
  } catch (const YAML::Exception&) {
    throw ParameterError(fullKey(key), "must be a string");
  }
}

std::string ParameterReader::text(const std::string& key, const std::string& fallback) const {
  return has(key) ? text(key) : fallback;
}

std::vector<double> ParameterReader::numbers(const std::string& key) const {
  const YAML::Node n = get(key);
  if (!n.IsSequence()) throw ParameterError(fullKey(key), "must be a list of numbers");
  std::vector<double> out;
  out.reserve(n.size());
  for (std::size_t i = 0; i < n.size(); ++i) {
    double v = 0.0;
    try {
      v = n[i].as<double>();
    } catch (const YAML::Exception&) {
      throw ParameterError(fullKey(key), "element " + std::to_string(i) + " is not a number");
    }
    if (!std::isfinite(v)) {
      throw ParameterError(fullKey(key), "element " + std::to_string(i) + " is not finite");
    }
    out.push_back(v);
  }
  return out;
}

std::vector<double> ParameterReader::numbers(const std::string& key, std::size_t size) const {
  std::vector<double> out = numbers(key);
  if (out.size() != size) {
    throw ParameterError(fullKey(key), "must have " + std::to_string(size) + " elements, got " +
                                           std::to_string(out.size()));
  }
  return out;
}

Eigen::Vector3d ParameterReader::vector3(const std::string& key) const {
  const std::vector<double> v = numbers(key, 3);
  return Eigen::Vector3d(v[0], v[1], v[2]);
}

Eigen::Vector3d ParameterReader::vector3(const std::string& key,
                                         const Eigen::Vector3d& fallback) const {
  return has(key) ? vector3(key) : fallback;
}

}  // namespace passive_force_control
