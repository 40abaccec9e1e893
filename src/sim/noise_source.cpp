#include "passive_force_control/sim/noise_source.h"

#include <locale>
#include <sstream>

#include "passive_force_control/sim/checkpoint_io.h"

namespace passive_force_control::sim {
namespace {

// splitmix64: decorrelates neighbouring (seed, stream) pairs before they seed the engine.
std::uint64_t mix(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

}  // namespace

NoiseSource::NoiseSource(std::uint64_t seed, std::uint64_t stream)
    : engine_(mix(mix(seed) ^ mix(stream + 0x632be59bd9b4e019ULL))) {}

double NoiseSource::gaussian(double standard_deviation) {
  if (standard_deviation <= 0.0) return 0.0;
  return standard_deviation * normal_(engine_);
}

Eigen::Vector3d NoiseSource::gaussian3(double standard_deviation) {
  // Three sequenced draws (no unspecified evaluation order).
  const double x = gaussian(standard_deviation);
  const double y = gaussian(standard_deviation);
  const double z = gaussian(standard_deviation);
  return Eigen::Vector3d(x, y, z);
}

double NoiseSource::uniform() {
  // 53 random bits: exact and portable (std::uniform_real_distribution is not specified
  // bit-for-bit across standard libraries).
  return static_cast<double>(engine_() >> 11) * 0x1.0p-53;
}

void NoiseSource::save(CheckpointWriter& w) const {
  // The standard streams write the full state (the distribution at max_digits10: exact).
  std::ostringstream out;
  out.imbue(std::locale::classic());
  out << engine_ << ' ' << normal_;
  w.section("noise");
  w.string(out.str());
}

void NoiseSource::restore(CheckpointReader& r) {
  r.section("noise");
  std::istringstream in(r.string(kMaxStateText));
  in.imbue(std::locale::classic());
  std::mt19937_64 engine;
  std::normal_distribution<double> normal;
  in >> engine >> normal;
  if (in.fail()) r.fail("random engine state does not parse");
  in >> std::ws;
  if (!in.eof()) r.fail("random engine state has trailing text");
  // Every source draws from N(0, 1) and scales: anything else is not this world's.
  if (normal.mean() != 0.0 || normal.stddev() != 1.0) r.fail("normal distribution is not N(0, 1)");
  engine_ = engine;
  normal_ = normal;
}

}  // namespace passive_force_control::sim
