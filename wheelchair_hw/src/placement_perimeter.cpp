#include "wheelchair_hw/placement_perimeter.h"

#include <cmath>
#include <limits>
#include <stdexcept>

namespace wheelchair_hw {

PlacementPerimeter::PlacementPerimeter(Polygon polygon) : polygon_(std::move(polygon)) {
  const auto& v = polygon_.vertices();
  if (v.size() < 3) throw std::invalid_argument("placement perimeter needs at least 3 vertices");
  if (polygon_.signedArea() <= 0.0) {
    throw std::invalid_argument("placement perimeter must run counter-clockwise");
  }
  cumulative_.push_back(0.0);
  for (std::size_t i = 0; i < v.size(); ++i) {
    const Point2D& a = v[i];
    const Point2D& b = v[(i + 1) % v.size()];
    cumulative_.push_back(cumulative_.back() + std::hypot(b.x - a.x, b.y - a.y));
  }
  length_ = cumulative_.back();
}

PlacementPerimeter PlacementPerimeter::rectangle(double length_x, double width_y, double cx,
                                                 double cy) {
  const double f = cx + 0.5 * length_x, b = cx - 0.5 * length_x;
  const double r = cy - 0.5 * width_y, l = cy + 0.5 * width_y;
  return PlacementPerimeter(Polygon({{f, r}, {f, l}, {b, l}, {b, r}}));
}

PerimeterPoint PlacementPerimeter::at(double s) const {
  s = std::fmod(s, length_);
  if (s < 0.0) s += length_;
  const auto& v = polygon_.vertices();
  // A corner belongs to the edge ending there: search with s in ]start, end].
  int edge = 0;
  while (edge + 1 < edgeCount() && s > cumulative_[edge + 1] + 1e-12) ++edge;
  const Point2D& a = v[edge];
  const Point2D& b = v[(edge + 1) % v.size()];
  const double len = cumulative_[edge + 1] - cumulative_[edge];
  const double t = len > 0.0 ? (s - cumulative_[edge]) / len : 0.0;
  PerimeterPoint p;
  p.x = a.x + t * (b.x - a.x);
  p.y = a.y + t * (b.y - a.y);
  p.edge = edge;
  // Counter-clockwise walk: the outward normal points to the right of travel.
  p.normal_yaw = std::atan2(b.y - a.y, b.x - a.x) - 0.5 * M_PI;
  return p;
}

void PlacementPerimeter::yawLimits(double s, double& min_yaw, double& max_yaw) const {
  const PerimeterPoint p = at(s);
  min_yaw = p.normal_yaw - 0.5 * M_PI;
  max_yaw = p.normal_yaw + 0.5 * M_PI;
}

double PlacementPerimeter::project(double x, double y) const {
  const auto& v = polygon_.vertices();
  double best_d = std::numeric_limits<double>::infinity(), best_s = 0.0;
  for (int i = 0; i < edgeCount(); ++i) {
    const Point2D& a = v[i];
    const Point2D& b = v[(i + 1) % v.size()];
    const double dx = b.x - a.x, dy = b.y - a.y;
    const double len2 = dx * dx + dy * dy;
    double t = len2 > 0.0 ? ((x - a.x) * dx + (y - a.y) * dy) / len2 : 0.0;
    t = std::fmin(1.0, std::fmax(0.0, t));
    const double d = std::hypot(x - (a.x + t * dx), y - (a.y + t * dy));
    if (d < best_d) {
      best_d = d;
      best_s = cumulative_[i] + t * (cumulative_[i + 1] - cumulative_[i]);
    }
  }
  return best_s >= length_ ? best_s - length_ : best_s;
}

}  // namespace wheelchair_hw
