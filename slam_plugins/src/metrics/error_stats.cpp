#include "slam_plugins/error_stats.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace slam_plugins {

ErrorStats ErrorStats::of(const std::vector<double>& values) {
  ErrorStats s;
  s.count = values.size();
  if (values.empty()) {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    s.mean = s.std = s.rmse = s.median = s.min = s.max = nan;
    return s;
  }
  const double n = static_cast<double>(values.size());
  s.min = values.front();
  s.max = values.front();
  for (double v : values) {
    s.sum += v;
    s.sse += v * v;
    s.min = std::min(s.min, v);
    s.max = std::max(s.max, v);
  }
  s.mean = s.sum / n;
  double var = 0.0;  // two passes: no cancellation for small spreads
  for (double v : values) var += (v - s.mean) * (v - s.mean);
  s.std = std::sqrt(var / n);
  s.rmse = std::sqrt(s.sse / n);
  std::vector<double> sorted = values;
  const std::size_t mid = sorted.size() / 2;
  std::nth_element(sorted.begin(), sorted.begin() + mid, sorted.end());
  s.median = sorted[mid];
  if (sorted.size() % 2 == 0) {
    const double below = *std::max_element(sorted.begin(), sorted.begin() + mid);
    s.median = 0.5 * (s.median + below);
  }
  return s;
}

wheelchair_hw::JsonObject ErrorStats::json() const {
  const char* f = "%.12g";
  wheelchair_hw::JsonObject j;
  j.add("count", static_cast<uint64_t>(count))
      .add("mean", mean, f)
      .add("std", std, f)
      .add("rmse", rmse, f)
      .add("median", median, f)
      .add("min", min, f)
      .add("max", max, f)
      .add("sum", sum, f)
      .add("sse", sse, f);
  return j;
}

}  // namespace slam_plugins
