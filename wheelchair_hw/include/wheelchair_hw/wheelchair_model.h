#pragma once

#include <string>

#include "wheelchair_hw/placement_perimeter.h"
#include "wheelchair_hw/polygon.h"

namespace wheelchair_hw {

// The chair's geometry and drive limits. Defaults are the Intellwheels chair
// and the dissertation's limits (mission.md).
struct WheelchairModel {
  // Navigation footprint in base_link (the real chair's).
  Polygon footprint{{{-0.5, -0.325}, {0.7, -0.325}, {0.7, 0.325}, {-0.5, 0.325}}};
  // Sensor placement perimeter: the dissertation's 3.22 m rectangle, centred
  // on the footprint's centre.
  PlacementPerimeter perimeter = PlacementPerimeter::rectangle(0.89, 0.72, 0.1, 0.0);
  double wheel_separation = 0.572;
  double wheel_diameter = 0.368;
  double height = 1.2;                 // top of chair and user (m), for 3D worlds
  double max_linear_velocity = 0.4;    // m/s
  double max_angular_velocity = 0.3;   // rad/s
  double max_linear_acceleration = 0.5;   // m/s^2
  double max_angular_acceleration = 1.0;  // rad/s^2

  // Loads a model YAML; absent keys keep their defaults.
  static WheelchairModel load(const std::string& file);
  // True when (x, y) lies on or inside the footprint or perimeter (with tolerance).
  bool onChair(double x, double y, double tolerance = 0.02) const;
};

}  // namespace wheelchair_hw
