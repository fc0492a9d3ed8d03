#pragma once

#include <cmath>

#include "wheelchair_hw/polygon.h"

namespace wheelchair_hw {

// A point on the placement perimeter and the edge it lies on.
struct PerimeterPoint {
  double x = 0.0;
  double y = 0.0;
  int edge = 0;
  double normal_yaw = 0.0;  // outward normal of the edge (rad, base_link)
};

// The closed line on which sensors may be mounted, walked counter-clockwise
// from its first vertex. The dissertation's default is a 0.89 x 0.72 m
// rectangle starting at the front-right corner: front 0.72, left 0.89,
// back 0.72, right 0.89 (3.22 m). A corner belongs to the edge that ends
// there, so s = 0.72 is still "front" (Table 4.1).
class PlacementPerimeter {
 public:
  explicit PlacementPerimeter(Polygon polygon);
  // The dissertation's rectangle centred on (centre_x, centre_y).
  static PlacementPerimeter rectangle(double length_x, double width_y, double centre_x,
                                      double centre_y);

  double length() const { return length_; }
  int edgeCount() const { return static_cast<int>(cumulative_.size()) - 1; }
  // Start and end of edge i along the walk.
  double edgeStart(int i) const { return cumulative_[i]; }
  double edgeEnd(int i) const { return cumulative_[i + 1]; }
  // s is wrapped into [0, length).
  PerimeterPoint at(double s) const;
  // Orientation limits of Table 4.1: the outward normal ± 90°.
  void yawLimits(double s, double& min_yaw, double& max_yaw) const;
  // Closest perimeter coordinate to (x, y).
  double project(double x, double y) const;
  const Polygon& polygon() const { return polygon_; }

 private:
  Polygon polygon_;
  std::vector<double> cumulative_;
  double length_ = 0.0;
};

}  // namespace wheelchair_hw
