#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <random>

namespace passive_force_control::sim {

class CheckpointWriter;
class CheckpointReader;

/// A seeded Gaussian noise stream. Every consumer (estimator of vehicle i, rotor readings of
/// vehicle i, a wind actor) owns one, seeded from the world seed and its own stream id, so the
/// streams do not depend on each other or on call order: same seed, same numbers.
class NoiseSource {
 public:
  NoiseSource(std::uint64_t seed, std::uint64_t stream);

  double gaussian(double standard_deviation);
  Eigen::Vector3d gaussian3(double standard_deviation);
  /// Uniform in [0, 1), from the same engine.
  double uniform();

  /// The engine's and the normal distribution's state (its cached second value too), via
  /// their stream operators: a restored source continues the stream bit for bit.
  void save(CheckpointWriter& w) const;
  /// Throws CheckpointError (and keeps its state) if the stored state does not parse.
  void restore(CheckpointReader& r);

 private:
  static constexpr std::size_t kMaxStateText = 16384;  // 312 numbers of <= 20 digits + spaces
  std::mt19937_64 engine_;
  std::normal_distribution<double> normal_{0.0, 1.0};
};

}  // namespace passive_force_control::sim
