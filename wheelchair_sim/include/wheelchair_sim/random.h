#pragma once

#include <cmath>
#include <cstdint>

namespace wheelchair_sim {

// A small, fast random generator (xoshiro256++ seeded by splitmix64) with its
// own normal sampler (Marsaglia-Tsang ziggurat, 128 layers), so that the same
// seed gives the same stream whatever the standard library.
class Random {
 public:
  explicit Random(uint64_t seed = 1, uint64_t stream = 0) { reseed(seed, stream); }

  // Independent streams of one seed: e.g. stream 0 for odometry, i + 1 for sensor i.
  void reseed(uint64_t seed, uint64_t stream = 0) {
    uint64_t x = seed ^ (0x9E3779B97F4A7C15ull * (stream + 1));
    for (uint64_t& word : s_) word = splitmix64(x);
  }

  uint64_t next() {
    const uint64_t result = rotl(s_[0] + s_[3], 23) + s_[0];
    const uint64_t t = s_[1] << 17;
    s_[2] ^= s_[0];
    s_[3] ^= s_[1];
    s_[1] ^= s_[2];
    s_[0] ^= s_[3];
    s_[2] ^= t;
    s_[3] = rotl(s_[3], 45);
    return result;
  }

  // Uniform in [0, 1).
  double uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }

  // Standard normal. Layer from the low 7 bits, value from the high 32, so
  // the two are independent; about 99% of draws take the first branch.
  double normal() {
    const uint64_t bits = next();
    const int layer = static_cast<int>(bits & 127u);
    const int32_t value = static_cast<int32_t>(bits >> 32);
    const ZigguratTables& z = ziggurat();
    if (static_cast<uint32_t>(value < 0 ? -static_cast<int64_t>(value) : value) < z.k[layer]) {
      return value * z.w[layer];
    }
    return normalSlow(layer, value);
  }
  double normal(double mean, double stddev) { return mean + stddev * normal(); }

 private:
  struct ZigguratTables {
    uint32_t k[128];
    double w[128];
    double f[128];
  };
  static const ZigguratTables& ziggurat();
  double normalSlow(int layer, int32_t value);
  static uint64_t rotl(uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }
  static uint64_t splitmix64(uint64_t& x) {
    uint64_t z = (x += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  uint64_t s_[4];
};

}  // namespace wheelchair_sim
