#include "wheelchair_sim/random.h"

namespace wheelchair_sim {

// Tables of Marsaglia & Tsang, "The Ziggurat Method for Generating Random
// Variables" (J. Stat. Software 5(8), 2000), for 128 layers of the normal.
const Random::ZigguratTables& Random::ziggurat() {
  static const ZigguratTables tables = [] {
    ZigguratTables z{};
    const double m = 2147483648.0;  // 2^31
    const double v = 9.91256303526217e-3;
    double d = 3.442619855899, t = d;
    const double q = v / std::exp(-0.5 * d * d);
    z.k[0] = static_cast<uint32_t>((d / q) * m);
    z.k[1] = 0;
    z.w[0] = q / m;
    z.w[127] = d / m;
    z.f[0] = 1.0;
    z.f[127] = std::exp(-0.5 * d * d);
    for (int i = 126; i >= 1; --i) {
      d = std::sqrt(-2.0 * std::log(v / d + std::exp(-0.5 * d * d)));
      z.k[i + 1] = static_cast<uint32_t>((d / t) * m);
      t = d;
      z.f[i] = std::exp(-0.5 * d * d);
      z.w[i] = d / m;
    }
    return z;
  }();
  return tables;
}

double Random::normalSlow(int layer, int32_t value) {
  const double r = 3.442619855899;  // start of the tail
  const ZigguratTables& z = ziggurat();
  while (true) {
    const double x = value * z.w[layer];
    if (layer == 0) {
      // The tail beyond r (Marsaglia's method).
      double tx, ty;
      do {
        tx = -std::log(1.0 - uniform()) / r;
        ty = -std::log(1.0 - uniform());
      } while (ty + ty < tx * tx);
      return value > 0 ? r + tx : -r - tx;
    }
    // The wedge between this layer and the one below.
    if (z.f[layer] + uniform() * (z.f[layer - 1] - z.f[layer]) < std::exp(-0.5 * x * x)) return x;
    const uint64_t bits = next();
    layer = static_cast<int>(bits & 127u);
    value = static_cast<int32_t>(bits >> 32);
    if (static_cast<uint32_t>(value < 0 ? -static_cast<int64_t>(value) : value) < z.k[layer]) {
      return value * z.w[layer];
    }
  }
}

}  // namespace wheelchair_sim
