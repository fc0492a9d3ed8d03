#pragma once

#include <cmath>
#include <string>

namespace slam_plugins {

// A robust loss rho(r) on a residual r (m) with scale k, for iteratively
// re-weighted least squares: cost(r) = rho(r), weight(r) = rho'(r) / (2 r),
// so that the squared loss has cost r^2 and weight 1.
//   squared: r^2
//   huber:   r^2 inside k, 2 k |r| - k^2 outside (outliers grow linearly)
//   cauchy:  k^2 log(1 + r^2 / k^2)   (outliers grow logarithmically)
//   tukey:   k^2 / 3 (1 - (1 - r^2/k^2)^3) inside k, k^2 / 3 outside (outliers ignored)
struct RobustLoss {
  enum class Kind { kSquared, kHuber, kCauchy, kTukey };
  Kind kind = Kind::kCauchy;
  double scale = 0.05;

  double cost(double r) const {
    const double r2 = r * r, k2 = scale * scale;
    switch (kind) {
      case Kind::kSquared:
        return r2;
      case Kind::kHuber:
        return std::fabs(r) <= scale ? r2 : 2.0 * scale * std::fabs(r) - k2;
      case Kind::kCauchy:
        return k2 * std::log1p(r2 / k2);
      case Kind::kTukey: {
        if (r2 >= k2) return k2 / 3.0;
        const double a = 1.0 - r2 / k2;
        return k2 / 3.0 * (1.0 - a * a * a);
      }
    }
    return r2;
  }

  double weight(double r) const {
    const double r2 = r * r, k2 = scale * scale;
    switch (kind) {
      case Kind::kSquared:
        return 1.0;
      case Kind::kHuber:
        return std::fabs(r) <= scale ? 1.0 : scale / std::fabs(r);
      case Kind::kCauchy:
        return 1.0 / (1.0 + r2 / k2);
      case Kind::kTukey: {
        if (r2 >= k2) return 0.0;
        const double a = 1.0 - r2 / k2;
        return a * a;
      }
    }
    return 1.0;
  }

  // "squared", "huber", "cauchy", "tukey"; false on anything else.
  static bool parse(const std::string& name, Kind& kind) {
    if (name == "squared") kind = Kind::kSquared;
    else if (name == "huber") kind = Kind::kHuber;
    else if (name == "cauchy") kind = Kind::kCauchy;
    else if (name == "tukey") kind = Kind::kTukey;
    else return false;
    return true;
  }
};

}  // namespace slam_plugins
