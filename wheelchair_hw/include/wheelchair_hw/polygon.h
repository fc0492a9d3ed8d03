#pragma once

#include <utility>
#include <vector>

namespace wheelchair_hw {

struct Point2D {
  double x = 0.0;
  double y = 0.0;
};

// A simple polygon given by its vertices in order.
class Polygon {
 public:
  Polygon() = default;
  explicit Polygon(std::vector<Point2D> vertices) : vertices_(std::move(vertices)) {}

  const std::vector<Point2D>& vertices() const { return vertices_; }
  bool empty() const { return vertices_.empty(); }
  double perimeter() const;
  // Positive when the vertices run counter-clockwise.
  double signedArea() const;
  bool contains(double x, double y) const;
  double distanceToBoundary(double x, double y) const;
  // Largest distance of a vertex from (x, y).
  double radiusAbout(double x, double y) const;

 private:
  std::vector<Point2D> vertices_;
};

}  // namespace wheelchair_hw
