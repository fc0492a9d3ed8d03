#include "optimiser_messages.h"

#include <algorithm>
#include <cmath>

#include "wheelchair_hw/json_object.h"

namespace placement_opt {

using wheelchair_hw::JsonObject;
using visualization_msgs::Marker;

std::string stateJson(const PlacementState& state) {
  std::string out = "[";
  for (const SensorGene& g : state.sensors) {
    JsonObject o;
    o.add("s", g.s).add("yaw_deg", g.yaw_deg).add("fov_deg", g.fov_deg).add("range_m", g.range_m);
    o.add("z_m", g.z_m).add("beams_per_deg", g.beams_per_deg);
    out += (out.size() > 1 ? "," : "") + o.str();
  }
  return out + "]";
}

std::string progressJson(const OptimisationRun::Progress& p) {
  JsonObject o;
  o.add("optimiser", p.optimiser);
  o.add("optimiser_index", static_cast<uint64_t>(p.optimiser_index));
  o.add("optimiser_count", static_cast<uint64_t>(p.optimiser_count));
  o.add("used", static_cast<uint64_t>(p.used)).add("budget", static_cast<uint64_t>(p.budget));
  o.add("computed", static_cast<uint64_t>(p.computed)).add("from_store", static_cast<uint64_t>(p.from_store));
  o.add("elapsed_s", p.elapsed_s, "%.3f");
  o.add("eta_s", p.eta_s < 0.0 ? NAN : p.eta_s, "%.1f");  // NaN is written as null
  if (p.has_best) {
    o.add("best_value", p.best_value, "%.9g").addRaw("best", stateJson(p.best));
  } else {
    o.addRaw("best_value", "null").addRaw("best", "null");
  }
  return o.str();
}

namespace {
std_msgs::ColorRGBA color(float r, float g, float b, float a) {
  std_msgs::ColorRGBA c;
  c.r = r;
  c.g = g;
  c.b = b;
  c.a = a;
  return c;
}

geometry_msgs::Point point(double x, double y, double z) {
  geometry_msgs::Point p;
  p.x = x;
  p.y = y;
  p.z = z;
  return p;
}

Marker marker(const PlacementMarkerOptions& options, const std::string& ns, int id, int32_t type) {
  Marker m;
  m.header.frame_id = options.frame_id;  // stamp 0: the latest transform
  m.ns = ns;
  m.id = id;
  m.type = type;
  m.action = Marker::ADD;
  m.pose.orientation.w = 1.0;
  m.scale.x = m.scale.y = m.scale.z = 1.0;
  m.frame_locked = true;
  return m;
}

Marker closedLine(const PlacementMarkerOptions& options, const std::string& ns, const wheelchair_hw::Polygon& polygon,
                  double width, const std_msgs::ColorRGBA& c) {
  Marker m = marker(options, ns, 0, Marker::LINE_STRIP);
  m.scale.x = width;
  m.color = c;
  for (const auto& v : polygon.vertices()) m.points.push_back(point(v.x, v.y, 0.0));
  if (!m.points.empty()) m.points.push_back(m.points.front());
  return m;
}

Marker arrow(const PlacementMarkerOptions& options, int id, const wheelchair_hw::SensorMount& mount) {
  Marker m = marker(options, "sensor", id, Marker::ARROW);
  m.pose.position = point(mount.x, mount.y, mount.z);
  m.pose.orientation.z = std::sin(0.5 * mount.yaw);
  m.pose.orientation.w = std::cos(0.5 * mount.yaw);
  m.scale.x = options.arrow_length;
  m.scale.y = m.scale.z = 0.03;
  m.color = color(0.9f, 0.1f, 0.1f, 1.0f);
  return m;
}

Marker fan(const PlacementMarkerOptions& options, int id, const wheelchair_hw::SensorMount& mount) {
  Marker m = marker(options, "fov", id, Marker::TRIANGLE_LIST);
  m.color = color(1.0f, 0.6f, 0.0f, 0.3f);
  const double radius = std::min(options.fan_radius, mount.max_range);
  const double fov = std::min(std::max(mount.fov, 0.0), 2.0 * M_PI);
  const int segments = std::max(1, static_cast<int>(std::ceil(fov / (options.fan_step_deg * M_PI / 180.0) - 1e-9)));
  const geometry_msgs::Point centre = point(mount.x, mount.y, mount.z);
  auto rim = [&](int k) {
    const double a = mount.yaw - 0.5 * fov + fov * k / segments;
    return point(mount.x + radius * std::cos(a), mount.y + radius * std::sin(a), mount.z);
  };
  for (int k = 0; k < segments; ++k) {
    m.points.push_back(centre);
    m.points.push_back(rim(k));
    m.points.push_back(rim(k + 1));
  }
  return m;
}
}  // namespace

visualization_msgs::MarkerArray placementMarkers(const wheelchair_hw::WheelchairModel& model,
                                                 const std::vector<wheelchair_hw::SensorMount>& mounts,
                                                 const PlacementMarkerOptions& options) {
  visualization_msgs::MarkerArray out;
  out.markers.push_back(closedLine(options, "footprint", model.footprint, 0.02, color(0.2f, 0.2f, 0.2f, 1.0f)));
  out.markers.push_back(
      closedLine(options, "perimeter", model.perimeter.polygon(), 0.01, color(0.1f, 0.4f, 0.9f, 0.8f)));
  for (std::size_t i = 0; i < mounts.size(); ++i) {
    out.markers.push_back(arrow(options, static_cast<int>(i), mounts[i]));
    out.markers.push_back(fan(options, static_cast<int>(i), mounts[i]));
  }
  return out;
}

}  // namespace placement_opt
