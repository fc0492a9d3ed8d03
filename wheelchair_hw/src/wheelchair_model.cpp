#include "wheelchair_hw/wheelchair_model.h"

#include "wheelchair_hw/config_reader.h"

namespace wheelchair_hw {

namespace {
Polygon readPolygon(const ConfigReader& r, const std::string& key) {
  std::vector<Point2D> v;
  for (const auto& p : r.points(key)) v.push_back({p.first, p.second});
  if (v.size() < 3) r.fail(key, "a polygon needs at least 3 points");
  Polygon poly(v);
  if (poly.signedArea() <= 0.0) r.fail(key, "polygon must run counter-clockwise and enclose an area");
  return poly;
}

double positive(const ConfigReader& r, const std::string& key, double fallback) {
  const double v = r.number(key, fallback);
  if (!(v > 0.0)) r.fail(key, "must be > 0");
  return v;
}
}  // namespace

WheelchairModel WheelchairModel::load(const std::string& file) {
  ConfigReader r(file, ConfigReader::loadFile(file));
  r.allowOnly({"footprint", "perimeter", "wheel_separation", "wheel_diameter", "height",
               "max_linear_velocity", "max_angular_velocity", "max_linear_acceleration",
               "max_angular_acceleration"});
  WheelchairModel m;
  if (r.has("footprint")) m.footprint = readPolygon(r, "footprint");
  if (r.has("perimeter")) m.perimeter = PlacementPerimeter(readPolygon(r, "perimeter"));
  m.wheel_separation = positive(r, "wheel_separation", m.wheel_separation);
  m.wheel_diameter = positive(r, "wheel_diameter", m.wheel_diameter);
  m.height = positive(r, "height", m.height);
  m.max_linear_velocity = positive(r, "max_linear_velocity", m.max_linear_velocity);
  m.max_angular_velocity = positive(r, "max_angular_velocity", m.max_angular_velocity);
  m.max_linear_acceleration = positive(r, "max_linear_acceleration", m.max_linear_acceleration);
  m.max_angular_acceleration = positive(r, "max_angular_acceleration", m.max_angular_acceleration);
  return m;
}

bool WheelchairModel::onChair(double x, double y, double tolerance) const {
  const Polygon& p = perimeter.polygon();
  return footprint.contains(x, y) || p.contains(x, y) ||
         footprint.distanceToBoundary(x, y) <= tolerance || p.distanceToBoundary(x, y) <= tolerance;
}

}  // namespace wheelchair_hw
