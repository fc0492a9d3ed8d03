#pragma once

#include <cmath>
#include <cstdint>

namespace slam_plugins {

// A small, fast pseudo-random stream (xoshiro256**, Blackman and Vigna 2018)
// whose state comes from SplitMix64 over a list of keys, so that a particle
// filter can derive an independent stream for every (seed, update, particle)
// without storing any: the numbers a particle draws then depend on nothing
// but those keys, not on which thread runs it or on what other particles drew.
// Normal deviates by the Box-Muller transform, implemented here so that the
// sequence is the same with every standard library.
class RandomStream {
 public:
  explicit RandomStream(uint64_t seed) { reseed(seed, 0, 0); }
  RandomStream(uint64_t a, uint64_t b, uint64_t c) { reseed(a, b, c); }

  void reseed(uint64_t a, uint64_t b, uint64_t c) {
    uint64_t x = splitMix(a ^ 0x243f6a8885a308d3ull);
    x = splitMix(x ^ b);
    x = splitMix(x ^ c);
    for (uint64_t& s : state_) {
      x += 0x9e3779b97f4a7c15ull;
      s = splitMix(x);
    }
    has_spare_ = false;
  }

  uint64_t next() {
    const uint64_t result = rotl(state_[1] * 5, 7) * 9;
    const uint64_t t = state_[1] << 17;
    state_[2] ^= state_[0];
    state_[3] ^= state_[1];
    state_[1] ^= state_[2];
    state_[0] ^= state_[3];
    state_[2] ^= t;
    state_[3] = rotl(state_[3], 45);
    return result;
  }

  // Uniform in [0, 1), 53 random bits.
  double uniform() { return static_cast<double>(next() >> 11) * (1.0 / 9007199254740992.0); }

  // Standard normal deviate.
  double normal() {
    if (has_spare_) {
      has_spare_ = false;
      return spare_;
    }
    const double u = 1.0 - uniform();  // (0, 1]: log(u) is finite
    const double v = uniform();
    const double r = std::sqrt(-2.0 * std::log(u));
    const double a = 2.0 * M_PI * v;
    spare_ = r * std::sin(a);
    has_spare_ = true;
    return r * std::cos(a);
  }

  double normal(double sigma) { return sigma * normal(); }

 private:
  static uint64_t rotl(uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }
  static uint64_t splitMix(uint64_t x) {
    x += 0x9e3779b97f4a7c15ull;
    x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ull;
    x = (x ^ (x >> 27)) * 0x94d049bb133111ebull;
    return x ^ (x >> 31);
  }

  uint64_t state_[4];
  double spare_ = 0.0;
  bool has_spare_ = false;
};

}  // namespace slam_plugins
