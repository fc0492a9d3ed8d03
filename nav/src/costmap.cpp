#include "wheelchair_nav/costmap.h"

#include <algorithm>
#include <climits>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>

#include "grid_traversal.h"

namespace wheelchair_nav {

using wheelchair_hw::OccupancyGrid;
using wheelchair_hw::Point2D;
using wheelchair_hw::Pose2D;

namespace {

// "No lethal cell in this column/row": far beyond any capped distance.
constexpr int64_t kFarSq = int64_t{1} << 40;
// Largest distance field radius, in cells (keeps the cost table small).
constexpr int kMaxCapCells = 2000;
// Half a cell's diagonal, and a whole one, rounded up (cells).
constexpr double kHalfDiagonal = 0.70711;
constexpr double kDiagonal = 1.41422;

[[noreturn]] void fail(const std::string& what) { throw std::invalid_argument("Costmap: " + what); }

std::string str(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

void checkMap(const OccupancyGrid& map) {
  if (map.width() <= 0 || map.height() <= 0 || map.cells().empty()) fail("the map is empty");
  if (!(map.resolution() > 0.0) || !std::isfinite(map.resolution())) {
    fail("map resolution must be positive (got " + str(map.resolution()) + ")");
  }
  if (!std::isfinite(map.originX()) || !std::isfinite(map.originY())) fail("map origin is not finite");
  const std::size_t n = static_cast<std::size_t>(map.width()) * static_cast<std::size_t>(map.height());
  if (n > static_cast<std::size_t>(INT32_MAX)) fail("map is too large");
  if (map.cells().size() != n) {
    fail("map holds " + std::to_string(map.cells().size()) + " cells, not " + std::to_string(map.width()) +
         " x " + std::to_string(map.height()));
  }
}

bool finite(const Point2D& p) { return std::isfinite(p.x) && std::isfinite(p.y); }
bool finite(const Pose2D& p) { return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.theta); }

// Lower envelope of parabolas (Felzenszwalb & Huttenlocher):
// d[q] = min_p (q - p)^2 + f[p]. v and z are scratch of n and n + 1.
void envelope(const int64_t* f, int n, int64_t* d, int* v, double* z) {
  const double inf = std::numeric_limits<double>::infinity();
  int k = 0;
  v[0] = 0;
  z[0] = -inf;
  z[1] = inf;
  for (int q = 1; q < n; ++q) {
    double s;
    while (true) {
      const int p = v[k];
      s = static_cast<double>((f[q] + int64_t{q} * q) - (f[p] + int64_t{p} * p)) / (2.0 * (q - p));
      if (s > z[k]) break;
      --k;
    }
    ++k;
    v[k] = q;
    z[k] = s;
    z[k + 1] = inf;
  }
  k = 0;
  for (int q = 0; q < n; ++q) {
    while (z[k + 1] < q) ++k;
    const int64_t dq = q - v[k];
    d[q] = dq * dq + f[v[k]];
  }
}

}  // namespace

void Costmap::Box::add(int cx, int cy) {
  if (empty()) {
    x0 = x1 = cx;
    y0 = y1 = cy;
    return;
  }
  x0 = std::min(x0, cx);
  x1 = std::max(x1, cx);
  y0 = std::min(y0, cy);
  y1 = std::max(y1, cy);
}

void Costmap::Box::add(const Box& other) {
  if (other.empty()) return;
  add(other.x0, other.y0);
  add(other.x1, other.y1);
}

Costmap::Costmap(const OccupancyGrid& map, Options options) : options_(std::move(options)) {
  checkOptions();
  std::vector<Point2D> narrowed = options_.footprint.vertices();
  for (Point2D& p : narrowed) p.y = std::copysign(std::max(0.0, std::fabs(p.y) - options_.side_slack_m), p.y);
  footprint_ = wheelchair_hw::Polygon(narrowed);
  if (std::abs(footprint_.signedArea()) < 1e-12 || footprint_.distanceToBoundary(0.0, 0.0) < 1e-9) {
    fail("option side_slack_m (" + str(options_.side_slack_m) + ") leaves the footprint no width");
  }
  inscribed_radius_ = footprint_.distanceToBoundary(0.0, 0.0);
  circumscribed_radius_ = footprint_.radiusAbout(0.0, 0.0);
  checkMap(map);
  rebuild(map);
}

void Costmap::checkOptions() const {
  const Options& o = options_;
  if (o.occupied_threshold < 1 || o.occupied_threshold > 100) {
    fail("option occupied_threshold must be in 1..100 (got " + std::to_string(o.occupied_threshold) + ")");
  }
  if (o.unknown_cost < 0 || o.unknown_cost > kMaxInflated) {
    fail("option unknown_cost must be in 0..252 (got " + std::to_string(o.unknown_cost) + ")");
  }
  const auto& vertices = o.footprint.vertices();
  if (vertices.size() < 3) fail("option footprint needs at least 3 vertices");
  for (const Point2D& p : vertices) {
    if (!finite(p)) fail("option footprint has a non-finite vertex");
  }
  if (std::abs(o.footprint.signedArea()) < 1e-12) fail("option footprint encloses no area");
  if (!o.footprint.contains(0.0, 0.0) && o.footprint.distanceToBoundary(0.0, 0.0) > 1e-9) {
    fail("option footprint must contain base_link's origin (0, 0)");
  }
  if (!(o.side_slack_m >= 0.0) || !std::isfinite(o.side_slack_m)) {
    fail("option side_slack_m must be finite and >= 0 (got " + str(o.side_slack_m) + ")");
  }
  if (!(o.inflation_radius >= 0.0) || !std::isfinite(o.inflation_radius)) {
    fail("option inflation_radius must be finite and >= 0 (got " + str(o.inflation_radius) + ")");
  }
  if (!(o.cost_scaling_factor >= 0.0) || !std::isfinite(o.cost_scaling_factor)) {
    fail("option cost_scaling_factor must be finite and >= 0 (got " + str(o.cost_scaling_factor) + ")");
  }
  if (!(o.obstacle_range >= 0.0)) fail("option obstacle_range must be >= 0 (got " + str(o.obstacle_range) + ")");
  if (!(o.raytrace_range >= 0.0)) fail("option raytrace_range must be >= 0 (got " + str(o.raytrace_range) + ")");
}

void Costmap::rebuild(const OccupancyGrid& map) {
  width_ = map.width();
  height_ = map.height();
  resolution_ = map.resolution();
  origin_x_ = map.originX();
  origin_y_ = map.originY();

  inscribed_cells_ = inscribed_radius_ / resolution_;
  circumscribed_cells_ = circumscribed_radius_ / resolution_;
  footprint_cells_.clear();
  for (const Point2D& p : footprint_.vertices()) {
    footprint_cells_.push_back({p.x / resolution_, p.y / resolution_});
  }
  whole_cells_.clear();
  for (const Point2D& p : options_.footprint.vertices()) whole_cells_.push_back({p.x / resolution_, p.y / resolution_});
  whole_inscribed_cells_ = options_.footprint.distanceToBoundary(0.0, 0.0) / resolution_;
  whole_circumscribed_cells_ = options_.footprint.radiusAbout(0.0, 0.0) / resolution_;
  const double inflation = std::max(options_.inflation_radius, inscribed_radius_);
  const double cap = std::ceil(std::max(inflation / resolution_, whole_circumscribed_cells_ + 1.5)) + 1.0;
  if (cap > kMaxCapCells) {
    fail("inflation_radius and footprint span " + str(cap) + " cells at resolution " + str(resolution_) +
         " (at most " + std::to_string(kMaxCapCells) + ")");
  }
  cap_cells_ = static_cast<int>(cap);
  cap_sq_ = cap_cells_ * cap_cells_;
  cost_by_sq_dist_.assign(static_cast<std::size_t>(cap_sq_) + 1, kFree);
  const double tolerance = 1e-6 * resolution_;
  for (int32_t s = 0; s <= cap_sq_; ++s) {
    const double d = std::sqrt(static_cast<double>(s)) * resolution_;
    uint8_t c = kFree;
    if (s == 0) {
      c = kLethal;
    } else if (d <= inscribed_radius_ + tolerance) {
      c = kInscribed;
    } else if (d <= inflation + tolerance) {
      c = static_cast<uint8_t>(kMaxInflated * std::exp(-options_.cost_scaling_factor * (d - inscribed_radius_)));
    }
    cost_by_sq_dist_[static_cast<std::size_t>(s)] = c;
  }

  const std::size_t n = static_cast<std::size_t>(width_) * static_cast<std::size_t>(height_);
  map_ = map.cells();
  live_.assign(n, 0);
  live_box_ = Box();
  sq_dist_.assign(n, cap_sq_);
  cost_.assign(n, kFree);
  pending_ = Box();
  pending_.add(0, 0);
  pending_.add(width_ - 1, height_ - 1);
  refresh();
}

int Costmap::cellClass(int8_t map_value, uint8_t live) const {
  if (live || map_value >= options_.occupied_threshold) return 1;
  if (map_value < 0) return options_.unknown_as == UnknownAs::kLethal ? 1 : 2;
  return 0;
}

bool Costmap::lethal(std::size_t i) const { return cellClass(map_[i], live_[i]) == 1; }

void Costmap::setMap(const OccupancyGrid& map) {
  checkMap(map);
  const bool same = map.width() == width_ && map.height() == height_ && map.resolution() == resolution_ &&
                    map.originX() == origin_x_ && map.originY() == origin_y_;
  if (!same) {
    rebuild(map);
    return;
  }
  const std::vector<int8_t>& cells = map.cells();
  for (int cy = 0; cy < height_; ++cy) {
    for (int cx = 0; cx < width_; ++cx) {
      const std::size_t i = index(cx, cy);
      if (cellClass(map_[i], live_[i]) != cellClass(cells[i], live_[i])) pending_.add(cx, cy);
    }
  }
  map_ = cells;
  refresh();
}

void Costmap::setLive(int cx, int cy, uint8_t value) {
  const std::size_t i = index(cx, cy);
  if (live_[i] == value) return;
  const int before = cellClass(map_[i], live_[i]);
  live_[i] = value;
  if (cellClass(map_[i], value) != before) pending_.add(cx, cy);
  if (value) live_box_.add(cx, cy);
}

void Costmap::clearScans() {
  if (!live_box_.empty()) {
    for (int cy = live_box_.y0; cy <= live_box_.y1; ++cy) {
      for (int cx = live_box_.x0; cx <= live_box_.x1; ++cx) setLive(cx, cy, 0);
    }
  }
  live_box_ = Box();
  refresh();
}

int Costmap::clearFootprint(const Pose2D& pose, bool touched_too) {
  if (!std::isfinite(pose.x) || !std::isfinite(pose.y) || !std::isfinite(pose.theta)) return 0;
  const double reach = circumscribed_radius_;
  int cx0, cy0, cx1, cy1;
  if (!worldToCell(std::max(pose.x - reach, origin_x_), std::max(pose.y - reach, origin_y_), cx0, cy0)) return 0;
  const double top_x = std::min(pose.x + reach, origin_x_ + (width_ - 0.5) * resolution_);
  const double top_y = std::min(pose.y + reach, origin_y_ + (height_ - 0.5) * resolution_);
  if (!worldToCell(top_x, top_y, cx1, cy1)) return 0;
  const double c = std::cos(pose.theta), s = std::sin(pose.theta);
  int changed = 0;
  for (int cy = cy0; cy <= cy1; ++cy) {
    for (int cx = cx0; cx <= cx1; ++cx) {
      const std::size_t i = index(cx, cy);
      if (cellClass(map_[i], live_[i]) == 0) continue;
      double x, y;
      cellToWorld(cx, cy, x, y);
      const double dx = x - pose.x, dy = y - pose.y;
      if (!options_.footprint.contains(c * dx + s * dy, -s * dx + c * dy)) continue;
      map_[i] = wheelchair_hw::OccupancyGrid::kFree;
      live_[i] = 0;
      pending_.add(cx, cy);
      ++changed;
    }
  }
  if (touched_too) {
    visitFootprint<false>(pose, [&](std::size_t i) {
      if (cellClass(map_[i], live_[i]) != 0) {
        map_[i] = wheelchair_hw::OccupancyGrid::kFree;
        live_[i] = 0;
        pending_.add(static_cast<int>(i % static_cast<std::size_t>(width_)),
                     static_cast<int>(i / static_cast<std::size_t>(width_)));
        ++changed;
      }
      return false;
    });
  }
  refresh();
  return changed;
}

void Costmap::markPoints(const std::vector<Point2D>& points) {
  int cx, cy;
  for (const Point2D& p : points) {
    if (worldToCell(p.x, p.y, cx, cy)) setLive(cx, cy, 1);
  }
  refresh();
}

void Costmap::clearRay(const Point2D& from, const Point2D& to, bool include_end) {
  const double range = options_.raytrace_range;
  const double length = std::hypot(to.x - from.x, to.y - from.y);
  if (!(range > 0.0) || !(length > 0.0) || !std::isfinite(length)) return;
  Point2D end = to;
  if (length > range) {
    // The hit is out of reach: clear all the way to the range.
    const double f = range / length;
    end = {from.x + f * (to.x - from.x), from.y + f * (to.y - from.y)};
    include_end = true;
  }
  int end_x = INT_MIN, end_y = INT_MIN;
  if (!include_end && !worldToCell(end.x, end.y, end_x, end_y)) end_x = end_y = INT_MIN;
  double u0 = (from.x - origin_x_) / resolution_, v0 = (from.y - origin_y_) / resolution_;
  double u1 = (end.x - origin_x_) / resolution_, v1 = (end.y - origin_y_) / resolution_;
  if (!std::isfinite(u0) || !std::isfinite(v0) || !std::isfinite(u1) || !std::isfinite(v1)) return;
  if (!detail::clipSegment(u0, v0, u1, v1, width_, height_)) return;
  u0 = std::clamp<double>(u0, 0.0, width_);
  u1 = std::clamp<double>(u1, 0.0, width_);
  v0 = std::clamp<double>(v0, 0.0, height_);
  v1 = std::clamp<double>(v1, 0.0, height_);
  detail::traverseSegment(u0, v0, u1, v1, [&](int i, int j) {
    if (inside(i, j) && !(i == end_x && j == end_y)) setLive(i, j, 0);
    return false;
  });
}

void Costmap::applyObservation(const Observation& observation, bool marking) {
  const Point2D& o = observation.origin;
  if (!marking) {
    for (const Point2D& p : observation.hits) {
      if (finite(p)) clearRay(o, p, false);
    }
    for (const Point2D& p : observation.misses) {
      if (finite(p)) clearRay(o, p, true);
    }
    return;
  }
  int cx, cy;
  for (const Point2D& p : observation.hits) {
    if (std::hypot(p.x - o.x, p.y - o.y) <= options_.obstacle_range && worldToCell(p.x, p.y, cx, cy)) {
      setLive(cx, cy, 1);
    }
  }
}

void Costmap::addObservation(const Observation& observation) {
  if (!finite(observation.origin)) fail("observation origin is not finite");
  applyObservation(observation, false);
  applyObservation(observation, true);
  refresh();
}

void Costmap::replaceObservations(const std::vector<Observation>& observations) {
  for (const Observation& o : observations) {
    if (!finite(o.origin)) fail("observation origin is not finite");
  }
  if (!live_box_.empty()) {
    for (int cy = live_box_.y0; cy <= live_box_.y1; ++cy) {
      for (int cx = live_box_.x0; cx <= live_box_.x1; ++cx) setLive(cx, cy, 0);
    }
  }
  live_box_ = Box();
  // Nothing is left for the rays to clear: only mark.
  for (const Observation& o : observations) applyObservation(o, true);
  refresh();
}

Costmap::Observation Costmap::observationFromScan(const Pose2D& robot, const wheelchair_hw::Scan& scan) {
  if (!finite(robot)) throw std::invalid_argument("Costmap::observationFromScan: robot pose is not finite");
  const Pose2D sensor = robot * scan.mount.pose();
  Observation obs;
  obs.origin = {sensor.x, sensor.y};
  for (std::size_t i = 0; i < scan.ranges.size(); ++i) {
    const double r = scan.ranges[i];
    if (std::isnan(r) || r < scan.mount.min_range) continue;
    const bool hit = std::isfinite(r) && r < scan.mount.max_range;
    const double length = hit ? r : scan.mount.max_range;
    if (!std::isfinite(length)) continue;
    const double a = scan.angle_min + static_cast<double>(i) * scan.angle_increment;
    Point2D p;
    sensor.transformPoint(length * std::cos(a), length * std::sin(a), p.x, p.y);
    (hit ? obs.hits : obs.misses).push_back(p);
  }
  return obs;
}

void Costmap::refresh() {
  if (pending_.empty()) return;
  // Cells within cap of a change may change; they need the lethal cells within cap of them.
  Box inner;
  inner.add(std::max(0, pending_.x0 - cap_cells_), std::max(0, pending_.y0 - cap_cells_));
  inner.add(std::min(width_ - 1, pending_.x1 + cap_cells_), std::min(height_ - 1, pending_.y1 + cap_cells_));
  Box outer;
  outer.add(std::max(0, inner.x0 - cap_cells_), std::max(0, inner.y0 - cap_cells_));
  outer.add(std::min(width_ - 1, inner.x1 + cap_cells_), std::min(height_ - 1, inner.y1 + cap_cells_));
  pending_ = Box();

  const int w = outer.x1 - outer.x0 + 1, h = outer.y1 - outer.y0 + 1;
  // Vertical distance (cells) to the nearest lethal cell in the column, row by row.
  dt_column_.assign(static_cast<std::size_t>(w) * static_cast<std::size_t>(h), 0);
  const int far = cap_cells_ + 1;  // "none within cap"; fits in 16 bits
  for (int y = 0; y < h; ++y) {
    uint16_t* row = &dt_column_[static_cast<std::size_t>(y) * w];
    const uint16_t* below = y > 0 ? row - w : nullptr;
    const std::size_t base = index(outer.x0, outer.y0 + y);
    for (int x = 0; x < w; ++x) {
      row[x] = static_cast<uint16_t>(lethal(base + x) ? 0 : (below ? std::min(below[x] + 1, far) : far));
    }
  }
  for (int y = h - 2; y >= 0; --y) {
    uint16_t* row = &dt_column_[static_cast<std::size_t>(y) * w];
    const uint16_t* above = row + w;
    for (int x = 0; x < w; ++x) row[x] = static_cast<uint16_t>(std::min<int>(row[x], above[x] + 1));
  }
  // Then the exact squared Euclidean distance along each row of the inner box.
  dt_f_.resize(w);
  dt_d_.resize(w);
  dt_v_.resize(w);
  dt_z_.resize(w + 1);
  for (int y = inner.y0 - outer.y0; y <= inner.y1 - outer.y0; ++y) {
    const uint16_t* row = &dt_column_[static_cast<std::size_t>(y) * w];
    bool any = false;
    for (int x = 0; x < w; ++x) {
      dt_f_[x] = row[x] >= far ? kFarSq : int64_t{row[x]} * row[x];
      any = any || row[x] < far;
    }
    const std::size_t base = index(outer.x0, outer.y0 + y);
    if (!any) {
      for (int x = inner.x0 - outer.x0; x <= inner.x1 - outer.x0; ++x) sq_dist_[base + x] = cap_sq_;
      continue;
    }
    envelope(dt_f_.data(), w, dt_d_.data(), dt_v_.data(), dt_z_.data());
    for (int x = inner.x0 - outer.x0; x <= inner.x1 - outer.x0; ++x) {
      sq_dist_[base + x] = static_cast<int32_t>(std::min<int64_t>(dt_d_[x], cap_sq_));
    }
  }
  for (int cy = inner.y0; cy <= inner.y1; ++cy) {
    for (int cx = inner.x0; cx <= inner.x1; ++cx) {
      const std::size_t i = index(cx, cy);
      cost_[i] = cellCost(i);
    }
  }
}

uint8_t Costmap::cellCost(std::size_t i) const {
  const int cls = cellClass(map_[i], live_[i]);
  if (cls == 1) return kLethal;
  const uint8_t c = cost_by_sq_dist_[static_cast<std::size_t>(sq_dist_[i])];
  if (cls == 2) {
    if (options_.unknown_as == UnknownAs::kCost) return std::max<uint8_t>(c, static_cast<uint8_t>(options_.unknown_cost));
    return c >= kInscribed ? c : kUnknown;
  }
  return c;
}

bool Costmap::worldToCell(double x, double y, int& cx, int& cy) const {
  const double u = (x - origin_x_) / resolution_;
  const double v = (y - origin_y_) / resolution_;
  if (!(u >= 0.0 && v >= 0.0 && u < width_ && v < height_)) return false;  // also NaN
  cx = std::min(static_cast<int>(u), width_ - 1);
  cy = std::min(static_cast<int>(v), height_ - 1);
  return true;
}

void Costmap::cellToWorld(int cx, int cy, double& x, double& y) const {
  x = origin_x_ + (cx + 0.5) * resolution_;
  y = origin_y_ + (cy + 0.5) * resolution_;
}

wheelchair_hw::OccupancyGrid Costmap::toOccupancyGrid() const {
  wheelchair_hw::OccupancyGrid grid(width_, height_, resolution_, origin_x_, origin_y_);
  for (std::size_t i = 0; i < cost_.size(); ++i) {
    const uint8_t c = cost_[i];
    grid.cells()[i] = c == kUnknown ? wheelchair_hw::OccupancyGrid::kUnknown
                      : c == kLethal ? wheelchair_hw::OccupancyGrid::kOccupied
                      : c == kInscribed ? 99
                                        : static_cast<int8_t>(c * 98 / kMaxInflated);
  }
  return grid;
}

OccupancyGrid Costmap::mapFromCostGrid(const OccupancyGrid& cost_grid) {
  OccupancyGrid map(cost_grid.width(), cost_grid.height(), cost_grid.resolution(), cost_grid.originX(),
                    cost_grid.originY());
  const std::vector<int8_t>& in = cost_grid.cells();
  std::vector<int8_t>& out = map.cells();
  for (std::size_t i = 0; i < in.size(); ++i) {
    out[i] = in[i] == OccupancyGrid::kOccupied ? OccupancyGrid::kOccupied
             : in[i] < 0                       ? OccupancyGrid::kUnknown
                                               : OccupancyGrid::kFree;
  }
  return map;
}

uint8_t Costmap::costAt(double x, double y) const {
  int cx, cy;
  return worldToCell(x, y, cx, cy) ? cost_[index(cx, cy)] : kLethal;
}

double Costmap::obstacleDistance(int cx, int cy) const {
  if (!inside(cx, cy)) return 0.0;
  return std::sqrt(static_cast<double>(sq_dist_[index(cx, cy)])) * resolution_;
}

double Costmap::maxObstacleDistance() const { return cap_cells_ * resolution_; }

template <bool kSkipClear, typename Visit>
bool Costmap::visitFootprint(const std::vector<Point2D>& cells, const Pose2D& pose, Visit&& visit) const {
  constexpr std::size_t kLocal = 32;
  const std::size_t n = cells.size();
  double local_u[kLocal], local_v[kLocal], local_x[kLocal];
  std::vector<double> heap;
  double* u = local_u;
  double* v = local_v;
  double* xs = local_x;
  if (n > kLocal) {
    heap.resize(3 * n);
    u = heap.data();
    v = u + n;
    xs = v + n;
  }
  const double c = std::cos(pose.theta), s = std::sin(pose.theta);
  const double pu = (pose.x - origin_x_) / resolution_, pv = (pose.y - origin_y_) / resolution_;
  double u_min = pu, u_max = pu, v_min = pv, v_max = pv;
  for (std::size_t k = 0; k < n; ++k) {
    const Point2D& f = cells[k];
    u[k] = pu + c * f.x - s * f.y;
    v[k] = pv + s * f.x + c * f.y;
    u_min = std::min(u_min, u[k]);
    u_max = std::max(u_max, u[k]);
    v_min = std::min(v_min, v[k]);
    v_max = std::max(v_max, v[k]);
  }
  if (!(u_min >= 0.0 && v_min >= 0.0 && u_max < width_ && v_max < height_)) return true;

  // The outline: every cell an edge passes through.
  for (std::size_t a = 0; a < n; ++a) {
    const std::size_t b = a + 1 == n ? 0 : a + 1;
    if (kSkipClear) {
      // Every cell the edge crosses has its centre within half the edge plus
      // a diagonal of the centre of the cell holding the edge's midpoint.
      const double du = u[b] - u[a], dv = v[b] - v[a];
      const int mi = static_cast<int>(u[a] + 0.5 * du), mj = static_cast<int>(v[a] + 0.5 * dv);
      const double reach = 0.5 * std::sqrt(du * du + dv * dv) + kDiagonal;
      if (static_cast<double>(sq_dist_[index(mi, mj)]) > reach * reach) continue;
    }
    if (detail::traverseSegment(u[a], v[a], u[b], v[b], [&](int i, int j) { return visit(index(i, j)); })) {
      return true;
    }
  }
  // The inside: cells whose centre is inside, row by row.
  const int j0 = std::max(0, static_cast<int>(std::ceil(v_min - 0.5)));
  const int j1 = std::min(height_ - 1, static_cast<int>(std::floor(v_max - 0.5)));
  for (int j = j0; j <= j1; ++j) {
    const double vc = j + 0.5;
    std::size_t m = 0;
    for (std::size_t a = 0; a < n; ++a) {
      const std::size_t b = a + 1 == n ? 0 : a + 1;
      if ((v[a] <= vc) != (v[b] <= vc)) xs[m++] = u[a] + (vc - v[a]) * (u[b] - u[a]) / (v[b] - v[a]);
    }
    std::sort(xs, xs + m);
    const std::size_t base = index(0, j);
    for (std::size_t p = 0; p + 1 < m; p += 2) {
      const int i0 = std::max(0, static_cast<int>(std::ceil(xs[p] - 0.5)));
      const int i1 = std::min(width_ - 1, static_cast<int>(std::floor(xs[p + 1] - 0.5)));
      if (kSkipClear && i0 <= i1) {
        // No lethal cell in the run when the nearest one is farther from its middle cell than its ends are.
        const int mid = (i0 + i1) / 2, reach = std::max(mid - i0, i1 - mid);
        if (sq_dist_[base + static_cast<std::size_t>(mid)] > reach * reach) continue;
      }
      for (int i = i0; i <= i1; ++i) {
        if (visit(base + static_cast<std::size_t>(i))) return true;
      }
    }
  }
  return false;
}

bool Costmap::footprintInCollision(const Pose2D& pose) const {
  return inCollision(pose, footprint_cells_, inscribed_cells_, circumscribed_cells_);
}

bool Costmap::wholeFootprintInCollision(const Pose2D& pose) const {
  return inCollision(pose, whole_cells_, whole_inscribed_cells_, whole_circumscribed_cells_);
}

bool Costmap::inCollision(const Pose2D& pose, const std::vector<Point2D>& cells, double inscribed_cells,
                          double circumscribed_cells) const {
  if (!finite(pose)) return true;
  int cx, cy;
  if (!worldToCell(pose.x, pose.y, cx, cy)) return true;
  // The nearest lethal cell from the pose's cell settles most poses.
  const double d = std::sqrt(static_cast<double>(sq_dist_[index(cx, cy)]));
  if (d + kHalfDiagonal < inscribed_cells) return true;
  if (d > circumscribed_cells + kDiagonal) {
    const double pu = (pose.x - origin_x_) / resolution_, pv = (pose.y - origin_y_) / resolution_;
    const double r = circumscribed_cells;
    if (pu - r >= 0.0 && pv - r >= 0.0 && pu + r < width_ && pv + r < height_) return false;
  }
  return visitFootprint<true>(cells, pose, [this](std::size_t i) { return cost_[i] == kLethal; });
}

uint8_t Costmap::footprintCost(const Pose2D& pose) const {
  if (!finite(pose)) return kLethal;
  uint8_t worst = kFree;
  bool unknown = false;
  const bool stopped = visitFootprint<false>(pose, [&](std::size_t i) {
    const uint8_t c = cost_[i];
    if (c == kLethal) return true;
    if (c == kUnknown) {
      unknown = true;
    } else if (c > worst) {
      worst = c;
    }
    return false;
  });
  if (stopped) return kLethal;
  return unknown ? kUnknown : worst;
}

}  // namespace wheelchair_nav
