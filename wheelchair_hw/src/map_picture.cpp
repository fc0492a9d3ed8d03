#include "wheelchair_hw/map_picture.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <stdexcept>

#include "wheelchair_hw/gray_image.h"

namespace wheelchair_hw {

using wheelchair_hw::Pose2D;

namespace {
constexpr uint8_t kUnknownGrey = 205;  // map_server's unknown

// Clips the segment to [lo_x, hi_x] x [lo_y, hi_y] (Liang-Barsky); false when
// nothing of it is inside.
bool clip(double& x0, double& y0, double& x1, double& y1, double lo_x, double lo_y, double hi_x, double hi_y) {
  double t0 = 0.0, t1 = 1.0;
  const double dx = x1 - x0, dy = y1 - y0;
  const double p[4] = {-dx, dx, -dy, dy};
  const double q[4] = {x0 - lo_x, hi_x - x0, y0 - lo_y, hi_y - y0};
  for (int i = 0; i < 4; ++i) {
    if (p[i] == 0.0) {
      if (q[i] < 0.0) return false;
      continue;
    }
    const double t = q[i] / p[i];
    if (p[i] < 0.0) {
      if (t > t1) return false;
      t0 = std::max(t0, t);
    } else {
      if (t < t0) return false;
      t1 = std::min(t1, t);
    }
  }
  const double nx0 = x0 + t0 * dx, ny0 = y0 + t0 * dy;
  x1 = x0 + t1 * dx;
  y1 = y0 + t1 * dy;
  x0 = nx0;
  y0 = ny0;
  return true;
}
}  // namespace

MapPicture::MapPicture(const OccupancyGrid& map) : MapPicture(map, Options()) {}

MapPicture::MapPicture(const OccupancyGrid& map, const Options& options) : options_(options) {
  if (map.width() <= 0 || map.height() <= 0) throw std::invalid_argument("MapPicture: the map is empty");
  if (options_.max_pixels < 1 || options_.max_pixels > 20000) {
    throw std::invalid_argument("MapPicture: max_pixels must be in [1, 20000]");
  }
  if (options_.line_width < 1 || options_.line_width > 50) {
    throw std::invalid_argument("MapPicture: line_width must be in [1, 50]");
  }
  if (!(options_.fov_radius >= 0.0) || !(options_.fov_alpha >= 0.0 && options_.fov_alpha <= 1.0)) {
    throw std::invalid_argument("MapPicture: fov_radius must be >= 0 and fov_alpha in [0, 1]");
  }
  resolution_ = map.resolution();
  origin_x_ = map.originX();
  origin_y_ = map.originY();
  pixels_per_cell_ = static_cast<double>(options_.max_pixels) / std::max(map.width(), map.height());
  width_ = std::max(1, std::min(options_.max_pixels, static_cast<int>(std::floor(map.width() * pixels_per_cell_ + 1e-9))));
  height_ = std::max(1, std::min(options_.max_pixels, static_cast<int>(std::floor(map.height() * pixels_per_cell_ + 1e-9))));
  rgb_.assign(static_cast<std::size_t>(width_) * height_ * 3, 0);
  renderMap(map);
}

void MapPicture::renderMap(const OccupancyGrid& map) {
  const double s = pixels_per_cell_;
  // The cells a pixel column / row covers: [first, last].
  auto range = [s](int pixel, int cells, int& first, int& last) {
    first = std::min(cells - 1, static_cast<int>(std::floor(pixel / s)));
    last = std::max(first, std::min(cells - 1, static_cast<int>(std::ceil((pixel + 1) / s)) - 1));
  };
  std::vector<int> col_first(width_), col_last(width_);
  for (int i = 0; i < width_; ++i) range(i, map.width(), col_first[i], col_last[i]);
  for (int j = 0; j < height_; ++j) {
    int row_first, row_last;
    range(height_ - 1 - j, map.height(), row_first, row_last);  // picture row 0 is the top
    for (int i = 0; i < width_; ++i) {
      int most = -1;  // most occupied known value
      for (int cy = row_first; cy <= row_last; ++cy) {
        for (int cx = col_first[i]; cx <= col_last[i]; ++cx) most = std::max(most, static_cast<int>(map.at(cx, cy)));
      }
      const uint8_t grey =
          most < 0 ? kUnknownGrey : static_cast<uint8_t>(std::lround(255.0 * (100 - std::min(most, 100)) / 100.0));
      uint8_t* p = &rgb_[(static_cast<std::size_t>(j) * width_ + i) * 3];
      p[0] = p[1] = p[2] = grey;
    }
  }
}

void MapPicture::toPixel(double x, double y, double& px, double& py) const {
  px = (x - origin_x_) / resolution_ * pixels_per_cell_;
  py = height_ - (y - origin_y_) / resolution_ * pixels_per_cell_;
}

MapPicture::Colour MapPicture::pixel(int px, int py) const {
  if (px < 0 || py < 0 || px >= width_ || py >= height_) throw std::out_of_range("MapPicture::pixel outside");
  const uint8_t* p = &rgb_[(static_cast<std::size_t>(py) * width_ + px) * 3];
  return {p[0], p[1], p[2]};
}

void MapPicture::plot(int px, int py, Colour c) {
  if (px < 0 || py < 0 || px >= width_ || py >= height_) return;
  uint8_t* p = &rgb_[(static_cast<std::size_t>(py) * width_ + px) * 3];
  p[0] = c.r;
  p[1] = c.g;
  p[2] = c.b;
}

void MapPicture::blend(int px, int py, Colour c, double alpha) {
  if (px < 0 || py < 0 || px >= width_ || py >= height_) return;
  uint8_t* p = &rgb_[(static_cast<std::size_t>(py) * width_ + px) * 3];
  p[0] = static_cast<uint8_t>(std::lround((1.0 - alpha) * p[0] + alpha * c.r));
  p[1] = static_cast<uint8_t>(std::lround((1.0 - alpha) * p[1] + alpha * c.g));
  p[2] = static_cast<uint8_t>(std::lround((1.0 - alpha) * p[2] + alpha * c.b));
}

void MapPicture::drawPixelLine(double px0, double py0, double px1, double py1, Colour colour) {
  if (!std::isfinite(px0) || !std::isfinite(py0) || !std::isfinite(px1) || !std::isfinite(py1)) return;
  const int w = options_.line_width;
  const double margin = w + 1.0;
  if (!clip(px0, py0, px1, py1, -margin, -margin, width_ + margin, height_ + margin)) return;
  // Bresenham between the pixels, stamping a w x w square at each step.
  int x0 = static_cast<int>(std::floor(px0)), y0 = static_cast<int>(std::floor(py0));
  const int x1 = static_cast<int>(std::floor(px1)), y1 = static_cast<int>(std::floor(py1));
  const int dx = std::abs(x1 - x0), dy = -std::abs(y1 - y0);
  const int sx = x0 < x1 ? 1 : -1, sy = y0 < y1 ? 1 : -1;
  int err = dx + dy;
  const int lo = -(w - 1) / 2, hi = w / 2;
  while (true) {
    for (int oy = lo; oy <= hi; ++oy) {
      for (int ox = lo; ox <= hi; ++ox) plot(x0 + ox, y0 + oy, colour);
    }
    if (x0 == x1 && y0 == y1) break;
    const int e2 = 2 * err;
    if (e2 >= dy) {
      err += dy;
      x0 += sx;
    }
    if (e2 <= dx) {
      err += dx;
      y0 += sy;
    }
  }
}

void MapPicture::drawLine(double x0, double y0, double x1, double y1, Colour colour) {
  double px0, py0, px1, py1;
  toPixel(x0, y0, px0, py0);
  toPixel(x1, y1, px1, py1);
  drawPixelLine(px0, py0, px1, py1, colour);
}

void MapPicture::tintRect(double x0, double y0, double x1, double y1, Colour colour, double alpha) {
  double px0, py0, px1, py1;
  toPixel(x0, y0, px0, py0);
  toPixel(x1, y1, px1, py1);
  if (!std::isfinite(px0) || !std::isfinite(py0) || !std::isfinite(px1) || !std::isfinite(py1)) return;
  // Every pixel whose centre lies inside, and at least the one under the rectangle's centre.
  const int a = static_cast<int>(std::ceil(std::min(px0, px1) - 0.5)), b = static_cast<int>(std::floor(std::max(px0, px1) - 0.5));
  const int c = static_cast<int>(std::ceil(std::min(py0, py1) - 0.5)), d = static_cast<int>(std::floor(std::max(py0, py1) - 0.5));
  if (a > b || c > d) {
    blend(static_cast<int>(std::floor(0.5 * (px0 + px1))), static_cast<int>(std::floor(0.5 * (py0 + py1))), colour, alpha);
    return;
  }
  for (int py = std::max(c, 0); py <= std::min(d, height_ - 1); ++py) {
    for (int px = std::max(a, 0); px <= std::min(b, width_ - 1); ++px) blend(px, py, colour, alpha);
  }
}

void MapPicture::drawPath(const std::vector<Pose2D>& path, Colour colour) {
  if (path.size() == 1) drawLine(path[0].x, path[0].y, path[0].x, path[0].y, colour);
  // Skip segments shorter than a pixel: long runs have thousands of poses.
  std::size_t last = 0;
  const double min_step = 1.0 / scale();
  for (std::size_t i = 1; i < path.size(); ++i) {
    const bool final_pose = i + 1 == path.size();
    if (!final_pose && std::hypot(path[i].x - path[last].x, path[i].y - path[last].y) < min_step) continue;
    drawLine(path[last].x, path[last].y, path[i].x, path[i].y, colour);
    last = i;
  }
}

void MapPicture::drawPath(const std::vector<wheelchair_hw::StampedPose>& path, Colour colour) {
  std::vector<Pose2D> poses;
  poses.reserve(path.size());
  for (const auto& p : path) poses.push_back(p.pose);
  drawPath(poses, colour);
}

void MapPicture::drawChair(const Pose2D& pose, const wheelchair_hw::Polygon& footprint, Colour colour) {
  const auto& v = footprint.vertices();
  double front = 0.0;
  for (std::size_t i = 0; i < v.size(); ++i) {
    const auto& a = v[i];
    const auto& b = v[(i + 1) % v.size()];
    double ax, ay, bx, by;
    pose.transformPoint(a.x, a.y, ax, ay);
    pose.transformPoint(b.x, b.y, bx, by);
    drawLine(ax, ay, bx, by, colour);
    front = std::max(front, a.x);
  }
  double fx, fy;
  pose.transformPoint(front, 0.0, fx, fy);
  drawLine(pose.x, pose.y, fx, fy, colour);
}

void MapPicture::drawSensors(const Pose2D& chair_pose, const std::vector<wheelchair_hw::SensorMount>& sensors,
                             Colour colour) {
  for (const wheelchair_hw::SensorMount& m : sensors) {
    const Pose2D sensor = chair_pose * m.pose();
    const double radius = options_.fov_radius > 0.0 ? std::min(options_.fov_radius, m.max_range) : m.max_range;
    const double half = 0.5 * m.fov;
    const bool full = m.fullCircle();
    // Fill: every pixel within the radius and the angular span.
    double cx, cy;
    toPixel(sensor.x, sensor.y, cx, cy);
    const double r_px = radius * scale();
    const int x_lo = std::max(0, static_cast<int>(std::floor(cx - r_px)));
    const int x_hi = std::min(width_ - 1, static_cast<int>(std::ceil(cx + r_px)));
    const int y_lo = std::max(0, static_cast<int>(std::floor(cy - r_px)));
    const int y_hi = std::min(height_ - 1, static_cast<int>(std::ceil(cy + r_px)));
    for (int py = y_lo; py <= y_hi; ++py) {
      for (int px = x_lo; px <= x_hi; ++px) {
        const double dx = px + 0.5 - cx, dy = cy - (py + 0.5);  // picture y grows downwards
        if (dx * dx + dy * dy > r_px * r_px) continue;
        if (!full && std::fabs(wheelchair_hw::normalizeAngle(std::atan2(dy, dx) - sensor.theta)) > half) continue;
        blend(px, py, colour, options_.fov_alpha);
      }
    }
    // Outline: the two edges and the arc.
    const int segments = std::max(8, static_cast<int>(std::ceil(m.fov / (M_PI / 36.0))));
    double prev_x = 0.0, prev_y = 0.0;
    for (int k = 0; k <= segments; ++k) {
      const double a = sensor.theta - half + m.fov * k / segments;
      const double x = sensor.x + radius * std::cos(a), y = sensor.y + radius * std::sin(a);
      if (k > 0) drawLine(prev_x, prev_y, x, y, colour);
      prev_x = x;
      prev_y = y;
    }
    if (!full) {
      drawLine(sensor.x, sensor.y, sensor.x + radius * std::cos(sensor.theta - half),
               sensor.y + radius * std::sin(sensor.theta - half), colour);
      drawLine(sensor.x, sensor.y, sensor.x + radius * std::cos(sensor.theta + half),
               sensor.y + radius * std::sin(sensor.theta + half), colour);
    }
  }
}

void MapPicture::write(const std::string& path) const { ImageFile::writeRgbPng(width_, height_, rgb_, path); }

}  // namespace wheelchair_hw
