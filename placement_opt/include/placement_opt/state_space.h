#pragma once

#include <cstdint>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "placement_opt/placement_state.h"
#include "wheelchair_hw/sensor_mount.h"
#include "wheelchair_hw/wheelchair_model.h"

namespace placement_opt {

// Where the optimiser may look (Tables 4.1 and 4.2 by default): per sensor a
// perimeter coordinate on a grid of `s_step`, an orientation within the
// side's limits (the edge's outward normal ± 90°) on a grid of `yaw_step`,
// a FOV and a max range on their grids, and optionally height and angular
// resolution. A variable that is not free keeps its fixed value. Forbidden
// zones are perimeter intervals no sensor may sit in (e.g. the user's legs).
class StateSpace {
 public:
  struct Variable {
    bool free = true;
    double min = 0.0, max = 0.0, step = 1.0;
    double fixed = 0.0;  // the value when not free
  };
  struct Options {
    int sensors = 1;  // 1..4
    double s_step = 0.1;
    bool free_s = true;
    double fixed_s = 0.36;
    bool free_yaw = true;
    double yaw_step = 10.0;
    double fixed_yaw = 0.0;
    Variable fov{true, 40.0, 180.0, 10.0, 180.0};
    Variable range{false, 4.0, 20.0, 2.0, 20.0};
    Variable z{false, 0.15, 1.0, 0.05, 0.24};
    Variable beams_per_deg{false, 0.5, 4.0, 0.5, 2.0};
    // Perimeter intervals [from, to] (m) where no sensor may be mounted.
    std::vector<std::pair<double, double>> forbidden;
  };

  // Throws std::invalid_argument (naming the option) on bad options, e.g.
  // inverted ranges, zero sensors or forbidden zones covering the perimeter.
  StateSpace(const Options& options, const wheelchair_hw::WheelchairModel& model);

  const Options& options() const { return options_; }
  const wheelchair_hw::WheelchairModel& model() const { return model_; }

  // A uniformly random valid state (on the grids).
  PlacementState random(std::mt19937_64& rng) const;
  // Every valid state one step away in one variable of one sensor (Table 4.2:
  // 8 per sensor with perimeter, orientation, FOV and range free), canonical
  // and without duplicates; the perimeter coordinate wraps round the chair.
  std::vector<PlacementState> neighbours(const PlacementState& state) const;
  // Empty when valid, else why not.
  std::string check(const PlacementState& state) const;
  // Moves every value onto its grid and into its limits (orientation into its
  // side's limits), then canonicalizes.
  PlacementState snap(PlacementState state) const;
  // The side's orientation limits (degrees in base_link) at perimeter coordinate s.
  void yawLimits(double s, double& lo, double& hi) const;
  bool forbidden(double s) const;

  // The LiDAR mounts a state describes, named laser0, laser1, ... in order.
  std::vector<wheelchair_hw::SensorMount> mounts(const PlacementState& state,
                                                 const wheelchair_hw::SensorMount& base) const;
  // Number of grid values of s (for random sampling and tests).
  int perimeterSlots() const { return static_cast<int>(s_values_.size()); }

 private:
  double snapYaw(double s, double yaw) const;
  Options options_;
  wheelchair_hw::WheelchairModel model_;
  std::vector<double> s_values_;  // allowed perimeter coordinates
};

}  // namespace placement_opt
