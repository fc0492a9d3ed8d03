#pragma once

#include <cstddef>
#include <vector>

#include "wheelchair_hw/json_object.h"

namespace slam_plugins {

// Summary statistics of a list of non-negative errors, with the same
// definitions as evo's `get_all_statistics()`: std is the population standard
// deviation (numpy's np.std, ddof = 0), median the mean of the two middle
// values for an even count, rmse = sqrt(mean of squares), sse = sum of squares.
// With no values every statistic is NaN except count = 0, sum = sse = 0.
struct ErrorStats {
  std::size_t count = 0;
  double mean = 0.0;
  double std = 0.0;
  double rmse = 0.0;
  double median = 0.0;
  double min = 0.0;
  double max = 0.0;
  double sum = 0.0;
  double sse = 0.0;

  static ErrorStats of(const std::vector<double>& values);

  // {"count", "mean", "std", "rmse", "median", "min", "max", "sum", "sse"};
  // numbers with 12 significant digits (NaN → null).
  wheelchair_hw::JsonObject json() const;
};

}  // namespace slam_plugins
